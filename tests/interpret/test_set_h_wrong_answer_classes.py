"""Wrong answers of set_h's first run, as classes with variants: a numbered row opens with its name
("1. Kowalski – 22 Elm Rd, flat 3B – grid 12, 4"), a name that opens with a noun ("Town hall"), "same Depot
each day (we're at 20,20)", "drop the Zoo, and add the Castle" removes only the Zoo, "me and jake ... we
both" are two routes, a start the list does not hold is asked about ("we both start at school" beside a
"corner shop"), "(km, from the school)" puts the school at (0, 0), and an order rule over "X, Y or the Z"."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.locations import read_locations
from app.interpret.weekdays import weekdays_as_days


def test_a_numbered_row_opens_with_its_name() -> None:
    text = "1. Kowalski – 22 Elm Rd, flat 3B – grid 12, 4 – lockout\n2. Baker St office – grid 3, 9\n"
    text += "3. Greene – grid 8, 15"
    assert {p.label for p in read_locations(text).book} == {"Kowalski", "Baker St office", "Greene"}


@pytest.mark.parametrize("name", ["Town hall", "Shop front", "Village green"])
def test_a_name_that_opens_with_a_noun(name: str) -> None:
    text = f"1. Café Nube (4, 3) — between 15 and 30\n2. {name} (6, 8) — 30 to 50\n3. Mrs Ruiz (9, -2)"
    assert name in {p.label for p in read_locations(text).book}


def test_the_same_depot_each_day() -> None:
    first = "School trip bus, two days, same Depot each day (we're at 20,20). Visit each once, at least one a day.\n"
    first += "Zoo 35,28 / Aquarium 8,30 / Botanic garden 28,5 / Science centre 12,9 / Planetarium 30,34"
    result = interpret([first, "Change of plan — drop the Zoo (closed), and add the Castle at 38,12 instead."])
    assert result.spec is not None, result.question
    labels = {loc.label for loc in result.spec.locations}
    assert "Depot" in labels and "Castle" in labels and "Zoo" not in labels


@pytest.mark.parametrize("people", ["me and jake r putting up posters", "both of us are putting up posters"])
def test_two_people_are_two_routes(people: str) -> None:
    text = (
        f"{people} after class. we both start at school and come back to school.\nplaces (km, from the school):\n"
        "corner shop 3,2\nchurch hall -2,4\nleisure centre 5,-3\npark cafe -4,-2\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.count == 2 and result.spec.routes.start == "school"


def test_a_start_the_list_does_not_hold_is_asked_about() -> None:
    text = "I start at school and come back there.\ncorner shop 3,2\nchurch hall -2,4\nleisure centre 5,-3\n"
    result = interpret([text])
    assert result.spec is None and result.question is not None and "school" in result.question


def test_an_order_rule_over_a_list_with_or() -> None:
    text = (
        "A round from the office and back. I have to get the keys from the key safe before I can go into Flat 2A, "
        "Flat 7C or the boiler room.\n\noffice 10,10\nkey safe 2,4\nFlat 2A 14,3\nFlat 7C 16,15\nboiler room 5,16\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    found = {(c.before, c.after) for c in result.spec.constraints if c.kind == "precedence"}
    assert found == {("key safe", "Flat 2A"), ("key safe", "Flat 7C"), ("key safe", "boiler room")}


def test_a_day_that_ends_where_we_sleep_despite_no_return() -> None:
    text = (
        "Road trip of 3 days, every place once.\nDay 1: I leave the Hostal Luna and I sleep in Hostal Sol (no return "
        "to Luna).\nDay 2: I leave Hostal Sol and I sleep in Hostal Mar.\nDay 3: from Hostal Mar a small loop and back "
        "to Hostal Mar.\n\nHostal Luna 0 0\nHostal Sol 30 10\nHostal Mar 52 4\nMirador 8 9\nCueva 14 -6\nErmita 22 15\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.each is not None
    assert [(e.start, e.end) for e in result.spec.routes.each] == [
        ("Hostal Luna", "Hostal Sol"),
        ("Hostal Sol", "Hostal Mar"),
        ("Hostal Mar", "Hostal Mar"),
    ]


def test_positions_from_the_kitchen_and_leaving_it() -> None:
    """ "I leave the kitchen at t=0 ... coordinates in km from the kitchen": the kitchen is the start, at (0, 0),
    not the "Hotel Prado" a depot-like name made the fallback take."""
    text = (
        "I leave the kitchen at t=0 and all times below are minutes after I leave. Van does 36 km/h on average, "
        "about 10 min at each drop. Shortest distance that still hits the windows:\n"
        "1. Café Nube (4, 3) — between 15 and 30\n2. Hotel Prado (-3, 6) — anytime\n3. Town hall (6, 8) — 30 to 50\n"
        "coordinates in km from the kitchen. ta!"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.start == "kitchen"
    assert {loc.label: loc.service_time for loc in result.spec.locations}["Hotel Prado"] == 10


def test_leaving_a_place_nobody_located_is_asked_about() -> None:
    text = "I leave the bakery at 7:00 and come back.\nHotel Roma (1, 2)\nMill (3, 4)\nQuay (5, 1)\n"
    result = interpret([text])
    assert result.spec is None and result.question is not None and "bakery" in result.question


def test_weekday_abbreviations_in_lower_case_when_they_are_days() -> None:
    """ "at my aunts on sat and my dads on sun ... sat = from aunts": two days; "I sat on the sun deck" is none."""
    text = (
        "this weekend im at my aunts on sat and my dads on sun\nsat = from aunts and back there, sun = from dads "
        "and back there. each day at least 1 place\naunts: 3,3\ndads: 11,12\nskate park 5,7\nmusic shop 1,9\n"
        "youth club 9,4\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.each is not None
    assert [e.start for e in result.spec.routes.each] == ["aunts", "dads"]
    read = weekdays_as_days("I sat on the sun deck, then we sat down on Monday and Friday.")
    assert read.startswith("I sat on the sun deck, then we sat down on day 1")


def test_a_window_with_a_wave_dash_and_a_follow_up_amount() -> None:
    book = {
        p.label: p.window for p in read_locations("Tanaka-san: (2, 3), 13:30〜14:00\nSuzuki: (4, -2), 13:00~17:00").book
    }
    assert book == {"Tanaka-san": (810, 840), "Suzuki": (780, 1020)}
    first = "Van carries 20 boxes, from the Depot (0, 0) and back, as many trips as needed.\n"
    first += "Nowa Huta (3, 4) 4 boxes\nKazimierz (6, 1) 5 boxes\nPodgórze (2, 7) 6 boxes\n"
    result = interpret([first, "Sorry, a correction: Nowa Huta is 7 boxes, not 4."])
    assert result.spec is not None, result.question
    assert {loc.label: loc.demand for loc in result.spec.locations}["Nowa Huta"] == 7


@pytest.mark.parametrize("said", ["our Magazyn (warehouse, at 0,0)", "the Yard (our depot, at 0,0)"])
def test_a_place_described_in_the_bracket_that_holds_its_position(said: str) -> None:
    text = f"Deliveries from {said}, back there each time.\nNowa Huta: (9, 3)\nKazimierz: (2, -2)\nPodgórze: (3, -5)\n"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.start in ("Magazyn", "Yard")
