"""JSON and YAML records whose keys are not ours: a record is a mapping with one coordinate pair, named by
its most name-like field (or its key in a mapping of places); the record of a depot-like key, or the one
record beside a list of visits, is the depot; phones, codes and addresses are attributes, never places."""

from __future__ import annotations

from app.interpret.builtin import interpret
from app.interpret.locations import read_locations
from app.interpret.structured import prose_line, read_structured


def _places(text: str) -> dict[str, tuple[float | None, float | None, str | None]]:
    return {p.label: (p.x, p.y, p.role) for p in read_locations(text).book}


def test_yaml_records_named_by_a_label_field_under_a_position_key() -> None:
    text = (
        "Please plan this.\n\n"
        "garage:\n  label: Bus Garage\n  coordinates: [5, 6]\n"
        "calls:\n  - label: Elm Farm\n    coordinates: [10, 20]\n  - label: Birch Lodge\n    coordinates: [30, 40]\n"
        "  - label: Ash Mill\n    coordinates: [15, 35]\n"
    )
    assert _places(text) == {
        "Bus Garage": (5.0, 6.0, "depot"),
        "Elm Farm": (10.0, 20.0, None),
        "Birch Lodge": (30.0, 40.0, None),
        "Ash Mill": (15.0, 35.0, None),
    }


def test_json_records_named_by_codes_and_their_phones_are_no_places() -> None:
    text = (
        '{"start": {"id": "DC-7", "position": [0, 0]}, "orders": ['
        '{"ref": "R-11", "position": [3, 4], "mobile": "0712 345 678"},'
        '{"ref": "R-12", "position": [6, 8], "mobile": "0712 345 679"},'
        '{"ref": "R-13", "position": [9, 1], "mobile": "0712 345 680"}]}'
    )
    assert _places(text) == {
        "DC-7": (0.0, 0.0, "depot"),
        "R-11": (3.0, 4.0, None),
        "R-12": (6.0, 8.0, None),
        "R-13": (9.0, 1.0, None),
    }


def test_a_name_field_wins_over_a_code_and_a_nested_x_y_is_a_position() -> None:
    text = (
        '{"hq": {"title": "Head Office", "where": {"X": 1, "Y": 2}, "opens": "07:30"},'
        ' "stops": [{"code": "T-1", "client": "Acme Tools", "where": {"X": 5, "Y": 5}, "ready": "09:00"},'
        ' {"code": "T-2", "client": "Bolt Bros", "where": {"X": 7, "Y": 1}, "ready": "10:00"}]}'
    )
    reading = read_structured(text)
    assert reading is not None
    assert [(p.label, p.x, p.y, p.role) for p in reading.places] == [
        ("Head Office", 1.0, 2.0, "depot"),
        ("Acme Tools", 5.0, 5.0, None),
        ("Bolt Bros", 7.0, 1.0, None),
    ]
    assert reading.places[1].window == (540.0, float("inf"))
    assert "opens: 07:30" in reading.prose  # a depot's times are the routes' own, for the prose readers


def test_a_mapping_of_names_to_coordinates() -> None:
    text = (
        '{"depots": {"North Yard": {"east": 10, "north": 90}},'
        ' "shops": {"Shop 4": {"east": 20, "north": 30}, "Corner 12": {"east": 40, "north": 60}}}'
    )
    assert _places(text) == {
        "North Yard": (10.0, 90.0, "depot"),
        "Shop 4": (20.0, 30.0, None),
        "Corner 12": (40.0, 60.0, None),
    }


def test_a_mapping_of_records_without_names_is_named_by_its_keys() -> None:
    text = "```yaml\nhome: {name: Cottage, at: [1, 1]}\nsites:\n  Quarry 2: {at: [4, 5]}\n  Lake 7: {at: [8, 2]}\n```"
    assert _places(text) == {"Cottage": (1.0, 1.0, "depot"), "Quarry 2": (4.0, 5.0, None), "Lake 7": (8.0, 2.0, None)}


def test_a_base_position_beside_its_name_and_a_stop_called_depot_is_a_stop() -> None:
    text = (
        "request:\n  home: Farmhouse\n  home_pos: [12, 14]\n  calls:\n"
        "    - client: Old Depot Road 3\n      coords: [1, 2]\n      id: 5531\n"
        "    - client: Weir Cottage\n      coords: [20, 22]\n      id: 5532\n      remark: only before noon\n"
    )
    reading = read_structured(text)
    assert reading is not None
    assert [(p.label, p.x, p.y, p.role) for p in reading.places] == [
        ("Farmhouse", 12.0, 14.0, "depot"),
        ("Old Depot Road 3", 1.0, 2.0, None),
        ("Weir Cottage", 20.0, 22.0, None),
    ]
    assert "Weir Cottage: only before noon" in reading.prose  # a note reaches the prose readers as a sentence
    assert not any("5531" in line for line in reading.prose)


def test_the_one_record_beside_a_list_of_visits_is_the_depot() -> None:
    text = (
        "office:\n  name: Town Office\n  pos: [50, 50]\nrounds:\n"
        "  - who: Mrs. Bell\n    pos: [10, 10]\n    address: 4 Mill Row\n"
        "  - who: Dr. Stone\n    pos: [20, 80]\n    address: 9 Hill Top\n"
    )
    assert _places(text) == {
        "Town Office": (50.0, 50.0, "depot"),
        "Mrs. Bell": (10.0, 10.0, None),
        "Dr. Stone": (20.0, 80.0, None),
    }


def test_a_coordinate_pair_under_a_depot_key_beside_a_list() -> None:
    text = "base: [7, 3]\nweeks: 1\npatients:\n  - {patient: Ann Lee, at: [1, 9]}\n  - {patient: Bo Chan, at: [5, 2]}\n"
    assert _places(text) == {"base": (7.0, 3.0, "depot"), "Ann Lee": (1.0, 9.0, None), "Bo Chan": (5.0, 2.0, None)}


def test_unnamed_records_are_asked_about_not_numbered() -> None:
    text = "Shortest loop from the first one please.\n"
    text += '{"points": [{"pos": [1, 2]}, {"pos": [3, 4]}, {"pos": [5, 1]}]}'
    result = interpret([text])
    assert result.spec is None and result.question


def test_a_record_with_two_positions_is_asked_about() -> None:
    text = (
        "Courier run from the Hub (0, 0), shortest route.\n"
        '{"parcels": [{"name": "P1", "pickup": [1, 2], "drop": [5, 6]},'
        ' {"name": "P2", "pickup": [3, 1], "drop": [7, 7]}]}'
    )
    result = interpret([text])
    assert result.spec is None and result.question


def test_a_unit_in_a_key_follows_the_number() -> None:
    assert prose_line("speed_km_per_h", 40) == "speed: 40 km per h"
    assert prose_line("service_mins", 12) == "service: 12 mins"
    assert prose_line("max_shift_distance", 70) == "max shift distance: 70"
    assert prose_line("plan_date", "2024-01-02") == "plan date: 2024-01-02"


def test_a_schedule_of_dated_items_is_one_day_each() -> None:
    text = (
        '{"plan": [{"date": "Mon 3rd", "hotel": "Inn A"}, {"date": "Tue 4th", "hotel": "Inn B"}],'
        ' "hotels": {"Inn A": {"x": 0, "y": 0}, "Inn B": {"x": 50, "y": 50}},'
        ' "sights": {"Tower": {"x": 10, "y": 5}, "Bridge": {"x": 45, "y": 40}}}'
    )
    reading = read_structured(text)
    assert reading is not None
    assert reading.prose[:2] == ["day 1 (Mon 3rd): hotel: Inn A", "day 2 (Tue 4th): hotel: Inn B"]


def test_an_unnamed_number_the_text_calls_a_load_is_the_demand() -> None:
    text = (
        "Each truck takes at most 10 crates.\n"
        "```yaml\ndepot: {name: Mill, at: [0, 0]}\nshops:\n  Baker: {at: [1, 2], crates: 4}\n"
        "  Grocer: {at: [3, 3], crates: 5}\n```"
    )
    book = read_locations(text).book
    assert [(p.label, p.demand) for p in book] == [("Mill", None), ("Baker", 4.0), ("Grocer", 5.0)]


def test_an_unnamed_number_nobody_speaks_of_stays_an_attribute() -> None:
    text = "```yaml\ndepot: {name: Mill, at: [0, 0]}\nshops:\n"
    text += "  Baker: {at: [1, 2], floor: 4}\n  Grocer: {at: [3, 3], floor: 5}\n```"
    assert [p.demand for p in read_locations(text).book] == [None, None, None]


def test_a_count_inside_a_mapping_is_the_count_of_its_key() -> None:
    text = (
        '{"trucks": {"number": 3, "make": "Ford"}, "base": {"name": "Mill", "xy": [0, 0]},'
        ' "drops": [{"name": "A", "xy": [1, 1]}, {"name": "B", "xy": [2, 2]}, {"name": "C", "xy": [3, 1]}]}'
    )
    reading = read_structured(text)
    assert reading is not None
    assert reading.prose[:2] == ["trucks: 3", "make: Ford"]
    result = interpret([text])
    assert result.spec is not None and result.spec.routes.count == 3 and result.spec.routes.start == "Mill"


def test_position_keys_the_text_defines() -> None:
    text = (
        '{"units": "E = x, N = y", "yard": {"name": "Works", "pos": {"E": 1, "N": 2}},'
        ' "lamps": [{"site": "Lamp 4", "pos": {"E": 5, "N": 6}}, {"site": "Lamp 9", "pos": {"E": 7, "N": 3}}]}'
    )
    assert _places(text) == {"Works": (1.0, 2.0, "depot"), "Lamp 4": (5.0, 6.0, None), "Lamp 9": (7.0, 3.0, None)}


def test_a_list_of_rules_is_one_sentence_a_line() -> None:
    text = (
        '{"base": {"id": "B", "pos": [0, 0]}, "sites": [{"id": "S1", "pos": [1, 1]}, {"id": "S2", "pos": [2, 2]}],'
        ' "rules": ["S1 on day 2 (closed on day 1)", "S2 before S1 please"], "tags": ["a", "b"]}'
    )
    reading = read_structured(text)
    assert reading is not None
    assert reading.prose == ["S1 on day 2 (closed on day 1)", "S2 before S1 please", "tags: a, b"]


def test_a_record_without_a_readable_position_is_asked_about_never_dropped() -> None:
    listed = (
        '{"depot": {"name": "D", "pos": [0, 0]},'
        ' "stops": [{"name": "A", "pos": [1, 2]}, {"name": "B", "pos": [5]}, {"name": "C", "pos": [3, 4]}]}'
    )
    keyed = "stops:\n  Mill: {at: [1, 2], boxes: 3}\n  Farm: {at: [3, 4], boxes: 1}\n  Quay: {boxes: 2}\n"
    for text, missing in ((listed, "B"), (keyed, "Quay")):
        reading = read_structured(text)
        assert reading is not None and any(p.label == missing and not p.located for p in reading.places)
        result = interpret(["Shortest loop from the first place.\n" + text])
        assert result.spec is None and result.question


def test_a_mapping_unlike_its_sibling_records_is_no_place() -> None:
    text = "stops:\n  Mill: {at: [1, 2]}\n  Farm: {at: [3, 4]}\n  meta: {units: km}\n"
    reading = read_structured(text)
    assert reading is not None and [p.label for p in reading.places] == ["Mill", "Farm"]
