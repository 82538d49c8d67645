"""Classes set_g's asked cases showed, with variants: positions measured from a place the list does not
hold ("metres relative to the pad", "miles east, miles north of the yard") put that place at (0, 0), but a
document is no place ("from the campus pdf", "relative to the left edge"); "| E | N |" headers; a CSV row
written above its header; window columns named "window_from"/"window_to", and a column of clock times no
header explains is asked about; a number said twice in a length rule; "can't get split deliveries"; a word
said in capitals is no place ("the visit has to START inside the window")."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.locations import read_locations


@pytest.mark.parametrize(
    ("legend", "base"),
    [
        ("Waypoints, metres relative to the pad (E, N):", "pad"),
        ("Field positions (miles east, miles north of the yard):", "yard"),
    ],
)
def test_positions_measured_from_a_place_put_it_at_the_origin(legend: str, base: str) -> None:
    text = f"Every trip starts and ends at the {base}.\n{legend}\nWP1 (600, 800)\nWP2 (1100, 200)\nWP3 (-400, 1300)\n"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert {loc.label: (loc.x, loc.y) for loc in result.spec.locations}[base] == (0, 0)
    assert result.spec.routes.start == base


@pytest.mark.parametrize(
    "legend", ["coords from the campus pdf:", "(miles, from the parish map)", "x/y relative to the left edge:"]
)
def test_a_document_or_an_edge_is_no_origin(legend: str) -> None:
    book = read_locations(f"{legend}\nlibrary 4,7\ncanteen 3,1\nFenwick Hall 11,1\n").book
    assert {p.label for p in book} == {"library", "canteen", "Fenwick Hall"}


def test_e_and_n_headers_are_east_and_north() -> None:
    text = "| # | Spot | E | N |\n|---|---|---|---|\n| 0 | Warehouse | 50 | 50 |\n| 1 | Main Gate | 62 | 71 |\n"
    text += "| 2 | Car Park | 75 | 66 |\n"
    assert {p.label: (p.x, p.y) for p in read_locations(text).book}["Main Gate"] == (62, 71)


CSV = (
    "Two engineers start from the depot at 07:30 and have to be back at the depot by 16:00. Vans average "
    "40 km/h. Minimise total km.\n\n"
    "depot,20,20,,,\njob,x_km,y_km,{a},{b},duration_min\nFenwick Rd,32,24,08:00,09:30,45\n"
    "Greys Court,8,30,09:00,11:00,30\nHarlow Mews,25,38,,,60\nIvy Terrace,5,12,13:00,15:00,30\n"
)


def test_a_row_above_its_header_and_window_columns() -> None:
    result = interpret([CSV.format(a="window_from", b="window_to")])
    assert result.spec is not None, result.question
    by_label = {loc.label: loc for loc in result.spec.locations}
    assert by_label["depot"].x == 20 and by_label["Fenwick Rd"].window == (480, 570)
    assert by_label["Greys Court"].service_time == 30


def test_a_column_of_clock_times_nobody_explains_is_asked_about() -> None:
    result = interpret([CSV.format(a="slot_a", b="slot_b")])
    assert result.spec is None and result.question is not None and "08:00" in result.question


def test_a_length_said_twice_in_one_rule() -> None:
    text = (
        "My e-cargo bike does 16 km on one battery, so every run starts and ends at the hub and can't be more "
        "than 16 km.\nhub (0, 0)\nA (3, 4)\nB (-2, 5)\nC (6, -1)\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert [c.limit for c in result.spec.constraints if c.kind == "max_route_length"] == [16]


@pytest.mark.parametrize("rule", ["Households can't get split deliveries.", "No split deliveries."])
def test_no_split_deliveries_restates_every_plan(rule: str) -> None:
    text = f"Vans carry 10 boxes, from the Depot (0, 0) and back. {rule} A (1, 2) 4 boxes; B (3, 1) 5 boxes; "
    text += "C (2, 2) 3 boxes"
    result = interpret([text])
    assert result.spec is not None, result.question


def test_a_word_in_capitals_is_no_place() -> None:
    text = (
        "I leave the clinic at 8:00 and have to be back by 1pm. I drive about 30 km/h and every visit takes 20 "
        "minutes. Some have fixed times (the visit has to START inside the window):\n"
        "- Mr Adeyemi (4, 6): 8:30-9:00\n- Mrs Chen (2, 11): after 11:00 but before 12:00\nThe clinic is at (5, 5)."
    )
    result = interpret([text])
    assert result.spec is not None, result.question


def test_one_van_that_takes_a_load_is_no_count_and_enough_vans_is_free() -> None:
    text = (
        "our bakery deliver bread every morning. one van take maximum 40 crates. the vans start at the Bakery and "
        "come back to Bakery. how many vans do we need? we have enough vans.\n\n"
        "Bakery (50, 50)\nCafe Luna (58, 61) 22 crates\nBistro (35, 52) 25 crates\nHotel Adler (62, 40) 18 crates\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.count is None  # as many vans as the 65 crates need


def test_waypoints_in_metres_make_a_limit_in_km_metres() -> None:
    text = (
        "Every flight takes off from and lands at the launch pad. Max flight distance is 5.5 km per battery.\n"
        "Waypoints, metres relative to the pad (E, N):\nWP1 (600, 800)\nWP2 (1100, 200)\nWP3 (-400, 1300)\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert [c.limit for c in result.spec.constraints if c.kind == "max_route_length"] == [5500]


def test_an_origin_the_request_never_goes_to_is_no_stop() -> None:
    """ "km east / km north of the airport": the airport frames the positions; nobody asked to drive there."""
    text = (
        "Two days from Hotel Astoria and back, every sight once. Positions in km east / km north of the airport:\n"
        "Hotel Astoria: 20 E, 30 N\nRoman Bridge: 8 E, 12 N\nRosa Gorge: 35 E, 5 N\nHill Fort: 5 E, 55 N\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert "airport" not in {loc.label for loc in result.spec.locations}
