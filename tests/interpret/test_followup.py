"""Follow-ups edit the previous problem and say what changed."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.types import Interpretation
from app.problem.constraints import MaxRouteLength, Precedence

BASE = "Round trip from Depot through all of these:\nDepot (0, 0)\nA (1, 5)\nB (4, 4)\nC (6, 1)\nF (2, 2)"


@pytest.fixture(scope="module")
def first() -> Interpretation:
    result = interpret([BASE])
    assert result.spec is not None
    return result


def _follow(first: Interpretation, message: str) -> Interpretation:
    return interpret([BASE, message], previous=first.spec)


def test_more_days(first: Interpretation) -> None:
    result = _follow(first, "now make it 4 days")
    assert result.spec is not None and result.spec.routes.count == 4 and result.spec.routes.start == "Depot"
    assert result.changes and "4 route" in result.changes[0]


def test_drop_a_stop(first: Interpretation) -> None:
    result = _follow(first, "drop F")
    assert result.spec is not None and "F" not in [loc.label for loc in result.spec.locations]
    assert result.changes == ["Dropped F."]


def test_add_a_stop(first: Interpretation) -> None:
    result = _follow(first, "add G at (3, 4)")
    assert result.spec is not None and result.spec.location("G").x == 3
    assert result.changes == ["Added G."]


def test_allow_a_limit(first: Interpretation) -> None:
    result = _follow(first, "allow 30 km per day")
    assert result.spec is not None
    assert [c.limit for c in result.spec.constraints if isinstance(c, MaxRouteLength)] == [30]


def test_move_the_depot_makes_the_old_one_a_stop(first: Interpretation) -> None:
    result = _follow(first, "Actually start and end at B, not Depot. Depot becomes a normal stop.")
    assert result.spec is not None and result.spec.routes.start == "B"
    assert "Depot" in result.spec.stop_labels()


def test_add_a_rule_keeps_the_rest(first: Interpretation) -> None:
    result = _follow(first, "Also C must be visited before B.")
    assert result.spec is not None and result.spec.routes.start == "Depot"
    assert any(isinstance(c, Precedence) for c in result.spec.constraints)


def test_real_place_follow_up_looks_up_the_new_start() -> None:
    first = interpret(["Road trip from Chicago through Detroit, Milwaukee and Indianapolis, then back to Chicago."])
    assert first.spec is not None
    result = interpret(["...", "actually start from Denver"], previous=first.spec)
    assert result.spec is not None and result.spec.routes.start == "Denver"


def test_unknown_place_in_a_plane_problem_is_asked_about(first: Interpretation) -> None:
    result = _follow(first, "actually start from Denver")
    assert result.question and "Denver" in result.question


def test_conversation_without_previous_reads_turns_in_order() -> None:
    result = interpret([BASE, "Now split it into 2 days instead, each day from Depot and back."])
    assert result.spec is not None and result.spec.routes.count == 2


def test_answering_a_question_completes_the_problem() -> None:
    turns = [
        "Shortest round trip from the depot (0, 0) through A (3, 8), B (10, 2), C, and D (7, 7).",
        "C is at (5, 5).",
    ]
    result = interpret(turns)
    assert result.spec is not None and result.spec.location("C").x == 5


def test_a_new_request_in_the_same_conversation_starts_over(first: Interpretation) -> None:
    result = _follow(first, "New plan: tour from Home through P (1, 1), Q (2, 2), R (3, 3).\nHome (0, 0)")
    assert result.spec is not None and result.spec.routes.start == "Home"


def test_end_somewhere_else_keeps_the_start(first: Interpretation) -> None:
    result = _follow(first, "What if I end at C instead?")
    assert result.spec is not None and (result.spec.routes.start, result.spec.routes.end) == ("Depot", "C")


def test_a_day_added_to_per_day_bases() -> None:
    first = interpret(["Day 1 from H1 (0,0), day 2 from H2 (10,10). Visit A (1,1), B (9,9), C (5,5)."])
    assert first.spec is not None
    result = interpret(["...", "Add a third day from H1."], previous=first.spec)
    assert result.spec is not None and result.spec.routes.each is not None
    assert [e.start for e in result.spec.routes.each] == ["H1", "H2", "H1"]


def test_remove_the_limit(first: Interpretation) -> None:
    limited = _follow(first, "allow 30 per day")
    result = interpret(["...", "Remove the distance limit."], previous=limited.spec)
    assert result.spec is not None and not result.spec.constraints


def test_an_answer_to_a_follow_up_question_keeps_the_intent(first: Interpretation) -> None:
    asked = _follow(first, "actually start from Denver")
    assert asked.question
    result = interpret([BASE, "actually start from Denver", "Denver is at (9, 9)."], previous=first.spec)
    assert result.spec is not None and result.spec.routes.start == "Denver"
