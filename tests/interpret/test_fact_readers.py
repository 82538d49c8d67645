"""The fact readers' registry: each Facts field has one owner, no reader states another's field or writes
the places, and a follow-up's facts merge reader by reader."""

from __future__ import annotations

from dataclasses import fields

import pytest

from app.interpret.fact_readers import READERS, merge
from app.interpret.facts import Facts, Prose
from app.interpret.locations import read_locations
from app.interpret.reading import prepare, read_facts

TEXTS = [
    "Two vans, each carries at most 10 boxes, start and end at Depot (0, 0). A (3, 4) needs 3 boxes, B (5, 1) "
    "takes 20 minutes, C (2, 8) is open 9:00-10:00. Visit A before B. No route longer than 40 km.",
    "Monday and Tuesday from the Depot (0,0); C (1,1) on day 2; D (4,4), E (6,2). Never more than 3 stops a day. "
    "Leave at 8:00, back by 17:00, 30 km/h. Balance the days.",
    "One courier, no need to come back. Start at Hub (2, 2). P (4, 4), Q (8, 1), R (3, 9). Each stop takes 5 min.",
]


def test_every_field_has_exactly_one_owner() -> None:
    owners: dict[str, list[str]] = {}
    for reader in READERS:
        for name in reader.owns:
            owners.setdefault(name, []).append(reader.name)
    assert {f.name for f in fields(Facts)} == set(owners)
    assert all(len(names) == 1 for names in owners.values()), owners


@pytest.mark.parametrize("text", TEXTS)
def test_a_reader_states_only_its_own_fields_and_leaves_the_places_alone(text: str) -> None:
    book = read_locations(text).book
    before = [(p.label, p.demand, p.service, p.window) for p in book]
    prose = Prose(prepare(text, book), book, False, raw=text)
    stated: set[str] = set()
    for reader in READERS:
        part = reader.read(prose)
        assert set(part.stated()) <= reader.owns, reader.name
        stated |= set(part.stated())
    assert [(p.label, p.demand, p.service, p.window) for p in book] == before
    assert len(stated) >= 4  # the texts state facts of several readers: the check above has something to see


def test_read_facts_writes_what_prose_says_of_places_only_where_nothing_was_given() -> None:
    text = TEXTS[0]
    book = read_locations(text).book
    facts = read_facts(text, book, False)
    a, b, c = (book.find(label) for label in "ABC")
    assert a is not None and b is not None and c is not None
    assert (a.demand, b.service, c.window) == (3.0, 20.0, (540.0, 600.0))
    assert facts.count == 2 and facts.capacity == 10 and facts.precedence == [("A", "B", False)]


def test_a_follow_up_replaces_what_it_states_and_keeps_the_rest() -> None:
    old = Facts(count=3, start="Depot", capacity=10.0, precedence=[("A", "B", False)], assignments={"C": 2})
    new = Facts(max_count=4, capacity=12.0, precedence=[("D", "E", True)], assignments={"F": 1})
    merged = merge(old, new)
    assert (merged.count, merged.max_count, merged.start, merged.capacity) == (None, 4, "Depot", 12.0)
    assert merged.precedence == [("A", "B", False), ("D", "E", True)]
    assert merged.assignments == {"C": 2, "F": 1}
    assert old.precedence == [("A", "B", False)] and old.assignments == {"C": 2}  # the old facts are not changed
