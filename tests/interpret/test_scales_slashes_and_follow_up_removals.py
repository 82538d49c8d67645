"""Classes set_f's asked cases showed, with variants: the map's scale ("1 unit = 100 m", "grid squares are
100 m", "coordinates in miles") turning limits and speeds said in km or miles into coordinate units; spaced
slashes separating fields and records; a place named in brackets after a description ("my halls (Fenwick
Hall)"); "my house" as a row's own name; a depot the text leaves out; seats "each"; "roughly 20 minutes";
"after 3pm, till 5pm"; and a follow-up's "take Site K off" or "Site K has been postponed"."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret

ROUNDS = (
    "Every round starts at my house and comes back home. {scale} No round longer than {limit}, at most 3 rounds."
    "\n\nmy house 50,50\nRose Court 42,60\nIvy Court 57,62\nLibrary 63,40\nChapel 51,35\nCo-op 38,40\n"
)


@pytest.mark.parametrize(
    ("scale", "limit", "units"),
    [
        ("The map grid squares are 100 m and the coordinates are in grid squares.", "6 km", 60.0),
        ("1 unit = 100 m.", "4.5 km", 45.0),
        ("Coordinates are in km.", "40 km", 40.0),
        ("Coordinates are in miles.", "80.4672 km", 50.0),
        ("Positions (x, y) in units of 500 m.", "10 km", 20.0),
        ("", "45", 45.0),
    ],
)
def test_a_limit_in_km_on_a_scaled_map_is_in_coordinate_units(scale: str, limit: str, units: float) -> None:
    result = interpret([ROUNDS.format(scale=scale, limit=limit)])
    assert result.spec is not None, result.question
    limits = [c.limit for c in result.spec.constraints if c.kind == "max_route_length"]
    assert limits == [pytest.approx(units)]
    assert "my house" in {loc.label for loc in result.spec.locations}


def test_a_speed_in_km_h_on_a_scaled_map_is_in_coordinate_units_per_minute() -> None:
    text = (
        "1 unit = 100 m. I leave the Depot at 8:00 and walk at 6 km/h, back by 12:00.\n\n"
        "Depot 0,0\nA 10,10 open 9:00-10:00\nB 20,5\nC 5,25\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    timed = [c for c in result.spec.constraints if c.kind == "time_windows"]
    assert len(timed) == 1 and timed[0].speed == pytest.approx(1.0)  # 60 units an hour


@pytest.mark.parametrize(
    "layout",
    [
        "stop name / kids waiting / position (km)\nOak / 5 / (2.0, 3.0)\nBridge / 7 / (6.5, 1.0)\n"
        "Market / 4 / (4.0, 5.5)",
        "Oak 2,3 / Bridge 6.5,1 / Market 4,5.5",
    ],
)
def test_spaced_slashes_separate_fields_and_records(layout: str) -> None:
    text = f"One minibus from Hilltop School (3.0, 6.5) and back, every stop once.\n\n{layout}\n"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert {loc.label for loc in result.spec.locations} == {"Hilltop School", "Oak", "Bridge", "Market"}


@pytest.mark.parametrize(
    "start",
    ["i start at my halls (Fenwick Hall)", "We leave from our base (the Fenwick Hall)", "start at HQ (Fenwick Hall)"],
)
def test_a_start_named_in_brackets_after_a_description(start: str) -> None:
    text = f"{start} and don't need to go back. library (4,7), canteen (3,1), Fenwick Hall (11,1), arts block (7,9)"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.start == "Fenwick Hall"


def test_a_listed_depot_the_text_leaves_out_is_accounted_for() -> None:
    text = (
        "Riverside depot is shut today, so the driver goes out of Depot Hill and back. Leave Riverside out.\n"
        '{"depots": [{"name": "Depot Hill", "pos": [310, 145]}, {"name": "Riverside", "pos": [120, 60]}],\n'
        ' "drops": [{"name": "Greaves", "pos": [250, 40]}, {"name": "Patel", "pos": [420, 90]},\n'
        '  {"name": "Bell", "pos": [200, 230]}]}'
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert "Riverside" not in {loc.label for loc in result.spec.locations}


def test_seats_each_minutes_roughly_and_an_open_ended_window_closed_later() -> None:
    text = (
        "We have 2 minibuses, 16 seats each. I leave the School at 7:30am at 30 km/h; each stop takes me roughly "
        "20 minutes, back by 6pm.\n- Oak: 2, 3 - 5 kids\n- Mill: 6, 1 - 7 kids\n- Quay: 4, 5 - 4 kids\n"
        "School (0, 0)\nMill: after 3pm, till 5pm\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert [c.capacity for c in result.spec.constraints if c.kind == "capacity"] == [16]
    by_label = {loc.label: loc for loc in result.spec.locations}
    assert by_label["Oak"].service_time == 20 and by_label["Mill"].window == (900, 1020)


@pytest.mark.parametrize(
    "follow_up",
    [
        "And take Site K off, it's been postponed.",
        "Site K has been postponed, please leave it out.",
        "Cross Site K off the list.",
        "Site K is cancelled.",
    ],
)
def test_a_follow_up_that_takes_a_site_off(follow_up: str) -> None:
    first = (
        "Two crews from the Yard (50,50) and back. Sites:\nSite A 10,20 / Site B 20,80 / Site C 45,95 / Site K 65,65"
    )
    result = interpret([first, f"Minimise the longest crew route instead. {follow_up}"])
    assert result.spec is not None, result.question
    assert {loc.label for loc in result.spec.locations} == {"Yard", "Site A", "Site B", "Site C"}
    assert result.spec.objective.value == "longest_route"
