"""One test per constraint kind: the violation is caught and named (route, stop, amount, in words), and an
answer that keeps the constraint passes. Problems are on a line so each number can be checked by eye."""

from __future__ import annotations

import pytest

from app.problem.view import Violation
from app.verify import Verdict, verify
from tests.verify.problems import line, two_days


def only(verdict: Verdict, kind: str) -> list[Violation]:
    """The violations, after checking they are all of one kind."""
    assert {v.kind for v in verdict.violations} == {kind}, verdict.messages()
    return verdict.violations


# --- max_route_length -----------------------------------------------------------------------------


def test_max_route_length_over() -> None:
    """A 6-long route against a limit of 5 is 1 over: route, amount and both numbers in the message."""
    spec = line(constraints=[{"kind": "max_route_length", "limit": 5}])
    [v] = only(verify(spec, [["A", "B", "C"]]), "max_route_length")
    assert v.route == 1 and v.amount == pytest.approx(1.0)
    assert v.message == "Route 1 is 6 long, 1 over the limit of 5."


def test_max_route_length_on_the_limit() -> None:
    """A route exactly as long as the limit passes; depot legs count toward the length."""
    spec = two_days(constraints=[{"kind": "max_route_length", "limit": 6}])
    verdict = verify(spec, [["C"], ["A", "B"]])
    assert verdict.feasible and verdict.route_costs == [pytest.approx(6.0), pytest.approx(4.0)]


# --- max_stops_per_route --------------------------------------------------------------------------


def test_max_stops_per_route_over() -> None:
    """Three stops against a limit of 2: one too many, on route 1."""
    spec = line(constraints=[{"kind": "max_stops_per_route", "limit": 2}])
    [v] = only(verify(spec, [["A", "B", "C"]]), "max_stops_per_route")
    assert v.route == 1 and v.amount == 1.0
    assert "3 stops" in v.message and "limit of 2" in v.message


def test_max_stops_per_route_kept() -> None:
    """Two days of at most two stops each pass."""
    spec = two_days(constraints=[{"kind": "max_stops_per_route", "limit": 2}])
    assert verify(spec, [["A", "B"], ["C"]]).feasible


# --- capacity --------------------------------------------------------------------------------------


def test_capacity_over() -> None:
    """Demands 2 + 3 + 4 = 9 on one vehicle of capacity 8: 1 over, on route 1."""
    demands = {"A": {"demand": 2}, "B": {"demand": 3}, "C": {"demand": 4}}
    spec = line(locations=demands, constraints=[{"kind": "capacity", "capacity": 8}])
    [v] = only(verify(spec, [["A", "B", "C"]]), "capacity")
    assert v.route == 1 and v.amount == pytest.approx(1.0)
    assert v.message == "Route 1 carries 9, 1 over the capacity of 8."


def test_capacity_kept() -> None:
    """Split over two vehicles (5 and 4) the demands fit; a load equal to the capacity fits."""
    demands = {"A": {"demand": 2}, "B": {"demand": 3}, "C": {"demand": 4}}
    spec = two_days(locations=demands, constraints=[{"kind": "capacity", "capacity": 5}])
    assert verify(spec, [["A", "B"], ["C"]]).feasible


def test_capacity_ignores_depot_demand() -> None:
    """A demand written on the depot is not loaded onto any route."""
    spec = line(locations={"D": {"demand": 100}}, constraints=[{"kind": "capacity", "capacity": 1}])
    assert verify(spec, [["A", "B", "C"]]).feasible


# --- time_windows ------------------------------------------------------------------------------------


def test_time_window_missed() -> None:
    """B is reached at 2 but its window closes at 1: 1 late, stop B on route 1."""
    spec = line(locations={"B": {"window": [0, 1]}}, constraints=[{"kind": "time_windows"}])
    [v] = only(verify(spec, [["A", "B", "C"]]), "time_windows")
    assert (v.route, v.stop) == (1, "B") and v.amount == pytest.approx(1.0)
    assert "reaches B at 2" in v.message and "[0, 1]" in v.message


def test_time_window_kept_and_waiting() -> None:
    """Arriving early waits for the window: A opens at 5, so B is reached at 6, inside [0, 6]."""
    spec = line(locations={"A": {"window": [5, 5]}, "B": {"window": [0, 6]}}, constraints=[{"kind": "time_windows"}])
    assert verify(spec, [["A", "B", "C"]]).feasible
    tight = line(locations={"A": {"window": [5, 5]}, "B": {"window": [0, 5.5]}}, constraints=[{"kind": "time_windows"}])
    [v] = only(verify(tight, [["A", "B", "C"]]), "time_windows")
    assert v.stop == "B" and v.amount == pytest.approx(0.5)


def test_time_window_service_speed_and_start() -> None:
    """Leaving at 10 at speed 2 with 1 of service at A, B is reached at 10 + 0.5 + 1 + 0.5 = 12."""
    constraint = {"kind": "time_windows", "speed": 2, "start_time": 10}
    on_time = line(locations={"A": {"service_time": 1}, "B": {"window": [0, 12]}}, constraints=[constraint])
    assert verify(on_time, [["A", "B", "C"]]).feasible
    late = line(locations={"A": {"service_time": 1}, "B": {"window": [0, 11.75]}}, constraints=[constraint])
    [v] = only(verify(late, [["A", "B", "C"]]), "time_windows")
    assert v.amount == pytest.approx(0.25)


def test_time_windows_back_by() -> None:
    """Back at D at 6 but the depot closes at 5: 1 late, the depot named as the stop."""
    spec = line(constraints=[{"kind": "time_windows", "end_by": 5}])
    [v] = only(verify(spec, [["A", "B", "C"]]), "time_windows")
    assert (v.route, v.stop) == (1, "D") and v.amount == pytest.approx(1.0)
    assert "back at D at 6" in v.message
    assert verify(line(constraints=[{"kind": "time_windows", "end_by": 6}]), [["A", "B", "C"]]).feasible


def test_time_windows_open_end_has_no_return() -> None:
    """An open route never returns, so end_by does not apply."""
    spec = line(routes={"start": "D", "open_end": True}, constraints=[{"kind": "time_windows", "end_by": 1}])
    assert verify(spec, [["A", "B", "C"]]).feasible


# --- precedence -------------------------------------------------------------------------------------


def test_precedence_broken_on_one_route() -> None:
    """C before A, but A comes first: blamed on A (route 1, stop 1), both positions in the message."""
    spec = line(constraints=[{"kind": "precedence", "before": "C", "after": "A"}])
    [v] = only(verify(spec, [["A", "B", "C"]]), "precedence")
    assert (v.route, v.stop) == (1, "A")
    assert "A (route 1, stop 1) comes before C (route 1, stop 3)" in v.message
    assert verify(spec, [["C", "B", "A"]]).feasible


def test_precedence_across_days() -> None:
    """Before on an earlier day is fine; after on an earlier day is not."""
    spec = two_days(constraints=[{"kind": "precedence", "before": "C", "after": "A"}])
    assert verify(spec, [["C"], ["A", "B"]]).feasible
    [v] = only(verify(spec, [["A", "B"], ["C"]]), "precedence")
    assert (v.route, v.stop) == (1, "A")


def test_precedence_same_route() -> None:
    """With same_route, an earlier day is not enough: the pair must share a route."""
    spec = two_days(constraints=[{"kind": "precedence", "before": "C", "after": "A", "same_route": True}])
    [v] = only(verify(spec, [["C"], ["A", "B"]]), "precedence")
    assert (v.route, v.stop) == (2, "A")
    assert "must share a route" in v.message
    assert verify(spec, [["C", "A"], ["B"]]).feasible


def test_precedence_with_a_stop_left_out() -> None:
    """When the earlier stop is optional and skipped, the order has nothing to check."""
    spec = line(locations={"C": {"prize": 1}}, constraints=[{"kind": "precedence", "before": "C", "after": "A"}])
    assert verify(spec, [["A", "B"]]).feasible


# --- assignment -------------------------------------------------------------------------------------


def test_assignment_on_the_wrong_day() -> None:
    """B must be on day 2 but is on day 1: named with the day it is on."""
    spec = two_days(constraints=[{"kind": "assignment", "stop": "B", "route": 2}])
    [v] = only(verify(spec, [["A", "B"], ["C"]]), "assignment")
    assert (v.route, v.stop) == (1, "B")
    assert v.message == "B is on route 1, but it must be on route 2."
    assert verify(spec, [["A"], ["B", "C"]]).feasible


# --- visit_exactly ----------------------------------------------------------------------------------


def test_visit_exactly_too_many() -> None:
    """Three stops visited where exactly two must be: amount +1."""
    spec = line(constraints=[{"kind": "visit_exactly", "k": 2}])
    [v] = only(verify(spec, [["A", "B", "C"]]), "visit_exactly")
    assert v.amount == 1.0 and "3 stops are visited, but exactly 2" in v.message


def test_visit_exactly_kept() -> None:
    """Any two stops pass; the stops left out are not coverage violations."""
    spec = line(constraints=[{"kind": "visit_exactly", "k": 2}])
    verdict = verify(spec, [["A", "C"]])
    assert verdict.feasible and verdict.unassigned == ["B"]
    [v] = only(verify(spec, [["A"]]), "visit_exactly")
    assert v.amount == -1.0


# --- one_per_group ----------------------------------------------------------------------------------


def test_one_per_group_two_visited() -> None:
    """A and B form a group; visiting both is one too many, and the message names them."""
    spec = line(constraints=[{"kind": "one_per_group", "groups": [["A", "B"]]}])
    [v] = only(verify(spec, [["A", "B", "C"]]), "one_per_group")
    assert v.amount == 1.0
    assert v.message == "Group 1 (A, B) has 2 stops visited (A, B); exactly one must be."


def test_one_per_group_none_visited() -> None:
    """Visiting no member is one too few; the stop outside every group is still required."""
    spec = line(constraints=[{"kind": "one_per_group", "groups": [["A", "B"]]}])
    [v] = only(verify(spec, [["C"]]), "one_per_group")
    assert v.amount == -1.0 and "(none)" in v.message
    assert verify(spec, [["B", "C"]]).feasible
    assert not verify(spec, [["B"]]).feasible
