"""The constraint readers: fleet size, depots, limits, capacity, times, order and objective."""

from __future__ import annotations

import pytest

from app.interpret.facts import Facts
from app.interpret.locations import read_locations
from app.interpret.objective import read_objective
from app.interpret.reading import prepare, read_facts

PLACES = "Depot (0, 0)\nH1 (1, 1)\nH2 (2, 2)\nA (3, 3)\nB (4, 4)\nC (5, 5)\nZ (6, 6)"


def facts(sentence: str, places: str = PLACES) -> Facts:
    reading = read_locations(places)
    return read_facts(sentence, reading.book, reading.coordinates == "latlon")


@pytest.mark.parametrize(
    ("sentence", "count", "max_count", "free"),
    [
        ("I have two days.", 2, None, None),
        ("A 3-day itinerary.", 3, None, None),
        ("We have exactly 2 trucks; each retailer is served by exactly one truck.", 2, None, None),
        ("At most 4 vans.", None, 4, None),
        ("Spread it over up to 2 days.", None, 2, None),
        ("Use as many vehicles as needed.", None, None, True),
        ("Number of robots: 8.", 8, None, None),
        ("One driver leaves at 8:00.", 1, None, None),
    ],
)
def test_fleet(sentence: str, count: int | None, max_count: int | None, free: bool | None) -> None:
    f = facts(sentence)
    assert (f.count, f.max_count, f.free_count) == (count, max_count, free)


def test_two_counts_are_a_conflict() -> None:
    assert facts("Plan 3 days. Over the 2 days visit everything.").count_conflict == (3, 2)


@pytest.mark.parametrize(
    ("sentence", "allowed"),
    [
        ("An empty day is allowed.", True),
        ("No day may be empty.", False),
        ("Each day at least one stop.", False),
        ("Two days.", None),
    ],
)
def test_empty_routes(sentence: str, allowed: bool | None) -> None:
    assert facts(sentence).empty_allowed is allowed


@pytest.mark.parametrize(
    "sentence",
    [
        "Start and end at Depot.",
        "I leave from the Depot and come back to the Depot.",
        "Round trip from Depot.",
        "3 days out of Depot, back Depot each night.",
        "All trucks are based at Depot.",
        "Depot is the depot.",
    ],
)
def test_one_depot(sentence: str) -> None:
    f = facts(sentence)
    assert f.start == "Depot" and f.end is None


def test_open_path_with_a_fixed_end() -> None:
    f = facts("I start at A and finish at B - no need to come back to A.")
    assert (f.start, f.end) == ("A", "B")


def test_fly_in_fly_out() -> None:
    f = facts("Fly into A, fly out of B. I don't return to A.")
    assert (f.start, f.end) == ("A", "B")


def test_open_end_anywhere() -> None:
    f = facts("Leave from Depot; the route can end at any city, no need to return.")
    assert f.start == "Depot" and f.open_end


@pytest.mark.parametrize(
    "sentence",
    [
        "Day 1 I stay at H1, day 2 at H2.",
        "* day 1 based at H1\n* day 2 based at H2",
        "day1=H1, day2=H2",
        "On the first day I sleep at H1 and on the second day at H2.",
    ],
)
def test_a_base_per_day(sentence: str) -> None:
    assert facts(sentence).per_route == {1: ("H1", "H1"), 2: ("H2", "H2")}


def test_days_sharing_a_base() -> None:
    assert facts("Day 1 and day 3 I'm at H1, day 2 at H2.").per_route == {
        1: ("H1", "H1"),
        3: ("H1", "H1"),
        2: ("H2", "H2"),
    }


def test_zero_based_robots() -> None:
    f = facts(
        "Robot 0 starts and ends at depot city 0. Robot 1 starts and ends at depot city 1.",
        "Depot city 0: (0, 0)\nDepot city 1: (5, 5)\nCity 2: (1, 1)\nCity 3: (3, 3)\noutput city indices",
    )
    assert f.per_route == {1: ("0", "0"), 2: ("1", "1")}


def test_rename() -> None:
    assert facts("The depot is called Home.", "depot (0, 0)\nA (1, 1)").renamed == {"depot": "Home"}


def test_ambiguous_start() -> None:
    f = facts("Start at the station.", "North Station (0, 0)\nSouth Station (5, 5)\nA (1, 1)")
    assert f.ambiguous_depot == ["North Station", "South Station"]


@pytest.mark.parametrize(
    ("sentence", "limit"),
    [
        ("No day longer than 250.", 250),
        ("Each vehicle can drive at most 75 distance units in total.", 75),
        ("I can't do more than 40 (distance) in one day.", 40),
        ("each route at most 40 long", 40),
        ("No single route may be longer than 85.", 85),
        ("Max route length: 30", 30),
    ],
)
def test_max_route_length(sentence: str, limit: float) -> None:
    assert facts(sentence).max_length == limit


def test_length_units_convert_for_real_places() -> None:
    reading = read_locations("Paris and Lyon and Lille.")
    f = read_facts("No day longer than 300 miles.", reading.book, True)
    assert f.max_length == pytest.approx(482.8, abs=0.1)


def test_capacity_is_not_a_length_limit() -> None:
    f = facts("Each van can carry at most 20 pallets.")
    assert f.max_length is None and f.capacity == 20


@pytest.mark.parametrize(
    "sentence",
    ["Vehicle capacity 10.", "Each holds 10 pallets.", "The capacity of each robot: 10", "capacity 10 each"],
)
def test_capacity(sentence: str) -> None:
    assert facts(sentence).capacity == 10


def test_timing() -> None:
    f = facts(
        "The driver leaves the Depot at 8:00 and drives at 30 units per hour. Every stop takes 10 minutes. "
        "Must be back at the Depot by 18:00."
    )
    assert (f.start_time, f.speed, f.service, f.end_by) == (480, 0.5, 10, 1080)


def test_speed_in_minutes_per_unit_and_relative_times() -> None:
    f = facts("Travel takes 2 minutes per unit. Windows are in minutes after departure.")
    assert f.speed == 0.5 and f.start_time == 0 and f.relative_times


@pytest.mark.parametrize(
    "sentence",
    ["C has to be visited before A.", "Visit C before A.", "A only after C.", "C must come before visiting A."],
)
def test_precedence(sentence: str) -> None:
    assert facts(sentence).precedence == [("C", "A", False)]


@pytest.mark.parametrize("sentence", ["Z must be on day 2.", "Day 2 must include Z.", "Visit Z on the second day."])
def test_assignment(sentence: str) -> None:
    assert facts(sentence).assignments == {"Z": 2}


def test_visit_exactly_counts_the_depot_when_told() -> None:
    assert facts("Visit exactly 4 cities, including the depot city.").visit_exactly == 3
    assert facts("Visit exactly 2 of them.").visit_exactly == 2
    assert facts("Visit exactly one city from each group.").visit_exactly is None


@pytest.mark.parametrize(
    ("sentence", "objective"),
    [
        ("Balance the days.", "longest_route"),
        ("Make the longest day as short as possible.", "longest_route"),
        ("Minimize the length of the LONGEST van route (makespan).", "longest_route"),
        ("Minimize the longest single leg.", "longest_leg"),
        ("Minimize the longest distance between any two consecutive cities.", "longest_leg"),
        ("Minimize total distance; at most 4 vans.", "total_distance"),
        ("Shortest loop please.", None),
    ],
)
def test_objective(sentence: str, objective: str | None) -> None:
    assert read_objective(prepare(sentence)) == objective


@pytest.mark.parametrize(
    "sentence", ["A cannot be visited before C.", "Don't visit A before C.", "Visit C first, then A."]
)
def test_negated_and_sequenced_precedence(sentence: str) -> None:
    assert facts(sentence).precedence == [("C", "A", False)]


def test_bases_named_by_weekday() -> None:
    f = facts("I'm staying at H1 on Monday and at H2 on Tuesday.")
    assert f.per_route == {1: ("H1", "H1"), 2: ("H2", "H2")}


def test_finish_sets_only_the_end() -> None:
    f = facts("End at C.")
    assert f.start is None and f.end == "C"


def test_values_written_in_sentences() -> None:
    reading = read_locations(PLACES)
    read_facts("A needs 3 boxes. B takes 20 minutes. C is open 9:00-10:00. Deliver to Z by 11:00.", reading.book, False)
    book = reading.book
    assert book.find("A").demand == 3 and book.find("B").service == 20  # type: ignore[union-attr]
    assert book.find("C").window == (540, 600) and book.find("Z").window == (0, 660)  # type: ignore[union-attr]


def test_day_ranges_and_bases_named_before_their_days() -> None:
    f = facts("Stay in H1 for days 1-2 and in H2 for day 3.")
    assert f.per_route == {1: ("H1", "H1"), 2: ("H1", "H1"), 3: ("H2", "H2")}


def test_a_long_chain_of_order_rules_is_checked_for_circles_without_recursion() -> None:
    """Thousands of "S1 before S2 before ..." rules: no circle, and no RecursionError on the way."""
    from app.problem.spec import ProblemSpec
    from app.verify import find_conflict

    n = 3000
    chain = [{"kind": "precedence", "before": f"S{i}", "after": f"S{i + 1}"} for i in range(n - 1)]

    def spec(rules: list[dict[str, str]]) -> ProblemSpec:
        stops = [{"label": f"S{i}", "x": i, "y": 1} for i in range(n)]
        return ProblemSpec.model_validate(
            {"locations": [{"label": "D", "x": 0, "y": 0}, *stops], "routes": {"start": "D"}, "constraints": rules}
        )

    assert find_conflict(spec(chain)) is None
    closing = {"kind": "precedence", "before": f"S{n - 1}", "after": "S0"}
    assert "circle" in (find_conflict(spec([*chain, closing])) or "")
