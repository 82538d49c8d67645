"""The structural rules the verifier owns: each stop once, known labels, depots only at the ends, the
number of routes and empty routes. Each test breaks one rule and checks it is named, then keeps it."""

from __future__ import annotations

import pytest

from app.verify import Verdict, verify
from tests.verify.problems import line, two_days, two_hotels


def only(verdict: Verdict, kind: str) -> list:
    """The violations of one kind, after checking no other kind was reported."""
    assert {v.kind for v in verdict.violations} == {kind}, verdict.messages()
    return [v for v in verdict.violations if v.kind == kind]


def test_compliant_tour_passes() -> None:
    """D -> A -> B -> C -> D visits every stop once and is 6 long."""
    verdict = verify(line(), [["A", "B", "C"]])
    assert verdict.feasible and verdict.violations == []
    assert verdict.cost == pytest.approx(6.0)
    assert verdict.route_costs == [pytest.approx(6.0)]


def test_stop_visited_twice() -> None:
    """A repeated stop is named with the route of the second visit."""
    [v] = only(verify(line(), [["A", "B", "A", "C"]]), "visit_once")
    assert (v.route, v.stop) == (1, "A")
    assert "A is visited twice" in v.message and "route" in v.message


def test_stop_visited_on_two_days() -> None:
    """A stop on day 1 and again on day 2 is reported against day 2, and the message names both days."""
    [v] = only(verify(two_days(), [["A", "B"], ["B", "C"]]), "visit_once")
    assert (v.route, v.stop) == (2, "B")
    assert "routes 1 and 2" in v.message


def test_stop_never_visited() -> None:
    """A required stop left out is named; no route is blamed."""
    [v] = only(verify(line(), [["A", "C"]]), "visit_once")
    assert (v.route, v.stop) == (None, "B")
    assert "B is never visited" in v.message


def test_optional_stop_may_be_left_out() -> None:
    """A stop with a prize is optional: leaving it out is feasible and costs its prize."""
    spec = line(locations={"E": {"x": 10, "y": 0, "prize": 4}})
    verdict = verify(spec, [["A", "B", "C"]])
    assert verdict.feasible
    assert verdict.cost == pytest.approx(6.0 + 4.0)
    assert verdict.unassigned == ["E"]


def test_unknown_stop() -> None:
    """A label that is no location is named, quoted, and left out of the route's length."""
    verdict = verify(line(), [["A", "Zed", "B", "C"]])
    [v] = only(verdict, "unknown_stop")
    assert (v.route, v.stop) == (1, "Zed")
    assert "'Zed'" in v.message and "Route 1" in v.message
    assert verdict.cost == pytest.approx(6.0)


def test_depot_inside_route() -> None:
    """Writing the depot between the stops is named; the depot is not visited twice."""
    [v] = only(verify(line(), [["A", "D", "B", "C"]]), "depot_inside_route")
    assert (v.route, v.stop) == (1, "D")
    assert "Route 1" in v.message and "depot D" in v.message


def test_depot_written_at_the_ends() -> None:
    """Depots are left out of routes; writing them at the ends as well is reported twice."""
    verdict = verify(line(), [["D", "A", "B", "C", "D"]])
    assert [(v.kind, v.stop) for v in verdict.violations] == [("depot_inside_route", "D")] * 2


def test_other_days_hotel_inside_route() -> None:
    """Day 1 may not pass through day 2's hotel: every route end is a depot, not a stop."""
    [v] = only(verify(two_hotels(), [["A", "H2", "B"], ["C"]]), "depot_inside_route")
    assert (v.route, v.stop) == (1, "H2")


def test_two_hotels_compliant() -> None:
    """Each day from its own hotel: 2 + 2 = 4."""
    verdict = verify(two_hotels(), [["A", "B"], ["C"]])
    assert verdict.feasible
    assert verdict.route_costs == [pytest.approx(4.0), pytest.approx(2.0)]


def test_too_many_routes() -> None:
    """A third route when exactly two are allowed is named, and its stops count as not visited."""
    verdict = verify(two_days(), [["A"], ["B"], ["C"]])
    kinds = [(v.kind, v.route, v.stop) for v in verdict.violations]
    assert ("route_count", 3, None) in kinds and ("visit_once", None, "C") in kinds
    assert "at most 2 routes" in verdict.messages()[0]


def test_too_few_routes() -> None:
    """One route when exactly two are required is reported with the shortfall as its amount."""
    [v] = only(verify(two_days(), [["A", "B", "C"]]), "route_count")
    assert v.amount == 1.0
    assert "exactly 2" in v.message


def test_free_count_too_few_routes() -> None:
    """A free count with min_count 2: one non-empty route is one short."""
    spec = line(routes={"count": None, "min_count": 2, "start": "D"})
    [v] = only(verify(spec, [["A", "B", "C"], []]), "route_count")
    assert v.amount == 1.0
    assert "at least 2" in v.message
    assert verify(spec, [["A"], ["B", "C"]]).feasible


def test_free_count_too_many_routes() -> None:
    """A free count with max_count 2: a third route is one too many."""
    spec = line(routes={"count": None, "max_count": 2, "start": "D"})
    verdict = verify(spec, [["A"], ["B"], ["C"]])
    assert [(v.kind, v.route) for v in verdict.violations] == [("route_count", 3), ("visit_once", None)]
    assert "Route 3 is one too many" in verdict.messages()[0]
    assert verify(spec, [["A"], ["B", "C"]]).feasible


def test_empty_route() -> None:
    """A fixed count of two with an empty day is named with that day's number."""
    [v] = only(verify(two_days(), [["A", "B", "C"], []]), "empty_route")
    assert v.route == 2
    assert "Route 2 visits no stop" in v.message


def test_empty_route_allowed() -> None:
    """With empty_allowed an empty day, or a day left out, is fine."""
    spec = two_days(routes={"empty_allowed": True})
    assert verify(spec, [["A", "B", "C"], []]).feasible
    assert verify(spec, [["A", "B", "C"]]).feasible


def test_open_end() -> None:
    """An open route ends at its last stop: D -> A -> B -> C is 3."""
    spec = line(routes={"count": 1, "start": "D", "open_end": True})
    verdict = verify(spec, [["A", "B", "C"]])
    assert verdict.feasible and verdict.cost == pytest.approx(3.0)


def test_fixed_end() -> None:
    """Start at A and end at C: B is the only stop, and A, C may not be written in the route."""
    spec = line(routes={"count": 1, "start": "A", "end": "C"})
    verdict = verify(spec, [["B", "D"]])
    assert verdict.feasible and verdict.cost == pytest.approx(1 + 2 + 3)
    [v] = only(verify(spec, [["B", "D", "C"]]), "depot_inside_route")
    assert v.stop == "C"
