"""Every quantity the request states is in the plan, or the plan waits: "15 minutes of unloading at every
stop", "3 vans", "no more than 40 km", "7:30" written in words no reader took.

A quantity here is a number with a word of routing after it (minutes, km, vans, days, boxes ...). When its
value appears nowhere in the spec (a coordinate, an amount, a window, a limit, a speed, a count, a day; in
the units the readers convert between), no reader took it, and planning would drop what it says. The
check is a safety net under all the readers: it knows nothing of phrasings, only of what the spec holds.
Numbers that count what is not there ("3 drivers on holiday") or name things (order and unit numbers)
are not quantities of the plan.
"""

from __future__ import annotations

import re

from app.problem.spec import ProblemSpec

_KINDS = {
    "time": r"minutes?|mins?|hours?|hrs?|h",
    "length": r"km|kms|kilomet(?:er|re)s?|miles?|mi|m|met(?:er|re)s?|nm|km/h|kmh|mph",
    "any": r"units?",  # a length, a load or a speed: whatever the text counts in units
    "count": r"vans?|vehicles?|trucks?|lorr(?:y|ies)|cars?|drivers?|technicians?|techs?|couriers?|robots?|drones?|"
    r"bikes?|crews?|teams?|days?|routes?|trips?|tours?|loops?|rounds?|runs?|shifts?|stops?|visits?",
    "load": r"boxes|crates|pallets?|parcels?|kg|tons?|tonnes?|bags?|items?|cases?|seats?",
}
_QUANTITY = re.compile(
    r"(?<![\w.,:/#-])(?P<n>\d+(?:\.\d+)?)\s*(?:" + "|".join(f"(?P<{k}>{v})" for k, v in _KINDS.items()) + r")\b",
    re.IGNORECASE,
)
_NOT_THERE = re.compile(
    r"^\s*(?:\w+\s+){0,2}(?:are\s+|is\s+|will\s+be\s+)?(?:on\s+holiday|on\s+vacation|on\s+leave|off\s+sick|away|"
    r"unavailable|not\s+available|sick|in\s+(?:the\s+)?(?:shop|garage|repair))\b",
    re.IGNORECASE,
)
_NAMING = re.compile(r"(?:#|\bno\.?|\bnr\.?|\border|\bticket|\bref|\bbatch|\binvoice|\bunit|\bflat|\broom)\s*$", re.I)
_NOTATION = re.compile(r"^\s*(?:clock|format|notation|time\s+format)\b", re.IGNORECASE)  # "a 24h clock"
_SENTENCE = re.compile(r"[^.!?\n]*(?:[.!?]+|\n|$)")
_FACTORS = (1.0, 60.0, 1 / 60.0, 1.609344, 1 / 1.609344, 1000.0, 0.001)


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
    }


def _used(value: float, used: set[float]) -> bool:
    return any(abs(u * f - value) <= 1e-6 * max(1.0, abs(value)) for u in used for f in _FACTORS)


def unexplained_quantities(text: str, spec: ProblemSpec) -> list[tuple[str, str]]:
    """(quantity, its sentence) for each quantity of routing the spec does not hold."""
    used = _used_values(spec)
    found: list[tuple[str, str]] = []
    for sentence in _SENTENCE.finditer(text):
        line = sentence.group(0)
        for match in _QUANTITY.finditer(line):
            value = float(match.group("n"))
            kind = next(k for k in _KINDS if match.group(k))
            after = line[match.end() :]
            if _NAMING.search(line[: match.start()]) or _NOT_THERE.match(after) or _NOTATION.match(after):
                continue
            if value in (0.0, 1.0) or _used(value, used[kind]):
                continue  # "1 van", "at least 1 stop" restate what every plan is
            found.append((match.group(0), " ".join(line.split())))
    return found
