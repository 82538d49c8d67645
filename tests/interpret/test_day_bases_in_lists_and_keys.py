"""Classes set_f's asked cases showed, with variants: a day's base after "day N - The Grand" (an article),
as a key ("day 1: camp: Camp Alpha"), and corrected later ("correction - Wednesday I'm at The Grand, not the
Plaza" replaces, never asks); and a paired definition of headers ("e/n are grid east/north")."""

from __future__ import annotations

import json

import pytest

from app.interpret.builtin import interpret

CLIENTS = (
    "\n\nHotel Plaza: 10, 10\nThe Grand: 22, 18\nThe Regent: 4, 25\nAcme: 14, 3\nBrightwell: 25, 9\nCorvus: 18, 24\n"
)


@pytest.mark.parametrize(
    ("lines", "bases"),
    [
        ("Mon - Hotel Plaza\nTue - The Grand\nWed - The Regent", ["Hotel Plaza", "Grand", "Regent"]),
        ("Day 1: the Grand\nDay 2: Hotel Plaza\nDay 3: the Regent", ["Grand", "Hotel Plaza", "Regent"]),
        (
            "Mon - Hotel Plaza\nTue - The Grand\nWed - Hotel Plaza\n\noh sorry correction - Wednesday I'm at The "
            "Regent, not the Plaza.",
            ["Hotel Plaza", "Grand", "Regent"],
        ),
    ],
)
def test_a_days_base_in_a_list_and_corrected_later(lines: str, bases: list[str]) -> None:
    text = f"Sales visits, hotel for each day:\n{lines}\nEvery day starts and ends at that day's hotel.{CLIENTS}"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.each is not None
    assert [ends.start for ends in result.spec.routes.each] == bases


def test_a_days_base_said_as_a_key() -> None:
    data = {
        "days": [{"day": 1, "camp": "Camp Alpha"}, {"day": 2, "camp": "Camp Bravo"}],
        "rule": "each day is a loop from that day's camp back to the same camp; every plot once",
        "camps": {"Camp Alpha": [3, 4], "Camp Bravo": [16, 9]},
        "plots": {"plot 3": [1, 9], "plot 7": [6, 1], "plot 12": [9, 6], "plot 15": [13, 14]},
    }
    result = interpret([json.dumps(data, indent=1)])
    assert result.spec is not None, result.question
    assert result.spec.routes.each is not None
    assert [ends.start for ends in result.spec.routes.each] == ["Camp Alpha", "Camp Bravo"]


@pytest.mark.parametrize("legend", ["# e/n are grid east/north", "# E/N = easting/northing"])
def test_a_paired_definition_of_two_headers(legend: str) -> None:
    text = (
        "depot:\n  name: Yard 2\n  e: 30\n  n: 30\ndays: 2\nsites:\n  - {id: P-01, e: 12, n: 41}\n"
        f"  - {{id: P-02, e: 45, n: 52}}\n  - {{id: P-03, e: 8, n: 18}}\n{legend}\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    by_label = {loc.label: (loc.x, loc.y) for loc in result.spec.locations}
    assert by_label["P-02"] == (45, 52) and by_label["Yard 2"] == (30, 30)
