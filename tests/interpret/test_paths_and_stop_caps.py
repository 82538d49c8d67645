"""Two readings the built-in interpreter used to get silently wrong: "drive from A to B, visiting X, Y and Z"
is a path from A to B (not a tour back to A), and "never more than 3 stops a day" caps the stops per route
(not an unread sentence)."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.facts import Prose
from app.interpret.places import PlaceBook
from app.interpret.reading import prepare
from app.interpret.stopcaps import read_stop_caps
from app.interpret.types import Interpretation
from app.interpret.unread import NOT_READ
from app.problem.constraints import MaxStopsPerRoute
from app.problem.spec import ProblemSpec, RouteEnds
from tests.interpret.reading import spec_of as _spec

PLACES = "\nHotel (0, 0)\nAirport (10, 10)\nA (1, 2)\nB (3, 4)\nC (5, 5)"


def _ends(spec: ProblemSpec) -> list[RouteEnds]:
    return [spec.routes.ends(i) for i in range(spec.routes.upper_count or 1)]


@pytest.mark.parametrize(
    "request_text",
    [
        "Drive from Hotel to Airport, visiting A, B and C.",
        "Drive from the hotel to the airport, visiting A, B and C.",
        "From the hotel to the airport via A, B and C.",
        "I need to get from Hotel to Airport and see A, B and C on the way.",
        "Plan a route from Hotel to Airport: A, B, C.",
        "Start at Hotel and finish at Airport, visiting A, B and C.",
        "Visit A, B and C, starting at Hotel and ending at Airport.",
        "Leave from Hotel, visit A, B and C, ending at Airport.",
    ],
)
def test_from_a_to_b_is_a_path_from_a_to_b(request_text: str) -> None:
    spec = _spec(request_text + PLACES)
    assert spec.routes.start == "Hotel" and spec.routes.end == "Airport" and not spec.routes.open_end
    assert _ends(spec) == [RouteEnds(start="Hotel", end="Airport")]
    assert {loc.label for loc in spec.locations} == {"Hotel", "Airport", "A", "B", "C"}


def test_coordinates_between_the_ends_do_not_hide_the_path() -> None:
    spec = _spec("Go from Hotel (0, 0) to Airport (10, 10) via A (1, 2), B (3, 4) and C (5, 5).")
    assert _ends(spec) == [RouteEnds(start="Hotel", end="Airport")]


@pytest.mark.parametrize(
    "request_text",
    [
        "Starting from the depot Hotel, visit A, B, C and Airport and come back.",
        "Leave from Hotel, visit A, B, C and Airport, then return to Hotel.",
        "From Hotel to Airport and back, via A, B and C.",
        "Drive from Hotel to A, B, C and Airport.",  # the stops, listed after "to"
        "A round trip from Hotel to Airport, A, B and C.",
        "The distance from Hotel to Airport is 5. Start at Hotel and visit A, B, C and Airport.",
        "Trucks leave from our depot Hotel to serve A, B, C and Airport.",
        "Go from Hotel to Airport first, then visit A, B and C and come back.",
    ],
)
def test_round_trips_and_lists_still_come_back(request_text: str) -> None:
    spec = _spec(request_text + PLACES)
    assert spec.routes.start == "Hotel"
    assert all(e == RouteEnds(start="Hotel", end="Hotel") for e in _ends(spec))


def test_a_parcel_carried_from_a_to_b_is_a_pickup_not_a_path() -> None:
    spec = _spec("Round trip from Hotel. Carry a parcel from A to B, and visit C and Airport." + PLACES)
    assert _ends(spec) == [RouteEnds(start="Hotel", end="Hotel")]
    assert [c.kind for c in spec.constraints] == ["precedence"]


def test_several_days_from_a_to_b() -> None:
    spec = _spec("Three days from Hotel to Airport, visiting A, B and C." + PLACES)
    assert spec.routes.count == 3 and spec.routes.start == "Hotel" and spec.routes.end == "Airport"
    per_day = _spec("Day 1 from Hotel to Airport, day 2 from Airport to Hotel. Visit A, B and C." + PLACES)
    assert per_day.routes.each == [
        RouteEnds(start="Hotel", end="Airport"),
        RouteEnds(start="Airport", end="Hotel"),
    ]
    closed = _spec("Over 2 days from Hotel, visit A, B, C and Airport." + PLACES)
    assert closed.routes.count == 2 and _ends(closed) == [RouteEnds(start="Hotel", end="Hotel")] * 2


BASE = "Start and end at Hotel. Visit A, B, C and Airport. "


def _unread(result: Interpretation) -> list[str]:
    return [note for note in result.notes if note.startswith(NOT_READ)]


@pytest.mark.parametrize(
    ("sentence", "limit"),
    [
        ("Never more than 3 stops a day.", 3),
        ("At most 2 visits per route.", 2),
        ("No more than 2 deliveries per van.", 2),
        ("I can't do more than three stops per day.", 3),
        ("Each van can make at most 2 deliveries.", 2),
        ("No day may have more than 3 stops.", 3),
        ("2 stops per day max.", 2),
        ("3 customers a day at most.", 3),
        ("Three stops or fewer per route.", 3),
        ("A maximum of two customers per vehicle.", 2),
        ("Fewer than 4 stops per technician.", 3),
        ("Max stops per route: 2.", 2),
        ("Visit at most 2 places on any day.", 2),
    ],
)
def test_a_stop_cap_is_read(sentence: str, limit: int) -> None:
    result = interpret([BASE + sentence + PLACES])
    assert result.spec is not None and _unread(result) == []
    assert [c for c in result.spec.constraints if isinstance(c, MaxStopsPerRoute)] == [MaxStopsPerRoute(limit=limit)]
    assert result.spec.routes.count is None  # as many routes (days, vans) as the cap needs


@pytest.mark.parametrize(
    ("sentence", "kinds"),
    [
        ("At most 3 vans.", []),
        ("No more than 50 km per day.", ["max_route_length"]),
        ("Each van carries at most 5 boxes.", ["capacity"]),
        ("At most 4 stops.", []),  # per what? not a cap on one route
        ("Each day must have more than 1 stop.", []),  # a minimum
        ("At least 2 stops per day.", []),
        ("No more than 5 deliveries per hour.", []),
        ("Never more than 3 days.", []),
        ("At most 10 orders per truck.", []),
    ],
)
def test_near_misses_are_no_stop_cap(sentence: str, kinds: list[str]) -> None:
    facts = read_stop_caps(Prose(prepare(sentence), PlaceBook(), False))
    assert facts.max_stops is None
    result = interpret([BASE + sentence + PLACES])
    if kinds == ["capacity"]:  # read as a capacity; with no stop's demand given, that is asked, not planned
        assert result.spec is None and result.question is not None and "demand" in result.question
        return
    if result.spec is None:  # a rule read by no reader is asked about, quoting it (it was a note before)
        assert result.question is not None and sentence in result.question
        return
    assert [c.kind for c in result.spec.constraints] == kinds


def test_the_smallest_cap_wins() -> None:
    facts = read_stop_caps(
        Prose(prepare("At most 4 stops per route, and never more than 3 stops a day."), PlaceBook(), False)
    )
    assert facts.max_stops == 3


def test_a_follow_up_keeps_or_changes_the_cap() -> None:
    first = BASE + "Never more than 2 stops a day." + PLACES
    kept = interpret([first, "Now make it 3 days."])
    assert kept.spec is not None and kept.spec.routes.count == 3
    assert MaxStopsPerRoute(limit=2) in kept.spec.constraints
    changed = interpret([first, "Actually at most 3 stops per day."])
    assert changed.spec is not None
    assert [c for c in changed.spec.constraints if isinstance(c, MaxStopsPerRoute)] == [MaxStopsPerRoute(limit=3)]


def test_a_path_with_a_stop_cap() -> None:
    spec = _spec("Drive from Hotel to Airport, visiting A, B and C, at most 2 stops per day." + PLACES)
    assert spec.routes.start == "Hotel" and spec.routes.end == "Airport"
    assert MaxStopsPerRoute(limit=2) in spec.constraints
