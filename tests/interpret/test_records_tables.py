"""Tables with more columns than a name and coordinates: an index or code column beside a name column, a
name column called "Site", "address" or "client", eastings and northings, phones and notes. The most
name-like column that tells the rows apart names them; names with numbers in them are kept whole."""

from __future__ import annotations

import pytest

from app.interpret import tables
from app.interpret.builtin import interpret
from app.interpret.tables import read_tables, without_tables


def _rows(text: str) -> list[tuple[str, float | None, float | None]]:
    return [(p.label, p.x, p.y) for p in read_tables(text).places]


def test_an_index_column_before_the_name_column_is_no_name() -> None:
    text = "| No | Client | Y | X | Slot |\n|---|---|---|---|---|\n| 1 | Plot 7 Mill Lane | 20 | 10 | 9:00-10:00 |\n"
    text += "| 2 | Hardware 24 | 40 | 30 | - |\n"
    places = read_tables(text).places
    assert [(p.label, p.x, p.y) for p in places] == [("Plot 7 Mill Lane", 10.0, 20.0), ("Hardware 24", 30.0, 40.0)]
    assert places[0].window == (540.0, 600.0)


def test_a_tab_sheet_named_by_its_address_column_with_phones_and_notes() -> None:
    text = (
        "Ref\tPhone\tNorthing\tEasting\tLocation\tNotes\n"
        "A1\t01632 960111\t5\t95\tBlock 3\tside door\n"
        "A2\t01632 960222\t81\t22\tFlat 12 Beacon Court\t\n"
        "A3\t01632 960333\t62\t14\tThe Granary\tring twice\n"
    )
    assert _rows(text) == [("Block 3", 95.0, 5.0), ("Flat 12 Beacon Court", 22.0, 81.0), ("The Granary", 14.0, 62.0)]


def test_a_semicolon_sheet_with_a_name_column_after_an_id() -> None:
    text = "id;site;easting;northing;contact\n7;Yard 2;50;50;Kev\n8;Unit 5 Leeds Road;62;71;Sue\n"
    text += "9;Hollis Garage;55;12;\n"
    assert _rows(text) == [("Yard 2", 50.0, 50.0), ("Unit 5 Leeds Road", 62.0, 71.0), ("Hollis Garage", 55.0, 12.0)]


def test_a_name_column_that_repeats_gives_way_to_one_that_tells_rows_apart() -> None:
    text = "| Customer | Site | x | y |\n|---|---|---|---|\n| Acme | North gate | 1 | 2 |\n"
    text += "| Acme | South gate | 5 | 6 |\n| Bolt | Main | 9 | 9 |\n"
    assert [label for label, _, _ in _rows(text)] == ["North gate", "South gate", "Main"]


def test_a_table_that_pairs_pickups_with_drops_is_planned_with_the_order() -> None:
    text = (
        "Courier from the Depot and back, shortest total.\n\n"
        "order,kind,place,x,y\n-,depot,Depot,0,0\nK1,collect,Mill,1,5\nK1,deliver,Farm,8,2\n"
        "K2,collect,Shop,4,4\nK2,deliver,School,9,9\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    rules = {(c.before, c.after) for c in result.spec.constraints if c.kind == "precedence"}
    assert rules == {("Mill", "Farm"), ("Shop", "School")}


def test_a_sheet_row_may_drop_its_empty_last_cells() -> None:
    text = "site\tx\ty\tphone\taccess\nRose Cottage\t70\t66\t07700 900290\tdog!\n7 Abbey Close\t55\t80\n"
    text += "2 The Mews\t62\t40\t07700 900002\n"
    assert _rows(text) == [("Rose Cottage", 70.0, 66.0), ("7 Abbey Close", 55.0, 80.0), ("2 The Mews", 62.0, 40.0)]


def test_a_phone_in_brackets_does_not_make_a_sheet_row_prose() -> None:
    text = "client;tel;east;north;from;until\nBistro 21;(555) 201-8870;12;19;8:00 AM;9:45 AM\n"
    text += "Mrs. Ivanova;(555) 201-7723;52;52;;\n"
    places = read_tables(text).places
    assert [(p.label, p.x, p.y) for p in places] == [("Bistro 21", 12.0, 19.0), ("Mrs. Ivanova", 52.0, 52.0)]
    assert places[0].window == (480.0, 585.0) and places[1].window is None


def test_a_space_typed_table_with_numbered_rows_and_a_column_the_text_defines() -> None:
    text = "Stop 0 is the depot; w_j is the demand of stop j.\n\n  j    x    y   w_j\n  0   10   20     -\n"
    text += "  1   30   40     5\n  2   50   10     2\n"
    places = read_tables(text).places
    assert [(p.label, p.x, p.y, p.demand) for p in places] == [
        ("0", 10.0, 20.0, None),
        ("1", 30.0, 40.0, 5.0),
        ("2", 50.0, 10.0, 2.0),
    ]


def test_letters_the_text_defines_as_coordinates_are_coordinates() -> None:
    text = "(a = x, b = y)\n| Name | a | b |\n|---|---|---|\n| Quay | 3 | 4 |\n| Fort | 5 | 6 |\n"
    assert _rows(text) == [("Quay", 3.0, 4.0), ("Fort", 5.0, 6.0)]


def test_a_column_of_coordinate_pairs_under_any_header() -> None:
    text = (
        "| Client | Spot | Boxes |\n|---|---|---|\n| Hill Farm | x:4 y:7 | 12 boxes |\n| Mill 2 | x:9 y:1 | 1 box |\n"
    )
    text += "| Quay | (3, 8) | 2 boxes |\n"
    assert _rows(text) == [("Hill Farm", 4.0, 7.0), ("Mill 2", 9.0, 1.0), ("Quay", 3.0, 8.0)]


def test_no_coordinate_is_read_from_a_cell_with_words() -> None:
    text = "| Hill Farm | 4 | 7 portions |\n| Mill 2 | 9 | 1 portion |\n"
    assert _rows(text) == []


def test_position_words_before_or_after_an_axis_name_a_coordinate_column() -> None:
    text = "| Ref | Grid X | Grid Y | Last order (€) | Outlet |\n|---|--:|--:|--:|---|\n"
    text += "| 1 | 50 | 50 | – | Main Yard |\n| 2 | 78 | 61 | 1,240 | Store 12 |\n| 3 | 22 | 70 | 860 | Store 3 |\n"
    assert _rows(text) == [("Main Yard", 50.0, 50.0), ("Store 12", 78.0, 61.0), ("Store 3", 22.0, 70.0)]
    text = "name,x_position,y_position\nA,1,2\nB,3,4\n"
    assert _rows(text) == [("A", 1.0, 2.0), ("B", 3.0, 4.0)]


def test_a_notes_column_gives_sentences_and_the_rows_are_no_prose() -> None:
    text = (
        "Shortest loop from the Yard please.\n\n"
        "client;east;north;tel;remarks\nYard;50;50;01632 960123;\nBaxter 2;62;71;01632 960451;open after 2\n"
        "Old Mill;38;80;01632 960002;-\n\nThanks!"
    )
    reading = read_tables(text)
    assert [p.label for p in reading.places] == ["Yard", "Baxter 2", "Old Mill"]
    assert reading.prose == ["Baxter 2: open after 2"]
    assert without_tables(text).splitlines() == ["Shortest loop from the Yard please.", "", *[""] * 4, "", "Thanks!"]


def test_pickup_and_drop_rows_become_sentences_once_tables_hand_prose_on(monkeypatch: pytest.MonkeyPatch) -> None:
    text = (
        "order|kind|place|x|y\n|---|---|---|---|---|\n|-|depot|Depot|0|0|\n|K1|collect|Mill 3|1|5|\n"
        "|K1|deliver|Farm|8|2|\n|K2|collect|Shop|4|4|\n|K2|deliver|School 9|9|9|\n"
    ).replace("order|kind|place|x|y", "|order|kind|place|x|y|")
    monkeypatch.setattr(tables, "PAIRS_HANDED_ON", False)
    assert [p.label for p in read_tables(text).places][1:3] == ["K1", "K1"]  # asked about, not planned
    monkeypatch.setattr(tables, "PAIRS_HANDED_ON", True)
    reading = read_tables(text)
    assert [p.label for p in reading.places] == ["Depot", "Mill 3", "Farm", "Shop", "School 9"]
    assert reading.prose == ["pick up at Mill 3 and deliver to Farm", "pick up at Shop and deliver to School 9"]
