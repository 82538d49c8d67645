"""Readings set_e showed missing, each as a class with variants: a bracket aside that says where the place
before it is ("the depot on Canal St (that's 10/10 on our grid)"), a flight's distance limit said as a key,
seats as a vehicle's capacity with children or passengers as each stop's amount, and litres as a column of
amounts."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret

CUSTOMERS = "\n\ncustomer / x / y\nAlbright 22/31\nBrookes 35/12\nCastellano 4/36\nDimitriou 30/28\n"


@pytest.mark.parametrize(
    "depot",
    [
        "the depot on Canal St (that's 10/10 on our grid)",
        "the depot (that is 10/10)",
        "the yard on Mill Lane (i.e. 10/10 on the map)",
    ],
)
def test_a_bracket_aside_places_the_place_before_it(depot: str) -> None:
    result = interpret([f"Two drivers, both start and finish at {depot}. Each customer once." + CUSTOMERS])
    assert result.spec is not None, result.question
    depots = [loc for loc in result.spec.locations if loc.label.lower() in ("depot", "yard")]
    assert len(depots) == 1 and (depots[0].x, depots[0].y) == (10, 10)
    assert result.spec.routes.start == depots[0].label


@pytest.mark.parametrize("key", ["max_flight_distance: 100", "maximum flight length: 100", "max sortie distance = 100"])
def test_a_flights_limit_said_as_a_key(key: str) -> None:
    text = (
        f"base: Pad (50, 50)\nmax_flights: 4\n{key}\nwaypoints:\n  A: {{x: 70, y: 62}}\n  B: {{x: 38, y: 80}}\n"
        "  C: {x: 20, y: 55}\n  D: {x: 28, y: 28}\nrules: every waypoint once, each flight from the pad and back"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    limits = [c for c in result.spec.constraints if c.kind == "max_route_length"]
    assert [c.limit for c in limits] == [100]


@pytest.mark.parametrize(
    ("vehicle", "unit"),
    [
        ("The school minibus has 8 seats for pupils.", "children"),
        ("Our shuttle offers 8 passenger seats.", "passengers"),
        ("The van takes 8 passengers at most.", "pupils"),
    ],
)
def test_seats_are_a_capacity_and_children_each_stops_amount(vehicle: str, unit: str) -> None:
    text = (
        f"{vehicle} It starts at the School (10, 10) and may do several runs, each back at the school.\n"
        f"- Oak Avenue: 12, 4 - 3 {unit}\n- Hill Street: 7, 15 - 2 {unit}\n- Farm: 20, 18 - 4 {unit}\n"
        f"- Church: 3, 9 - 1 {unit}\n- Station: 22, 6 - 4 {unit}\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    capacity = [c for c in result.spec.constraints if c.kind == "capacity"]
    assert [c.capacity for c in capacity] == [8]
    demand = {loc.label: loc.demand for loc in result.spec.locations}
    assert demand["Oak Avenue"] == 3 and demand["Farm"] == 4


@pytest.mark.parametrize("header", ["Litres", "Gallons", "tonnes"])
def test_a_column_of_litres_is_each_stops_amount(header: str) -> None:
    text = (
        "Two tankers, each holds 1,200, both leave from the Depot and come back. Minimise the distance.\n\n"
        f"| Farm | Position (x, y) | {header} | Phone |\n|---|---|---|---|\n| Depot | (30, 30) | - | 555-0199 |\n"
        "| Ash | (10, 45) | 350 | 555-0101 |\n| Bram | (22, 58) | 200 | 555-0102 |\n"
        "| Cold | (48, 52) | 400 | 555-0103 |\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert {loc.label: loc.demand for loc in result.spec.locations if loc.label != "Depot"} == {
        "Ash": 350,
        "Bram": 200,
        "Cold": 400,
    }
