"""A place's window said in a sentence of its own ("the bank only lets me in between 9 and 9:45", "the post
office closes at 10am"), and a stop ruled out of a day ("can't be on Monday"): on the one day left, or a
question when several days, or none, are left."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret

ERRANDS = (
    "I leave the office at 8:30am and drive at 30 km/h (coordinates are in km). Each stop takes 15 minutes. "
    "{rule} The printer can be any time. Shortest total distance?\n\n"
    "office 10,10\nbank 14,20\npharmacy 3,16\nprinter 6,4\n"
)


@pytest.mark.parametrize(
    ("rule", "windows"),
    [
        (
            "The bank only lets me in between 9 and 9:45, the pharmacy pickup is between 10:30 and 11:15am.",
            {"bank": (540, 585), "pharmacy": (630, 675)},
        ),
        (
            "The bank closes at 10am and the pharmacy is open from 1pm to 3pm.",
            {"bank": (0, 600), "pharmacy": (780, 900)},
        ),
        (
            "The bank counter shuts at 11:30. The pharmacy can take me between 9:15 and 10:00.",
            {"bank": (0, 690), "pharmacy": (555, 600)},
        ),
    ],
)
def test_a_window_said_in_a_sentence_about_the_place(rule: str, windows: dict[str, tuple[int, int]]) -> None:
    result = interpret([ERRANDS.format(rule=rule)])
    assert result.spec is not None, result.question
    found = {loc.label: tuple(loc.window) for loc in result.spec.locations if loc.window}
    assert found == windows


DAYS = (
    "{plan}, out of the Depot and back each day, every day with at least one visit. {rule} Each place once.\n\n"
    "Depot (50, 50), Town Hall (60, 80), Library (55, 85), School (20, 60), Clinic (80, 55), Pool (15, 35)"
)


@pytest.mark.parametrize(
    ("rule", "days"),
    [
        ("The Town Hall meeting can't be on Monday.", {"Town Hall": 2}),
        ("Town Hall must not be on day 2, and the Library is only possible on Monday.", {"Town Hall": 1, "Library": 1}),
        ("The Clinic won't happen on Tuesday.", {"Clinic": 1}),
    ],
)
def test_a_stop_ruled_out_of_one_of_two_days_is_on_the_other(rule: str, days: dict[str, int]) -> None:
    result = interpret([DAYS.format(plan="Two days, Monday and Tuesday", rule=rule)])
    assert result.spec is not None, result.question
    assigned = {c.stop: c.route for c in result.spec.constraints if c.kind == "assignment"}
    assert assigned == days


def test_a_stop_ruled_out_of_one_of_three_days_is_asked_about() -> None:
    result = interpret([DAYS.format(plan="Three days, Monday to Wednesday", rule="The Clinic can't be on Monday.")])
    assert result.spec is None
    assert result.question is not None and "Clinic" in result.question and "day 2 or day 3" in result.question


def test_a_stop_put_on_a_day_it_is_ruled_out_of_is_asked_about() -> None:
    rule = "The Clinic is only possible on Monday. The Clinic can't be on Monday."
    result = interpret([DAYS.format(plan="Two days, Monday and Tuesday", rule=rule)])
    assert result.spec is None
    assert result.question is not None and "Clinic" in result.question
