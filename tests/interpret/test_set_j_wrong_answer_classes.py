"""Classes set_j's first run answered wrongly (or asked about), each with variants written here: a base
named before ", which stands at the origin (0, 0)", slash pairs listed after a comma or "and" (and a slash
pair no place holds asked about), "the longer of our two walks as short as possible", a JSON plan of days
with their bases, names in letters beyond Latin-1 ("Łódź"), "take it off the list" in a follow-up, "drop
the post at X (9, 5)" (a delivery, not a removal), a row's amount corrected in passing, "20 jugs each"
after the depot, orders restated ("the prescription before Mrs Kaur"), "drop them at", and an amount
between a name and its "coordinate" word."""

from __future__ import annotations

import json

import pytest

from app.interpret.accounting import unplaced_pairs
from app.interpret.builtin import interpret
from app.problem.spec import ProblemSpec
from tests.interpret.reading import labels_of as _labels
from tests.interpret.reading import spec_of as _spec

POINTS = [("Alder", 4, 9), ("Birch Row", 12, 3), ("Cobble Yard", 7, 14), ("Dunmore", 15, 11)]


def _orders(spec: ProblemSpec) -> set[tuple[str, str]]:
    return {(c.before, c.after) for c in spec.constraints if c.kind == "precedence"}


@pytest.mark.parametrize("verb", ["stands", "lies", "is"])
@pytest.mark.parametrize("owner", ["its", "their", "the"])
def test_a_base_named_before_which_is_at_the_origin(verb: str, owner: str) -> None:
    rows = "   ".join(f"{name} ({x}, {y})" for name, x, y in POINTS)
    text = (
        f"A robot leaves {owner} Dock, which {verb} at the origin (0, 0), and visits each point once before "
        f"going back to the Dock.\n\n  {rows}\n\nShortest total path?"
    )
    spec = _spec([text])
    assert spec.routes.start == "Dock" and "origin" not in _labels(spec)


@pytest.mark.parametrize("joint", [", ", " and ", " & "])
def test_slash_pairs_listed_one_after_another(joint: str) -> None:
    text = (
        f"I sleep at the Premier Inn. Premier Inn 20/30, Kings Arms 50/38{joint}Lakeside B&B 45/10 (x/y)\n"
        "Hartley & Sons 12/40\nBrennan Farm 30/52\nShortest loop."
    )
    spec = _spec([text])
    at = {loc.label: (loc.x, loc.y) for loc in spec.locations}
    assert at["Kings Arms"] == (50, 38) and at["Lakeside B&B"] == (45, 10)


def test_a_slash_pair_no_place_holds_is_asked_about() -> None:
    spec = ProblemSpec.model_validate(
        {
            "locations": [{"label": "Depot", "x": 0, "y": 0}, {"label": "A", "x": 20, "y": 30}],
            "routes": {"count": 1, "start": "Depot"},
        }
    )
    text = "Depot 0/0, A 20/30, the Kings Arms somewhere 50/38. Ref 2024/117, a 50/50 split, due 14/3."
    assert [pair for pair, _ in unplaced_pairs(text, spec, [])] == ["50/38"]


@pytest.mark.parametrize(
    "said",
    [
        "we want the longer of our two walks to be as short as possible - we don't care about the total",
        "the longer of both rounds should be as short as possible",
        "make the longest of the 2 walks as short as possible",
    ],
)
def test_the_longer_of_our_walks_as_short_as_possible(said: str) -> None:
    rows = "; ".join(f"{name} {x},{y}" for name, x, y in POINTS)
    text = (
        f"My brother and I both start from our house and come back to it; {said}. Streets: {rows}. Our house is at 5,5."
    )
    assert _spec([text]).objective == "longest_route"


@pytest.mark.parametrize("key", ["sleep_and_start", "base", "start_and_end"])
def test_a_json_plan_of_days_with_their_bases(key: str) -> None:
    plan = {
        "days": [{"day": 1, key: "Milan"}, {"day": 2, key: "Florence"}],
        "cities_once_each": ["Turin", "Genoa", "Bologna", "Pisa", "Siena"],
        "goal": "least total great-circle distance",
    }
    each = _spec([f"Two-day recce, great-circle km:\n{json.dumps(plan, indent=2)}"]).routes.each or []
    assert [(r.start, r.end) for r in each] == [("Milan", "Milan"), ("Florence", "Florence")]


@pytest.mark.parametrize("towns", [["Łódź", "Kraków", "Gdańsk"], ["Białystok", "Częstochowa", "Lublin"]])
def test_names_in_letters_beyond_latin_1(towns: list[str]) -> None:
    text = (
        f"I start in Warsaw and visit {', '.join(towns)} and Poznań, no need to come back. Shortest, as the crow flies."
    )
    assert _labels(_spec([text])) == {"Warsaw", "Poznań", *towns}


@pytest.mark.parametrize("closed", ["is closed both days", "has shut for good", "is cancelled"])
def test_take_it_off_the_list_drops_the_place_just_named(closed: str) -> None:
    first = "Two days from home and back, least driving. Home is (0, 0):\n" + ", ".join(
        f"{name} ({x}, {y})" for name, x, y in POINTS
    )
    second = f"Ah, two changes: Birch Row {closed} so take it off the list, and add the vet at (4, -6)."
    labels = _labels(_spec([first, second]))
    assert "Birch Row" not in labels and "vet" in labels and "Alder" in labels


@pytest.mark.parametrize("goods", ["the internal post", "the big parcel from Mum", "the spare keys"])
def test_drop_goods_at_a_place_is_a_visit_not_a_removal(goods: str) -> None:
    text = (
        "I leave the Depot (0, 0) and finish at home (14, 9). On the way:\n- see Alder (3, 8)\n"
        f"- drop {goods} at the Admin Annex (9, 5)\n- call at Dunmore (6, -3)\nShortest."
    )
    assert "Admin Annex" in _labels(_spec([text]))


@pytest.mark.parametrize("correction", ["sorry, make that 7", "oops, I meant 7", "no, 7"])
def test_a_rows_amount_corrected_in_passing(correction: str) -> None:
    text = (
        "My van fits 20 jugs, at most 3 runs from my yard and back. Yard at (0, 0).\n"
        f"Gym (2, 3) - 8 jugs\nClinic (5, 1) - 4 jugs\nHall (-3, 4) - 3 jugs, {correction}, the caretaker texted\n"
        "School (-4, -1) - 9 jugs"
    )
    demand = {loc.label: loc.demand for loc in _spec([text]).locations}
    assert demand["Hall"] == 7 and demand["Gym"] == 8


def test_a_correction_not_read_is_asked_about() -> None:
    text = (
        "Two vans from Yard (0,0), 20 jugs each.\nGym (2, 3) - 8 jugs\nClinic (5, 1) - 4 jugs\n"
        "Hall (-3, 4) - 3 jugs, the caretaker says make that 7 later\nSchool (-4, -1) - 9 jugs"
    )
    result = interpret([text])
    assert result.spec is None and result.question is not None and "make that 7" in result.question


@pytest.mark.parametrize("unit", ["jugs", "crates", "baskets"])
def test_an_amount_each_after_the_depot_is_the_vans(unit: str) -> None:
    rows = "\n".join(f"{name} ({x}, {y}) - {2 + i} {unit}" for i, (name, x, y) in enumerate(POINTS))
    spec = _spec([f"Two vans from Yard (0,0), 20 {unit} each. Least km.\n{rows}"])
    assert {loc.label: loc.demand for loc in spec.locations}["Yard"] == 0
    assert [c.capacity for c in spec.constraints if c.kind == "capacity"] == [20]


@pytest.mark.parametrize(
    "rule,expected",
    [
        ("the prescription before Mrs Kaur", {("Boots", "Mrs Kaur")}),
        ("the lawyer first, as I said", {("Boots", "Mrs Kaur")}),
    ],
)
def test_an_order_restated_in_other_words(rule: str, expected: set[tuple[str, str]]) -> None:
    text = (
        "I leave the Hospital at (0, 0) and finish at my flat at (14, 9). On the way:\n"
        "- collect a prescription at Boots (6, -3) and take it to Mrs Kaur (2, 10)\n- see the Lawyer (3, 3)\n"
        f"The prescription has to be picked up first, and {rule}. Shortest total distance please."
    )
    result = interpret([text])
    if "lawyer" in rule:  # the Lawyer is in no order: the clause rules something nobody read
        assert result.spec is None and result.question is not None
    else:
        assert result.spec is not None, result.question
        assert _orders(result.spec) == expected


@pytest.mark.parametrize("verb", ["drop them at", "hand them to", "leave them at", "give them to"])
def test_goods_picked_up_and_left_elsewhere(verb: str) -> None:
    text = (
        "I start at the Depot (0, 0) and come back. Pick up the samples at Riverside Clinic (3, 8) and "
        f"{verb} the Central Lab (11, 2). Also see Alder (5, 5). Shortest."
    )
    assert _orders(_spec([text])) == {("Riverside Clinic", "Central Lab")}


@pytest.mark.parametrize("unit", ["basket", "baskets", "trays"])
def test_an_amount_between_the_name_and_its_coordinate_word(unit: str) -> None:
    rows = "\n".join(f"{name} - {3 + i} {unit}, coordinate {x}, {y}" for i, (name, x, y) in enumerate(POINTS))
    text = f"2 cars from the bakery and back, in one car fit maximum 20 {unit}. Bakery coordinate is 0, 0.\n{rows}"
    spec = _spec([text])
    assert {loc.label: loc.demand for loc in spec.locations if loc.label != "Bakery"} == {
        "Alder": 3,
        "Birch Row": 4,
        "Cobble Yard": 5,
        "Dunmore": 6,
    }
