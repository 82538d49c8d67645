"""Questions for facts that are missing or stated two ways: a place without coordinates, a name that could
be two places, no depot, two different route counts or capacities, windows without a speed.

Each question is specific, so the user's reply (a new message in the same conversation) can be read on its
own and merged with what was already understood.
"""

from __future__ import annotations

import re
import string

from app.interpret.clauses import sentence_around
from app.interpret.facts import Facts
from app.interpret.fleet_spec import fleet_wanted
from app.interpret.gazetteer import City, index
from app.interpret.locations import without_examples
from app.interpret.numbers import digitize
from app.interpret.places import PlaceBook
from app.interpret.stopcaps import PER_ROUTE

_LETTER_RANGE = re.compile(r"(?<![\w-])([A-Z])\s*(?:-|–|—|to|through|thru|\.\.\.?|…)\s*([A-Z])(?![\w-])")
_LOWER_RANGE = re.compile(r"(?<![\w-])([a-z])\s*(?:\.\.\.?|…|–)\s*([a-z])(?![\w-])")
_NUMBERED_RANGE = re.compile(
    r"(?<![\w-])([A-Za-z]+ ?)(\d+)\s*(?:-|–|—|to|through|thru|\.\.\.?|…)\s*(?:\1)?(\d+)(?![\w.])(?!\s*,\s*\d)"
)
_STOP_COUNT = re.compile(
    r"(?<![\w.,:/-])(?P<n>\d+)[ \t]+(?:of[ \t]+(?:my|our|the)[ \t]+)?(?:(?!consecutive|adjacent|successive|"
    r"neighbou?ring|nearby|closest|nearest|other|different|given|such|separate|more|extra|additional)[a-z]+[ \t]+)?"
    r"(?P<noun>customers|clients|stops|cities|"
    r"towns|villages|sites|places|locations|shops|jobs|calls|retailers|deliveries|points|nodes|sights|inspections|"
    r"addresses|houses|homes|buildings|stores|restaurants|schools|farms|clinics|branches|spots|targets|waypoints|"
    r"destinations|attractions|patients|offices|parcels\s+drops|drops)\b",
    re.IGNORECASE,
)


_LOAD_CUE = re.compile(
    r"\b(?:payload|capacit\w*|carr(?:y|ies|ying)|holds?|load\w*|fits?|cargo|max(?:imum)?|limit\w*)\b[^.\n]{0,40}\d|"
    r"\b(?:payload|capacit\w*|cargo)\b[^.]{0,60}?\d|"  # "vehicle,capacity\nVan A,12": a table's header
    r"(?im:^[ \t]*(?:vehicles?|vans?|trucks?|lorr(?:y|ies)|fleet|drivers?)[ \t]*[,;\t|])|"  # a fleet table
    r"\d[^.\n]{0,25}\b(?:per|each|a|every)[ _](?:truck|van|vehicle|trip|run|tour|lorry|car|bike)s?\b|"
    r"\b\w+[ _]per[ _](?:truck|van|vehicle|trip|run|lorry|car)\b|"
    r"\d[\d,. \t]*[ \t]*[A-Za-z]{0,12}[ \t]+(?:each|apiece)\b|\bcan(?:'?t|not)\s+be\s+split\b|"
    r"\bsplit\s+(?:over|between|across)\b",
    re.IGNORECASE,
)  # a sentence that speaks of what a vehicle takes: "10,000 L each", "a farm's milk can't be split"
_NO_LOAD_LIMIT = re.compile(
    r"\bcarr(?:y|ies)\s+(?:everything|it\s+all|all\s+of\s+(?:it|them))|\bno\s+(?:capacity|load|weight)\s+"
    r"(?:limit|restriction|issue|problem)|\bunlimited\s+capacity|\bcapacity\s+(?:is\s+)?(?:not\s+an?\s+(?:issue|"
    r"problem)|unlimited|no\s+problem|doesn'?t\s+matter)|\b(?:fits|room\s+for)\s+everything",
    re.IGNORECASE,
)


def _join(names: list[str]) -> str:
    if len(names) <= 1:
        return "".join(names)
    return ", ".join(names[:-1]) + " and " + names[-1]


def range_gaps(text: str, book: PlaceBook) -> list[str]:
    """Names a range such as 'A-G' or 'P1..P7' promises but the places do not include."""
    missing: list[str] = []
    for match in _LETTER_RANGE.finditer(text):
        a, b = match.group(1), match.group(2)
        if re.search(r"\bfrom\s*$", text[max(0, match.start() - 6) : match.start()], re.IGNORECASE):
            continue
        if a < b and ord(b) - ord(a) <= 25:
            missing += [c for c in string.ascii_uppercase[ord(a) - 65 : ord(b) - 64] if book.find(c) is None]
    for match in _LOWER_RANGE.finditer(text):
        a, b = match.group(1), match.group(2)
        if a < b:
            missing += [c for c in string.ascii_lowercase[ord(a) - 97 : ord(b) - 96] if book.find(c) is None]
    for match in _NUMBERED_RANGE.finditer(text):
        prefix, lo, hi = match.group(1), int(match.group(2)), int(match.group(3))
        if prefix.strip().lower() in ("day", "days", "vehicle", "route", "robot", "van", "truck", "at", "between"):
            continue
        if lo < hi <= lo + 200 and (book.find(f"{prefix}{lo}") or book.find(f"{prefix}{hi}")):
            missing += [f"{prefix}{i}" for i in range(lo, hi + 1) if book.find(f"{prefix}{i}") is None]
    return list(dict.fromkeys(missing))


_BOUND_AFTER = re.compile(
    r"\s*(?:at\s+(?:the\s+)?most|or\s+(?:fewer|less)|max(?:imum)?|tops|a\s+piece)\b", re.IGNORECASE
)


_CAP_IN_SENTENCE = re.compile(
    r"\b(?:limit\w*|at\s+most|no\s+more\s+than|not\s+more\s+than|max(?:imum)?|up\s+to|cap(?:ped)?|"
    r"or\s+(?:fewer|less)|never\s+more)\b",
    re.IGNORECASE,
)


def stop_count_mismatch(text: str, book: PlaceBook, depots: int) -> tuple[int, int] | None:
    """(stated, found) when the text says 'all 12 customers' but a different number of stops is listed."""
    found = len(book) - depots
    text = digitize(without_examples(text))
    for match in _STOP_COUNT.finditer(text):
        stated = int(match.group("n"))
        before = text[max(0, match.start() - 25) : match.start()].lower()
        if re.search(
            r"exactly|only|any|at least|at most|up to|more than|less than|fewer than|\b(?:of|per|each|than|"
            r"every|first|next|last|other|remaining|between|any|among|within)\s+(?:the\s+|my\s+|our\s+|any\s+)?$",
            before,
        ):
            continue
        if PER_ROUTE.match(text, match.end()) or _BOUND_AFTER.match(text, match.end()):
            continue  # "2 stops per day", "3 stops at most" cap each route, they do not count the stops
        if _CAP_IN_SENTENCE.search(sentence_around(text, match.start(), match.end())):
            continue  # "Limit each route to 3 stops": a cap, said anywhere in its sentence
        total_noun = match.group("noun").lower() in ("cities", "nodes", "locations", "points", "places")
        if stated >= 2 and stated != found and not (total_noun and stated == len(book)):
            return stated, found
    return None


def ambiguous_place(name: str, options: list[City]) -> str:
    idx = index()
    shown = [c.describe(idx.country_names, idx.state_names) for c in options[:3]]
    return f"Which {name} do you mean: {' or '.join(shown)}? You can add the state or country, e.g. '{name}, ...'."


def ask(
    facts: Facts,
    book: PlaceBook,
    text: str,
    unlocated: list[str],
    ambiguous: dict[str, list[City]],
    depots: int,
    missing: str | None,
) -> str | None:
    """The one question to ask first, or None when nothing is missing."""
    if ambiguous:
        name, options = next(iter(ambiguous.items()))
        return ambiguous_place(name, options)
    gaps = list(dict.fromkeys([*unlocated, *range_gaps(text, book)]))
    if gaps:
        return (
            f"I don't have coordinates for {_join(gaps)}. Where {'is' if len(gaps) == 1 else 'are'} "
            f"{'it' if len(gaps) == 1 else 'they'}? Give x, y (or latitude, longitude) for each, e.g. "
            f"'{gaps[0]} (3, 4)'."
        )
    fleet = fleet_wanted(facts)  # the vehicles' own counts and capacities explain the numbers said
    if facts.count_conflict and not fleet:
        a, b = facts.count_conflict
        return f"You mention both {a} and {b} routes/days. How many should there be?"
    if facts.free_count and facts.count is not None and facts.count > 1 and not fleet:
        return (
            f"You say to use as many routes as needed, but also mention {facts.count}. Should there be exactly "
            f"{facts.count}, or as many as needed?"
        )  # "as many vans as required ... we have 3 drivers on holiday": which is it
    if facts.assignment_conflict:
        stop, first, second = facts.assignment_conflict
        return f"You put {stop} on day {first} and also on day {second}. Which day is right?"
    if facts.shift_conflict:
        who, shifts = facts.shift_conflict
        who = "every vehicle" if who == "*" else who
        return f"The shift of {who} is given as both {shifts}. Which is right?"
    if facts.capacity_conflict and not fleet:
        low, high = facts.capacity_conflict
        return f"The capacity is given as both {low:g} and {high:g}. Which is right?"
    shipped = {label for pair in facts.shipments for label in pair} if fleet_wanted(facts) else set()
    stops = [p for p in book if p.label not in {facts.start, facts.end, *shipped} and p.role != "depot"]
    capacity = facts.capacity
    if fleet and capacity is None:
        capacity = next((v.capacity for v in facts.vehicles if v.capacity is not None), None)
    if capacity is not None and stops and not any(p.demand for p in stops):
        return (
            f"{'A vehicle' if fleet else 'Each vehicle'} carries {capacity:g}, but I did not find how much any stop "
            f"needs. How much is each stop's demand? For example '{stops[0].label} needs 3'."
        )  # a capacity without demands constrains nothing: planning it would ignore what the user said
    without = [p.label for p in stops if not p.demand]
    if capacity is not None and without and len(without) < len(stops):
        return (
            f"I read how much some stops need, but not {_join(without[:6])}"
            f"{' and others' if len(without) > 6 else ''}. "
            f"How much does each of them need (for example '{without[0]} needs 3'), or nothing?"
        )  # planning the rest as needing nothing would overload the vans the user described
    loads_said = _LOAD_CUE.search(text) and not _NO_LOAD_LIMIT.search(text)
    if capacity is None and any(p.demand for p in stops) and loads_said:
        return (
            "I read how much each stop needs, but not how much a vehicle carries. What is a vehicle's capacity "
            "(for example 'each van carries 20'), or is there no limit?"
        )  # amounts and a sentence about loads that no reader took: planning would drop the capacity
    mismatch = stop_count_mismatch(text, book, depots)
    if mismatch:
        stated, found = mismatch
        return f"You mention {stated} stops, but I found {found} with coordinates. Which ones are missing or extra?"
    if facts.ambiguous_depot:
        return f"Which place do the routes start from: {' or '.join(facts.ambiguous_depot)}?"
    if facts.unknown_depot:
        return f"Where is {facts.unknown_depot}? I need its coordinates to start the routes there."
    if missing:
        return f"Where should the routes start? Tell me {missing} (for example 'start and end at Depot')."
    return None


def ask_speed(book: PlaceBook, facts: Facts) -> str | None:
    """Time windows need a travel speed; ask rather than assume one."""
    timed = any(p.window is not None for p in book) or facts.end_by is not None
    if timed and facts.speed is None:
        return (
            "How fast do the vehicles travel (for example '30 units per hour' or '1 unit per minute')? I need it "
            "to check the time windows."
        )
    return None


def _shown(position: tuple[float | None, ...]) -> str:
    return "(" + ", ".join("?" if v is None else f"{v:g}" for v in position) + ")"


def clash_question(book: PlaceBook) -> str | None:
    """Two positions under one name: the text either names two places alike or I misread a name."""
    if not book.clashes:
        return None
    label, first, second = book.clashes[0]
    return (
        f"I read two places called {label}, at {_shown(first)} and at {_shown(second)}. Are they one place, or "
        "should they have different names? Please give each place its own name."
    )


_CORRECTION = re.compile(
    r"\b(?:sorry|correction|i\s+meant?|i\s+mean|actually|rather|make\s+that|typo|wrong|should\s+(?:be|read))\b",
    re.IGNORECASE,
)


def apply_corrections(text: str, book: PlaceBook) -> list[str]:
    """A place given again after a correction ("sorry, I mean: B is at (4, 4)") is where the correction puts
    it; the clash is settled, and a note says so. Notes for the corrections applied."""
    notes = []
    for label, _first, second in list(book.clashes):
        first_at, last_at = text.lower().find(label.lower()), text.lower().rfind(label.lower())
        cue = _CORRECTION.search(text, first_at + 1) if first_at >= 0 else None
        place = book.find(label)
        if cue is None or cue.start() > last_at or place is None:
            continue
        if place.x is not None:
            place.x, place.y = second
        else:
            place.lat, place.lon = second
        if _first[0] is not None and _first[1] is not None:
            book.set_aside.append((_first[0], _first[1]))
        book.clashes.remove((label, _first, second))
        notes.append(f"I took {label} at {_shown(second)}, as you corrected.")
    return notes
