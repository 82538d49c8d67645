"""Every quantity the request states is in the plan, or the plan waits: "15 minutes of unloading at every
stop", "3 vans", "no more than 40 km", "the bank lets me in between 9 and 9:45": what no reader took.

A quantity here is a number with a word of routing after it (minutes, km, vans, days, boxes ...). When its
value appears nowhere in the spec (a coordinate, an amount, a window, a limit, a speed, a count, a day; in
the units the readers convert between), no reader took it, and planning would drop what it says. The
check is a safety net under all the readers: it knows nothing of phrasings, only of what the spec holds.
Every clock time ("9:45", "11am") is a time of the plan too: a start, a deadline or a window's bound.
Numbers that count what is not there ("3 drivers on holiday") or name things (order and unit numbers)
are not quantities of the plan.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

from app.interpret.fleet import SUPERSEDED_BEFORE
from app.interpret.inline import COORD, MINUS_WORD, coordinate_pair
from app.interpret.locations import without_examples
from app.interpret.relative import OFFSET, relative_places, rows_placed_as_said
from app.interpret.scale import SCALES, unit_km
from app.interpret.units import clock_minutes, decimal_commas
from app.problem.spec import Metric, ProblemSpec

_KINDS = {
    "time": r"minutes?|mins?|hours?|hrs?|h",
    "length": r"km|kms|kilomet(?:er|re)s?|miles?|mi|m|met(?:er|re)s?|nm|km/h|kmh|mph",
    "any": r"units?",  # a length, a load or a speed: whatever the text counts in units
    "count": r"vans?|vehicles?|trucks?|lorr(?:y|ies)|cars?|drivers?|technicians?|techs?|couriers?|robots?|drones?|"
    r"bikes?|crews?|teams?|days?|routes?|trips?|tours?|loops?|rounds?|runs?|shifts?|stops?|visits?|flights?|sorties|"
    r"tankers?|minibus(?:es)?|coaches|ambulances?|taxis?|volunteers?|guards?|patrols?|sweeps?",
    "load": r"boxes|crates|pallets?|parcels?|kg|tons?|tonnes?|bags?|items?|cases?|seats?|litres?|liters?|gallons?",
    # not "2 people", "3 kids": in prose those are mostly the party travelling, not a load nobody read
}
_QUANTITY = re.compile(
    r"(?<![\w.,:/#-])(?P<n>\d+(?:\.\d+)?)\s*(?:" + "|".join(f"(?P<{k}>{v})" for k, v in _KINDS.items()) + r")\b",
    re.IGNORECASE,
)
_KEYED_COUNT = re.compile(
    r"(?:^|\bmax(?:imum)?\.?\s+|\bnumber\s+of\s+|[\"'{,]\s*)(?P<noun>" + _KINDS["count"] + r")"
    r"(?:\s+[a-z]+){0,2}[\"']?\s*[:=]\s*"
    r"(?P<n>\d+(?:\.\d+)?)(?![\w.:,/-]|\.\d)",
    re.IGNORECASE | re.MULTILINE,
)  # "trucks available: 3", "max flights: 4": a count said as a key and its value; not "Mrs van der Berg: 55"
_CORRECTED_TO = re.compile(
    r"\b(?:make\s+(?:that|it)(?:\s+to)?|sorry,?\s+(?:it'?s\s+|i\s+meant?\s+)?|i\s+meant?|correction:?)\s*"
    r"(?P<n>\d+(?:\.\d+)?)\b(?![:h.,]\d|\s*(?:am|pm|" + "|".join(_KINDS.values()) + r")\b)",
    re.IGNORECASE,
)  # a bare number a sentence corrects to; with a unit after it, _QUANTITY sees it already
_NOT_THERE = re.compile(
    r"^\s*(?:\w+\s+){0,2}(?:are\s+|is\s+|will\s+be\s+)?(?:on\s+holiday|on\s+vacation|on\s+leave|off\s+sick|away|"
    r"unavailable|not\s+available|sick|in\s+(?:the\s+)?(?:shop|garage|repair))\b",
    re.IGNORECASE,
)
_NAMING = re.compile(r"(?:#|\bno\.?|\bnr\.?|\border|\bticket|\bref|\bbatch|\binvoice|\bunit|\bflat|\broom)\s*$", re.I)
_IN_CLOCK = re.compile(r"(?:\bin|\busing|\bon\s+a|[(,])\s*$", re.IGNORECASE)
_NOTATION = re.compile(r"^\s*(?:clock|format|notation|time\s+format)\b", re.IGNORECASE)  # "a 24h clock"
_SENTENCE = re.compile(r"(?:[^.!?\n]|(?<=\d)\.(?=\d))*(?:[.!?]+|\n|$)")  # "4.5 km" is one number, not two sentences
_FACTORS = (1.0, 60.0, 1 / 60.0, 1.609344, 1 / 1.609344, 1000.0, 0.001)
_CLOCK = re.compile(
    r"(?<![\w.:/,-])(?:(?:[01]?\d|2[0-3])(?::|h)[0-5]\d(?:\s*[ap]\.?m\b\.?)?|(?:1[0-2]|0?\d)\s*[ap]\.?m\b\.?|noon|midday)"
    r"(?![\w:/])",
    re.IGNORECASE,
)  # "8:30", "08h00", "11:15am", "10am", "noon"; not "14.05." (a date) nor "4:3" (a ratio)


def _used_values(spec: ProblemSpec) -> dict[str, set[float]]:
    """The numbers the spec holds, by what they measure: a quantity of minutes is looked for among times,
    not among coordinates (which hold every small number)."""
    times: set[float] = set()
    loads: set[float] = set()
    for loc in spec.locations:
        times.add(float(loc.service_time))
        loads.add(float(loc.demand))
        if loc.window is not None:
            times.update(float(v) for v in loc.window)
    counts = {float(len(spec.stop_labels())), float(len(spec.locations)), float(len(spec.depot_labels()))}
    counts.update(float(v) for v in (spec.routes.count, spec.routes.max_count) if v is not None)
    numbers: set[float] = set()
    _fleet_values(spec, times, loads, counts, numbers)
    starts = {0.0}  # times counted from the start: "9:00" is a window's 60 when the day starts at 8:00
    for constraint in spec.constraints:
        start = constraint.model_dump().get("start_time")
        if isinstance(start, (int, float)) and not isinstance(start, bool):
            starts.add(float(start))
    for constraint in spec.constraints:
        for value in constraint.model_dump().values():
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                numbers.add(float(value))
            elif isinstance(value, dict):  # per-stop values and assignments
                numbers.update(float(v) for v in value.values() if isinstance(v, (int, float)))
    return {
        "any": times | loads | numbers,
        "time": times | numbers,
        "length": numbers,
        "count": counts | numbers,
        "load": loads | numbers,
        "clock": {t + start for t in times | numbers for start in starts},
    }


def _fleet_values(
    spec: ProblemSpec, times: set[float], loads: set[float], counts: set[float], numbers: set[float]
) -> None:
    """What a fleet spec holds beyond the locations' own values: each stop's windows and amounts, each
    vehicle's capacity, shift, breaks (their length, and their windows' ends with the break's length added:
    "between 12 and 14" for 30 minutes starts by 13:30), limits and speed; any count up to the fleet's size."""
    vehicles = spec.routes.vehicles or []
    for loc in spec.locations:
        times.update(float(v) for w in loc.windows or [] for v in w)
        loads.update(float(v) for v in [*(loc.delivery or []), *(loc.pickup or [])])
    for v in vehicles:
        loads.update(float(c) for c in v.capacity or [])
        times.update(float(t) for t in v.shift or ())
        for b in v.breaks or []:
            times.add(float(b.duration))
            times.update(float(t) for w in b.windows or [] for t in (w[0], w[1], w[1] + b.duration))
        numbers.update(float(x) for x in (v.max_tasks, v.max_distance, v.max_travel_time) if x is not None)
        numbers.add(float(v.speed_factor))
    counts.update(float(n) for n in range(1, len(vehicles) + 1))
    for c in spec.constraints if vehicles else []:
        loads.update(float(a) for a in getattr(c, "amount", None) or [])  # a shipment's load


def _used(value: float, used: set[float]) -> bool:
    return any(abs(u * f - value) <= 1e-6 * max(1.0, abs(value)) for u in used for f in _FACTORS)


def _positions(spec: ProblemSpec) -> set[tuple[float, float]]:
    """Every pair the places hold as written: x, y or latitude, longitude (either way round), and windows."""
    pairs: set[tuple[float, float]] = set()
    for loc in spec.locations:
        for a, b in ((loc.x, loc.y), (loc.lat, loc.lon), loc.window or (None, None)):  # "A (10, 0) [10, 30]"
            if a is not None and b is not None:
                pairs |= {(round(a, 6), round(b, 6)), (round(b, 6), round(a, 6))}
    return pairs


_NOT_A_POSITION = re.compile(
    r"\b(?:groups?|clusters?|sets?|indices|indexes|ids?|nodes|cities|windows?|times?|between|from|range)\b"
    r"[^()\[\]]{0,12}$",
    re.IGNORECASE,
)  # "Group 1: [2, 3]" lists members, "window [10, 30]" is a time


_SHARE_AFTER = re.compile(r"\s*(?:%|split|chance|mix|odds|ratio|share|rule)\b", re.IGNORECASE)


def _strong_pairs(line: str) -> Iterator[tuple[str, float, float]]:
    """Coordinate pairs no one writes for anything else: in brackets, "x=.. y=..", "lat .. lon ..", a grid
    reference, or two decimals side by side ("9.0, 9.5"); not "488 20" (a phone number) nor "3, 4 boxes"."""
    line = MINUS_WORD.sub("-", line)  # "minus 300 east" as the inline reader read it
    for match in COORD.finditer(line):
        if _NOT_A_POSITION.search(line[max(0, match.start() - 40) : match.start()]):
            continue
        kind, first, second, _ = coordinate_pair(match)
        bare = match.group("b1") is not None  # "9.0, 9.5"; a semicolon pair ("1,5 ; 2") is kind "bare" too
        decimals = kind == "bare" and bare and "." in match.group("b1") and "." in match.group("b2")
        undated = kind == "slash" and not (min(first, second) <= 12 and max(first, second) <= 31)
        undated = undated and not _SHARE_AFTER.match(line, match.end())  # "50/38" is no date; "a 50/50 split"
        undated = undated and not re.search(r"\d{4}", match.group(0))  # "ref 2024/117": a year and a number
        undated = undated and not _NAMING.search(line[max(0, match.start() - 12) : match.start()])
        if kind in ("paren", "xy", "latlon", "compass") or decimals or undated:
            yield match.group(0), first, second


def unplaced_pairs(text: str, spec: ProblemSpec, set_aside: list[tuple[float, float]]) -> list[tuple[str, str]]:
    """(pair, its line) for each coordinate pair in the prose that is no place's, nor one the request set
    aside (left out as asked, or corrected): a place whose name the readers lost ("Standing Stones 9.0, 9.5"
    run into the line before) would otherwise vanish from the plan."""
    positions = _positions(spec) | {(round(a, 6), round(b, 6)) for a, b in set_aside}
    positions |= {(b, a) for a, b in positions}
    found: list[tuple[str, str]] = []
    for line in without_examples(text).splitlines():  # lines: a decimal point ends no sentence here
        for written, first, second in _strong_pairs(line):
            if (round(first, 6), round(second, 6)) not in positions:
                found.append((written.strip(), " ".join(line.split())))
    return found


def _placed_offsets(text: str, spec: ProblemSpec) -> list[tuple[int, int]]:
    """Spans of "400m due east"-style offsets, when the places they describe are where the spec has them."""
    placed, rows, _, _ = relative_places(without_examples(text))
    if len(placed) < 2:  # a follow-up's "add the Co-op, 2 km north of the bakery", placed in the problem's unit
        points = {loc.label: (loc.x, loc.y) for loc in spec.locations if loc.x is not None and loc.y is not None}
        said = rows_placed_as_said(without_examples(text), points)
        return [
            (start + m.start(), start + m.end())
            for row in said
            if (start := text.find(row.line)) >= 0
            for m in OFFSET.finditer(row.line)
        ]
    at = {loc.label.casefold(): (loc.x, loc.y) for loc in spec.locations}
    if not all(at.get(label.casefold()) == point for label, point in placed.items() if label.casefold() in at):
        return []
    spans: list[tuple[int, int]] = []
    for row in rows.values():  # only the rows of places the spec holds: an offset on another line is unread
        start = text.find(row.line)
        if start >= 0:
            spans += [(start + m.start(), start + m.end()) for m in OFFSET.finditer(row.line)]
    return spans


def unexplained_quantities(
    text: str, spec: ProblemSpec, speed_said: bool = False, also_used: dict[str, set[float]] | None = None
) -> list[tuple[str, str]]:
    """(quantity, its sentence) for each quantity of routing the spec does not hold. Clock times count when
    the plan can keep times (it has time windows, or the text says how fast the vehicles go): without a speed
    "I have clinic there from 2pm" cannot change a route."""
    text = decimal_commas(text)  # "max. 3,8 km": one quantity, as the readers read it
    used = _used_values(spec)
    for kind, values in (also_used or {}).items():  # "at most 30 minutes of walking at 5 km/h": a length limit
        used[kind] |= values
    timed = speed_said or any(c.kind == "time_windows" for c in spec.constraints) or spec.routes.vehicles is not None
    found: list[tuple[str, str]] = []
    coordinates = {abs(v) for loc in spec.locations for v in (loc.x, loc.y, loc.lat, loc.lon) if v is not None}
    scale = unit_km(without_examples(text)) if spec.metric == Metric.euclidean else None
    if scale is not None:  # "no round over 3 km" on a grid of 100 m squares is a limit of 30 units
        used["length"] |= {u * scale for u in used["length"]}
    scale_spans = [m.span() for p in SCALES for m in p.finditer(text)] if scale is not None else []
    offset_spans = _placed_offsets(text, spec)
    for sentence in _SENTENCE.finditer(text):
        line = sentence.group(0)
        for match in _QUANTITY.finditer(line):
            value = float(match.group("n"))
            kind = next(k for k in _KINDS if match.group(k))
            after = line[match.end() :]
            if _NAMING.search(line[: match.start()]) or _NOT_THERE.match(after) or _NOTATION.match(after):
                continue
            if value in (12.0, 24.0) and kind == "time" and _IN_CLOCK.search(line[: match.start()]):
                continue  # "window in 24h", "(12 h clock)": how times are written, not a time of the plan
            at = sentence.start() + match.start()
            if kind == "length" and any(a <= at < b for a, b in scale_spans):
                continue  # "1 unit = 100 m": the scale, read and applied to every length said in km or miles
            if value in (0.0, 1.0) or _used(value, used[kind]):
                continue  # "1 van", "at least 1 stop" restate what every plan is
            if any(a <= at < b for a, b in offset_spans):
                continue  # "400m due east of my flat": where a place is, and the place is there
            if kind == "count" and SUPERSEDED_BEFORE.search(line[max(0, match.start() - 40) : match.start()]):
                continue  # "originally I said 4 days ... 3 days now": the count the text itself replaced
            found.append((match.group(0), " ".join(line.split())))
        for match in _CORRECTED_TO.finditer(line):  # "3 jugs, sorry, make that 7": the 7 is the amount
            value = float(match.group("n"))
            if not _used(value, used["any"] | used["count"] | coordinates):
                found.append((match.group(0), " ".join(line.split())))
        for match in _KEYED_COUNT.finditer(line):
            value = float(match.group("n"))
            if value not in (0.0, 1.0) and not _used(value, used["count"]):
                found.append((match.group(0), " ".join(line.split())))
        for match in _CLOCK.finditer(line) if timed else ():
            minutes = clock_minutes(match.group(0))
            if minutes is not None and not any(abs(minutes - u) < 1e-6 for u in used["time"] | used["clock"]):
                found.append((match.group(0), " ".join(line.split())))
    return found
