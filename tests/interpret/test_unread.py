"""A constraint the built-in readers cannot read stops the reading with a question quoting it, never a plan
that leaves it out; once asked, the reply is read with it and a note records it. Sentences that say nothing
constraining, or whose constraint was read, add neither."""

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
        "Never more than 3 coffee breaks a day.",
        "Each driver works at most 8 hours.",
        "B must be done first.",
        "A and B can't be on the same day.",
        "Please avoid the motorway.",
    ],
)
def test_an_unreadable_constraint_is_asked_about_quoting_it(sentence: str) -> None:
    result = interpret([BASE + sentence])
    assert result.spec is None and result.question is not None and sentence in result.question
    assert result.unread == [sentence]
    skipped = interpret([BASE + sentence, "skip it"])
    assert skipped.spec is not None
    notes = _unread(skipped)
    assert len(notes) == 1 and sentence in notes[0]


def test_the_unread_part_of_a_sentence_is_named() -> None:
    """The order rule is read from the sentence, the limit is not: the question names the part that was not."""
    result = interpret([BASE + "Visit C before A, and never more than 3 coffee breaks a day."])
    assert result.question is not None
    assert '"never more than 3 coffee breaks a day." in "Visit C before A' in result.question


def test_a_rephrased_answer_is_read_and_the_plan_keeps_it() -> None:
    asked = interpret([BASE + "Never more than 3 coffee breaks a day."])
    assert asked.question is not None
    answered = interpret([BASE + "Never more than 3 coffee breaks a day.", "Fine, then no day longer than 250."])
    assert answered.spec is not None and len(_unread(answered)) == 1
    assert [(c.kind, c.limit) for c in answered.spec.constraints] == [("max_route_length", 250.0)]  # type: ignore[union-attr]


def test_a_follow_up_asks_what_it_could_not_read() -> None:
    result = interpret([BASE, "Now 4 days, and never more than 3 coffee breaks a day."])
    assert result.spec is None and result.question is not None and "coffee breaks" in result.question
    skipped = interpret([BASE, "Now 4 days, and never more than 3 coffee breaks a day.", "skip it"])
    assert skipped.spec is not None and skipped.spec.routes.count == 4
    assert len(_unread(skipped)) == 1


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
        "250 km is the most I can drive in a day.",  # these three read since the length reader takes any order
        "Daily driving must not go above 250 km.",
        "Keep each day's distance to 250 or less.",
    ],
)
def test_read_or_harmless_sentences_add_no_note(sentence: str) -> None:
    result = interpret([BASE + sentence])
    assert _unread(result) == []


def test_at_most_three_are_quoted_in_one_question() -> None:
    many = " ".join(f"Never more than {n} coffee breaks a day." for n in range(2, 8))
    asked = interpret([BASE + many])
    assert asked.question is not None and len(asked.unread) == 3
    assert all(f"{n} coffee breaks" in asked.question for n in (2, 3, 4))
    skipped = interpret([BASE + many, "skip it"])
    assert skipped.spec is not None and len(_unread(skipped)) == 3
