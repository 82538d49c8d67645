"""Coordinates written in prose or in lists: "D (18, 6)", "Lodge: x=4, y=6", "Alpha sits at 93,98",
"Camp=(2,1), P1=(26,15)", "1. (7.9, 9.5)", "A (21, 33) window 8:00-9:20", "A: 40, 22, 4".

Each coordinate's label is cut from the words before it (labels.py); what follows it up to the next place
(demand, service time, window, penalty) belongs to it. Names listed between located places but without
coordinates of their own are reported, so the interpreter can ask for them instead of dropping them.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, field

from app.interpret.columns import parse_window
from app.interpret.labels import ATTRIBUTE_WORD, LOAD_UNIT, clean, coded, label_before
from app.interpret.numbers import parse_number
from app.interpret.places import Place
from app.interpret.tables import hint_roles
from app.interpret.units import CLOCK, DURATION, clock_minutes, duration_minutes

V = r"[-+]?\d+(?:\.\d+)?"
DECIMAL_COMMA = r"[-+]?\d+,\d+"
INTEGER = r"[-+]?\d+(?![\d,.])"
_PAREN = (
    # "(2,5 ; 1,5)", "(-4 ; -0,5)": decimal commas
    rf"\(\s*(?P<e1>{DECIMAL_COMMA}|{INTEGER})\s*[;|]\s*(?P<e2>{DECIMAL_COMMA}|{INTEGER})\s*\)|"
    rf"\(\s*(?P<p1>{V})\s*(?:[,;]|/(?!\d{{4}}))\s*(?P<p2>{V})(?P<pmore>(?:\s*[,;]\s*{V})*)(?P<pnote>\s*[;,]\s*[A-Za-z0-9][^()\n]*)?\s*\)"
    rf"|\[\s*(?P<q1>{V})\s*[,;]\s*(?P<q2>{V})\s*\]"
    rf"|\(\s*(?P<r1>{V})(?:\s*\|\s*|\s+)(?P<r2>{V})\s*\)"
)  # "(3, 4)", "[3, 4]", and "(3|4)" or "(64 54)": two numbers alone in brackets
_XY = rf"\b[xX]\s*[=:]?\s*(?P<x1>{V})\s*[,;]?\s*(?:and\s+)?\b[yY]\s*[=:]?\s*(?P<x2>{V})"
_LATLON = (
    rf"\blat(?:itude)?\s*[=:]?\s*(?P<l1>{V})\s*°?\s*[NS]?\s*[,;/]?\s*(?:and\s+)?"
    rf"\b(?:lon|lng|long|longitude)\s*[=:]?\s*(?P<l2>{V})"
)
_BARE = (
    rf"(?<![\w.:/+-])(?!0\d)(?P<b1>{V})\s*(?:,\s*|\s+;\s+|\s+(?!{V}\s*,\s*[-+]?\d))(?!0\d)(?P<b2>{V})(?P<bmore>(?:\s*,\s*{V}(?![\d.]|\s*[-–—]\s*\d))*)"
    rf"(?!\.\d|[\w/]|:\d|\s*(?:am|pm|%|€|\$|£|kg|km|tons?|tonnes?|units|pallets|boxes|crates|parcels|items|cages|"
    rf"bags|pcs|pieces)\b)"
)
# "@ 30/24", "=> 30 / 24", after a connector
_SLASH = rf"(?<![\w.:/+-])(?!0\d)(?P<s1>{V})\s*/\s*(?P<s2>{V})(?![\w/]|\.\d)"
_AND = (  # "coordinates 23 and 35", "position: 4 and 9": a pair joined by a word, only after a coordinate cue
    rf"\b(?:coordinates|co-ordinates|coords|position|located\s+at|location)\s*[:=]?\s*(?P<a1>{V})\s*,?\s*and\s+"
    rf"(?P<a2>{V})(?![\w.:]|\.\d)"
)
_COMPASS = (  # "40 east 22 north", "50 east, 50 north", "(E 30, N 20)": a grid reference, east first
    rf"(?P<c1>{V})\s*(?P<cw>east|e|across|along|right|west|w|left)\b\s*[,;/]?\s*(?:and\s+)?(?P<c2>{V})\s*"
    rf"(?P<cs>north|n|up|south|s|down)\b"
    rf"|\bE\s*(?P<d1>{V})\s*[,;/]?\s*N\s*(?P<d2>{V})\b"
)
_SEMICOLON = (  # "Boulangerie : 1,5 ; 2": a semicolon between the numbers makes their commas decimal
    r"(?<![\w.,:/+-])(?P<m1>[-+]?\d+(?:,\d+)?)[ \t]*;[ \t]*(?P<m2>[-+]?\d+(?:,\d+)?)(?![\w.,/]|[ \t]*;[ \t]*\d)"
)
COORD = re.compile(f"{_PAREN}|{_XY}|{_LATLON}|{_COMPASS}|{_AND}|{_SLASH}|{_SEMICOLON}|{_BARE}", re.IGNORECASE)
LABEL_CONTEXT = 200  # characters before a coordinate pair where its label and connector are looked for

_DEMAND = re.compile(
    rf"\b(?:demand|load|needs?|wants?|orders?|qty|quantity|weight|size|requires?)\b\s*(?:of|=|:|is)?\s*(?P<v>{V})"
    rf"|(?P<w>{V})\s*{LOAD_UNIT}\b",
    re.IGNORECASE,
)
_SERVICE = re.compile(
    rf"\b(?:service|servicing|takes|dwell|stay(?:ing)?|spend(?:ing)?|unload(?:ing)?|handling)\b[^\d]{{0,20}}?"
    rf"(?P<v>{DURATION})|(?P<w>{DURATION})\s*(?:of\s+)?(?:service|on\s+site|there|stop)\b",
    re.IGNORECASE,
)
_WINDOW = re.compile(
    rf"(?P<v>(?:between\s+|from\s+)?(?:{CLOCK}|\d+h?)\s*(?:-|–|—|〜|~|\.\.|to|until|till|and)\s*(?:{CLOCK}|\d+h?))(?![\w:])",
    re.IGNORECASE,
)  # "9:00-10:30", "13h-15h", "14h30-16h30", "t = 40..85"
_WINDOWS_LEGEND = re.compile(r"\b(?:time\s+)?(?:windows?|slots?)\b", re.IGNORECASE)
_DECLARED_RANGE = re.compile(r"(?:between\s+\d+\s*and|(?:from\s+)?\d+\s*(?:-|–|—|\.\.|to|until|till))\s*\d+", re.I)
_CAPACITY_BEFORE = re.compile(
    r"\b(?:carr(?:y|ies)|holds?|fits?|capacity(?:\s+of)?|room\s+for|space\s+for|takes?\s+up\s+to)\s+"
    r"(?:at\s+most\s+|up\s+to\s+|only\s+|a\s+maximum\s+of\s+|no\s+more\s+than\s+|max(?:imum)?\s+)?$",
    re.IGNORECASE,
)
_WINDOW_WORD = re.compile(r"\b(?:window|tw|open|available|between|slot|hours)\b", re.IGNORECASE)
_PRIZE = re.compile(
    rf"\b(?:penalty|prize|reward|profit|skip(?:ping)?(?:\s+it)?(?:\s+costs?)?)\b\s*(?:of|=|:|is)?\s*(?P<v>{V})",
    re.IGNORECASE,
)
_DAY = re.compile(r"(?:^|[\s,;:(\[–—-])(?:on\s+)?day\s*#?\s*(?P<d>\d{1,2})\b(?!\s*(?:and|or|,|-|–|to)\s*\d)", re.I)
_UNTIL = re.compile(
    rf"(?<!\bnot\s)\b(?:by|before|no\s+later\s+than|until|till|latest(?:\s+at)?)\s+(?:\w+\s+){{0,1}}?(?P<t>{CLOCK})",
    re.IGNORECASE,
)
_FROM = re.compile(
    rf"\b(?:after|not\s+before|from|earliest(?:\s+at)?)\s+(?P<t>{CLOCK})(?!\s*(?:-|–|—|to|until|till)\s*\d)", re.I
)
_TIMEISH = re.compile(rf"{CLOCK}|\b(?:morning|afternoon|evening|lunch\w*|noon|midday)\b", re.IGNORECASE)
FAR = float("inf")
_NUMBERED = re.compile(r"^\s*(?:[-*•]\s*)?\(?(?P<n>\d{1,3})(?:[.)]|\))?\s*$")
_BULLET_ONLY = re.compile(r"^\s*[-*•]\s*$")
_RENAME = re.compile(
    r"\b(?:label|call|name)\w*\s+(?:them|these|the\s+\w+)\s+(?:as\s+)?[\"'“]?"
    r"(?P<prefix>[A-Za-z][A-Za-z ]*?)(?P<sep>\s?)1\b",
    re.IGNORECASE,
)
_LISTED_NAME = re.compile(r"^(?:[A-Z][\w'’.-]*(?:\s+[A-Z0-9][\w'’.-]*){0,2}|[A-Za-z]\d{0,3})$")
_NOT_PLACES = re.compile(
    r"^(?:group|cluster|set|tour|route|robot|vehicle|truck|van|day|path|trip|output|example|answer|result|"
    r"solution|window|demand|capacity|total|cost|mob|mobile|tel|phone|cell|fax|whatsapp|ph|call)\b\.?$|"
    r"^(?:group|cluster|set|tour|route|robot|vehicle|truck|van|day|path|trip|output|example|answer|result|"
    r"solution|window|demand|capacity|total|cost)\b",
    re.IGNORECASE,
)
_NOT_LISTED = {"And", "Then", "Or", "Also", "The", "Please", "I", "We", "Back", "Home", "Return", "Finally", "Plus"}


@dataclass
class InlineReading:
    """Located places from prose and lists, names listed without coordinates, and the coordinate kind."""

    places: list[Place] = field(default_factory=list)
    unlocated: list[str] = field(default_factory=list)
    coordinates: str | None = None
    record_lines: list[int] = field(default_factory=list)  # lines that open with a place: a list's rows
    unread: list[str] = field(default_factory=list)  # rows whose time words no window took ("only in the morning")


def coordinate_pair(match: re.Match[str]) -> tuple[str, float, float, list[float]]:
    """(kind, first, second, extra numbers) of one coordinate match."""
    if match.group("e1") is not None:
        first, second = (float(match.group(k).replace(",", ".")) for k in ("e1", "e2"))
        return "paren", first, second, []
    if match.group("m1") is not None:
        first, second = (float(match.group(k).replace(",", ".")) for k in ("m1", "m2"))
        return "bare", first, second, []
    for kind, a, b, more in (
        ("paren", "p1", "p2", "pmore"),
        ("paren", "q1", "q2", None),
        ("paren", "r1", "r2", None),
        ("xy", "x1", "x2", None),
        ("latlon", "l1", "l2", None),
        ("and", "a1", "a2", None),
        ("compass", "c1", "c2", "compass"),
        ("compass", "d1", "d2", None),
        ("slash", "s1", "s2", None),
        ("bare", "b1", "b2", "bmore"),
    ):
        if match.group(a) is not None and more == "compass":  # "300 west, 250 south": negative east and north
            west = match.group("cw").lower() in ("west", "w", "left")
            south = match.group("cs").lower() in ("south", "s", "down")
            return kind, float(match.group(a)) * (-1 if west else 1), float(match.group(b)) * (-1 if south else 1), []
        if match.group(a) is not None:
            extra = [float(v) for v in re.findall(V, match.group(more) or "")] if more else []
            return kind, float(match.group(a)), float(match.group(b)), extra
    raise AssertionError("no coordinate group matched")


_NOT_A_NAME_BEFORE_DATE = re.compile(
    r"(?:mon|tues|wednes|thurs|fri|satur|sun)day|jan\w*|feb\w*|march|april|may|june|july|aug\w*|sept?\w*|oct\w*|"
    r"nov\w*|dec\w*|no|ref|order|invoice|ticket",
    re.IGNORECASE,
)


MINUS_WORD = re.compile(r"\b(?:minus|negative)\s+(?=\d)", re.IGNORECASE)
_CONNECTOR = re.compile(
    r"(?:[:=@—–>-]|\b(?:at|is|sits|located|coordinates?|coords|position|pos|location|loc|gps|xy|grid(?:\s+ref\w*)?|ref)|"
    r"\(\s*(?:that'?s|that\s+is|i\.?e\.?|which\s+is|it'?s))$",
    re.IGNORECASE,
)  # "the depot on Canal St (that's 10/10 on our grid)": the bracket says where the place before it is
_NAMED_COMMA = re.compile(r"\b([A-Z][\w'’.-]*),$")
_LAST_WORD = re.compile(r"\b([A-Za-z]+)\.?,?$")


def _after_a_date_word(segment: str) -> bool:
    """Whether the text before a slash pair ends with a weekday or month ("Friday (14/3)", "Thursday 6/6")."""
    last_word = _LAST_WORD.search(segment.rstrip()[-60:])
    return last_word is not None and _NOT_A_NAME_BEFORE_DATE.fullmatch(last_word.group(1)) is not None


def _bare_allowed(segment: str, at_start: bool, kind: str = "bare") -> bool:
    """A bare '3,4' or '3 4' counts only right after a label and a connector ('A: 3,4', 'A sits at 3,4'); a
    slash pair also right after a name and a comma ('Port Ellis Marina, 77/15'), not after a day or a month
    ('Friday, 14/3' is a date)."""
    stripped = segment.rstrip()
    tail = stripped[-60:]  # both patterns end at the pair: searching the whole segment for each pair was slow
    if kind == "slash" and _after_a_date_word(tail):
        return False  # "Subject: Thursday 6/6", "due March 3/4": a date, whatever connector came before
    if _CONNECTOR.search(tail):
        return True
    named = _NAMED_COMMA.search(tail)
    if kind == "slash" and named and not _NOT_A_NAME_BEFORE_DATE.fullmatch(named.group(1)):
        return True
    if re.fullmatch(r"\s*(?:[,;|&]\s*(?:and\s+)?|and\s+)[A-Z][\w'’.&-]*(?:\s+[A-Za-z0-9&][\w'’.&-]*){0,3}\s*", segment):
        return True  # "Premier Inn 20/30, Kings Arms 50/38": the next place of a list, after the last pair
    local = re.split(r"[;:\n]", segment)[-1]
    return (
        (at_start or local != segment)
        and bool(
            re.fullmatch(
                r"\s*(?:[-*•]\s+)?(?:#?\d+[.):]?\s+)?[A-Z][\w'.&-]*(?:\s+[A-Za-z0-9&][\w'.-]*){0,3}\s*|\s*[a-z]\d*\s*",
                local,
            )  # "- #5512  Greenfield Nursery       15 / 72": a row's code, its name, then spaces
            or (local != segment and re.fullmatch(r"\s*[a-z][a-z'-]{2,}\s*", local))  # "...: practice 57, 73;"
        )
        or (
            at_start
            and bool(re.fullmatch(r"\s*(?:[-*•]\s+)?[A-Za-z][\w' .-]{0,40}", segment))
            and not re.search(r"\d", segment)
        )
    )


def _demand(text: str) -> re.Match[str] | None:
    """The first demand after a place, not counting a vehicle's capacity written in the same sentence
    ("the depot is at (0, 0) and each van carries at most 10 crates" gives the depot no demand)."""
    for match in _DEMAND.finditer(text):
        if _EACH_AFTER.match(text, match.end()):
            continue  # "Two vans from Yard (0,0), 20 jugs each": what each van takes
        if not _CAPACITY_BEFORE.search(text[max(0, match.start() - 40) : match.start()]):
            return match
    return None


_EACH_AFTER = re.compile(r"\s+(?:each|apiece|per\s+(?:van|vehicle|truck|lorry|car|trip|run|load|bike|driver))\b", re.I)


_LOAD_UNIT = re.compile(
    rf"\b(?:capacit\w*|carr(?:y|ies)|holds?|fits?|loads?|takes?|exceed\w*|up\s+to|at\s+most|maximum|max)\b[^.\n;]{{0,30}}?"
    rf"{V}\s*(?P<unit>[a-z]{{3,}})\b",
    re.IGNORECASE,
)


def _amount_in(said: str, units: frozenset[str]) -> re.Match[str] | None:
    """'3 bouquets' opening what a row says between its name and its pair, counted in a unit the text loads
    vehicles in ('each boot fits 10 bouquets')."""
    counted = re.match(rf"\s*(?:\([^()]*\)\s*)?[:,–—-]?\s*(?P<w>{V})\s*(?P<unit>[A-Za-z]+)\b\s*[,;:–—-]?\s*$", said)
    if counted is None:
        return None
    unit = counted.group("unit").lower()
    return counted if unit in units or unit + "s" in units or unit + "es" in units else None  # "1 bouquet"


def load_units(text: str) -> set[str]:
    """The words a vehicle's load is counted in ("Van capacity 9 trays": trays), so "4 trays" after a place's
    coordinates is its demand whatever the unit is called."""
    return {m.group("unit").lower() for m in _LOAD_UNIT.finditer(text)} - {"per", "each", "and", "the", "for", "km"}


def attributes(
    place: Place,
    text: str,
    extra: list[float],
    roles: list[str] | None,
    windows_declared: bool = False,
    units: frozenset[str] = frozenset(),
) -> None:
    """Demand, service time, window and penalty written after a place's coordinates; `windows_declared` when
    a legend before the list said the ranges are windows ("window in minutes"), so '10 to 30' is one; `units`
    the words the text counts loads in (load_units)."""
    wanted = [r for r in (roles or []) if r not in ("label", "x", "y", "lat", "lon")]
    for role, value in zip(wanted, extra, strict=False):
        if role in ("demand", "prize"):
            setattr(place, role, value)
        elif role == "service":
            place.service = value
    if place.demand is None and (m := _demand(text)):
        place.demand = _corrected(text, m.end(), float(m.group("v") or m.group("w")))
    if place.demand is None and units:
        counted = re.match(rf"\s*[,;:–—\[(-]?\s*(?P<w>{V})\s*(?P<unit>[A-Za-z]+)\b", text)  # right after the pair
        each = counted is not None and _EACH_AFTER.match(text, counted.end())
        if counted and counted.group("unit").lower() in units and not each:  # "20 jugs each": what a van takes
            place.demand = _corrected(text, counted.end(), float(counted.group("w")))
    if place.service is None and (m := _SERVICE.search(text)):
        place.service = duration_minutes(m.group("v") or m.group("w"))
    if place.window is None:
        for m in _WINDOW.finditer(text):
            window = parse_window(m.group("v"))
            clockish = re.search(
                r"\d[:h.]\d\d|\d{1,2}h\b|[ap]\.?m\b|noon|\b(?:[01]\d|2[0-3])[0-5]\d\s*[-–—]\s*(?:[01]\d|2[0-3])[0-5]\d\b",
                m.group("v"),
                re.IGNORECASE,
            )
            declared = windows_declared and _DECLARED_RANGE.fullmatch(m.group("v"))
            if window is not None and (clockish or declared or _WINDOW_WORD.search(text[: m.start()])):
                place.window = window
                break
    if place.window is None:  # "by 10am at the latest", "after 2pm", "from 15:00 (till 16:30 at the latest)"
        until, since = _UNTIL.search(text), _FROM.search(text)
        late = clock_minutes(until.group("t")) if until else None
        early = clock_minutes(since.group("t")) if since else None
        if early is not None or late is not None:
            window = (early if early is not None else 0.0, late if late is not None else FAR)
            place.window = window if window[0] <= window[1] else None
    if place.prize is None and (m := _PRIZE.search(text)):
        place.prize = parse_number(m.group("v"))
    if place.day is None and (m := _DAY.search(text)):
        place.day = int(m.group("d"))  # "Kessler Bau (10, 20) — day 1": the stop is fixed to that day


_CORRECTION = re.compile(
    rf"\s*[,;:(–—-]?\s*(?:sorry|oops|no|correction|actually|wait|i\s+mean|i\s+meant|err?m?)\b[,:!]?\s*"
    rf"(?:(?:make|change)\s+(?:that|it)(?:\s+to)?|it'?s|it\s+is|that'?s|should\s+be|i\s+meant?|read|not\s+\d+\s*,?\s*but)?"
    rf"\s*(?P<n>{V})\b",
    re.IGNORECASE,
)  # "- 3 jugs, sorry, make that 7, the caretaker just texted"


def _corrected(text: str, end: int, value: float) -> float:
    """An amount the row corrects right after saying it: the corrected one."""
    correction = _CORRECTION.match(text, end)
    corrected = parse_number(correction.group("n")) if correction else None
    return value if corrected is None else corrected


def _listed_names(gap: str) -> list[str]:
    """Names in an enumeration gap such as ', C, and ' (between two located places)."""
    gap = re.split(r"(?<!\bSt)(?<!\bMt)(?<!\bDr)(?<!\bMrs)(?<!\bMr)(?<!\bMs)(?<!\bNo)[.!?](?:\s|$)|[;:]", gap)[0]
    names = []
    for part in re.split(r"\s*,\s*|\s+\band\b\s+|\s+\bor\b\s+", gap):
        name = clean(re.sub(r"^(?:and|or|then|also|plus)\s+", "", part.strip(), flags=re.IGNORECASE))
        if name and _LISTED_NAME.match(name) and name not in _NOT_LISTED:
            names.append(name)
    return names


_ATTRIBUTE_START = re.compile(
    rf"\s*(?:[-–—,;:]\s*)?\b{ATTRIBUTE_WORD}\b\s*[:=]?\s*\d|[:,–—-]\s*\d+(?:[.,]\d+)?\s*{LOAD_UNIT}\b|"
    rf"\s\d+(?:[.,]\d+)?\s*{LOAD_UNIT}\s*$",
    re.IGNORECASE,
)  # "shop3 needs 2 boxes": the name ends where what it needs begins
_OWNED_ROW = re.compile(
    r"\s*(?:[-*•]\s+)?(?P<owner>my|our|your|their)\s+(?P<noun>[a-z][\w'-]*(?:\s+[a-z][\w'-]*)?)\s*[:=]?\s*"
)
_PIPE = re.compile(r"\s+[|/\-–—•·]\s+")
# "Site 1 (3, 9) | Site 2 (7, 1)", "Ford 9.0, 9.5 - Barn 2.0, 10.0", "library 4,7 / canteen 3,1"


_SENTENCE_CUT = re.compile(
    r"(?<=[.!?])(?<!\bDr\.)(?<!\bMr\.)(?<!\bMrs\.)(?<!\bMs\.)(?<!\bSt\.)(?<!\bMt\.)(?<!\bNo\.)\s+(?=[A-Z])"
)  # "The Plough is at 6.0, 6.0 (km). Standing Stones 9.0, 9.5": each sentence holding a pair is a record


def _outside_brackets(separator: re.Pattern[str], line: str) -> list[str]:
    """The line split at each separator that no bracket encloses: "(4,5 | 7,0)" is one pair."""
    pieces, begin, depth = [], 0, 0
    cuts = {m.start(): m.end() for m in separator.finditer(line)}
    for index, char in enumerate(line):
        depth += (char in "([") - (char in ")]")
        if depth <= 0 and index in cuts and index >= begin:
            pieces.append(line[begin:index])
            begin = cuts[index]
    return [*pieces, line[begin:]]


def _address_pairs(line: str) -> set[tuple[int, int]]:
    """Spans of bare pairs that are part of a name, not a position: "Flat 2, 14 Albion St - (2.0, 3.0)", where
    words follow the numbers in the same clause and a pair in brackets (or keyed) comes after them; none
    follows a connector ('at', '@', '=', ':'), which would make it the place's position."""
    matches = list(COORD.finditer(line))
    strong = [
        m.start()
        for m in matches
        if coordinate_pair(m)[0] not in ("bare", "slash", "paren")
        or (coordinate_pair(m)[0] == "paren" and m.group(0)[:1] == "(")
    ]
    spans: set[tuple[int, int]] = set()
    for m in matches:
        if coordinate_pair(m)[0] not in ("bare", "slash"):
            continue
        later = [s for s in strong if s >= m.end()]
        if not later or re.search(r"(?:\bat|\bis|@|=|:|=>|->)\s*$", line[: m.start()], re.IGNORECASE):
            continue
        between = line[m.end() : later[0]]
        if re.search(r"[A-Za-z]{2,}", between) and not re.search(r"[.;!?]\s", between):
            spans.add(m.span())
    return spans


def _holds_pair(piece: str, addresses: set[str]) -> bool:
    return any(m.group(0) not in addresses for m in COORD.finditer(piece))


def _records(lines: list[str], skip_lines: set[int]) -> Iterator[tuple[int, str]]:
    """(line number, text) of each record: a line, or each piece of a line that pipes separate into places
    ("Site 1 (3, 9) | Site 2 (7, 1)"), so each piece's label is read as at the start of a line."""
    for number, line in enumerate(lines):
        if number in skip_lines:
            continue
        pieces = [p for s in _outside_brackets(_SENTENCE_CUT, line) for p in _outside_brackets(_PIPE, s)]
        addresses = {line[a:b] for a, b in _address_pairs(line)}  # "Flat 2, 14 Albion St - (2.0, 3.0)": one record

        if len(pieces) > 1 and sum(1 for piece in pieces if _holds_pair(piece, addresses)) >= 2:
            records: list[str] = []
            for piece in pieces:
                if records and not _holds_pair(piece, addresses):
                    records[-1] += " " + piece  # "A (3, 4). Needs 2 boxes. B (5, 6)": the sentence is A's
                else:
                    records.append(piece)
            for record in records:
                yield number, record
        else:
            yield number, line


def _opens_with(segment: str, label: str) -> bool:
    """The text before a pair is the place's name and punctuation: the line is a row of a list."""
    words = [w.casefold() for w in re.sub(r"[^\w]+", " ", segment).split()]
    name = [w.casefold() for w in re.sub(r"[^\w]+", " ", label).split()]
    if words[:1] and words[0].isdigit() and words[1 : 1 + len(name)] == name:
        words = words[1:]  # "3. Bakery - (3, 4)": a numbered row
    return words[: len(name)] == name and len(words) <= len(name) + 3  # "Bakery lies at", "Bakery:"


def read_inline(text: str, skip_lines: set[int], capacity_mentioned: bool = False) -> InlineReading:
    """Every coordinate mention outside the lines the table readers used."""
    out = InlineReading()
    text = MINUS_WORD.sub("-", text)  # "dam paddock is minus 300 east": a negative number, said in words
    lines = text.splitlines()
    heading = "stop"
    unnamed = 0  # places given a made-up label so far (counted, not recounted per place: lists run long)
    rename = _RENAME.search(text)
    windows_declared = False
    units = frozenset(load_units(text))
    for number, line in _records(lines, skip_lines):
        matches = list(COORD.finditer(line))
        if not matches:
            windows_declared = windows_declared or bool(_WINDOWS_LEGEND.search(line))
        roles = hint_roles("\n".join(lines[max(0, number - 3) : number + 1]))
        if roles is None and capacity_mentioned:
            roles = ["x", "y", "demand"]
        previous_end = 0
        found_here: list[tuple[int, int]] = []
        whole = lines[number]
        at = whole.find(line)  # the record's place in its line, for the pairs that are part of a name
        addresses = {(a - at, b - at) for a, b in _address_pairs(whole)} if matches and at >= 0 else set()
        for i, m in enumerate(matches):
            kind, first, second, extra = coordinate_pair(m)
            # what precedes the pair since the last place, at most LABEL_CONTEXT characters: skipped pairs do not
            # move previous_end, and rereading the whole stretch before each pair was quadratic in the line
            at_start = previous_end == 0 and m.start() <= LABEL_CONTEXT
            segment = line[max(previous_end, m.start() - LABEL_CONTEXT) : m.start()]
            windows_declared = windows_declared or bool(_WINDOWS_LEGEND.search(segment))
            if kind in ("bare", "slash") and not _bare_allowed(segment, at_start, kind):
                continue
            if kind in ("bare", "slash") and m.span() in addresses:
                continue  # "Flat 2, 14 Albion St - (2.0, 3.0)": the bracketed pair is the position, 2, 14 the address
            if kind == "paren" and "/" in m.group(0) and _after_a_date_word(segment):
                continue  # "Friday (14/3)" is a date; "Ferris Dental (10/10)" a place
            after_place = bool(out.places and found_here) and not segment.strip(" ,;") and first <= second
            if after_place and kind == "paren" and (windows_declared or m.group(0)[:1] != line[found_here[-1][0]]):
                # "A (10, 0) [10, 30]": a pair in other brackets right after a place (or any pair, once a
                # legend said windows) is its time window; "(2,2) (6,1) (3,8)" are three places
                if out.places[-1].window is None:
                    out.places[-1].window = (first, second)
                previous_end = m.end()
                continue
            if (
                out.places
                and found_here
                and re.fullmatch(r"\s*[,;]?\s*(?:i\.?e\.?|that\s+is|aka|=|so)\s*[,:]?\s*", segment, re.IGNORECASE)
                and (out.places[-1].x, out.places[-1].y) == (first, second)
            ):
                previous_end = m.end()  # "two east two north i.e. (2,2)": the same place said again
                continue
            numbered = _NUMBERED.match(segment) if at_start else None
            label = None if numbered else label_before(segment, at_start)
            said_before = ""  # "Village Ada - needs 3500 L - at 6,8": what the row says before its pair
            if label is not None and (said := _ATTRIBUTE_START.search(label)) and said.start() > 0:
                label, said_before = label[: said.start()].strip(" -–—,;:"), label[said.start() :]
            elif label is not None and (at := segment.rfind(label)) >= 0 and _ATTRIBUTE_START.search(segment, at):
                said_before = segment[at + len(label) :]
            elif (
                label is not None
                and (at := segment.rfind(label)) >= 0
                and _amount_in(segment[at + len(label) :], units)
            ):
                said_before = segment[at + len(label) :]  # "Aunty Grace: 3 bouquets, 2.0 east": in the text's unit
            if label is None:
                if numbered is None and not (at_start and _BULLET_ONLY.match(segment or "-")):
                    if kind in ("bare", "slash"):
                        continue
                if at_start and numbered is None and re.search(r"[A-Za-z]{2,}", re.split(r"[:]", segment)[-1]):
                    out.unread.append(line.strip())  # a row with words but no name read: ask, never "stop 1"
                    previous_end = m.end()
                    continue
                unnamed += 1
                index = int(numbered.group("n")) if numbered else unnamed
                if rename:
                    label = f"{rename.group('prefix').strip()}{rename.group('sep') or ''}{index}"
                else:
                    label = f"{heading} {index}"
                place = Place(label=label, note="unnamed")
            elif _NOT_PLACES.match(label):
                previous_end = m.end()
                continue
            else:
                label, described = coded(label)
                owned = _OWNED_ROW.fullmatch(segment)
                if owned and owned.group("noun") == label:  # a row "my house 50,50" is named "my house"
                    label, described = f"{owned.group('owner')} {label}", described or label
                if ticket := re.fullmatch(r"(#\d+[A-Za-z]?)\s+([A-Za-z].*)", label):  # "#5512 Greenfield Nursery"
                    label, described = ticket.group(2), described or ticket.group(1)
                place = Place(label=label, aliases={described} if described else set())
            if kind == "latlon":
                place.lat, place.lon = first, second
                out.coordinates = "latlon"
            else:
                place.x, place.y = first, second
            next_start = matches[i + 1].start() if i + 1 < len(matches) else len(line)  # finditer: in order
            note = (m.group("pnote") or "").lstrip(" ;,")  # "(37, 35; 3 crates)": what the brackets add
            opens_line = at_start and _opens_with(segment, place.label)
            rest_of_line = line[m.end() : next_start]
            if not opens_line:
                rest_of_line = _SENTENCE_CUT.split(rest_of_line, maxsplit=1)[0]  # its sentence only
            tail = note + " " + rest_of_line + (" " + said_before if said_before else "")
            attributes(place, tail, extra, roles, windows_declared, units)
            if place.demand is None and said_before and (amount := _amount_in(said_before, units)):
                place.demand = float(amount.group("w"))
            row = opens_line and not found_here
            if row:
                out.record_lines.append(number)
            if row and place.window is None and _TIMEISH.search(tail):
                out.unread.append(line.strip())  # a list row, not a sentence that also says when to leave
            gap = line[previous_end : m.start()]
            if found_here:
                out.unlocated += [n for n in _listed_names(gap) if n != label]
            found_here.append((m.start(), m.end()))
            out.places.append(place)
            previous_end = m.end()
        windows_declared = windows_declared or bool(_WINDOWS_LEGEND.search(line[previous_end:]))  # a legend after
        if found_here:
            tail = line[previous_end:]
            if re.match(r"\s*(?:,|\band\b)", tail):
                out.unlocated += _listed_names(tail)
        stripped = line.strip()
        if stripped.endswith(":"):
            words = re.findall(r"[A-Za-z]+", stripped.rsplit(".", 1)[-1])
            if words:
                noun = words[-1].lower()
                heading = noun[:-1] if noun.endswith("s") and len(noun) > 3 else noun
    _drop_record_noun(out.places)
    return out


_RECORD_NOUN = re.compile(r"(?P<noun>stop|customer|client|job|drop|delivery|order|visit|call)\s+(?P<name>\S.*)", re.I)


def _drop_record_noun(places: list[Place]) -> None:
    """'Stop R1: ...', 'Stop R2: ...': when the records open with the same word for what a record is, the
    rest is the name the user calls each place ('R1'; 'Stop R1' stays an alias). A number or one letter after
    the word is no name of its own ('Stop 3', 'Customer A' stay whole)."""
    found = [(p, m) for p in places if p.note != "unnamed" and (m := _RECORD_NOUN.fullmatch(p.label))]
    named = [p for p, _ in found]
    matches = [m for _, m in found]
    if len(found) < 2:
        return
    if len({m.group("noun").lower() for m in matches if m}) != 1:
        return
    if any(re.fullmatch(r"\d+[a-z]?|[A-Za-z]", m.group("name")) for m in matches if m):
        return
    for place, match in zip(named, matches, strict=True):
        assert match is not None
        place.aliases.add(place.label)
        place.label = match.group("name")
