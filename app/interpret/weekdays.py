"""Weekdays as days: "deliveries Monday and Wednesday" is a plan of two routes, Monday's first, and
"Monday" in the rest of the text means day 1. A lone weekday in passing, or one said to be off, is no day."""

from __future__ import annotations

import re

_WEEKDAYS = ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday")
_SHORT_DAY = r"(?i:mon|tues?|wed|thu(?:rs?)?|fri|sat|sun)"
_WEEKDAY = re.compile(
    r"\b(?:(?i:(?P<full>" + "|".join(_WEEKDAYS) + r"))s?|(?P<short>Mon|Tues?|Wed|Thu(?:rs?)?|Fri|Sat|Sun)\.?|"
    rf"(?P<slashed>{_SHORT_DAY}(?=\s*/\s*{_SHORT_DAY}\b)|(?<=/){_SHORT_DAY})|"
    r"(?P<lower>(?<=\bon\s)(?:mon|tues?|wed|thu(?:rs?)?|fri|sat|sun)(?!\s+(?:the|a|an|my|our)\b)|"
    r"(?:mon|tues?|wed|thu(?:rs?)?|fri|sat|sun)(?=\s*[=:]\s*\S)))\b"
)  # "Monday", "mondays", "Tue", "Thurs" (capitalised: "sun" and "wed" are words), and "mon/tue/wed"
_RANGE = re.compile(
    r"(?P<a>\w+)\.?\s*(?:-|–|—|to|through|thru|until|till)\s*(?P<b>\w+)\.?", re.IGNORECASE
)  # "Monday to Thursday", "Mon-Thu"
_DAY_OFF = re.compile(
    r"^\.?\s*(?:is|are|will\s+be)\s+(?:a\s+)?(?:bank\s+|public\s+)?(?:holiday|off|closed|free)\b", re.IGNORECASE
)  # "(Mon is a bank holiday)": a day with no route
_OPENS_WITH_DAY = re.compile(
    r"^\W*(?:(?:\d{1,2}|[a-z])[.):]\s*)?(?:(?:and|then|on|every|each|for|day\s*\d*\s*[:=-]?)\s+)*$", re.IGNORECASE
)
_SCHEDULE_SPLIT = re.compile(r"(?<=[.!?])\s+|\n+")


def _weekday(match: re.Match[str]) -> str:
    """The weekday a match names, as its full lowercase name."""
    if match.group("full"):
        return match.group("full").lower()
    short = match.group("short") or match.group("slashed") or match.group("lower") or match.group(0)
    return next(day for day in _WEEKDAYS if day.startswith(short.lower()[:3]))


def named_weekdays(text: str) -> list[str]:
    """The weekdays the plan runs on, in week order: those named together in one sentence or line ("Monday
    and Wednesday at the campsite", "days: [Mon, Tue, Wed]", "Monday to Thursday" as four) or opening one
    ("On Monday I sleep at X."); not a lone weekday in passing ("the round is on Saturday ... a party on
    Sunday") nor one said to be off ("Mon is a bank holiday")."""
    days: set[str] = set()
    for sentence in _SCHEDULE_SPLIT.split(text):
        found = [m for m in _WEEKDAY.finditer(sentence) if not _DAY_OFF.match(sentence[m.end() :])]
        names = {_weekday(m) for m in found}
        for span in _RANGE.finditer(sentence):
            first, last = (_WEEKDAY.fullmatch(span.group(k) or "") for k in ("a", "b"))
            if first and last:
                a, b = _WEEKDAYS.index(_weekday(first)), _WEEKDAYS.index(_weekday(last))
                names |= set(_WEEKDAYS[a : b + 1]) if a <= b else set()
        opens = bool(found) and bool(_OPENS_WITH_DAY.match(sentence[: found[0].start()]))
        if len(names) >= 2 or opens:
            days |= names
    return sorted(days, key=_WEEKDAYS.index)


def weekdays_as_days(text: str) -> str:
    """The plan's weekdays ('Monday' ... 'Friday') become 'day 1' ... in week order; other weekdays stay."""
    named = named_weekdays(text)
    if len(named) < 2:
        return text

    def day(match: re.Match[str]) -> str:
        name = _weekday(match)
        return f"day {named.index(name) + 1}" if name in named else match.group(0)

    text = _NUMBERED_WEEKDAY.sub(lambda m: f"day {m.group('n')}", text)  # "Tuesday (day 1)" says its number
    text = _DATED_WEEKDAY.sub(lambda m: m.group("w"), text)  # "Thursday 7th": the 7th is the date, not a count
    return _WEEKDAY.sub(day, text)


_DATED_WEEKDAY = re.compile(
    r"(?P<w>"
    + _WEEKDAY.pattern
    + r")\s+(?:the\s+)?(?:\d{1,2}(?:st|nd|rd|th)\b|\d{1,2}(?=\s*(?:[,/);.\n\-–—]|$|\s(?:then|and|to|"
    r"until|or)\b|\s+(?:of\s+)?(?:jan|feb|mar|apr|may|jun|jul|aug|sep|oct|nov|dec))))(?:\s+(?:of\s+)?(?:jan|feb|mar|"
    r"apr|may|jun|jul|aug|sep|oct|nov|dec)[a-z]*\.?)?",
    re.IGNORECASE,
)
_NUMBERED_WEEKDAY = re.compile(_WEEKDAY.pattern + r"\s*[(\[]\s*day\s*#?\s*(?P<n>\d+)\s*[)\]]", re.IGNORECASE)
