"""Every layout people paste places in: inline pairs, x=/y=, lists, tables, CSV, aligned columns,
JSON and YAML, value lists, unnamed numbered stops, and names listed without coordinates."""

from __future__ import annotations

import pytest

from app.interpret.locations import read_locations


def _coords(text: str) -> dict[str, tuple[float | None, float | None]]:
    return {p.label: (p.x, p.y) for p in read_locations(text).book}


@pytest.mark.parametrize(
    "text",
    [
        "D (18, 6)\nA (17, 11)",
        "- D: (18, 6)\n- A: (17, 11)",
        "D: x=18, y=6\nA: x=17, y=11",
        "D 18,6\nA 17,11",
        "D=(18,6), A=(17,11)",
        "D sits at 18,6. A sits at 17,11.",
        "D [18, 6]; A [17, 11]",
    ],
)
def test_inline_layouts(text: str) -> None:
    assert _coords(text) == {"D": (18.0, 6.0), "A": (17.0, 11.0)}


def test_markdown_table_with_extra_columns() -> None:
    text = (
        "| Stop | X | Y | Window | Pallets |\n|---|---|---|---|---|\n| Depot | 0 | 0 | - | 0 |\n"
        "| A | 3 | 4 | 9:00-10:00 | 5 |"
    )
    book = read_locations(text).book
    a = book.find("A")
    assert a is not None and (a.x, a.y, a.window, a.demand) == (3.0, 4.0, (540.0, 600.0), 5.0)
    assert book.find("Depot") is not None


@pytest.mark.parametrize("sep", [",", ";", "\t"])
def test_delimited_with_header(sep: str) -> None:
    text = (
        sep.join(["job", "x", "y", "earliest", "latest", "service_minutes"])
        + "\n"
        + sep.join(["J1", "18", "10", "9:00", "10:00", "20"])
        + "\n"
        + sep.join(["J2", "14", "0", "9:00", "11:00", "30"])
    )
    j1 = read_locations(text).book.find("J1")
    assert j1 is not None and (j1.x, j1.window, j1.service) == (18.0, (540.0, 600.0), 20.0)


def test_csv_without_header_and_prose_line_before_it() -> None:
    text = "At most 4 vans, capacity 20 each, all based at DEPOT.\nDEPOT,21,19,0\nN1,45,92,7\nN2,24,48,5"
    assert _coords(text)["N1"] == (45.0, 92.0)


def test_aligned_columns_with_hint() -> None:
    text = "Calls:\n  Adams 12 68\n  Baker 63 59\n(columns are name, x, y)"
    assert _coords(text) == {"Adams": (12.0, 68.0), "Baker": (63.0, 59.0)}


def test_hint_gives_third_column_meaning() -> None:
    text = "Customers (x, y, demand):\nA: 40, 22, 4\nB: 15, 40, 3"
    book = read_locations(text).book
    assert book.find("A").demand == 4.0  # type: ignore[union-attr]


def test_labels_from_prose() -> None:
    text = (
        'Our office (I call it "the office") is at 2,25. Clients: Alpha sits at 93,98. On day 1 I sleep at '
        "North Inn (4, 30)."
    )
    assert set(_coords(text)) == {"the office", "Alpha", "North Inn"}


def test_parenthetical_qualifier_is_not_part_of_label() -> None:
    assert "Frankfurt" in _coords("Frankfurt (am Main): (50, 8)\nBonn: (51, 7)")


def test_unnamed_numbered_stops_take_the_heading_or_the_users_naming() -> None:
    text = "Home is at (8.8, 3.5). Stops:\n1. (7.9, 9.5)\n2. (3.1, 7.7)\nLabel them stop 1 ... stop 2."
    assert set(_coords(text)) == {"Home", "stop 1", "stop 2"}


def test_name_listed_without_coordinates_is_reported() -> None:
    reading = read_locations("From the depot (0, 0) through A (3, 8), B (10, 2), C, and D (7, 7).")
    assert reading.unlocated == ["C"]


def test_json_paste() -> None:
    text = (
        '{"depot": {"name": "HQ", "x": 0, "y": 0}, "vehicles": 2, '
        '"stops": [{"name": "A", "x": 1, "y": 2, "demand": 3}, {"id": "B", "coords": [4, 5]}]}'
    )
    reading = read_locations(text)
    assert [p.label for p in reading.book] == ["HQ", "A", "B"]
    assert reading.book.find("HQ").role == "depot"  # type: ignore[union-attr]
    assert "vehicles: 2" in reading.extra_prose


def test_yaml_paste() -> None:
    text = "locations:\n  HQ: [0, 0]\n  A: {x: 3, y: 4, window: '9:00-10:00'}\n  B: [5, 5]\nvehicles: 2\n"
    reading = read_locations(text)
    assert reading.book.find("A").window == (540.0, 600.0)  # type: ignore[union-attr]


def test_value_lists_and_indexed_labels() -> None:
    text = (
        "Depot city 0: (30, 40)\nCity 1: (37, 52)\nCity 2: (49, 49)\n\nDemand list:\nCity 0: 0\nCity 1: 19\n"
        "City 2: 30\n\nPlease output the tour as a list of city indices."
    )
    book = read_locations(text).book
    assert [p.label for p in book] == ["0", "1", "2"]
    assert book.find("2").demand == 30.0  # type: ignore[union-attr]
    assert book.find("0").role == "depot"  # type: ignore[union-attr]


def test_groups_are_read() -> None:
    reading = read_locations("City 1: (1, 1)\nCity 2: (2, 2)\nGroup 0: [1, 2]\nGroup 1: [3]")
    assert reading.groups == [["1", "2"], ["3"]]


def test_example_output_section_is_not_read_as_places() -> None:
    text = "A (1, 1)\nB (2, 2)\n###\nFormat requirements\nTour: [0, 1]\nRobot 0 Tour: [0, 1, 0]"
    assert set(_coords(text)) == {"A", "B"}


def test_latitude_longitude_pairs() -> None:
    reading = read_locations("Coordinates are (lat, lon).\nParis: 48.85, 2.35\nLyon: 45.76, 4.83")
    paris = reading.book.find("Paris")
    assert reading.coordinates == "latlon" and paris is not None and (paris.lat, paris.lon) == (48.85, 2.35)


def test_coordinates_in_one_cell_and_dash_separators() -> None:
    table = "| Stop | Coordinates |\n|---|---|\n| Depot | (0, 0) |\n| A | (3, 4) |"
    assert _coords(table) == {"Depot": (0.0, 0.0), "A": (3.0, 4.0)}
    assert _coords("Depot — 0, 0\nA — 3, 4") == {"Depot": (0.0, 0.0), "A": (3.0, 4.0)}
    assert _coords("Depot at x 0, y 0; A at x 3, y 4") == {"Depot": (0.0, 0.0), "A": (3.0, 4.0)}


def test_a_second_pair_after_a_place_is_its_window() -> None:
    book = read_locations("Depot (0,0)\nA (10,0) [10, 30]").book
    assert book.find("A").window == (10.0, 30.0) and len(book) == 2  # type: ignore[union-attr]


def test_numbered_places_are_found_as_city_n() -> None:
    book = read_locations("1: (0,0)\n2: (4,0)").book
    assert book.find("city 2") is book.find("2")


def test_the_same_place_named_twice_merges() -> None:
    book = read_locations("Depot W (0,0).\n| id | x | y |\n|---|---|---|\n| W | 0 | 0 |\n| a | 1 | 1 |").book
    assert [p.label for p in book] == ["W", "a"] and book.find("W").role == "depot"  # type: ignore[union-attr]
