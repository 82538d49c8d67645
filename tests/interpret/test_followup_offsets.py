"""A follow-up that adds a stop by where it is from a known place ("also add the Co-op, 4 crates, 2 km north
of the bakery"), in the unit the earlier messages gave; and a base the text names but does not list ("from
the bakery and back"), which is asked about, or put at (0, 0) only when the positions lie all around it."""

from __future__ import annotations

import random

import pytest

from app.interpret.builtin import interpret
from tests.interpret.reading import labels_of, spec_of

_SHOPS = ["Hilltop Cafe", "Sunrise B&B", "Mo's corner shop", "Riverside school", "Daisy's deli", "Kiosk 7"]
_DIRECTIONS = {"north": (0, 1), "south": (0, -1), "east": (1, 0), "west": (-1, 0)}


def _first_turn(rng: random.Random, unit_phrase: str, scale: float) -> tuple[str, dict[str, tuple[float, float]]]:
    names = rng.sample(_SHOPS, 4)
    points = {n: (rng.randint(-8, 8) / 2, rng.randint(-8, 8) / 2) for n in names}
    rows = "\n".join(f"{n}: {rng.randint(1, 4)} crates @ ({x}, {y})" for n, (x, y) in points.items())
    text = (
        "One van, holds 10 crates, as many runs as needed, from the Depot and back to the Depot.\n"
        f"Depot (0, 0)\nPositions {unit_phrase}:\n{rows}"
    )
    return text, {n: (x * scale, y * scale) for n, (x, y) in points.items()}


@pytest.mark.parametrize("seed", range(5))
def test_a_new_stop_measured_from_a_known_one_in_the_problems_unit(seed: int) -> None:
    rng = random.Random(seed)
    unit_phrase, per_unit_m = rng.choice([("in km", 1000.0), ("in metres", 1.0), ("in miles", 1609.344)])
    first, points = _first_turn(rng, unit_phrase, 1.0)
    anchor = rng.choice([*points, "Depot"])
    direction = rng.choice(list(_DIRECTIONS))
    distance_m = rng.choice([500, 1500, 2000])
    said = f"{distance_m / 1000:g} km" if distance_m >= 1000 else f"{distance_m} m"
    follow = f"oh and also add the Co-op, 2 crates, {said} {direction} of {anchor}"
    spec = spec_of([first, follow])
    by_label = {loc.label: loc for loc in spec.locations}
    ax, ay = (0.0, 0.0) if anchor == "Depot" else points[anchor]
    ex, ey = _DIRECTIONS[direction]
    step = distance_m / per_unit_m
    assert "Co-op" in by_label
    assert (by_label["Co-op"].x, by_label["Co-op"].y) == pytest.approx((ax + ex * step, ay + ey * step))
    assert by_label["Co-op"].demand == 2


def test_an_offset_with_a_unit_in_a_problem_of_unsaid_units_is_asked() -> None:
    first = "Start and end at Depot (0, 0). Visit A (3, 4), B (6, 1) and C (2, 7)."
    result = interpret([first, "also add D, 2 km north of A"])
    assert result.spec is None and result.question is not None and "D" in result.question


def test_an_offset_without_a_unit_is_in_the_problems_units() -> None:
    first = "Start and end at Depot (0, 0). Visit A (3, 4), B (6, 1) and C (2, 7)."
    spec = spec_of([first, "also add D, 2 north of A"])
    d = next(loc for loc in spec.locations if loc.label == "D")
    assert (d.x, d.y) == (3, 6)


def test_a_new_stop_in_a_frame_placed_by_offsets() -> None:
    first = (
        "I start at my flat and come back to it. Biscuit is 400m due east of my flat. Luna lives 300 m north "
        "of Biscuit. Otis is 500m south of my flat."
    )
    spec = spec_of([first, "add Rex too, he's 200 m west of Otis"])
    rex = next(loc for loc in spec.locations if loc.label == "Rex")
    assert (rex.x, rex.y) == (-200, -500)


@pytest.mark.parametrize("base", ["bakery", "yard", "studio"])
def test_an_unlisted_base_is_asked_about_not_taken_from_a_shop(base: str) -> None:
    text = (
        f"Round from the {base}, back to the {base} at the end. Shortest loop please.\n"
        "* Mo's corner shop 3,5\n* Hotel Baltic 8,2\n* school canteen 4,6\n* deli on Marsh St 6,4"
    )
    result = interpret([text])
    assert result.spec is None and result.question is not None and base in result.question


@pytest.mark.parametrize("base", ["bakery", "yard", "studio"])
def test_an_unlisted_base_with_positions_all_around_it_is_the_origin(base: str) -> None:
    text = (
        f"Round from the {base}, back to the {base} at the end. Shortest loop please.\n"
        "* Mo's corner shop 3,5\n* Hotel Baltic 8,-2\n* school canteen -4,6\n* Marsh St deli -6,-4"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.start == base and any(base in note and "(0, 0)" in note for note in result.notes)
    assert labels_of(result.spec) == {base, "Mo's corner shop", "Hotel Baltic", "school canteen", "Marsh St deli"}


def test_a_base_word_before_a_name_is_that_place() -> None:
    spec = spec_of(
        "Starting from the depot Hotel, visit A, B and C and come back.\nHotel (0, 0)\nA (1, 2)\nB (3, 4)\nC (5, 5)"
    )
    assert spec.routes.start == "Hotel"
