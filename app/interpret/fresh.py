"""A self-contained request read from scratch: refusals first, then places, facts, defaults and the checks
every reading shares. Follow-ups that turn out to be new requests come here too.
"""

from __future__ import annotations

import re

from app.interpret.amount_units import mixed_units_question
from app.interpret.conclude import safe_conclude
from app.interpret.depots import DEPOT_WORDS, depot_fallback, unlisted_base
from app.interpret.facts import Facts
from app.interpret.locations import LocationReading, read_locations
from app.interpret.matching import pathway
from app.interpret.places import Place, PlaceBook
from app.interpret.questions import apply_corrections, clash_question
from app.interpret.reading import read_facts, read_only, read_removals
from app.interpret.refusals import (
    EMPTY_QUESTION,
    GIBBERISH_ERROR,
    INJECTION_ERROR,
    INJECTION_NOTE,
    is_empty,
    looks_like_routing,
    strip_injection,
)
from app.interpret.tables import without_tables
from app.interpret.types import Interpretation
from app.interpret.units import CLOCK_RE
from app.problem.spec import ProblemSpec

NAME = "builtin"


def _apply_renames(book: PlaceBook, facts: Facts) -> None:
    for old, new in facts.renamed.items():
        place = book.find(old)
        if place is None:
            continue
        place.aliases.add(place.label)
        place.label = new
        for name in ("start", "end"):
            if getattr(facts, name) == old:
                setattr(facts, name, new)
        if facts.per_route:
            facts.per_route = {
                k: (new if s == old else s, new if e == old else e) for k, (s, e) in facts.per_route.items()
            }


def _drop_unwanted(text: str, book: PlaceBook, facts: Facts, notes: list[str]) -> None:
    """Places the request excludes ('all except D') or does not include ('only visit A and C')."""
    depots = {facts.start, facts.end} | {v for pair in (facts.per_route or {}).values() for v in pair}
    keep = set(read_only(text, book))
    dropped = [p.label for p in book if keep and p.label not in keep and p.label not in depots]
    dropped += [label for label in read_removals(text, book) if label not in depots and label not in dropped]
    for label in dropped:
        book.remove(label)
    if dropped:
        notes.append(f"Left out {', '.join(dropped)}, as asked.")


def _windows_in_hours(book: PlaceBook, facts: Facts, notes: list[str]) -> None:
    """Windows written as bare hours ('8-11', '12-14') beside a clock departure ('start at 8', 'back by
    14:00'): read as minutes they would all close before anyone leaves, so they are hours of the day."""
    windows = [p.window for p in book if p.window is not None]
    clock = max(facts.start_time or 0.0, facts.end_by or 0.0)
    if not windows or clock < 60 or facts.relative_times or any(b > 24 or a < 0 for a, b in windows):
        return
    for place in book:
        if place.window is not None:
            place.window = (place.window[0] * 60.0, place.window[1] * 60.0)
    notes.append("I read the time windows as hours of the day ('8-11' as 8:00 to 11:00).")


def _apply_day_column(book: PlaceBook, facts: Facts) -> None:
    """A 'Day' column: a hotel's day makes it that day's base, a stop's day fixes the stop to that day."""
    for place in book:
        if place.day is None or place.day < 1:
            continue
        if place.role == "depot" or DEPOT_WORDS.search(place.label):
            facts.per_route = {**(facts.per_route or {}), place.day: (place.label, place.label)}
        else:
            facts.assign(place.label, place.day)


def resolve_groups(book: PlaceBook, raw: list[list[str]]) -> list[list[str]]:
    """Group members as labels ('City 3' and '3' both find the place labelled '3')."""
    groups = []
    for group in raw:
        labels = [p.label for name in group if (p := book.find(name)) is not None]
        if labels:
            groups.append(labels)
    return groups


def _spec_from_instance(reading: LocationReading) -> Interpretation:
    assert reading.instance is not None
    way, template = pathway(reading.instance)
    return Interpretation(
        spec=reading.instance, pathway=way, template=template, notes=["Read the pasted instance file as it is."]
    )


def _centred_on_origin(book: PlaceBook) -> bool:
    """Positions on a plane on both sides of zero on both axes, none at (0, 0) itself: offsets from a place
    the list leaves out (the base the text names), not a map's own grid."""
    points = [(p.x, p.y) for p in book if p.x is not None and p.y is not None]
    if len(points) < 3 or any(x == 0 and y == 0 for x, y in points):
        return False
    xs, ys = [x for x, _ in points], [y for _, y in points]
    return min(xs) < 0 < max(xs) and min(ys) < 0 < max(ys)


def read_message(text: str, settled: frozenset[str] = frozenset()) -> Interpretation:
    """One self-contained request; `settled`: unread sentences already asked about (conclude.py)."""
    if is_empty(text):
        return Interpretation(question=EMPTY_QUESTION)
    text, injected = strip_injection(text)
    notes = [INJECTION_NOTE] if injected else []
    if is_empty(text):
        return Interpretation(error=INJECTION_ERROR)
    reading = read_locations(text)
    if reading.instance_error:
        return Interpretation(error=reading.instance_error)
    notes += apply_corrections(text, reading.book)
    if (clash := clash_question(reading.book)) is not None:
        return Interpretation(question=clash, notes=notes)
    if reading.instance is not None:
        return _spec_from_instance(reading)
    if reading.addresses is not None:  # an address the road map lacks or has twice: asked, not guessed
        asked, names, left_out = reading.addresses.ask(settled)
        if asked is not None:
            return Interpretation(question=asked, unread=names, notes=[*notes, *reading.notes])
        notes += left_out
    rows = [row for row in reading.unread_rows if row not in settled]
    if rows:
        quoted = " and ".join(f'"{row}"' for row in rows[:3])
        timely = all(CLOCK_RE.search(row) for row in rows)
        return Interpretation(
            question=f"I could not read the time in {quoted}. When can the visit start, for example "
            "'9:00-11:00', 'by 10:00' or 'after 14:00'? Or reply 'skip it' to plan without it."
            if timely
            else f"I could not read {quoted}. Please say what it means for the plan, or reply 'skip it' to plan "
            "without it.",
            unread=rows,
            notes=notes,
        )  # a stop's time said in words that no window took: planning without it would drop it
    if not len(reading.book):
        if injected and not looks_like_routing(text):
            return Interpretation(error=INJECTION_ERROR)
        if reading.unlocated or looks_like_routing(text):
            return Interpretation(
                question=(
                    "Which places should the route visit? Give each a name and coordinates, e.g. 'A (3, 4)', a table, "
                    "or real city names, and say where the route starts."
                ),
                notes=notes,
            )
        return Interpretation(error=GIBBERISH_ERROR)
    from_gazetteer = all(p.note and p.note.startswith("geonameid") for p in reading.book)
    if from_gazetteer and (len(reading.book) < 2 or not looks_like_routing(text)):
        return Interpretation(error=GIBBERISH_ERROR if not injected else INJECTION_ERROR)
    latlon = reading.coordinates == "latlon"
    prose = "\n".join([without_tables(text), *reading.extra_prose])  # a table's rows are data, not sentences
    facts = read_facts(prose, reading.book, latlon)
    _apply_renames(reading.book, facts)
    _apply_day_column(reading.book, facts)
    _windows_in_hours(reading.book, facts, notes)
    unlisted = unlisted_base(prose, reading.book) if facts.start is None and facts.per_route is None else None
    if unlisted is not None and facts.unknown_depot is None and _centred_on_origin(reading.book):
        reading.book.add(Place(label=unlisted, x=0.0, y=0.0, role="depot"))  # "* Café Rosa 3,5 * Mrs Grey -2,-6"
        facts.start = unlisted
        notes.append(
            f"{unlisted} is not in the list and the positions lie all around (0, 0), so I took them as measured "
            f"from {unlisted} and put {unlisted} at (0, 0). If it is elsewhere, give its position."
        )
    elif unlisted is not None and facts.unknown_depot is None:
        facts.unknown_depot = unlisted  # "from the bakery and back" with no bakery listed: never the corner shop
    elif facts.start is None and facts.per_route is None:
        fallback = depot_fallback(reading.book)
        if fallback is not None and fallback.label != facts.end:  # "finish at Hotel Belvedere" is no start
            facts.start = fallback.label
            notes.append(f"I took {fallback.label} as the depot (start and end).")
    _drop_unwanted(text, reading.book, facts, notes)
    if facts.one_per_group and not reading.groups:
        facts.one_per_group = False
    groups = resolve_groups(reading.book, reading.groups)
    if groups and not facts.one_per_group and re.search(r"\bgroups?\b", text, re.IGNORECASE):
        facts.one_per_group = True
    result = safe_conclude(
        reading.book,
        facts,
        latlon,
        groups,
        prose,
        reading.unlocated,
        reading.ambiguous,
        [*notes, *reading.notes],
        settled,
    )
    if result.spec is not None and carries_loads(result.spec) and (mixed := mixed_units_question(text)) is not None:
        return Interpretation(question=mixed, notes=result.notes)  # 1.2 m³ beside litres would load as 1.2
    return result.model_copy(update={"interpreter": NAME})


def carries_loads(spec: ProblemSpec) -> bool:
    """The plan loads vehicles: a capacity, or an amount at some stop."""
    return any(c.kind == "capacity" for c in spec.constraints) or any(loc.demand for loc in spec.locations)
