"""Classes set_d's asked cases showed, with variants: an amount said where a name could be ("Maple Ave &
3rd: 6 kids, at (12, 20)"), rows separated by spaced dashes with the amount before the pair ("Abbott & Sons
- 4 - 15,85" under "Orders (units, x, y)"), and a JSON drop named by whom it goes to ({"to": "Apt 1A"})."""

from __future__ import annotations

import json

import pytest

from app.interpret.builtin import interpret


@pytest.mark.parametrize("unit", ["kids", "children", "parcels", "crates"])
def test_an_amount_after_a_colon_is_not_the_name(unit: str) -> None:
    text = (
        "The minibus carries 20, at most 2 runs from the School and back.\n\nSchool: (50, 50)\nStops:\n"
        f"* Maple Ave & 3rd: 6 {unit}, at (12, 20)\n* Maple Ave & 9th: 4 {unit}, at (18, 44)\n"
        f"* Oak Street Park: 5 {unit}, at (40, 82)\n* Mill Road: 6 {unit}, at (92, 35)\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    demand = {loc.label: loc.demand for loc in result.spec.locations if loc.label != "School"}
    assert demand == {"Maple Ave & 3rd": 6, "Maple Ave & 9th": 4, "Oak Street Park": 5, "Mill Road": 6}


@pytest.mark.parametrize("separator", [" - ", " / "])
def test_rows_with_the_amount_before_the_pair(separator: str) -> None:
    rows = [
        ("Abbott & Sons", 4, "15,85"),
        ("Baxter Ltd", 6, "35,95"),
        ("Kline Bros", 5, "60,90"),
        ("Fox Farm", 6, "30,5"),
    ]
    lines = "\n".join(separator.join((name, str(units), pair)) for name, units, pair in rows)
    text = f"Two vans from the Depot (50,50), capacity 25 units each, back to the Depot. Orders (units, x, y):\n{lines}"
    result = interpret([text])
    assert result.spec is not None, result.question
    by_label = {loc.label: (loc.x, loc.y, loc.demand) for loc in result.spec.locations}
    assert by_label["Abbott & Sons"] == (15, 85, 4) and by_label["Fox Farm"] == (30, 5, 6)


def test_a_drop_named_by_whom_it_goes_to() -> None:
    data = {
        "dispatch": {"pos": "50,50"},
        "drops": [{"to": "Apt 1A", "pos": "20,20"}, {"to": "Bldg C", "pos": "80,80"}, {"to": "Gate 2", "pos": "95,55"}],
    }
    text = "Two couriers from Dispatch and back to Dispatch.\n\n```json\n" + json.dumps(data) + "\n```"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert {loc.label for loc in result.spec.locations} >= {"Apt 1A", "Bldg C", "Gate 2"}
