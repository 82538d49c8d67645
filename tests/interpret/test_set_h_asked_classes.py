"""Classes set_h's asked cases showed, each with variants written here: "start + finish at", single-letter
E/N headers with units and {"e": .., "n": ..} keys, a depot record under a "base" key, a label with a note
in brackets ("Rifugio Alpe (hut)"), "our house" as home, "stay at home on one or two of those days", a row
naming a person by where they are from, weekday-named bases with "night", numbered weekday lists, "from the
Pathology Lab" for Lab, snake_case keys in prose, provinces as qualifiers, "No bus route may be longer",
"the bowser holds", "max 8 pallets on each", "capacity_crates" and ", Position 4/7" after an amount."""

from __future__ import annotations

import json

import pytest

from app.interpret.builtin import interpret
from app.interpret.gazetteer import candidates, fold, index
from app.interpret.realplaces import find_places
from app.interpret.regions import REGION_ANCHORS
from tests.interpret.reading import labels_of as _labels
from tests.interpret.reading import spec_of as _spec

POINTS = [("Alder", 4, 9), ("Birch Row", 12, 3), ("Cobble Yard", 7, 14), ("Dunmore", 15, 11)]


@pytest.mark.parametrize("joint", ["start + finish at", "start+end at", "start & finish at", "start n end at"])
def test_start_and_finish_joined_by_a_symbol(joint: str) -> None:
    rows = "\n".join(f"- {name} {x},{y}" for name, x, y in POINTS)
    spec = _spec(f"van run today, {joint} the yard (1,1)\n{rows}\nshortest loop pls")
    assert spec.routes.start == "yard" and not spec.routes.open_end


@pytest.mark.parametrize("unit", ["", " (km)", " (mi)"])
def test_single_letter_east_north_headers(unit: str) -> None:
    rows = "\n".join(f"| {name} | {x} | {y} |" for name, x, y in POINTS)
    text = (
        f"We start and end at Camp. Shortest loop.\n| Place | E{unit} | N{unit} |\n|---|---|---|\n"
        f"| Camp | 0 | 0 |\n{rows}"
    )
    spec = _spec(text)
    at = {loc.label: (loc.x, loc.y) for loc in spec.locations}
    assert at["Birch Row"] == (12, 3) and at["Camp"] == (0, 0)


@pytest.mark.parametrize("key", ["base", "depot", "home"])
def test_json_records_with_east_north_keys_and_a_named_base(key: str) -> None:
    data = {
        key: {"name": "Yard West", "coords": {"e": 2.5, "n": 1.0}},
        "jobs": [{"site": name, "coords": {"e": x, "n": y}} for name, x, y in POINTS],
    }
    text = f"Least driving please. I leave from {key} and go back to {key} after.\n{json.dumps(data, indent=1)}"
    spec = _spec(text)
    assert spec.routes.start == "Yard West"
    assert {loc.label: (loc.x, loc.y) for loc in spec.locations}["Dunmore"] == (15, 11)


@pytest.mark.parametrize("note,prose", [("hut", "the hut"), ("farm", "Lower Hill (the farm)"), ("b&b", "the b&b")])
def test_a_note_in_brackets_after_a_label_is_another_name(note: str, prose: str) -> None:
    rows = "\n".join(f"{name}: {x}, {y}" for name, x, y in POINTS)
    text = f"We stay at {prose} and walk out and back each of 2 days, least walking.\nLower Hill ({note}): 9, 9\n{rows}"
    spec = _spec(text)
    assert spec.routes.start == "Lower Hill" and spec.routes.count == 2
    assert "Lower Hill" in _labels(spec)


@pytest.mark.parametrize("dwelling", ["our house", "my flat", "the cottage"])
def test_home_is_the_one_dwelling(dwelling: str) -> None:
    rows = "\n".join(f"   {name} - {x}, {y}" for name, x, y in POINTS)
    text = f"We always sleep at home, {dwelling} is at 20, 20. Three days of visits, fewest miles.\n{rows}"
    spec = _spec(text)
    assert spec.routes.start is not None and spec.routes.start.lower().endswith(dwelling.split()[-1])


def test_home_as_an_adjective_is_no_place() -> None:
    rows = "\n".join(f"- {name}: x={x} y={y}" for name, x, y in POINTS)
    text = (
        f"Subject: home visits on Thursday\nI leave from my flat and end at the Surgery, no need to go back home.\n"
        f"- Flat: x=1 y=1\n{rows}\n- Surgery: x=20 y=20\nLeast driving."
    )
    spec = _spec(text)
    assert spec.routes.start == "Flat" and spec.routes.end == "Surgery"


@pytest.mark.parametrize(
    "leeway",
    [
        "if it works out better to stay at home on one or two of those days that is fine",
        "we could stay home for a day or two of them if it is shorter",
    ],
)
def test_staying_home_on_some_days_allows_empty_days(leeway: str) -> None:
    rows = "\n".join(f"{name} - {x}, {y}" for name, x, y in POINTS)
    spec = _spec(f"We sleep at Home (0, 0). We have 3 days free next week, but {leeway}. Fewest miles.\n{rows}")
    assert spec.routes.count == 3 and spec.routes.empty_allowed


@pytest.mark.parametrize("row", ["Bill from the bowls club", "Ann at the post office", "Joe of the parish council"])
def test_a_row_naming_a_person_by_where_they_are(row: str) -> None:
    text = f"We always start and end at Home (0, 0). Shortest loop.\nFriends:\n   {row} — 6, 2\n   Hendersons — 3, 8\n"
    spec = _spec(text)
    assert row in _labels(spec) and spec.routes.start == "Home"


@pytest.mark.parametrize("first,second", [("Friday", "Saturday"), ("Monday", "Tuesday")])
def test_a_weekday_night_at_a_hotel_is_that_days_base(first: str, second: str) -> None:
    text = (
        f"{first} night I'm at the Grand Hotel, so {first}'s loop starts and ends there; on {second} I've moved to "
        f"the Ivy Inn and {second}'s loop starts and ends there. Least km in total.\n"
        "Grand Hotel (2, 3), Ivy Inn (14, 10), the cake maker (5, 8), the florist (1, 11), the DJ (16, 15)."
    )
    routes = _spec(text).routes
    assert [(r.start, r.end) for r in routes.each or []] == [("Grand Hotel", "Grand Hotel"), ("Ivy Inn", "Ivy Inn")]


@pytest.mark.parametrize("enumerator", ["1)", "1.", "a)"])
def test_a_numbered_list_of_weekdays_with_bases(enumerator: str) -> None:
    second, third = ("2)", "3)") if enumerator == "1)" else ("2.", "3.") if enumerator == "1." else ("b)", "c)")
    text = (
        f"3 days for our sales rep:\n{enumerator} Monday – he sleeps in Hotel North, start and finish there\n"
        f"{second} Tuesday – Hotel South, start and finish there\n{third} Wednesday – again Hotel North\n"
        "Hotel North – (20, 30)\nHotel South – (60, 25)\nKlient A – (28, 42)\nKlient B – (12, 22)\n"
        "Klient C – (55, 40)\nKlient D – (70, 15)\nEvery client once, minimum km."
    )
    each = _spec(text).routes.each or []
    assert [r.start for r in each] == ["Hotel North", "Hotel South", "Hotel North"]


@pytest.mark.parametrize("said", ["from the Pathology Lab", "from the Central Lab", "out of the Main Lab"])
def test_a_capitalised_word_before_a_known_label(said: str) -> None:
    rows = "\n".join(f"{name}: {x},{y}" for name, x, y in POINTS)
    spec = _spec(f"Plan the runs (as many as needed) {said}, each under 40 km, least km.\n\nLab: 0,0\n{rows}")
    assert spec.routes.start == "Lab"


@pytest.mark.parametrize("key", ["home_base", "start_city", "depot_town"])
def test_snake_case_keys_read_as_words(key: str) -> None:
    text = f"plan:\n  {key}: Toronto\n  number_of_trips: 2\n  cities:\n    - Ottawa\n    - Montreal\n    - Kingston\n"
    spec = _spec(text)
    assert spec.routes.start == "Toronto" and spec.routes.count == 2


def test_every_region_anchor_is_in_the_gazetteer() -> None:
    regions = index().regions
    for country, named in REGION_ANCHORS.items():
        for names, anchor in named.items():
            assert any(c.country == country for c, _ in candidates(anchor)), anchor
            assert all(fold(n) in regions for n in names), names


@pytest.mark.parametrize(
    "text,expected",
    [
        ("Kingston, Ontario and Hamilton, ON", [("Kingston", "Ontario"), ("Hamilton", "ON")]),
        ("Perth (Western Australia) then Siena, Tuscany", [("Perth", "Western Australia"), ("Siena", "Tuscany")]),
        ("Sydney, Victoria, Melbourne", [("Sydney", None), ("Victoria", None), ("Melbourne", None)]),
    ],
)
def test_provinces_qualify_towns_they_hold(text: str, expected: list[tuple[str, str | None]]) -> None:
    assert [(m.name, m.qualifier) for m in find_places(text)] == expected


def test_a_town_qualified_by_its_province_is_no_extra_stop() -> None:
    text = "Round trip from Toronto by great circle: Kingston, Ontario; London, Ontario; Windsor, Ontario."
    spec = _spec(text)
    assert _labels(spec) == {"Toronto", "Kingston", "London", "Windsor"}
    london = next(loc for loc in spec.locations if loc.label == "London")
    assert london.lon is not None and london.lon < -80  # London, Ontario, not London, England


@pytest.mark.parametrize("vehicle", ["bus", "school bus", "delivery"])
def test_no_route_of_a_named_kind_may_be_longer(vehicle: str) -> None:
    rows = "\n".join(f"{name}: {x}, {y}" for name, x, y in POINTS)
    text = (
        f"3 buses from the School and back. No {vehicle} route may be longer than 40 miles. Least miles.\n"
        f"School: 10, 10\n{rows}"
    )
    spec = _spec(text)
    assert [c.limit for c in spec.constraints if c.kind == "max_route_length"] == [40]


@pytest.mark.parametrize("thing,unit", [("bowser", "litres"), ("trailer", "kg"), ("cart", "crates")])
def test_the_subject_that_holds_an_amount_is_the_vehicle(thing: str, unit: str) -> None:
    rows = "\n".join(f"{name} — {x}, {y} — needs {3 + i * 100} {unit}" for i, (name, x, y) in enumerate(POINTS))
    text = f"The {thing} holds 1000 {unit}, as many trips as it takes from Base and back.\nBase — 0, 0\n{rows}"
    spec = _spec(text)
    assert [c.capacity for c in spec.constraints if c.kind == "capacity"] == [1000]


def test_a_stop_that_takes_an_amount_is_no_vehicle() -> None:
    text = (
        "Two vans from Depot (0,0), 10 crates each. The Bakery takes 4 crates and Mill Cafe takes 5 crates.\n"
        "Bakery (3, 4)\nMill Cafe (6, 1)\nBarn (2, 7)"
    )
    result = interpret([text])
    spec = result.spec
    assert spec is None or [c.capacity for c in spec.constraints if c.kind == "capacity"] == [10]


@pytest.mark.parametrize(
    "bound", ["max 8 pallets on each", "at most 8 pallets in each", "no more than 8 pallets on each"]
)
def test_a_bound_before_the_amount_each_vehicle_takes(bound: str) -> None:
    rows = "\n".join(f"{name},{x},{y},{1 + i}" for i, (name, x, y) in enumerate(POINTS))
    text = f"Two lorries, {bound}. Both leave from the DC and come back. Min km.\n\nname,x,y,pallets\nDC,0,0,0\n{rows}"
    spec = _spec(text)
    assert [c.capacity for c in spec.constraints if c.kind == "capacity"] == [8]


@pytest.mark.parametrize("key", ["capacity_crates", "capacity_kg", "capacity_in_boxes"])
def test_a_capacity_key_with_its_unit(key: str) -> None:
    data = {
        "vehicle": {"reg": "BX19 KLM", key: 12},
        "start": {"name": "Brewery", "loc": [0, 0]},
        "stops": [{"customer": name, "loc": [x, y], "crates": 2 + i} for i, (name, x, y) in enumerate(POINTS)],
    }
    text = f"one van, as many runs as needed, back to the start each time, least km.\n{json.dumps(data)}"
    spec = _spec(text)
    assert [c.capacity for c in spec.constraints if c.kind == "capacity"] == [12]


@pytest.mark.parametrize("word", ["Position", "Location", "Grid"])
def test_a_position_word_after_the_amount_is_no_name(word: str) -> None:
    rows = "\n".join(f"- {name}: {10 * (i + 1)} kg, {word} {x}/{y}" for i, (name, x, y) in enumerate(POINTS))
    text = f"My van carries max 60 kg per trip, every trip from the Hof (0/0) and back. Least km.\n{rows}"
    spec = _spec(text)
    assert _labels(spec) == {"Hof", *(name for name, _, _ in POINTS)}


@pytest.mark.parametrize("cue", ["We stay at the hut", "We're sleeping in the barn", "We are based at the lodge"])
def test_an_unlisted_base_is_asked_about_not_replaced_by_a_yard(cue: str) -> None:
    text = (
        f"{cue} and walk out and back each of 2 days.\nLower Hill: 9, 9\nAlder: 4, 9\nCobble Yard: 7, 14\nDun: 15, 11"
    )
    result = interpret([text])
    assert result.spec is None and result.question is not None
    assert cue.split()[-1] in result.question
