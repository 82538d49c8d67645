"""Times, durations, distances and speeds as people write them, in minutes and in the metric's unit.

Clock times ("9:30", "2 pm", "14h30", "noon") become minutes since midnight; durations ("10 min",
"1.5 hours", "1h30") minutes; distances ("250 km", "300 metres", "10 miles") kilometres; speeds
("30 units per hour", "40 km/h") distance units per minute, since every time in a spec is in minutes.
"""

from __future__ import annotations

import re

from app.interpret.numbers import parse_number

NUM = r"\d+(?:[.,]\d+)?"
CLOCK = (
    r"(?:(?:[01]?\d|2[0-4])[:h.][0-5]\d\s*(?:[ap]\.?m\.?\b)?|(?:1[0-2]|0?\d)\s*[ap]\.?m\.?\b|noon|midday|midnight|"
    r"(?:[01]?\d|2[0-3])h(?![\w.:]))"
)  # "8:00", "8.30", "9am", and the French "8h" ("14h30" is the first form)
CLOCK_RE = re.compile(CLOCK, re.IGNORECASE)
_CLOCK_PARTS = re.compile(r"(\d{1,2})(?:[:h.](\d{2}))?\s*([ap])?", re.IGNORECASE)

MARK = r"(?:minute\s+|t\s*=\s*)\d+(?:\.\d+)?"  # "at minute 30", "t=30": a time counted in minutes from t = 0
MINUTE_WORDS = r"(?:minutes?|mins?|m)(?![a-z])"
HOUR_WORDS = r"(?:hours?|hrs?|h)(?![a-z])"
DURATION = rf"(?:{NUM}\s*{HOUR_WORDS}\s*(?:{NUM}\s*(?:{MINUTE_WORDS})?)?|{NUM}\s*{MINUTE_WORDS})"
DURATION_RE = re.compile(DURATION, re.IGNORECASE)

KM_PER = {
    "km": 1.0,
    "kilometer": 1.0,
    "kilometre": 1.0,
    "m": 0.001,
    "meter": 0.001,
    "metre": 0.001,
    "mi": 1.609344,
    "nm": 1.852,
    "nautical mile": 1.852,
    "mile": 1.609344,
}
DISTANCE_UNIT = r"(?:km|kilomet(?:er|re)s?|kms|met(?:er|re)s?|m\b|miles?|mi\b|nm\b|nautical\s+miles?)"


_DECIMAL_COMMA = re.compile(
    r"(?<![\d,.])(?P<i>\d+),(?P<f>\d{1,2})(?=\s*(?:km|kms|kilomet\w*|m|metres?|meters?|mi|miles?|h|hrs?|hours?|"
    r"mins?|minutes?|kg|t|tons?|tonnes?|l|litres?|liters?|€|eur|euros?|units?)\b)",
    re.IGNORECASE,
)


def decimal_commas(text: str) -> str:
    """'max. 3,8 km', '1,5 h': a comma before one or two digits and a unit is a decimal point (a thousands
    separator has three digits after it). Same length, so spans found in the result fit the text."""
    return _DECIMAL_COMMA.sub(lambda m: f"{m.group('i')}.{m.group('f')}", text)


def clock_minutes(text: str) -> float | None:
    """'9:30' -> 570, '2 pm' -> 840, '14h30' -> 870, 'noon' -> 720; None when it is not a clock time."""
    low = text.strip().lower()
    if low in ("noon", "midday"):
        return 720.0
    if low == "midnight":
        return 0.0
    match = _CLOCK_PARTS.fullmatch(low.replace(".m.", "m").replace(" ", "").rstrip("m").rstrip("."))
    if match is None:
        match = _CLOCK_PARTS.match(low)
        if match is None:
            return None
    hours, minutes = int(match.group(1)), int(match.group(2) or 0)
    suffix = (match.group(3) or "").lower()
    if suffix == "p" and hours < 12:
        hours += 12
    elif suffix == "a" and hours == 12:
        hours = 0
    if hours > 24 or minutes > 59:
        return None
    return float(hours * 60 + minutes)


def mark_minutes(text: str) -> float | None:
    """'minute 150' -> 150, 't=30' -> 30; None when the text is not such a mark."""
    match = re.fullmatch(r"\s*(?:minute\s+|t\s*=\s*)(\d+(?:\.\d+)?)\s*", text, re.IGNORECASE)
    return float(match.group(1)) if match else None


def duration_minutes(text: str) -> float | None:
    """'10 min' -> 10, '1.5 hours' -> 90, '1h30' -> 90, '45' -> 45 (bare numbers are minutes)."""
    low = text.strip().lower()
    match = re.fullmatch(rf"({NUM})\s*{HOUR_WORDS}\s*(?:({NUM})\s*(?:{MINUTE_WORDS})?)?", low)
    if match:
        hours = parse_number(match.group(1)) or 0.0
        minutes = parse_number(match.group(2)) if match.group(2) else 0.0
        return hours * 60.0 + (minutes or 0.0)
    return parse_number(low)


def time_value(text: str) -> float | None:
    """A time written as a clock time or as a plain number of minutes (after departure)."""
    text = text.strip()
    if CLOCK_RE.fullmatch(text):
        return clock_minutes(text)
    return duration_minutes(text)


def km_factor(unit: str | None) -> float | None:
    """Kilometres per `unit` ('m' -> 0.001); None for an unknown or missing unit."""
    if not unit:
        return None
    low = unit.lower().rstrip("s") if unit.lower() not in ("kms",) else "km"
    return KM_PER.get(low)
