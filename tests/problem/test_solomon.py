"""Solomon VRPTW .txt under the DIMACS convention: trunc-1 distances, windows, service, NUMBER vehicles."""

from __future__ import annotations

import pytest

from app.problem.constraints import Capacity, TimeWindows
from app.problem.instances import parse_instance, parse_solution
from app.problem.spec import Metric
from app.verify import verify
from tests.problem.helpers import data


def test_tiny_solomon_reads_every_column() -> None:
    spec = parse_instance("solomon", data("tiny.txt"))
    assert spec.name == "TINY4" and spec.metric is Metric.euclidean_trunc1
    assert [loc.label for loc in spec.locations] == ["0", "1", "2", "3", "4"]
    assert spec.depot_labels() == ["0"] and spec.location("0").window is None
    first = spec.location("1")
    assert (first.x, first.y, first.demand, first.window, first.service_time) == (3, 4, 4, (0, 100), 5)
    assert spec.constraints == [Capacity(capacity=12), TimeWindows(speed=1, start_time=0, end_by=1000)]
    routes = spec.routes
    assert (routes.count, routes.min_count, routes.max_count, routes.empty_allowed) == (None, 1, 3, True)


def test_tiny_solution_verifies_and_a_late_visit_does_not() -> None:
    spec = parse_instance("solomon", data("tiny.txt"))
    sol = parse_solution("solomon", data("tiny.sol"), spec)
    verdict = verify(spec, sol.routes)
    assert verdict.feasible, verdict.messages()
    assert verdict.cost == pytest.approx(31.7, abs=1e-9) and sol.cost == 31.7  # 1.4 + 3.6 + 6.7 + 10 + 5 + 5
    late = verify(spec, [["3", "4"], ["1", "2"]])  # 4 closes at 30, but 3 opens only at 50
    assert [v.stop for v in late.violations] == ["4"]
    assert "route_count" in {v.kind for v in verify(spec, [["1"], ["2"], ["3"], ["4"]]).violations}  # 3 vehicles


def test_c101_file_with_crlf_verifies_at_the_bks() -> None:
    spec = parse_instance("solomon", data("C101.txt"))
    assert spec.name == "C101" and len(spec.locations) == 101
    assert spec.routes.max_count == 25 and spec.constraints[0] == Capacity(capacity=200)
    assert spec.constraints[1] == TimeWindows(speed=1, start_time=0, end_by=1236)
    sol = parse_solution("solomon", data("C101.sol"), spec)
    verdict = verify(spec, sol.routes)
    assert verdict.feasible and len(sol.routes) == 10
    assert verdict.cost == pytest.approx(827.3, abs=1e-6)


def test_file_without_a_name_line_is_read() -> None:
    text = "VEHICLE\nNUMBER CAPACITY\n2 5\nCUSTOMER\n0 0 0 0 0 100 0\n1 1 0 1 0 50 0\n"
    spec = parse_instance("solomon", text)
    assert spec.name is None and spec.stop_labels() == ["1"]
