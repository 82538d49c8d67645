"""Classes set_d's asked cases showed, with variants: a pair followed by a colon and the row's window
("Mr. Osei at 35,40: anytime"), slash pairs in brackets ("Ferris Dental (10/10)", but "Friday (14/3)" is a
date), a row opening with its ticket code ("- #5512  Greenfield Nursery   15 / 72"), grid words ("12 across,
80 up"), a clause that only says where a place is ("Lighthouse Café, next to the ferry pier: ..."), YAML
positions under east/north keys, "from 15:00 (till 16:30 at the latest)", and "Start and end is our Lager"."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.locations import read_locations


def _places(text: str) -> dict[str, tuple[float | None, float | None]]:
    return {p.label: (p.x, p.y) for p in read_locations(text).book}


def test_a_pair_followed_by_a_colon_and_a_window() -> None:
    text = "- Mr. Osei at 35,40: anytime\n- Corner Launderette at 80,25: 11:00-12:30\n- Mr. Grant at 45,92: from 15:00"
    book = read_locations(text).book
    assert {p.label: p.window for p in book} == {
        "Mr. Osei": None,
        "Corner Launderette": (660.0, 750.0),
        "Mr. Grant": (900.0, float("inf")),
    }


def test_from_a_time_with_its_end_in_brackets() -> None:
    book = read_locations("- Mr. Grant at 45,92: from 15:00 (till 16:30 at the latest)").book
    assert [p.window for p in book] == [(900.0, 990.0)]


@pytest.mark.parametrize(
    ("text", "places"),
    [
        ("Workshop (50/50)\nFerris Dental (10/10)\nGrove Vets (20/65)", {"Workshop", "Ferris Dental", "Grove Vets"}),
        ("We go on Friday (14/3) to Mill (1,2) and Barn (3,4)", {"Mill", "Barn"}),
        ("- #5512  Greenfield Nursery       15 / 72\n- #5513  Oak Barn   28 / 88", {"Greenfield Nursery", "Oak Barn"}),
        ("- Old Lighthouse: 12 across, 80 up\n- Clock Tower: 47 across, 35 up", {"Old Lighthouse", "Clock Tower"}),
        (
            "- Lighthouse Café, next to the ferry pier: 18 across, 71 up\n- Fish Market, opposite the bank: 55, 90",
            {"Lighthouse Café", "Fish Market"},
        ),
    ],
)
def test_row_shapes(text: str, places: set[str]) -> None:
    assert set(_places(text)) == places


def test_yaml_positions_under_east_and_north() -> None:
    text = (
        "Two vans load at Central Depot and come back.\n\ndepot:\n  name: Central Depot\n  at: {east: 50, north: 10}\n"
        'shops:\n  - name: "Costa #114"\n    at: {east: 12, north: 40}\n  - name: Tesco\n'
        "    at: {east: 45, north: 52}\n  - name: Boots 2\n    at: {east: 5, north: 15}\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert {loc.label: (loc.x, loc.y) for loc in result.spec.locations}["Costa #114"] == (12, 40)


@pytest.mark.parametrize("start", ["Start and end is our Lager (the warehouse).", "Start and end: the Lager."])
def test_start_and_end_said_with_a_copula(start: str) -> None:
    text = f"{start}\n\nKunde;X;Y\nLager;41,5;22\nHuber;18;35,5\nApotheke;30;58\nKita;9;16\n"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.start == "Lager"
