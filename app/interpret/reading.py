"""All constraint readers over one message: number words to digits, then fleet, depots, limits, timing,
ordering and objective, each filling its part of one Facts value.
"""

from __future__ import annotations

import re

from app.interpret.depots import read_depots
from app.interpret.facts import Facts
from app.interpret.fleet import read_fleet
from app.interpret.limits import read_limits
from app.interpret.locations import without_examples
from app.interpret.mentions import find_mentions
from app.interpret.numbers import digitize
from app.interpret.objective import read_objective
from app.interpret.ordering import read_ordering
from app.interpret.places import PlaceBook
from app.interpret.prose_values import read_prose_values
from app.interpret.stopcaps import read_stop_caps
from app.interpret.timing import read_timing
from app.interpret.translate import to_english

_REMOVE = re.compile(
    r"\b(?:drop(?!\s+(?:\w+\s+){0,2}?(?:off\s+)?(?:at|to|in|by)\b)|remove|skip|delete|exclude|forget(?:\s+about)?|leave\s+out|"
    r"cancel|take\s+out|no\s+longer\s+(?:visit|"
    r"need\s+to\s+visit|go\s+to)|don'?t\s+(?:visit|go\s+to|need\s+to\s+visit)|without|except(?:\s+for)?|excluding|"
    r"apart\s+from|but\s+not|other\s+than|no\s+need\s+to\s+(?:visit|go\s+to|see|stop\s+at))[^\S\n]+(?P<names>[^.;\n]+)",
    re.IGNORECASE,
)
_ONLY = re.compile(
    r"\b(?:only\s+(?:visit|need\s+to\s+visit|go\s+to|see|serve|deliver\s+to)|(?:visit|see|serve)\s+only)[^\S\n]+"
    r"(?P<names>[^.;\n]+)",
    re.IGNORECASE,
)
_NOT_A_LIST = re.compile(
    r"\b(?:before|after|until|unless|if|on\s+day|because|since|then|first|when|once)\b", re.IGNORECASE
)


_THEN_FOR_THAN = re.compile(
    r"\b(more|less|longer|shorter|further|farther|greater|fewer|higher|bigger|later|earlier)\s+then\b", re.I
)  # "not more then 75 km": the common slip
_THOUSANDS = re.compile(r"(?<![\d.,])\d{1,3}(?:,\d{3})+(?=\s*[A-Za-z€$£])")
_WEEKDAYS = ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday")
_SHORT_DAY = r"(?i:mon|tues?|wed|thu(?:rs?)?|fri|sat|sun)"
_WEEKDAY = re.compile(
    r"\b(?:(?i:(?P<full>" + "|".join(_WEEKDAYS) + r"))s?|(?P<short>Mon|Tues?|Wed|Thu(?:rs?)?|Fri|Sat|Sun)\.?|"
    rf"(?P<slashed>{_SHORT_DAY}(?=\s*/\s*{_SHORT_DAY}\b)|(?<=/){_SHORT_DAY}))\b"
)  # "Monday", "mondays", "Tue", "Thurs" (capitalised: "sun" and "wed" are words), and "mon/tue/wed"
_RANGE = re.compile(
    r"(?P<a>\w+)\.?\s*(?:-|–|—|to|through|thru|until|till)\s*(?P<b>\w+)\.?", re.IGNORECASE
)  # "Monday to Thursday", "Mon-Thu"
_DAY_OFF = re.compile(
    r"^\.?\s*(?:is|are|will\s+be)\s+(?:a\s+)?(?:bank\s+|public\s+)?(?:holiday|off|closed|free)\b", re.IGNORECASE
)  # "(Mon is a bank holiday)": a day with no route
_OPENS_WITH_DAY = re.compile(r"^\W*(?:(?:and|then|on|every|each|for|day\s*\d*\s*[:=-]?)\s+)*$", re.IGNORECASE)
_SCHEDULE_SPLIT = re.compile(r"(?<=[.!?])\s+|\n+")


def _weekday(match: re.Match[str]) -> str:
    """The weekday a match names, as its full lowercase name."""
    if match.group("full"):
        return match.group("full").lower()
    short = match.group("short") or match.group("slashed") or match.group(0)
    return next(day for day in _WEEKDAYS if day.startswith(short.lower()[:3]))


def _named_weekdays(text: str) -> list[str]:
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


def _weekdays_as_days(text: str) -> str:
    """The plan's weekdays ('Monday' ... 'Friday') become 'day 1' ... in week order; other weekdays stay."""
    named = _named_weekdays(text)
    if len(named) < 2:
        return text

    def day(match: re.Match[str]) -> str:
        name = _weekday(match)
        return f"day {named.index(name) + 1}" if name in named else match.group(0)

    return _WEEKDAY.sub(day, text)


def prepare(text: str, book: PlaceBook | None = None) -> str:
    """The text the constraint readers see: translated common words, digits for number words, no examples."""
    keep = {name for name, _ in book.names()} if book is not None else set()
    text = to_english(without_examples(text), keep)
    protected: dict[str, str] = {}
    for name in sorted(keep, key=len, reverse=True):
        if digitize(name) != name:
            token = f"\x00{len(protected)}\x00"
            text, count = re.subn(rf"(?<!\w){re.escape(name)}(?!\w)", token, text, flags=re.IGNORECASE)
            if count:
                protected[token] = name
    text = _THEN_FOR_THAN.sub(r"\1 than", _weekdays_as_days(digitize(text)))
    text = _THOUSANDS.sub(lambda m: m.group(0).replace(",", ""), text)  # "a payload of 1,000 kg": one number
    for token, name in protected.items():
        text = text.replace(token, name)
    return text


def read_facts(text: str, book: PlaceBook, metric_km: bool) -> Facts:
    """Everything the message states about routes, limits, times, order and the objective."""
    prose = prepare(text, book)
    facts = Facts()
    read_fleet(prose, facts)
    days = len(_named_weekdays(without_examples(text)))
    if days >= 2 and facts.count is None and facts.max_count is None and not facts.free_count:
        facts.count = days  # "deliveries Monday and Tuesday": one route a named day, in week order
    read_depots(prose, book, facts)
    read_limits(prose, facts, metric_km)
    read_stop_caps(prose, facts)
    read_timing(prose, facts, metric_km)
    read_ordering(prose, book, facts)
    read_prose_values(prose, book)
    facts.objective = read_objective(prose)
    return facts


_CANCELLED = re.compile(
    r"(?P<names>[^.;!?\n]{1,80}?)\s+(?:has\s+|have\s+|just\s+|has\s+just\s+)?(?:cancell?ed|dropped\s+out|pulled\s+out|"
    r"called\s+off)\b|\btake\s+(?P<obj>[^.;!?\n]{1,60}?)\s+off\s+(?:the\s+|my\s+|our\s+)?(?:plan|list|route|"
    r"schedule|round|run)\b",
    re.IGNORECASE,
)  # "Kingsmead Academy just cancelled on us, please take them off the plan"


def read_removals(text: str, book: PlaceBook) -> list[str]:
    """Labels a follow-up drops: 'drop F', 'remove B and C', 'skip the Bakery', 'X cancelled'."""
    found: list[str] = []
    for match in _CANCELLED.finditer(prepare(text, book)):
        names = match.group("names") or match.group("obj")
        found += [m.place.label for m in find_mentions(names, book)]
    for match in _REMOVE.finditer(prepare(text, book)):
        names = match.group("names")
        if _NOT_A_LIST.search(names):
            continue
        for mention in find_mentions(names, book):
            found.append(mention.place.label)
    return list(dict.fromkeys(found))


def read_only(text: str, book: PlaceBook) -> list[str]:
    """Labels a request limits the visit to: 'only visit A, C and E' (empty when it does not)."""
    for match in _ONLY.finditer(prepare(text, book)):
        names = _NOT_A_LIST.split(match.group("names"))[0]
        labels = [m.place.label for m in find_mentions(names, book)]
        if labels:
            return labels
    return []
