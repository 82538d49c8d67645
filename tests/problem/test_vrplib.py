"""CVRPLIB .vrp: capacity, demands, depots, the fleet rule, route limits, and the .sol numbering."""

from __future__ import annotations

import pytest

from app.problem.constraints import Capacity, MaxRouteLength, TimeWindows
from app.problem.instances import parse_instance, parse_solution
from app.problem.spec import Metric
from app.verify import verify
from tests.problem.helpers import data


def test_a_n32_k5_reads_capacity_demands_depot_and_fleet() -> None:
    spec = parse_instance("vrplib", data("A-n32-k5.vrp"))
    assert spec.name == "A-n32-k5" and spec.metric is Metric.euc_2d
    assert [loc.label for loc in spec.locations] == [str(i) for i in range(1, 33)]
    assert spec.depot_labels() == ["1"] and len(spec.stop_labels()) == 31
    assert spec.constraints == [Capacity(capacity=100)]
    assert spec.location("2").demand == 19 and spec.location("32").demand == 9
    assert (spec.location("1").x, spec.location("1").y) == (82, 76)
    routes = spec.routes
    assert (routes.count, routes.min_count, routes.max_count, routes.empty_allowed) == (None, 1, 7, True)
    assert routes.ends(0).start == routes.ends(0).end == "1"


def test_a_n32_k5_best_known_solution_verifies_at_784() -> None:
    spec = parse_instance("vrplib", data("A-n32-k5.vrp"))
    sol = parse_solution("vrplib", data("A-n32-k5.sol"), spec)
    assert sol.routes[0][:3] == ["22", "32", "20"]  # .sol number i is the file's node i + 1
    assert sol.cost == 784
    verdict = verify(spec, sol.routes)
    assert verdict.feasible, verdict.messages()
    assert verdict.cost == 784


def _vrp(name: str, extra: str = "") -> str:
    return (
        f"NAME : {name}\nTYPE : CVRP\nDIMENSION : 3\n{extra}EDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 5\n"
        "NODE_COORD_SECTION\n1 0 0\n2 1 0\n3 0 1\nDEMAND_SECTION\n1 0\n2 1\n3 2\nDEPOT_SECTION\n1\n-1\nEOF\n"
    )


@pytest.mark.parametrize(
    ("name", "extra", "fleet"),
    [
        ("A-n3-k5", "", 7),  # 5 + max(2, ceil(0.5))
        ("X-n3-k25", "", 28),  # 25 + ceil(2.5)
        ("X-n3-k43", "", 48),  # 43 + ceil(4.3)
        ("X-n3-k13", "", 15),
        ("X-n3-k20", "VEHICLES : 4\n", 4),  # an explicit VEHICLES wins over the name
        ("mine", "", 2),  # no fleet given: one vehicle per customer never binds
    ],
)
def test_fleet_comes_from_vehicles_or_the_name(name: str, extra: str, fleet: int) -> None:
    assert parse_instance("vrplib", _vrp(name, extra)).routes.max_count == fleet


def test_several_depots_give_each_depot_the_fleet_and_distance_with_service_is_a_duration() -> None:
    spec = parse_instance("vrplib", data("tiny_multi_depot.vrp"))
    assert [(e.start, e.end) for e in spec.routes.each or []] == [("1", "1"), ("1", "1"), ("2", "2"), ("2", "2")]
    assert spec.routes.empty_allowed and spec.depot_labels() == ["1", "2"]
    assert spec.constraints == [
        Capacity(capacity=10),
        MaxRouteLength(limit=60),
        TimeWindows(speed=1, start_time=0, end_by=60),
    ]
    assert [loc.service_time for loc in spec.locations] == [0, 0, 15, 15, 15, 15]
    shared = verify(spec, [["3", "4"], [], ["5", "6"], []])
    assert not shared.feasible  # 34 travel + 30 service > 60, although each route is only 34 long
    assert {v.kind for v in shared.violations} == {"time_windows"}
    alone = verify(spec, [["3"], ["4"], ["5"], ["6"]])
    assert alone.feasible and alone.cost == 80


def test_time_windows_and_per_node_service_times() -> None:
    text = _vrp("tw").replace(
        "EOF\n",
        "SERVICE_TIME_SECTION\n1 0\n2 2\n3 3\nTIME_WINDOW_SECTION\n1 0 100\n2 0 10\n3 5 20\nEOF\n",
    )
    spec = parse_instance("vrplib", text)
    assert spec.constraints[1] == TimeWindows(speed=1, start_time=0, end_by=100)
    assert [(loc.window, loc.service_time) for loc in spec.locations] == [(None, 0), ((0, 10), 2), ((5, 20), 3)]
    assert verify(spec, [["2", "3"]]).feasible


def test_explicit_vrp_and_overloaded_routes_fail_capacity() -> None:
    text = (
        "NAME : E-n4-k1\nTYPE : CVRP\nDIMENSION : 4\nEDGE_WEIGHT_TYPE : EXPLICIT\nEDGE_WEIGHT_FORMAT : LOWER_ROW\n"
        "CAPACITY : 3\nEDGE_WEIGHT_SECTION\n1\n2 3\n4 5 6\nDEMAND_SECTION\n1 0\n2 1\n3 1\n4 2\n"
        "DEPOT_SECTION\n1\n-1\nEOF\n"
    )
    spec = parse_instance("vrplib", text)
    assert spec.matrix == [[0, 1, 2, 4], [1, 0, 3, 5], [2, 3, 0, 6], [4, 5, 6, 0]]
    assert spec.routes.max_count == 3  # k = 1: 1 + 2
    assert verify(spec, [["2", "3"], ["4"]]).feasible
    assert [v.kind for v in verify(spec, [["2", "3", "4"]]).violations] == ["capacity"]
