"""Order rules whose second place follows a clause ("before I can show Flat 9 or Flat 19"), day rules said
with a weekday ("Greenhouse Farm is Wednesday only"), counts said as keys ("trucks available: 3"), and a
place named by a sibling key ("base: Launch Pad" beside "base_position: {x: 50, y: 50}")."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.locations import read_locations

PLACES = "Office (0,0), Agent (3,4), Flat Nine (5,1), Flat Ten (6,6), Notary (2,8), Kiosk (7,2), Pharmacy (1,5). "
TOUR = "Start and end at the Office. "


@pytest.mark.parametrize(
    ("rule", "pairs"),
    [
        ("I must collect the keys at the Agent before I can show Flat Nine.", [("Agent", "Flat Nine")]),
        ("I can only go to the Notary after I've shown Flat Ten.", [("Flat Ten", "Notary")]),
        ("Grab the parcel at the Kiosk before we drop it at the Pharmacy.", [("Kiosk", "Pharmacy")]),
        ("The survey at the Kiosk must happen before the repair at the Notary.", [("Kiosk", "Notary")]),
        (
            "Keys from the Agent before I can show Flat Nine or Flat Ten.",
            [("Agent", "Flat Nine"), ("Agent", "Flat Ten")],
        ),
        ("Kiosk and then, only after the Pharmacy, the Notary.", None),  # no reader owns it: asked, not dropped
    ],
)
def test_an_order_rule_whose_place_follows_a_clause(rule: str, pairs: list[tuple[str, str]] | None) -> None:
    result = interpret([TOUR + PLACES + rule])
    if pairs is None:
        assert result.spec is None or any(c.kind == "precedence" for c in result.spec.constraints)
        return
    assert result.spec is not None, result.question
    found = {(c.before, c.after) for c in result.spec.constraints if c.kind == "precedence"}
    assert found == set(pairs)


DAYS = "Plan for Mon, Tue and Wed from the Depot (50,50), back every day, every day used. "
STOPS = "Mill (1,2), Barn (5,5), Church (9,1), Forge (3,8).\n"


@pytest.mark.parametrize(
    ("rule", "assigned"),
    [
        ("Church is Wednesday only.", {"Church": 3}),
        ("Forge is only on Tuesday.", {"Forge": 2}),
        ("Church is Monday only, Forge is Tuesday only.", {"Church": 1, "Forge": 2}),
        ("Church is day 1 only and Forge is Tuesday only.", {"Church": 1, "Forge": 2}),
    ],
)
def test_a_day_rule_said_with_a_weekday(rule: str, assigned: dict[str, int]) -> None:
    result = interpret([DAYS + STOPS + rule])
    assert result.spec is not None, result.question
    assert {c.stop: c.route for c in result.spec.constraints if c.kind == "assignment"} == assigned
    assert result.spec.routes.start == "Depot" and result.spec.routes.each is None  # no stop became a base


def test_a_weekday_rule_no_reader_takes_is_asked_about() -> None:
    result = interpret([DAYS + STOPS + "Church would rather see us Wednesday, if you can manage it."])
    assert result.spec is None and result.question is not None and "Wednesday" in result.question


@pytest.mark.parametrize(
    ("key", "count", "max_count"),
    [("trucks_available", 3, None), ("max_flights", None, 4), ("vans_max", None, 2), ("number_of_vans", 2, None)],
)
def test_a_count_said_as_a_key(key: str, count: int | None, max_count: int | None) -> None:
    value = count or max_count
    sites = ", ".join(f'{{"site": "{n}", "xy": [{x}, {y}]}}' for n, x, y in [("A", 1, 2), ("B", 4, 4), ("C", 6, 1)])
    text = f'{{"start_and_end": "Hub", "hub_xy": [0, 0], "{key}": {value}, "sites": [{sites}]}}'
    result = interpret(["Plan it, shortest total distance.\n" + text])
    assert result.spec is not None, result.question
    assert (result.spec.routes.count, result.spec.routes.max_count) == (count, max_count)


def test_a_count_key_no_reader_takes_is_asked_about() -> None:
    sites = ", ".join(f'{{"site": "{n}", "xy": [{x}, {y}]}}' for n, x, y in [("A", 1, 2), ("B", 4, 4), ("C", 6, 1)])
    text = f'{{"start_and_end": "Hub", "hub_xy": [0, 0], "drivers_on_call": 5, "sites": [{sites}]}}'
    result = interpret(["Plan it, shortest total distance.\n" + text])
    assert result.spec is None and result.question is not None and "5" in result.question


def test_a_place_named_by_a_sibling_key() -> None:
    text = (
        "base: Launch Pad\nbase_position: {x: 50, y: 50}\nwaypoints:\n  WP-A: {x: 70, y: 62}\n  WP-B: {x: 38, y: 80}\n"
    )
    book = read_locations(text).book
    pad = book.find("Launch Pad")
    assert pad is not None and (pad.x, pad.y) == (50.0, 50.0) and book.find("base_position") is None


@pytest.mark.parametrize(
    ("rule", "pairs"),
    [
        ("Collect the parcel at the Kiosk before I drop it off at Mrs. Okafor's.", [("Kiosk", "Mrs. Okafor")]),
        ("Go to Dr. Lind's before the Pharmacy.", [("Dr. Lind", "Pharmacy")]),
        ("Visit the Pharmacy before Mr. Dube's house.", [("Pharmacy", "Mr. Dube")]),
    ],
)
def test_a_rule_naming_a_titled_person_in_the_possessive(rule: str, pairs: list[tuple[str, str]]) -> None:
    """'Mrs.' does not end the sentence, and 'Mrs. Okafor's' names the place 'Mrs. Okafor'."""
    places = "Office (0,0), Kiosk (7,2), Pharmacy (1,5), Mrs. Okafor (4,4), Dr. Lind (8,8), Mr. Dube (2,9). "
    result = interpret([TOUR + places + rule])
    assert result.spec is not None, result.question
    found = {(c.before, c.after) for c in result.spec.constraints if c.kind == "precedence"}
    assert found == set(pairs)


def test_an_apostrophe_inside_a_name_does_not_end_a_shorter_one() -> None:
    """A place 'O' is not named by "O'Brien's"; the possessive ends only a whole name."""
    result = interpret([TOUR + "Office (0,0), O (3,3), O'Brien (5,5). Visit O'Brien's before O."])
    assert result.spec is not None, result.question
    found = {(c.before, c.after) for c in result.spec.constraints if c.kind == "precedence"}
    assert found == {("O'Brien", "O")}
