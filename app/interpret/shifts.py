"""Shifts and breaks: "Sam works 8:00-16:00", "the drivers work 7 to 15", "Van B's shift is 9-17", "a
30-minute lunch between 12 and 14", "Ann takes a 15 min break at 10:00".

A shift or break is said of someone (a driver's name, a vehicle's name, "the truck") or of every vehicle
("all drivers", none named): the key EVERY. Bare hours ("8-16") are hours of the day; every time is in
minutes since midnight, as the spec's clock is. A break's window is the time it must fit in: "between 12 and
14" for a 30-minute lunch lets it start from 12:00 to 13:30 (app/interpret/fleet_spec.py says so).
"""

from __future__ import annotations

import re

from app.interpret.facts import EVERY, BreakWords, Facts, Prose
from app.interpret.fleet_table import fleet_rows
from app.interpret.fleet_vehicles import _PERSON, VEHICLE
from app.interpret.units import CLOCK, clock_minutes

TIME = rf"(?:{CLOCK}|(?:[01]?\d|2[0-4])(?![\d:]|[.,]\d|\s*(?:km|miles?|units?|minutes?|mins?|hours?|h)\b))"
_SPAN = rf"(?P<a>{TIME})\s*(?:-|–|—|to|until|till|and)\s*(?P<b>{TIME})"
_PEOPLE = r"(?:drivers?|couriers?|technicians?|techs?|nurses?|staff|crews?|riders?|everyone|everybody|we|they)"
_ALL = re.compile(
    rf"^(?:(?:all|every|each|all\s+the|all\s+our)\s+)(?:the\s+|our\s+)?(?:{_PEOPLE}|{VEHICLE}|vehicles)$|"
    rf"^(?:the\s+|our\s+)?(?:drivers|couriers|technicians|techs|nurses|staff|crews|riders|vans|trucks|lorries|cars|"
    rf"vehicles|bikes|buses)$|^(?:we|they|everyone|everybody)$",
    re.IGNORECASE,
)  # "all drivers", "the vans", "we": every vehicle; "the van" is one (app/interpret/fleet_spec.py finds it)
_WHO = (
    rf"(?<![\w-])(?P<who>(?:(?i:the|each|every|all|our|all\s+the|all\s+our)\s+)*(?:[a-z][a-z-]*\s+)??(?i:{_PEOPLE}|"
    rf"{VEHICLE}|vehicles)\b(?:\s+(?:[A-Z]\b|\d{{1,3}}\b))?|[A-Z][a-z]+\b(?:\s+(?i:{VEHICLE})\b)?(?:\s+(?:[A-Z]\b|"
    rf"\d{{1,3}}\b))?)"
)
_SHIFT = re.compile(
    rf"(?<![\w-]){_WHO}(?:\s*\([^)]*\))?(?:['’]s?\s+(?:shift|hours|working\s+hours|day)\s+(?:is|are|runs?)|\s+(?:(?i:works?|is\s+working|"
    rf"are\s+working|(?:is|are)\s+on\s+duty|(?:is|are)\s+available|(?:is|are)\s+on\s+shift|drives?|(?:has|have|on)\s+"
    rf"(?:a|the)\s+shift(?:\s+of)?|shifts?\s+(?:is|are|runs?))))\s*(?:(?i:from|between)\s+)?{_SPAN}",
)  # "Sam works 8:00-16:00", "the drivers work from 7 to 15", "Van B's shift is 9-17"
_SHIFT_KEY = re.compile(
    rf"\b(?:(?:driver\s+|working\s+)?shifts?|working\s+hours)\s*(?:[:=]|is|are|runs?)\s*"
    rf"(?:from\s+)?{_SPAN}",
    re.IGNORECASE,
)  # "shift: 8:00-16:00", "shifts are 7-15"
_ELIDED = re.compile(
    rf"(?:,|\band)\s+(?i:works?|is\s+on\s+duty|is\s+available|(?:has|is\s+on)\s+(?:a\s+)?shift(?:\s+of)?)\s+"
    rf"(?i:from\s+|between\s+)?{_SPAN}"
)  # "Van A carries 10 and works 7-15": the shift of the one the sentence names before
_SUBJECT = re.compile(_WHO)
_START_END = re.compile(
    rf"(?<![\w-]){_WHO}\s+(?i:starts?|begins?)\s+(?i:work\s+)?(?i:at\s+)?(?P<a>{TIME})\s*(?i:,|and)?\s*(?i:finish(?:es)?|"
    rf"ends?|stops?|is\s+done|leaves|goes\s+home|clocks?\s+off)\s+(?i:work\s+)?(?i:at|by)\s+(?P<b>{TIME})"
)  # "Ann starts at 9 and finishes at 17"
_DURATION = r"(?P<d>\d+(?:\.\d+)?)[\s-]*(?P<u>minutes?|mins?|min|hours?|hrs?|h)\b"
_DURATION2 = _DURATION.replace("?P<d>", "?P<d2>").replace("?P<u>", "?P<u2>")
_BREAK_WORD = r"(?:(?:lunch|coffee|tea|rest|meal)[\s-]*(?:break|pause)?|breaks?|pause)"
_BREAK = re.compile(
    rf"(?:(?:half[\s-]an[\s-]hour|half[\s-]hour)(?P<half>)|(?P<hour>an[\s-]hour(?:['’]s)?)|{_DURATION})[\s-]*(?:long\s+)?"
    rf"(?:for\s+)?{_BREAK_WORD}\b|\b{_BREAK_WORD}\s+(?:of\s+)?(?:{_DURATION2}|(?P<half2>half\s+an\s+hour)|"
    rf"(?P<hour2>an\s+hour))",
    re.IGNORECASE,
)  # "a 30-minute lunch", "half an hour for lunch", "a lunch break of 45 minutes"
_WITHIN = re.compile(
    rf"\s*(?:break\s+)?,?\s*(?:(?:sometime|some\s+time|taken|to\s+be\s+taken|that\s+must\s+be\s+taken|which\s+must\s+"
    rf"start|starting)\s+)?(?:(?:(?P<between>between|from)\s+)?{_SPAN}|(?P<at>at)\s+(?P<t>{TIME})|(?P<before>before|by)\s+"
    rf"(?P<u>{TIME})|(?P<after>after)\s+(?P<v>{TIME}))",
    re.IGNORECASE,
)
_NEGATED = re.compile(r"\b(?:no|without|never|not|skip\w*|n't)\s+(?:\w+\s+){0,2}$", re.IGNORECASE)
_OWNER = re.compile(
    rf"{_WHO}\s+(?:(?i:has|have|takes?|gets?|needs?|must\s+take|should\s+take|is\s+entitled\s+to|with))\s+"
    rf"(?:(?i:a|an|his|her|their|one)\s+)?(?:\w+[\s-]+){{0,3}}$"
)
FAR = 24 * 60.0 * 7  # a week of minutes: "a break after 14:00" closes with no end of the day said


def minutes(value: str) -> float | None:
    """A clock time ('8:30', '2pm') or a bare hour of the day ('8', '16') in minutes since midnight."""
    value = value.strip()
    if re.fullmatch(r"\d{1,2}", value):
        hour = int(value)
        return float(hour * 60) if hour <= 24 else None
    return clock_minutes(value)


def _span(match: re.Match[str]) -> tuple[float, float] | None:
    a, b = minutes(match.group("a")), minutes(match.group("b"))
    if a is None or b is None:
        return None
    if b < a and b + 720 > a and b < 720:  # "1 to 5" after "9": the afternoon
        b += 720
    elif b < a and a >= 720:  # "22:00-06:00": over midnight
        b += 24 * 60
    return (a, b) if a < b else None


def who_key(who: str) -> str:
    """EVERY for "the drivers", "all vans", "we"; else the name as said ("Sam", "the truck", "Van A")."""
    who = " ".join(who.split())
    return EVERY if _ALL.match(who) else re.sub(r"^(?i:the|our)\s+", "", who)


def _duration(match: re.Match[str]) -> float:
    if match.group("half") is not None or match.group("half2"):
        return 30.0
    if match.group("hour") or match.group("hour2"):
        return 60.0
    d = float(match.group("d") or match.group("d2"))
    return d * 60.0 if (match.group("u") or match.group("u2")).lower().startswith("h") else d


_CORRECTION = re.compile(r"\b(?:sorry|correction|i\s+meant?|actually|make\s+that|rather|instead)\b", re.IGNORECASE)


def _said(facts: Facts, text: str, key: str, span: tuple[float, float], at: int, where: dict[str, int]) -> None:
    """A shift said of `key`; said again differently, the later one stands after a correction ("sorry,
    Van A works 10-18"), else the two are a conflict to ask about."""
    old = facts.shifts.get(key)
    if old is not None and old != span:
        if _CORRECTION.search(text, min(where[key], at), max(where[key], at)) and at > where[key]:
            facts.shifts[key], where[key] = span, at
        elif facts.shift_conflict is None:
            shown = " and ".join(f"{a // 60:g}:{a % 60:02g}-{b // 60:g}:{b % 60:02g}" for a, b in (old, span))
            facts.shift_conflict = (key, shown)
        return
    facts.shifts.setdefault(key, span)
    where.setdefault(key, at)


def read_shifts(prose: Prose) -> Facts:
    """Each shift by whom it is said of; each break by its driver (the one named before it in the sentence)."""
    text, facts = prose.text, Facts()
    where: dict[str, int] = {}
    owners: list[tuple[int, str]] = []  # where a sentence names whose shift it is: a break after it is theirs
    for pattern in (_SHIFT, _START_END):
        for match in pattern.finditer(text):
            span = _span(match)
            if span is None:
                continue
            key = who_key(match.group("who"))
            _said(facts, text, key, span, match.start(), where)
            owners.append((match.start(), key))
    for match in _PERSON.finditer(text):  # "Tom (van, 10 crates, 7-15)": Tom works 7-15
        span_said = re.search(_SPAN, match.group("inside"))
        span = _span(span_said) if span_said else None
        if span is not None:
            facts.shifts.setdefault(match.group("name"), span)
    for match in _ELIDED.finditer(text):
        span = _span(match)
        sentence_start = max(text.rfind(c, 0, match.start()) for c in ".;\n") + 1
        subjects = list(_SUBJECT.finditer(text, sentence_start, match.start()))
        if span is not None and subjects:
            key = who_key(subjects[-1].group("who"))
            _said(facts, text, key, span, match.start(), where)
            owners.append((match.start(), key))
    for match in _SHIFT_KEY.finditer(text):
        span = _span(match)
        if span is not None:
            facts.shifts.setdefault(EVERY, span)
    for row in fleet_rows(text):  # a fleet table's row, read as the words "NAME works SHIFT with a BREAK"
        span_cell = row.cells.get("shift") or (
            f"{row.cells['start']}-{row.cells['end']}" if "start" in row.cells and "end" in row.cells else ""
        )
        cell = row.cells.get("break", "")
        if not re.search(_BREAK_WORD, cell, re.IGNORECASE):  # "30 min 12-14": a 30 min break 12-14
            cell = re.sub(rf"^\s*({_DURATION.replace('?P<d>', '').replace('?P<u>', '')})", r"\1 break", cell)
        words = Prose(f"{row.name} works {span_cell}. {row.name} takes a {cell}.", prose.book, False)
        part = read_shifts(words) if span_cell or "break" in row.cells else Facts()
        for key, span in part.shifts.items():
            facts.shifts.setdefault(key, span)
        for key, breaks in part.breaks.items():
            facts.breaks.setdefault(key, []).extend(breaks)
    for match in _BREAK.finditer(text):
        before = text[max(0, match.start() - 40) : match.start()]
        if _NEGATED.search(before):
            continue  # "no lunch break": nothing to plan
        duration = _duration(match)
        within = None
        after = _WITHIN.match(text, match.end())
        if after is not None:
            if after.group("a"):
                within = _span(after)
            elif after.group("at") and (t := minutes(after.group("t"))) is not None:
                within = (t, t + duration)
            elif after.group("before") and (u := minutes(after.group("u"))) is not None:
                within = (0.0, u)
            elif after.group("after") and (v := minutes(after.group("v"))) is not None:
                within = (v, FAR)
            if within is None:
                continue  # a window said that is no window ("between 14 and 12"): left to the accounting
        sentence_start = max(text.rfind(c, 0, match.start()) for c in ".;\n") + 1
        owner = _OWNER.search(text, sentence_start, match.start())
        key = who_key(owner.group("who")) if owner else EVERY
        if owner is None:
            said = [k for at, k in owners if sentence_start <= at < match.start()]
            key = said[-1] if said else EVERY
        name = "lunch" if "lunch" in match.group(0).lower() else "break"
        facts.breaks.setdefault(key, []).append(BreakWords(duration=duration, within=within, name=name))
    return facts
