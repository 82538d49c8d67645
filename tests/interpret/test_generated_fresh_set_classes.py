"""Classes the generated fresh sets still asked about, with variants of my own: a spaced table whose names
are two words ("Unit 3A 8 32" under "name x y"), "Keep each trip within 131", "every route must stay under
90", and "Vans are limited to 13 parcels"."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.locations import read_locations


@pytest.mark.parametrize(
    ("header", "rows", "expected"),
    [
        ("name x y", "Unit 3A 8 32\nUnit 7 32 35\nUnit 12 11 28", {"Unit 3A": (8, 32), "Unit 7": (32, 35)}),
        ("name x y demand", "Old Mill Farm 4 35 1\nUnit 15 12 0 6\nBarn 2 2 3", {"Old Mill Farm": (4, 35)}),
    ],
)
def test_a_spaced_table_with_names_of_several_words(
    header: str, rows: str, expected: dict[str, tuple[int, int]]
) -> None:
    book = {p.label: (p.x, p.y) for p in read_locations(f"{header}\n{rows}\n").book}
    assert all(book[label] == position for label, position in expected.items())
    assert len(book) == len(rows.splitlines())


@pytest.mark.parametrize(
    "rule", ["Keep each trip within 131.", "Every route must stay under 131.", "Keep every tour under 131 km."]
)
def test_a_length_limit_said_as_keeping_within(rule: str) -> None:
    text = f"Begin at the Warehouse (20, 30). Fir (9, 3), Ash (26, 18), Beech (9, 29). Back to the Warehouse. {rule}"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert [c.limit for c in result.spec.constraints if c.kind == "max_route_length"] == [131]


@pytest.mark.parametrize("rule", ["Vans are limited to 13 parcels.", "Trucks are capped at 13 crates."])
def test_a_capacity_said_as_a_limit_on_the_vehicles(rule: str) -> None:
    text = (
        "Begin at the Depot (22, 0), back there after, any number of trips. "
        f"Mill House (34,23) 4 parcels; Bridge End (29,9) 4 parcels; Hilltop (10,38) 2 parcels. {rule}"
    )
    result = interpret([text.replace("parcels", "crates") if "crates" in rule else text])
    assert result.spec is not None, result.question
    assert [c.capacity for c in result.spec.constraints if c.kind == "capacity"] == [13]
