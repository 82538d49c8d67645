"""Follow-ups: "now make it 4 days", "actually start from Denver", "drop F", "add G at (3, 4)", "allow 300 km
per day". The previous spec is read back as Facts; what the new message states replaces the old value,
everything else stays, and the reply lists what changed.
"""

from __future__ import annotations

import re

from app.interpret.amount_units import mixed_units_question
from app.interpret.conclude import safe_conclude
from app.interpret.fact_readers import merge
from app.interpret.fresh import carries_loads, read_message, resolve_groups
from app.interpret.gazetteer import resolve
from app.interpret.locations import KnownFrame, read_locations
from app.interpret.places import Place
from app.interpret.questions import clash_question
from app.interpret.reading import read_facts, read_removals
from app.interpret.refusals import EMPTY_QUESTION, INJECTION_NOTE, is_empty, strip_injection
from app.interpret.relative import frame_metres
from app.interpret.specfacts import NOTHING_CHANGED, book_from_spec, describe_changes, facts_from_spec, is_latlon
from app.interpret.types import Interpretation
from app.problem.spec import ProblemSpec


def _is_new_problem(previous: ProblemSpec, located: list[Place]) -> bool:
    """A message listing several places the previous problem never had is a new request, not an edit."""
    known = {loc.label.casefold() for loc in previous.locations}
    fresh = [p for p in located if p.label.casefold() not in known]
    return len(located) >= 3 and len(fresh) * 2 > len(located)


def follow_up(
    previous: ProblemSpec,
    text: str,
    settled: frozenset[str] = frozenset(),
    expect_change: bool = True,
    history: str = "",
) -> Interpretation:
    """The previous problem with the message's changes applied; `settled` as for read_message. With
    `expect_change`, a message that changes nothing (and is no 'same again') is asked about. `history`: the
    earlier messages, whose stated unit lets "2 km north of the bakery" place a new stop."""
    if is_empty(text):
        return Interpretation(question=EMPTY_QUESTION)
    text, injected = strip_injection(text)
    notes = [INJECTION_NOTE] if injected else []
    points = {loc.label: (loc.x, loc.y) for loc in previous.locations if loc.x is not None and loc.y is not None}
    reading = read_locations(text, KnownFrame(points, frame_metres(history)) if not is_latlon(previous) else None)
    if (clash := clash_question(reading.book)) is not None:
        return Interpretation(question=clash, notes=notes)
    located = [p for p in reading.book if p.located]
    if _is_new_problem(previous, located):
        return read_message(text, settled)
    latlon = is_latlon(previous)
    book = book_from_spec(previous)
    for place in reading.book:
        same_kind = place.lat is not None if latlon else place.x is not None
        if same_kind or (book.find(place.label) is not None and not place.located):
            book.add(place)
    old, old_groups = facts_from_spec(previous)
    new = read_facts(text, book, latlon, changes_places=True)
    removed = read_removals(text, book)
    if new.unknown_depot and latlon:
        resolution = resolve([(new.unknown_depot, None)])
        city = resolution.chosen.get(new.unknown_depot)
        if city is not None and new.unknown_depot not in resolution.ambiguous:
            book.add(Place(label=new.unknown_depot, lat=city.lat, lon=city.lon))
            new.start, new.unknown_depot = new.unknown_depot, None
            notes += resolution.notes
    facts = merge(old, new)
    depots = {facts.start, facts.end} | {v for pair in (facts.per_route or {}).values() for v in pair}
    for label in removed:
        if label not in depots:
            book.remove(label)
    labels = {p.label for p in book}
    facts.precedence = [r for r in facts.precedence if r[0] in labels and r[1] in labels]
    facts.assignments = {k: v for k, v in facts.assignments.items() if k in labels}
    groups = resolve_groups(book, old_groups)
    unlocated = [n for n in reading.unlocated if book.find(n) is None]
    unplaced = [p.label for p in book if not p.located]
    result = safe_conclude(
        book, facts, latlon, groups, text, [*unlocated, *unplaced], reading.ambiguous, [*notes, *reading.notes], settled
    )
    if result.spec is not None and carries_loads(result.spec):
        if (mixed := mixed_units_question(history + "\n" + text)) is not None:
            return Interpretation(question=mixed, notes=notes)  # "0.5 t more for B" beside "van carries 800 kg"
    if result.spec is not None:
        changes = describe_changes(previous, result.spec)
        unchanged = changes == [NOTHING_CHANGED] and expect_change and text.strip() not in settled
        if unchanged and not _ASKS_NO_CHANGE.search(text):
            return Interpretation(question=_unchanged_question(text), unread=[text.strip()], notes=notes)
        result = result.model_copy(update={"changes": changes})
    return result


_ASKS_NO_CHANGE = re.compile(
    r"^\W*(?:(?:ok(?:ay)?|thanks?(?:\s+you)?|thx|cheers|great|perfect|nice|good|cool|fine|yes|yep|sure|"
    r"(?:solve|run|plan|do)\s+(?:it|that|this)\s+again|again|same(?:\s+again)?|keep\s+(?:it|everything)(?:\s+as\s+"
    r"(?:it\s+is|before))?|no\s+changes?|as\s+(?:it\s+is|before)|re-?run|retry|one\s+more\s+time)\W*)+$",
    re.IGNORECASE,
)  # a follow-up that asks for nothing new: solving the same problem again is the right answer


def _unchanged_question(text: str) -> str:
    """A follow-up that said something but changed nothing the readers know: planning the old problem again
    would answer a request the user just changed, so ask, quoting what they wrote."""
    quoted = " ".join(text.split())
    quoted = quoted if len(quoted) <= 240 else quoted[:237] + "..."
    return (
        f'I could not tell what to change from "{quoted}": the plan would be the same as before. Please say the '
        "change another way, for example 'drop C', 'make it 3 days' or 'no need to come back', or reply "
        "'same again' to plan it unchanged."
    )
