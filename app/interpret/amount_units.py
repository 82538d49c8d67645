"""Amounts written in two units of one kind ("need: 2,500 L" beside "need: 1.2 m3", "a 2 t truck" beside
"400 kg"): the readers take the numbers, not their units, so 1.2 m³ would load as 1.2 litres. Until each
amount is converted where it is read, such a request is asked about, quoting the two units."""

from __future__ import annotations

import re

_UNITS = {
    "volume": {
        "L": r"l|litres?|liters?|ltrs?",
        "m³": r"m3|m³|cubic\s+met(?:re|er)s?|cbm",
        "gal": r"gal(?:lons?)?",
    },
    "mass": {
        "kg": r"kgs?|kilos?|kilograms?",
        "t": r"t(?!\s*=)|tonnes?|tons?",
        "g": r"g|grams?",
        "lb": r"lbs?|pounds?",
    },
}
_ALTERNATIVES = [f"(?P<{kind}_{i}>{p})" for kind, units in _UNITS.items() for i, p in enumerate(units.values())]
_AMOUNT = re.compile(
    r"(?<![\w.,])(?P<n>\d+(?:[.,]\d+)*)\s*(?P<unit>" + "|".join(_ALTERNATIVES) + r")(?![\w/])",
    re.IGNORECASE,
)
_NAMES = {f"{kind}_{i}": name for kind, units in _UNITS.items() for i, name in enumerate(units)}


def mixed_units_question(text: str) -> str | None:
    """A question when the text gives amounts of one kind in two units, quoting one amount of each."""
    seen: dict[str, dict[str, str]] = {}
    for match in _AMOUNT.finditer(text):
        group = next(g for g, v in match.groupdict().items() if v is not None and g in _NAMES)
        kind = group.split("_")[0]
        seen.setdefault(kind, {}).setdefault(_NAMES[group], match.group(0).strip())
    for found in seen.values():
        if len(found) >= 2:
            quoted = " and ".join(f'"{amount}"' for amount in list(found.values())[:3])
            units = ", ".join(found)
            return (
                f"The amounts are given in {units} ({quoted}), and I would read the numbers as if they were in "
                f"one unit. Please give every amount and the capacity in the same unit, for example all in "
                f"{next(iter(found))}."
            )
    return None
