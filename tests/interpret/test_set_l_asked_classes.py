"""Classes from set_l's asked cases, each on generated variants: an address's numbers beside a bracketed
pair ("Flat 2, 14 Albion St - (2.0, 3.0)"), a limit in miles on a map in km whose legend also says "the limit
is in miles", a count the text itself replaces ("originally four days ... three days now"), and weekdays
with their dates ("Thursday 7th then Friday 8th") that are no counts."""

from __future__ import annotations

import random

import pytest

from tests.interpret.reading import labels_of, spec_of


@pytest.mark.parametrize("seed", range(4))
def test_numbers_of_an_address_beside_a_bracketed_pair(seed: int) -> None:
    rng = random.Random(seed)
    rows = [
        (f"Flat {rng.randint(1, 9)}, {rng.randint(10, 99)} Albion St", rng.randint(-9, 9) / 2, rng.randint(-9, 9) / 2),
        (
            f"Unit {rng.randint(1, 9)}B, {rng.randint(1, 30)} Canal Wharf",
            rng.randint(-9, 9) / 2,
            rng.randint(-9, 9) / 2,
        ),
        ("Corner Cafe", rng.randint(-9, 9) / 2, rng.randint(-9, 9) / 2),
    ]
    lines = "\n".join(f"{i}. {n} - ({x}, {y})" for i, (n, x, y) in enumerate(rows, start=1))
    spec = spec_of(f"Each run starts and ends at the Hub (0, 0).\n{lines}")
    at = {loc.label: (loc.x, loc.y) for loc in spec.locations}
    assert at == {"Hub": (0, 0), **{n: (x, y) for n, x, y in rows}}


@pytest.mark.parametrize("miles", [20, 28, 35])
def test_a_limit_in_miles_on_a_map_in_km(miles: int) -> None:
    text = (
        f"Each van starts at the Yard and returns to it; no van may drive more than {miles} miles in total. "
        "Coordinates are in km (sorry, mixed units: the limit is in miles, the map is in km).\n"
        "Yard (0, 0)\nA (6, 8)\nB (11, 2)\nC (9, -7)"
    )
    spec = spec_of(text)
    limit = next(c.limit for c in spec.constraints if c.kind == "max_route_length")
    assert limit == pytest.approx(miles * 1.609344)


@pytest.mark.parametrize(
    ("said", "days"),
    [
        ("originally I said four days, but Friday has been cancelled, so it's three days now", 3),
        ("at first we planned 2 days; it is 3 days now", 3),
        ("we had booked five days, it's four days instead", 4),
    ],
)
def test_a_count_the_text_replaces(said: str, days: int) -> None:
    spec = spec_of(
        f"For the audit trip: {said}. Each day starts and ends at the Hotel (0, 0).\n"
        "A (3, 4)\nB (6, 1)\nC (-2, 5)\nD (-4, -3)\nE (5, -5)"
    )
    assert spec.routes.count == days


@pytest.mark.parametrize(
    "dates", ["Thursday 7th then Friday 8th", "Thu 7 / Fri 8", "Thursday the 7th and Friday the 8th"]
)
def test_weekdays_with_their_dates_are_no_counts(dates: str) -> None:
    spec = spec_of(
        f"Plan the two days, {dates}, one crew. The crew starts and ends at the Yard (0, 0) each day.\n"
        "A (3, 4)\nB (6, 1)\nC (-2, 5)\nD (-4, -3)"
    )
    assert spec.routes.count == 2 and labels_of(spec) == {"Yard", "A", "B", "C", "D"}
