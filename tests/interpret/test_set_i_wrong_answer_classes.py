"""Classes set_i's first run answered wrongly, each with variants written here: bases said for "Day-1" and
"Day-2" (and two bases with no day for each, asked about), a position key with its unit ("base_xy_km"),
company names with full stops ("sp. z o.o.") and "Bus stop 22", a country after a comma that does not hold
the town ("Akure, Benin City"), "the truck will stay in Abuja", a start named without a preposition ("van
starts HQ") that is asked about, not replaced by a Garage, coordinates in words, a pair restated ("i.e.
(2,2)"), a table row whose position is "tbc", and a position in a YAML comment."""

from __future__ import annotations

import json

import pytest

from app.interpret.builtin import interpret
from app.interpret.realplaces import find_places
from tests.interpret.reading import labels_of as _labels
from tests.interpret.reading import spec_of as _spec

POINTS = [("Alder", 4, 9), ("Birch Row", 12, 3), ("Cobble Lane", 7, 14), ("Dunmore", 15, 11)]


def _rows(sep: str = " - ") -> str:
    return "\n".join(f"{name}{sep}({x}, {y})" for name, x, y in POINTS)


@pytest.mark.parametrize("day", ["Day-{n}", "day-{n}", "DAY-{n}"])
def test_bases_for_hyphenated_days(day: str) -> None:
    text = (
        f"On {day.format(n=1)} he will be staying at Guest House Lakshmi and on {day.format(n=2)} he will be "
        "staying at Hotel Krishna. Each day he starts from that day's hotel and returns to it. Minimise km.\n"
        f"Guest House Lakshmi - (12, 4)\nHotel Krishna - (3, 14)\n{_rows()}"
    )
    each = _spec(text).routes.each or []
    assert [r.start for r in each] == ["Guest House Lakshmi", "Hotel Krishna"]


@pytest.mark.parametrize("verb", ["staying at", "sleeping at", "based at"])
def test_two_bases_without_a_day_each_are_asked_about(verb: str) -> None:
    text = (
        f"Two days of visits. He will be {verb} Guest House Lakshmi and later {verb} Hotel Krishna.\n"
        f"Guest House Lakshmi - (12, 4)\nHotel Krishna - (3, 14)\n{_rows()}"
    )
    result = interpret([text])
    assert result.spec is None and result.question is not None
    assert "Guest House Lakshmi" in result.question and "Hotel Krishna" in result.question


@pytest.mark.parametrize("key", ["base_xy_km", "base_xy_m", "base_coords_km"])
def test_a_position_key_with_its_unit(key: str) -> None:
    data = {"base": "Depot Nord", key: [0, 0], "max_trips": 3, "meters": {n: [x, y] for n, x, y in POINTS}}
    spec = _spec(f"Every trip starts and ends at Depot Nord, least km.\n{json.dumps(data)}")
    assert spec.routes.start == "Depot Nord" and key not in _labels(spec)


@pytest.mark.parametrize("name", ["Kowalski Junior sp. z o.o.", "Acme Ltd.", "Bus stop 22", "Car park 3"])
def test_names_with_full_stops_and_numbered_nouns(name: str) -> None:
    text = f"Every day from the Magazyn and back, least km.\n0. Magazyn -> x=10 y=10\n1. {name} -> x=20 y=8\n"
    text += "\n".join(f"{i + 2}. {n} -> x={x} y={y}" for i, (n, x, y) in enumerate(POINTS))
    assert name in _labels(_spec(text))


@pytest.mark.parametrize(
    "text,expected",
    [
        ("stock at Osogbo, Akure, Benin City and Lokoja", [("Osogbo", None), ("Akure", None), ("Benin City", None)]),
        ("from Paris, France to Lyon, France", [("Paris", "France"), ("Lyon", "France")]),
        ("Portland, Oregon then Salem", [("Portland", "Oregon"), ("Salem", None)]),
    ],
)
def test_a_region_after_a_comma_qualifies_only_a_town_it_holds(
    text: str, expected: list[tuple[str, str | None]]
) -> None:
    assert [(m.name, m.qualifier) for m in find_places(text)][: len(expected)] == expected


def test_benin_city_is_a_stop_not_a_country() -> None:
    text = (
        "I am moving a truck from our Lagos office to Abuja. On the way we drop stock at Ibadan, Ilorin, Akure, "
        "Benin City and Lokoja, one time each. The truck will stay in Abuja, it is not coming back to Lagos. "
        "Shortest, great circle."
    )
    spec = _spec(text)
    assert "Benin City" in _labels(spec)
    assert spec.routes.start == "Lagos" and spec.routes.end == "Abuja"


@pytest.mark.parametrize("stays", ["The truck will stay in Abuja", "the van is going to remain at Abuja"])
def test_a_vehicle_that_will_stay_at_the_end(stays: str) -> None:
    text = f"Drive from Lagos visiting Ibadan, Ilorin and Lokoja. {stays}; no need to come back. Shortest."
    routes = _spec(text).routes
    assert routes.start == "Lagos" and routes.end == "Abuja"


@pytest.mark.parametrize("said", ["van starts HQ", "we start HQ", "driver begins Main Office"])
def test_a_start_named_without_a_preposition_is_not_replaced(said: str) -> None:
    text = f"{said} and comes back when done. Shortest.\n  Alpha Kiosk x=1, y=9\n  Foxtrot Garage [4; 12]\n{_rows()}"
    result = interpret([text])
    assert result.spec is None and result.question is not None and "Garage" not in (result.question or "")


@pytest.mark.parametrize(
    "written,point",
    [
        ("which is at x five y five", (5, 5)),
        ("at x four, y two", (4, 2)),
        ("three east and minus two north", (3, -2)),
        ("at x twenty-one y thirteen", (21, 13)),
    ],
)
def test_coordinates_in_words(written: str, point: tuple[int, int]) -> None:
    text = f"The van starts at HQ, {written}, and comes back. Shortest.\n{_rows()}"
    spec = _spec(text)
    hq = next(loc for loc in spec.locations if loc.label == "HQ")
    assert (hq.x, hq.y) == point


def test_number_words_elsewhere_stay_words() -> None:
    text = f"I have one van and two hours, x first then y. Start and end at the Depot (0, 0).\n{_rows()}"
    assert _labels(_spec(text)) == {"Depot", *(n for n, _, _ in POINTS)}


@pytest.mark.parametrize("restated", ["i.e.", "that is", "="])
def test_a_pair_said_twice_is_one_place(restated: str) -> None:
    text = f"Start and end at Base (0, 0).\n  Delta Dry Cleaners, two east two north {restated} (2,2)\n{_rows()}"
    spec = _spec(text)
    assert len(spec.locations) == 2 + len(POINTS)
    assert {loc.label: (loc.x, loc.y) for loc in spec.locations}["Delta Dry Cleaners"] == (2, 2)


@pytest.mark.parametrize(
    "table",
    [
        "point\tx\ty\nBus Depot\t0\t0\nMill Lane\t3\t7\nElm Farm (new)\ttbc\ttbc\nChapel End\t1\t4",
        "| point | x | y |\n|---|---|---|\n| Bus Depot | 0 | 0 |\n| Mill Lane | 3 | 7 |\n| Elm Farm (new) | ? | ? |\n"
        "| Chapel End | 1 | 4 |",
        "name,x,y\nBus Depot,0,0\nMill Lane,3,7\nElm Farm (new),tba,tba\nChapel End,1,4",
    ],
)
def test_a_row_whose_position_is_not_known_yet_is_asked_about(table: str) -> None:
    result = interpret([f"Single bus from the Bus Depot and back, shortest loop.\n\n{table}\n"])
    assert result.spec is None and result.question is not None and "Elm Farm" in result.question


@pytest.mark.parametrize("comment", ["# at [40, 40]", "# (40, 40)", "#  @ [40,40]"])
def test_a_position_in_a_yaml_comment(comment: str) -> None:
    jobs = "\n".join(f"  - name: {n}\n    at: [{x}, {y}]" for n, x, y in POINTS)
    text = f"crews: 2\nbase: Depot Hill   {comment}\nobjective: minimise total\njobs:\n{jobs}\n"
    spec = _spec(text)
    hill = next(loc for loc in spec.locations if loc.label == "Depot Hill")
    assert (hill.x, hill.y) == (40, 40) and spec.routes.start == "Depot Hill"


def test_a_csv_name_with_brackets_keeps_its_table() -> None:
    rows = "\n".join(f"{n},{x},{y}" for n, x, y in POINTS)
    text = (
        "Two drivers from St Aidan's Hall and back, keep the longer route short.\n\nname,x,y\nSt Aidan's Hall,10,10\n"
    )
    spec = _spec(text + f"Kaur Family (no. 2),6,21\n{rows}")
    assert spec.routes.start == "St Aidan's Hall" and "Kaur Family (no. 2)" in _labels(spec)


@pytest.mark.parametrize("name", ["Almacén Central", "Depósito Norte"])
def test_a_place_name_in_another_language_stays_whole(name: str) -> None:
    rows = "\n".join(f"| {n} | {x} | {y} |" for n, x, y in POINTS)
    text = f"Hola. 2 vans, all start at the {name} and return to the {name}.\n\n| Punto | X | Y |\n|---|---|---|\n"
    assert _spec(text + f"| {name} | 40 | 40 |\n{rows}").routes.start == name


def test_a_salutation_a_sign_off_and_a_phone_number_are_no_places() -> None:
    text = (
        "Respected Sir/Madam,\n\nI am based in Pune (Maharashtra). I have to cover Mumbai, Nashik, Kolhapur and "
        "Satara, each one time, in 2 tours from Pune and back, least total km.\n\nThanking you,\nRahul Deshmukh\n"
        "Mob: 98220 55501"
    )
    spec = _spec(text)
    assert _labels(spec) == {"Pune", "Mumbai", "Nashik", "Kolhapur", "Satara"}
