"""The map's scale: how many kilometres one coordinate unit is, when the text says so ("1 unit = 100 m",
"the grid squares are 100 m", "coordinates in miles", "position (km)", "in hundreds of metres"). A limit
or a speed said in kilometres or miles is then converted to coordinate units; without a stated scale the
coordinates are taken to be in the unit the limits use, as before."""

from __future__ import annotations

import re

from app.interpret.units import km_factor

_UNIT = r"(?P<unit>km|kms|kilomet(?:er|re)s?|m|met(?:er|re)s?|miles?|mi)\b"
_N = r"(?P<n>\d+(?:\.\d+)?)"
_MULTIPLE = {"tens": 10.0, "hundreds": 100.0, "thousands": 1000.0}
SCALES = [
    re.compile(
        rf"\b(?:1|one|each|a|every)\s+(?:distance\s+|grid\s+|map\s+)?(?:unit|square|cell|box|step)\s*(?:=|is|equals|"
        rf"means|represents|stands\s+for|corresponds\s+to)\s*(?:about\s+|roughly\s+)?{_N}\s*{_UNIT}",
        re.IGNORECASE,
    ),
    re.compile(rf"\b(?:squares|cells|units)\s+(?:are|of)\s+{_N}\s*{_UNIT}", re.IGNORECASE),
    re.compile(
        rf"\b(?:coordinates|coords|positions?|grid|map|x\s*/\s*y|x\s*,\s*y|numbers|units)\b"
        rf"(?:(?!\b(?:limits?|speeds?|distances?|max\w*)\b)[^.\n\d]){{0,30}}?"  # "units: the limit is in miles"
        rf"\bin\s+(?:units\s+of\s+)?(?:{_N}\s*)?{_UNIT}",
        re.IGNORECASE,
    ),
    re.compile(rf"\[\s*x\s*,\s*y\s*\]\s+in\s+(?:{_N}\s*)?{_UNIT}", re.IGNORECASE),
    re.compile(  # "Waypoints, metres relative to the pad", "Positions: miles east and north of the yard"
        r"\b(?:waypoints|positions?|coordinates|coords|points|locations)\s*[,:(]?\s*(?:in\s+)?"
        r"(?P<unit>km|kilomet(?:er|re)s|met(?:er|re)s|miles)\s+(?:relative\s+to|from|east|north|west|south)\b",
        re.IGNORECASE,
    ),
    re.compile(rf"\b(?:positions?|coordinates|coords|grid|x\s*/\s*y)\s*\(\s*{_UNIT}\s*\)", re.IGNORECASE),
    re.compile(
        r"\bin\s+(?P<many>tens|hundreds|thousands)\s+of\s+(?P<unit>met(?:er|re)s|m|kilomet(?:er|re)s|km|miles)\b",
        re.IGNORECASE,
    ),
]


def unit_km(text: str) -> float | None:
    """Kilometres per coordinate unit, or None when the text states no scale (or two that disagree)."""
    found: set[float] = set()
    for pattern in SCALES:
        for match in pattern.finditer(text):
            per = km_factor(match.group("unit"))
            if per is None:
                continue
            groups = match.groupdict()
            count = float(groups["n"]) if groups.get("n") else _MULTIPLE.get((groups.get("many") or "").lower(), 1.0)
            found.add(round(count * per, 9))
    return next(iter(found)) if len(found) == 1 else None


def to_units(value: float, unit: str | None, per_unit_km: float | None) -> float:
    """A length said in `unit` as coordinate units: unchanged without a scale or a unit of its own."""
    factor = km_factor(unit)
    if per_unit_km is None or factor is None:
        return value
    return value * factor / per_unit_km
