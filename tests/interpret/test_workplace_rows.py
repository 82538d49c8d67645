"""Shapes from set_l's first run (people at work), each a class checked on generated variants: role notes
in a name's brackets ("Office (start/end)"), dotted leaders, a unit number before a site ("Unit 3, Mill
Yard"), a number ending a name before a comma pair ("Pump Stn 3   4, 9"), a day's legs as JSON fields,
amounts in two units of one kind, titles with and without their point, and cancellations of "St." names."""

from __future__ import annotations

import json
import random

import pytest

from app.interpret.builtin import interpret
from tests.interpret.reading import labels_of, spec_of

_SITES = ["Whitegate Farm", "St. Anne's Primary", "Holt & Sons Ltd", "Brook End Mill", "Kirkby's Garage"]


@pytest.mark.parametrize("note", ["start/end", "start & end", "depot", "base", "start and finish", "home base"])
def test_a_role_in_brackets_names_the_depot(note: str) -> None:
    rows = "\n".join(
        f"| {n} | {x} | {y} |" for n, x, y in zip(_SITES, (12, 10, -6, 1, 8), (3, 8, 11, 14, -7), strict=True)
    )
    text = f"Round trip, fewest km.\n\n| Site | x | y |\n|---|---|---|\n| Office ({note}) | 0 | 0 |\n{rows}\n"
    spec = spec_of(text)
    assert spec.routes.start == "Office" and labels_of(spec) == {"Office", *_SITES}


@pytest.mark.parametrize("seed", range(4))
def test_dotted_leaders_and_unit_numbers(seed: int) -> None:
    rng = random.Random(seed)
    names = [*rng.sample(_SITES, 3), "Unit 3, Mill Yard", "Pier 3"]
    points = {n: (rng.randint(-20, 20), rng.randint(-20, 20)) for n in names}
    width = max(len(n) for n in names) + 3
    rows = "\n".join(
        f"  {n} {'.' * (width - len(n)) if i % 2 else '.'} {x}, {y}" for i, (n, (x, y)) in enumerate(points.items())
    )
    spec = spec_of(f"Start and end at Home.\nHome: 0, 0\nCustomers (x, y in km):\n{rows}\n")
    at = {loc.label: (loc.x, loc.y) for loc in spec.locations}
    assert at == {"Home": (0, 0), **points}


def test_a_row_with_marks_no_reader_knows_is_asked_about() -> None:
    text = "Round trip from Home.\nHome: 0, 0\n  Abbey Farm ~~ 5, 6\n  Mrs. Souza: 9, -3\n  Bell Antiques ~ 14, 8\n"
    result = interpret([text])
    assert result.spec is None and result.question and "Abbey Farm" in result.question


@pytest.mark.parametrize("seed", range(3))
def test_a_number_ending_a_name_before_a_comma_pair(seed: int) -> None:
    rng = random.Random(seed)
    names = ["Pump Stn 3", "Meter Pit 9", "Sluice Gate 12", "Valve V-17"]
    points = {n: (rng.randint(-12, 12), rng.randint(-12, 12)) for n in names}
    rows = "\n".join(f"  {n:<18}{x}, {y}" for n, (x, y) in points.items())
    spec = spec_of(f"Two crews from the Works Yard and back.\nPositions (km east, km north of the Works Yard):\n{rows}")
    at = {loc.label: (loc.x, loc.y) for loc in spec.locations}
    assert {n: at[n] for n in names} == points


@pytest.mark.parametrize(("start_key", "end_key"), [("from", "to"), ("start", "end"), ("depart", "arrive")])
def test_json_legs_give_each_day_its_start_and_end(start_key: str, end_key: str) -> None:
    legs = [("Home", "Hotel L"), ("Hotel L", "Station Inn"), ("Station Inn", "Home")]
    data = {
        "legs": [
            {"day": d, start_key: a, end_key: b}
            for d, (a, b) in zip(("Thu 12th", "Fri 13th", "Sat 14th"), legs, strict=True)
        ],
        "places": {
            "Home": [0, 0],
            "Hotel L": [30, 10],
            "Station Inn": [45, -15],
            "A": [8, 7],
            "B": [22, 3],
            "C": [40, -20],
        },
    }
    spec = spec_of("3-day roadshow, minimise total distance, days in the order listed:\n" + json.dumps(data, indent=1))
    assert spec.routes.each is not None
    assert [(e.start, e.end) for e in spec.routes.each] == legs


@pytest.mark.parametrize(
    ("capacity", "odd"), [("6,000 L", "1.2 m3"), ("2 t", "400 kg"), ("800 kg", "0.3 tonnes"), ("500 litres", "0.2 m³")]
)
def test_amounts_in_two_units_of_one_kind_are_asked(capacity: str, odd: str) -> None:
    text = (
        f"The tanker carries {capacity}, every trip from the Depot (0, 0) and back.\n"
        f"- Farm A (3, 4): needs {capacity.split()[0][:1]}00 {capacity.split()[1]}\n- Farm B (6, 1): needs {odd}\n"
        f"- Farm C (-2, 5): needs 1{capacity.split()[0][:1]}0 {capacity.split()[1]}"
    )
    result = interpret([text])
    assert result.spec is None and result.question and odd.split()[1] in result.question


@pytest.mark.parametrize(
    ("listed", "said"), [("Mr. Rao", "Mr Rao"), ("Dr Patel", "Dr. Patel"), ("Mrs. Iyer", "Mrs Iyer")]
)
def test_a_title_with_or_without_its_point_is_one_place(listed: str, said: str) -> None:
    first = f"Start and end at Clinic (0, 0). Visit {listed} (4, 3), Ms. Kapoor (1, -6) and Mr. Menon (7, 4)."
    spec = spec_of([first, f"{said} has cancelled, so leave them out."])
    assert labels_of(spec) == {"Clinic", "Ms. Kapoor", "Mr. Menon"}


@pytest.mark.parametrize(
    "phrase", ["St. Mary's has cancelled", "St. Mary's cancelled", "St. Mary's has been called off"]
)
def test_a_cancelled_name_with_a_point(phrase: str) -> None:
    first = "Round trip from the Grand Hotel (0, 0): Mr. Haddad (3, 8), St. Mary's (4, -9), Bell & Co (9, 5)."
    spec = spec_of([first, f"Change of plan: {phrase}, so leave it out."])
    assert labels_of(spec) == {"Grand Hotel", "Mr. Haddad", "Bell & Co"}


@pytest.mark.parametrize("said", ["'s slot is now 11.00 am to 12.00 noon", "'s time slot has changed to 11:00-12:00"])
def test_a_slot_changed_in_a_follow_up(said: str) -> None:
    first = (
        "The nurse leaves the Clinic (0, 0) at 9:00 and drives at 20 km/h; each visit 15 minutes.\n"
        "Mr. Rao (4, 3) 9:30-10:30\nMs. Kapoor (1, -6) 10:30-12:00\nMr. Menon (7, 4) 9:00-13:00"
    )
    spec = spec_of([first, f"Update: Mr Rao{said}."])
    rao = next(loc for loc in spec.locations if loc.label == "Mr. Rao")
    assert rao.window == (660, 720)
