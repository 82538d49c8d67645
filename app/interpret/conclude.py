"""The last steps every reading shares: ask what is missing, say which constraint-like sentences were not
understood, build the spec, look for a provable conflict, and decide the pathway. Fresh requests and
follow-ups both end here, so they behave alike.
"""

from __future__ import annotations

from pydantic import ValidationError

from app.interpret.accounting import unexplained_quantities, unplaced_pairs
from app.interpret.assemble import assemble
from app.interpret.facts import Facts
from app.interpret.gazetteer import City
from app.interpret.matching import pathway
from app.interpret.places import PlaceBook
from app.interpret.questions import ask, ask_speed
from app.interpret.types import Interpretation
from app.interpret.unread import NOT_READ, ask_about, unread_sentences
from app.verify import find_conflict


def conclude(
    book: PlaceBook,
    facts: Facts,
    latlon: bool,
    groups: list[list[str]],
    text: str,
    unlocated: list[str],
    ambiguous: dict[str, list[City]],
    notes: list[str],
    settled: frozenset[str] = frozenset(),
) -> Interpretation:
    """An Interpretation with a spec, a question or an error. A sentence that states a constraint nobody read
    stops the reading with a question quoting it, unless it was asked about already (`settled`: the user was
    told and answered); then a note says the plan leaves it out."""
    depots = (
        len({facts.start, facts.end} - {None})
        if facts.per_route is None
        else len({v for pair in facts.per_route.values() for v in pair if v is not None})
    )
    unread = unread_sentences(text, book, latlon)
    notes = [*notes, *(u.note() for u in unread if u.sentence in settled)]
    asking = [u for u in unread if u.sentence not in settled]
    missing = None if facts.start or facts.per_route else "where the routes start"
    question = ask(facts, book, text, unlocated, ambiguous, depots, missing) or ask_speed(book, facts)
    if question:
        return Interpretation(question=question, notes=notes)
    if asking:
        return Interpretation(question=ask_about(asking), notes=notes, unread=[u.sentence for u in asking])
    assembly = assemble(book, facts, latlon, groups)
    notes = [*notes, *assembly.notes]
    if assembly.missing:
        return Interpretation(question=f"Please tell me {assembly.missing}.", notes=notes)
    spec = assembly.spec
    assert spec is not None
    if not spec.stop_labels():  # only depots were read: whatever the text lists, it was not understood
        where = ", ".join(spec.depot_labels())
        return Interpretation(
            question=f"I found where the routes start ({where}) but no place to visit. Which places should they "
            "visit? Give each a name and coordinates, e.g. 'A (3, 4)', one per line or in a table.",
            notes=notes,
        )
    asked_about = {u.sentence for u in unread}
    pairs = [(q, s) for q, s in unplaced_pairs(text, spec, book.set_aside) if s not in settled]
    if pairs:
        quoted = " and ".join(f'"{q}" in "{s}"' for q, s in pairs[:3])
        return Interpretation(
            question=f"I could not tell which place is at {quoted}. Please name it, for example 'Mill "
            f"({pairs[0][0].strip('()[] ')})', or reply 'skip it' to plan without it.",
            notes=notes,
            unread=[s for _, s in pairs],
        )  # a pair that is no place's: its place was lost, and planning would leave it out
    converted = (
        {"time": {facts.max_duration}, "length": {facts.speed, facts.speed * 60}}
        if facts.max_duration is not None and facts.speed is not None
        else {}
    )  # the limit said in minutes and the speed that made it a distance
    unexplained = unexplained_quantities(text, spec, facts.speed is not None, converted)
    quantities = [(q, s) for q, s in unexplained if s not in asked_about]
    unused = [(q, s) for q, s in quantities if s not in settled]
    if unused:
        by_sentence: dict[str, list[str]] = {}
        for q, s in unused:
            by_sentence.setdefault(s, []).append(f'"{q}"')
        quoted = " and ".join(f'{_and(qs)} in "{s}"' for s, qs in list(by_sentence.items())[:3])
        return Interpretation(
            question=f"I did not use {quoted}: none of what I read says it. What should it change in the plan? "
            "Please say it another way, for example 'each stop takes 15 minutes', or reply 'skip it' to plan "
            "without it.",
            notes=notes,
            unread=[s for _, s in unused],
        )  # a quantity no reader took: planning without it would answer another problem
    notes += [
        f'{NOT_READ} "{q}" in "{s}"; after I asked, the plan leaves it out.' for q, s in quantities if s in settled
    ]
    way, template = pathway(spec)
    conflict = find_conflict(spec)
    if conflict:
        return Interpretation(
            spec=spec, error=f"This cannot be done: {conflict}", notes=notes, pathway=way, template=template
        )
    return Interpretation(spec=spec, pathway=way, template=template, notes=notes)


def _and(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def safe_conclude(*args: object, **kwargs: object) -> Interpretation:
    """conclude(), with a spec the model rejects turned into a question instead of a crash."""
    try:
        return conclude(*args, **kwargs)  # type: ignore[arg-type]
    except ValidationError as exc:
        first = exc.errors()[0].get("msg", str(exc)) if exc.errors() else str(exc)
        return Interpretation(
            question=f"I could not put the request together ({first}). Could you restate where "
            "the routes start and which places they visit?"
        )
