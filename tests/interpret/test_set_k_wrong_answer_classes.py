"""Classes set_k's first run answered wrongly, each with variants written here: a base named by its short
form ("Meadow View" for "Meadow View campsite"), a day's base corrected ("wait no, other way round: Monday
is Station Rd"), a country named in passing ("not the one in South Africa") and "New York" the city, "stop
in X" as a visit and "finish Osaka" as the end, compass letters ("1W 5N"), and a row whose place is not
known yet ("not sure exactly ... I'll ring him")."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.realplaces import find_places
from tests.interpret.reading import spec_of as _spec

POINTS = [("Abbey ruins", 8, 47), ("Hartley Gardens", 25, 31), ("Pottery", 33, 30), ("Lighthouse", 41, 26)]


def _rows() -> str:
    return "\n".join(f"{n} @ {x}, {y}" for n, x, y in POINTS)


@pytest.mark.parametrize("tail", ["campsite", "hotel", "shop"])
def test_a_base_named_without_its_generic_noun(tail: str) -> None:
    text = (
        f"On Monday we shall be at Meadow View {tail}, on Tuesday we move to Riverside Park, and on Wednesday we "
        "return to Meadow View. Each day out from that site and back to it. Least miles.\n\n"
        f"Meadow View {tail} @ 12.0, 40.5\nRiverside Park @ 30.5, 22.0\n{_rows()}"
    )
    each = _spec(text).routes.each or []
    assert [r.start for r in each] == [f"Meadow View {tail}", "Riverside Park", f"Meadow View {tail}"]


@pytest.mark.parametrize("cue", ["Wait no, other way round", "Sorry, the other way around", "No wait"])
def test_a_days_base_corrected(cue: str) -> None:
    rows = "\n".join(f"{n},{x},{y}" for n, x, y in POINTS)
    text = (
        "Drops for Mon & Tue. Monday the van goes out from our Main St shop, Tuesday from the Station Rd shop. "
        f"Each day out and back to that day's shop. {cue}: Monday is Station Rd, Tuesday is Main St. Least km.\n\n"
        f"place,east_km,north_km\nMain St shop,0,0\nStation Rd shop,3.4,-2.6\n{rows}"
    )
    each = _spec(text).routes.each or []
    assert [r.start for r in each] == ["Station Rd shop", "Main St shop"]


@pytest.mark.parametrize(
    "text,names",
    [
        ("Galway and Athlone (not the one in South Africa lol).", ["Galway", "Athlone"]),
        ("We see New York and Boston.", ["New York", "Boston"]),
        ("Cork, then Ennis, nothing in New Zealand.", ["Cork", "Ennis"]),
    ],
)
def test_a_country_in_passing_is_no_town_and_new_york_is_the_city(text: str, names: list[str]) -> None:
    assert [m.name for m in find_places(text)] == names


@pytest.mark.parametrize("visit", ["I want to stop in", "we also stop in", "and then stop at"])
def test_stopping_somewhere_on_the_way_is_a_visit(visit: str) -> None:
    text = (
        "Landing at Tokyo, flying home from Osaka, so start Tokyo, finish Osaka, no going back to Tokyo. "
        f"In between {visit} Shizuoka, Nagoya, Kyoto and Kobe, each once. Great-circle km, shortest order."
    )
    routes = _spec(text).routes
    assert routes.start == "Tokyo" and routes.end == "Osaka"


@pytest.mark.parametrize("notation", ["{x}{ew} {y}{ns}", "{x} {ew} {y} {ns}"])
def test_compass_letters_for_both_directions(notation: str) -> None:
    rows = [("Low Moor", 3, "E", 2, "N"), ("Sike Head", 1, "W", 5, "N"), ("Hagg End", 6, "W", 1, "S")]
    lines = "\n".join(f"{n} " + notation.format(x=x, ew=ew, y=y, ns=ns) for n, x, ew, y, ns in rows)
    spec = _spec(f"Round trip from the practice and back, shortest.\nFarms (km from practice, E/N):\n{lines}")
    at = {loc.label: (loc.x, loc.y) for loc in spec.locations}
    assert at["Sike Head"] == (-1, 5) and at["Hagg End"] == (-6, -1)


@pytest.mark.parametrize("unsure", ["not sure exactly, he's moved", "somewhere past the reservoir?", "tbc, I'll ring"])
def test_a_row_whose_place_is_not_known_yet(unsure: str) -> None:
    text = (
        "Round trip from the practice and back, shortest.\nFarms (km from practice, E/N):\nLow Moor 3E 2N\n"
        f"Wetherby's new place - {unsure}\nHagg End 6W 1S\n"
    )
    result = interpret([text])
    assert result.spec is None and result.question is not None and "Wetherby's new place" in result.question


@pytest.mark.parametrize("country", ["Scotland", "Wales", "Portugal"])
def test_a_country_a_tour_is_of_is_no_unknown_town(country: str) -> None:
    text = (
        f"Minibus tour of {country}, 2 days from Edinburgh and back: Stirling, Perth, Dundee, Aberdeen. Great circle."
    )
    result = interpret([text])
    assert result.question is None or country not in result.question


@pytest.mark.parametrize("night", ["spend the night at the hostel in", "sleep at the B&B in", "stay overnight in"])
def test_a_day_that_ends_where_the_night_is_spent(night: str) -> None:
    text = (
        f"Day 1: set off from Edinburgh, drive round some of the towns, and {night} Inverness.\n"
        "Day 2: leave Inverness, do the rest of the towns, and finish back in Edinburgh.\n"
        "Towns (each once): Stirling, Perth, Dundee, Aberdeen, Elgin and Glasgow. Great-circle km."
    )
    each = _spec(text).routes.each or []
    assert [(r.start, r.end) for r in each] == [("Edinburgh", "Inverness"), ("Inverness", "Edinburgh")]
