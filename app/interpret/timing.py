"""Times: departure ("leaves the Depot at 8:00", "departs Base 8:00"), the deadline ("must be back by
18:00", "the depot closes at 17:00"), speed ("30 units per hour", "40 km/h", "1 unit per minute") and
service time ("every stop takes 10 minutes", "service time 15 min at every customer").

All times are minutes; windows written as minutes after departure ("t=0", "minutes after I leave") set the
departure to 0 so both readings agree.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from app.interpret.facts import Facts, Prose
from app.interpret.scale import to_units
from app.interpret.units import CLOCK, DURATION, MARK, clock_minutes, duration_minutes, km_factor, mark_minutes

N = r"(?P<n>\d+(?:\.\d+)?)"
# "both start at the depot at 8 and ...": a bare hour right after 'at', before a joint or the sentence's end
_HOUR = r"(?<=\bat\s)(?:[01]?\d|2[0-3])(?=\s*(?:and\b|,|;|\.(?!\d)|$|\s+(?:sharp|o'?clock|in\s+the\s+morning)))"
_DEPART = re.compile(
    rf"\b(?:leav(?:e|es|ing)|depart(?:s|ing|ure)?|start(?:s|ing)?|set(?:s|ting)?\s+off|set(?:s|ting)?\s+out|"
    rf"begin(?:s|ning)?|out|goes\s+out|head(?:s|ing)?\s+out|on\s+the\s+road|shift\s+starts?)\b[^.\n;]{{0,40}}?"
    rf"(?:\bat\s+|\bfrom\s+|\s)\(?(?P<t>{CLOCK}|{MARK}|{_HOUR})(?![\d:])(?!\s*[,/]\s*\d)",  # not "start at (0, 0)"
    re.IGNORECASE,
)
_DEPART_KEYED = re.compile(rf"\b(?:departure|start)\s*(?:time)?\s*(?:is|=|:)\s*(?P<t>{CLOCK})", re.IGNORECASE)
_BACK_BY = re.compile(
    rf"\b(?:back|return(?:s|ed|ing)?|(?<!leave\s)(?<!leaves\s)(?<!leaving\s)(?<!left\s)(?<!from\s)home|"
    rf"finish(?:ed)?|done|close[sd]?|closing|shift\s+ends?|end|locks?\s+up)\b"
    rf"[^.\n;]{{0,40}}?\b(?:by|before|until|no\s+later\s+than|at|latest)(?:\s*[:=])?\s+"
    rf"(?P<t>{CLOCK}|{MARK}|\d+\s*(?:min(?:utes)?\b|(?!\s*[A-Za-z])))(?![\d:])(?!\s*[,/]\s*\d)",
    # not a pair ("End lies at 37, 38"), nor a count: "each job is done once, by one van"
    re.IGNORECASE,
)
_DEADLINE_KEYED = re.compile(
    rf"\b(?:deadline|depot\s+close[sd]?|closing\s+time|return\s+by|latest\s+return(?:\s+time)?|"
    rf"return\s+deadline|end\s+of\s+(?:the\s+)?(?:day|shift))\s*(?:is|=|:|at)?\s*"
    rf"(?P<t>{CLOCK})",
    re.IGNORECASE,
)
_SPEED_UNIT = r"(?:distance\s+|grid\s+|map\s+)?units?|km|kilomet(?:er|re)s?|miles?|mi|m|metres?|meters?"
_SPEED = re.compile(
    rf"(?:(?:\bspeed\s*(?:of|is|=|:)?\s*|\b(?:drives?|driving|travels?|travell?ing|moves?|goes|rides?|walks?|flies|"
    rf"average|averages|at)\s+(?:at\s+)?(?:a\s+(?:constant\s+)?(?:speed\s+of\s+)?)?){N}\s*(?P<unit>{_SPEED_UNIT})?|"
    rf"(?P<n2>\d+(?:\.\d+)?)\s*(?P<unit2>{_SPEED_UNIT}))\s*(?:/|per|an|a|each)\s*(?P<per>hour|hr|h|minute|min)\b",
    re.IGNORECASE,
)
_SPEED_BARE = re.compile(rf"{N}\s*(?P<unit>km|mph|kmh|kph|m/s)\b(?:/h)?", re.IGNORECASE)
_MINUTES_PER_UNIT = re.compile(
    rf"{N}\s*min(?:ute)?s?\s*(?:per|for\s+each|for\s+every|a|/)\s*(?:distance\s+)?"
    rf"(?:unit|km|kilomet\w+|mile)",
    re.IGNORECASE,
)
_UNIT_MINUTE = re.compile(
    r"\b(?:travel\s+)?time\s+(?:equals|=|is)\s+(?:the\s+)?distance\b(?!\s*/)|"
    r"\b1\s+(?:distance\s+)?unit\s+(?:takes|=|is)\s+1\s+min",
    re.IGNORECASE,
)
_SERVICE = [
    re.compile(
        rf"\b(?:every|each|all|per|at\s+each|at\s+every)\s+(?:\w+\s+)?(?:stop|customer|visit|job|call|site|"
        rf"location|delivery|client|place|house|shop|node|city|patient|store)s?\s*(?:takes?|needs?|requires?|"
        rf"has|lasts?|is|gets|:|=)?\s+(?:a\s+)?(?:service\s+(?:time\s+)?(?:of\s+)?)?(?P<d>{DURATION})",
        re.IGNORECASE,
    ),
    re.compile(rf"\bservice\s*(?:time|duration)?\s*(?:of|is|=|:|takes|lasts)?\s*(?P<d>{DURATION})", re.IGNORECASE),
    re.compile(
        rf"(?P<d>{DURATION})\s*(?:of\s+)?(?:(?:unloading|loading|handling|work|dwell|stop\s+time)\s+)?(?:service|on\s+site|"
        rf"at\s+(?:each|every)|per\s+(?:stop|visit|"
        rf"customer|job))",
        re.IGNORECASE,
    ),
    re.compile(rf"\b(?:spend|spends|stay|stays|wait)\s+(?P<d>{DURATION})\s+(?:at|in)\s+(?:each|every)", re.IGNORECASE),
    re.compile(  # "At each hotel the pickup takes 5 minutes": what happens at every stop, said after it
        rf"\bat\s+(?:each|every)\s+[a-z]+\s*,?\s+(?:the\s+|a\s+|our\s+)?(?:[a-z]+\s+)?(?:takes?|lasts?|needs?)\s+"
        rf"(?:about\s+|around\s+)?(?P<d>{DURATION})",
        re.IGNORECASE,
    ),
    re.compile(  # "every intervention take 30 minute", "each inspection lasts 20 min": any visit noun but a route's
        rf"\b(?:every|each|all|per)\s+(?!(?:day|route|trip|tour|van|vehicle|truck|shift|drive|leg|loop|journey|"
        rf"night|week)s?\b)(?:[a-z]+\s+){{1,2}}?(?:takes?|needs?|lasts?|requires?)\s+(?:(?:him|her|them|us|me|you)\s+)?"
        rf"(?:about\s+|around\s+|roughly\s+|approx(?:imately|\.)?\s+|some\s+|circa\s+|~\s*)?"
        rf"(?P<d>{DURATION})",
        re.IGNORECASE,
    ),
]
_RELATIVE = re.compile(
    r"\bt\s*=\s*0\b|\bminutes?\s+(?:after|since|from)\s+(?:departure|(?:i|we|you|they|the\s+\w+)\s+"
    r"(?:leave|start|depart)|leaving|starting|the\s+start)",
    re.IGNORECASE,
)


def _mark_or(raw: str, read: Callable[[str], float | None]) -> float | None:
    """'minute 150' as 150, anything else as `read` reads it."""
    mark = mark_minutes(raw)
    return mark if mark is not None else read(raw)


def read_timing(prose: Prose) -> Facts:
    """Start_time, end_by, speed, service and relative_times."""
    text, metric_km, facts = prose.text, prose.metric_km, Facts()
    if _RELATIVE.search(text):
        facts.relative_times = True
        facts.start_time = 0.0
    for pattern in (_DEPART_KEYED, _DEPART):
        match = pattern.search(text)
        if match and facts.start_time is None:
            facts.start_time = _mark_or(match.group("t"), clock_minutes)
    for pattern in (_DEADLINE_KEYED, _BACK_BY):
        match = pattern.search(text)
        if match and facts.end_by is None:
            raw = match.group("t")
            facts.end_by = _mark_or(
                raw,
                clock_minutes if re.search(r"[:h.]\d\d|[ap]\.?m|noon|midnight", raw, re.I) else duration_minutes,
            )
    match = _SPEED.search(text)
    if match:
        value = float(match.group("n") or match.group("n2"))
        unit = match.group("unit") or match.group("unit2")
        factor = km_factor(unit) if metric_km and unit else None
        per_hour = not match.group("per").lower().startswith("min")
        distance = value * (factor or 1.0) if metric_km else to_units(value, unit, prose.unit_km)
        facts.speed = distance / (60.0 if per_hour else 1.0)
    elif (bare := _SPEED_BARE.search(text)) and re.search(r"/h|mph|kmh|kph", bare.group(0), re.I):
        unit = bare.group("unit").lower()
        value = float(bare.group("n")) * (1.609344 if unit == "mph" else 1.0)  # km/h
        facts.speed = (value if metric_km or prose.unit_km is None else value / prose.unit_km) / 60.0
    elif (minutes := _MINUTES_PER_UNIT.search(text)) and float(minutes.group("n")) > 0:
        facts.speed = 1.0 / float(minutes.group("n"))
    elif _UNIT_MINUTE.search(text):
        facts.speed = 1.0
    for pattern in _SERVICE:
        match = pattern.search(text)
        if match:
            facts.service = duration_minutes(match.group("d"))
            break
    return facts
