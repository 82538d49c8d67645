"""A constraint the built-in readers cannot read is reported in a note quoting it, never silently dropped;
sentences that say nothing constraining, or whose constraint was read, add no such note."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.types import Interpretation
from app.interpret.unread import NOT_READ

BASE = "Three days from the Hotel at (0, 0). Visit A (30, 40), B (60, 0), C (-20, 50), E (-40, -10), F (20, -30). "


def _unread(result: Interpretation) -> list[str]:
    return [note for note in result.notes if note.startswith(NOT_READ)]


@pytest.mark.parametrize(
    "sentence",
    [
        "250 km is the most I can drive in a day.",
        "Daily driving must not go above 250 km.",
        "Keep each day's distance to 250 or less.",
        "Never more than 3 coffee breaks a day.",
        "Each driver works at most 8 hours.",
        "B must be done first.",
        "A and B can't be on the same day.",
        "Please avoid the motorway.",
    ],
)
def test_an_unreadable_constraint_is_quoted_in_a_note(sentence: str) -> None:
    result = interpret([BASE + sentence])
    assert result.spec is not None
    notes = _unread(result)
    assert len(notes) == 1 and sentence in notes[0]


def test_the_unread_part_of_a_sentence_is_named() -> None:
    """The capacity is read from the sentence, the limit is not: the note names the part that was not."""
    result = interpret([BASE + "Each van carries at most 10 boxes, and keep each day to 250 or less."])
    assert result.spec is not None and [c.kind for c in result.spec.constraints] == ["capacity"]
    (note,) = _unread(result)
    assert '"keep each day to 250 or less." in "Each van carries' in note


def test_a_follow_up_reports_what_it_could_not_read() -> None:
    result = interpret([BASE, "Now 4 days, and keep each day to 250 or less."])
    assert result.spec is not None and result.spec.routes.count == 4
    assert len(_unread(result)) == 1


@pytest.mark.parametrize(
    "sentence",
    [
        "No day over 250 km.",
        "I don't want to drive more than 250 km on any day.",
        "Visit C before A.",
        "Over the 3 days, visit each place once, at least one per day.",
        "Don't visit B.",
        "There are 5 places (listed above).",
        "After lunch we are free, so any order works.",
        "Minimise the total distance.",
        "Never more than 3 stops a day.",
    ],
)
def test_read_or_harmless_sentences_add_no_note(sentence: str) -> None:
    result = interpret([BASE + sentence])
    assert _unread(result) == []


def test_at_most_three_notes() -> None:
    many = " ".join(f"Never more than {n} coffee breaks a day." for n in range(2, 8))
    assert len(_unread(interpret([BASE + many]))) == 3
