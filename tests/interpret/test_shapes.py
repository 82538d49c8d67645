"""Shapes of writing the generated requests do not cover, each a class that was misread: bare points, named
weekdays, a correction, two positions under one name, a capacity with no demands."""

from __future__ import annotations

from app.interpret.builtin import interpret


def _spec(text: str):  # type: ignore[no-untyped-def]
    reading = interpret([text])
    assert reading.spec is not None, reading.question or reading.error
    return reading


def test_bare_points_are_all_places_and_a_start_point_is_no_start_time() -> None:
    reading = _spec("(2,2) (6,1) (3,8) (5,5), start at (0,0) and come back.")
    spec = reading.spec
    stops = sorted((loc.x, loc.y) for loc in spec.locations if loc.label not in spec.depot_labels())
    assert stops == [(2, 2), (3, 8), (5, 5), (6, 1)]
    assert all(loc.window is None for loc in spec.locations)
    depot = spec.location(spec.routes.start)
    assert (depot.x, depot.y) == (0, 0) and not spec.constraints


def test_a_window_in_other_brackets_after_a_place_is_still_its_window() -> None:
    spec = _spec("Depot (0,0). A (10, 0) [10, 30], B (5,5) [0, 50]. Speed 1 unit per minute.").spec
    assert spec.location("A").window == (10, 30) and spec.location("B").window == (0, 50)


def test_named_weekdays_are_days_in_week_order() -> None:
    spec = _spec(
        "Deliveries on Tuesday and Thursday from the Depot (0,0): A (1,1), B (2,5), C (6,2), D (5,5). "
        "A must be on Thursday."
    ).spec
    assert spec.routes.count == 2
    assert [(c.kind, c.stop, c.route) for c in spec.constraints] == [("assignment", "A", 2)]  # type: ignore[union-attr]


def test_a_correction_moves_the_place_and_says_so() -> None:
    reading = _spec("Route from Depot (0,0): A (1,2), B (3,4), C (5,6). Sorry, I mean: B is at (4,4).")
    assert (reading.spec.location("B").x, reading.spec.location("B").y) == (4, 4)
    assert any("corrected" in note for note in reading.notes)


def test_one_name_at_two_positions_without_a_correction_is_asked() -> None:
    for text in ("Depot (0,0). B (3,4), A (1,1), B (4,4).", "Depot (0,0). York (6, 0), New York (4, 13), A (1, 1)."):
        reading = interpret([text])
        if reading.spec is not None:  # read right: two different names
            labels = {loc.label for loc in reading.spec.locations}
            assert {"York", "New York"} <= labels
        else:
            assert reading.question is not None and "two places called" in reading.question


def test_a_capacity_without_any_demand_is_asked_not_planned() -> None:
    reading = interpret(["From the Depot (0,0) visit A (1,1), B (2,2), C (3,3). Each van carries at most 10 boxes."])
    assert reading.spec is None and reading.question is not None and "demand" in reading.question
