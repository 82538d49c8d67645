"""ORToolsGenerator: every kind it claims is solved feasibly (by the verifier and by direct checks), what it
cannot model is declined, and known instances come out near their best-known cost within a couple of seconds."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from app.problem.instances import parse_instance_file
from app.problem.spec import ProblemSpec
from app.solve.ortools_engine import ORToolsGenerator, why_not
from app.solve.types import Candidate
from app.verify import Verdict, compile_spec, verify
from tests.solve.problems import best_verified
from tests.solve.problems import integer_points as points

DATA = Path(__file__).resolve().parents[1] / "data"


def run(spec: ProblemSpec, seconds: float = 0.3, incumbents: list[Candidate] | None = None) -> tuple[Verdict, list]:
    """The best verified answer the generator yields within `seconds`; every proposal must be feasible."""
    return best_verified(ORToolsGenerator(), spec, seconds, incumbents, why_not)


def position(routes: list[list[str]]) -> dict[str, tuple[int, int]]:
    return {s: (r, i) for r, route in enumerate(routes) for i, s in enumerate(route)}


def test_tsp_visits_every_stop_once() -> None:
    verdict, routes = run(points(15))
    assert len(routes) == 1 and sorted(routes[0]) == sorted(f"S{i}" for i in range(1, 16))


def test_capacity_free_count() -> None:
    demands = {f"loc_S{i}": {"demand": float(1 + i % 4)} for i in range(1, 21)}
    spec = points(
        20,
        routes={"count": None, "max_count": 8, "start": "D"},
        constraints=[{"kind": "capacity", "capacity": 12}],
        **demands,
    )
    verdict, routes = run(spec)
    demand = {loc.label: loc.demand for loc in spec.locations}
    assert all(sum(demand[s] for s in r) <= 12 for r in routes)


def test_time_windows_with_service_and_speed() -> None:
    windows = {f"loc_S{i}": {"window": (10.0 * i, 10.0 * i + 60), "service_time": 3.0} for i in range(1, 11)}
    tw = {"kind": "time_windows", "speed": 2.0, "start_time": 5.0, "end_by": 400.0}
    spec = points(10, routes={"count": None, "start": "D"}, constraints=[tw], **windows)
    verdict, routes = run(spec)
    assert_on_time(spec, routes)


def assert_on_time(spec: ProblemSpec, routes: list[list[str]]) -> None:
    """Replay each route's clock independently of the verifier: service starts inside every window."""
    problem = compile_spec(spec)
    tw = spec.constraints[0]
    for r, stops in enumerate(routes):
        ends = spec.routes.ends(min(r, spec.route_slots() - 1))
        clock, here = tw.start_time, ends.start
        for label in stops:
            loc = spec.location(label)
            clock += problem.matrix[problem.index_of[here], problem.index_of[label]] / tw.speed
            if loc.window is not None:
                clock = max(clock, loc.window[0])
                assert clock <= loc.window[1] + 1e-9, (label, clock, loc.window)
            clock += loc.service_time
            here = label
        if ends.end is not None and tw.end_by is not None:
            assert clock + problem.matrix[problem.index_of[here], problem.index_of[ends.end]] / tw.speed <= tw.end_by


def test_max_route_length_and_max_stops() -> None:
    rules = [{"kind": "max_route_length", "limit": 180.5}, {"kind": "max_stops_per_route", "limit": 5}]
    verdict, routes = run(points(16, routes={"count": None, "start": "D"}, constraints=rules))
    assert max(verdict.route_costs) <= 180.5 and all(len(r) <= 5 for r in routes)


def test_precedence_on_the_same_route() -> None:
    pairs = [("S5", "S1"), ("S2", "S7"), ("S2", "S3")]
    rules = [{"kind": "precedence", "before": a, "after": b, "same_route": True} for a, b in pairs]
    spec = points(10, routes={"count": 2, "start": "D"}, constraints=rules)
    verdict, routes = run(spec)
    pos = position(routes)
    assert all(pos[a][0] == pos[b][0] and pos[a][1] < pos[b][1] for a, b in pairs)


def test_precedence_across_days() -> None:
    pairs = [("S1", "S2"), ("S2", "S3"), ("S4", "S1")]
    rules = [{"kind": "precedence", "before": a, "after": b} for a, b in pairs]
    rules.append({"kind": "max_stops_per_route", "limit": 3})
    verdict, routes = run(points(9, routes={"count": 3, "start": "D"}, constraints=rules))
    pos = position(routes)
    assert all(pos[a] < pos[b] for a, b in pairs)


def test_assignment_to_a_day() -> None:
    pins = {"S1": 2, "S2": 2, "S3": 1, "S4": 3}
    rules = [{"kind": "assignment", "stop": s, "route": r} for s, r in pins.items()]
    verdict, routes = run(points(10, routes={"count": 3, "start": "D"}, constraints=rules))
    pos = position(routes)
    assert all(pos[s][0] == r - 1 for s, r in pins.items())


def test_assignment_of_optional_stops() -> None:
    rules = [{"kind": "assignment", "stop": "S1", "route": 2}, {"kind": "assignment", "stop": "S2", "route": 1}]
    extras = {"loc_S1": {"prize": 1e4}, "loc_S2": {"prize": 1e-3}}
    verdict, routes = run(points(8, routes={"count": 2, "start": "D"}, constraints=rules, **extras))
    pos = position(routes)
    assert pos["S1"][0] == 1 and "S2" not in pos


def test_fixed_count_none_empty() -> None:
    verdict, routes = run(points(8, routes={"count": 4, "start": "D"}))
    assert len(routes) == 4 and all(routes)


def test_min_count_of_a_free_fleet() -> None:
    verdict, routes = run(points(8, routes={"count": None, "min_count": 3, "max_count": 5, "start": "D"}))
    assert sum(1 for r in routes if r) >= 3


def test_longest_route_is_balanced() -> None:
    routes_spec = {"count": 3, "start": "D"}
    balanced, _ = run(points(12, routes=routes_spec, objective="longest_route"), 0.5)
    shortest, _ = run(points(12, routes=routes_spec), 0.5)
    assert balanced.cost == pytest.approx(max(balanced.route_costs))
    assert balanced.cost <= max(shortest.route_costs) + 1e-9
    assert balanced.cost < 0.5 * sum(balanced.route_costs)


def test_visit_exactly_k() -> None:
    verdict, routes = run(points(10, constraints=[{"kind": "visit_exactly", "k": 4}]))
    assert sum(len(r) for r in routes) == 4


def test_one_per_group_with_prizes() -> None:
    groups = [["S1", "S2", "S3"], ["S4", "S5"]]
    extras = {"loc_S6": {"prize": 0.001}, "loc_S7": {"prize": 1e4}}
    verdict, routes = run(points(9, constraints=[{"kind": "one_per_group", "groups": groups}], **extras))
    visited = {s for r in routes for s in r}
    assert [len(visited & set(g)) for g in groups] == [1, 1]
    assert "S7" in visited and "S6" not in visited


def test_depot_per_day_and_open_ends() -> None:
    each = [{"start": "H1", "end": "H2"}, {"start": "H2", "end": None}, {"start": "H3", "end": "H3"}]
    spec = points(12, depots=("H1", "H2", "H3"), routes={"count": 3, "each": each})
    verdict, routes = run(spec)
    assert len(routes) == 3 and all(routes)


def test_warm_start_from_an_incumbent_is_no_worse() -> None:
    spec = points(25, routes={"count": 3, "start": "D"})
    first, routes = run(spec, 0.3)
    incumbent = Candidate(routes=routes, generator="x", iteration=0, elapsed_s=0.0, verdict=first)
    again, _ = run(spec, 0.1, [incumbent])
    assert again.cost <= first.cost + 1e-9


PIN_1 = {"kind": "assignment", "stop": "S1", "route": 1}


@pytest.mark.parametrize(
    "changes",
    [
        {"objective": "longest_leg"},
        {"constraints": [PIN_1, {**PIN_1, "route": 2}], "routes": {"count": 2, "start": "D"}},
        {"constraints": [{"kind": "assignment", "stop": "S1", "route": 3}], "routes": {"count": 2, "start": "D"}},
        {"constraints": [{"kind": "one_per_group", "groups": [["S1", "S2"], ["S2", "S3"]]}]},
        {"constraints": [{"kind": "time_windows", "speed": 1}, {"kind": "time_windows", "speed": 2}]},
        {"constraints": [{"kind": "visit_exactly", "k": 9}]},
    ],
)
def test_declines_what_it_cannot_model(changes: dict[str, Any]) -> None:
    problem = compile_spec(points(6, **changes))
    assert not ORToolsGenerator().supports(problem)
    assert why_not(problem)


@pytest.mark.parametrize(
    ("path", "best_known", "seconds", "gap"),
    [("A-n32-k5.vrp", 784, 2.0, 0.03), ("C101.txt", 827.3, 1.0, 0.01), ("eil51.tsp", 426, 1.0, 0.03)],
)
def test_benchmarks_near_best_known(path: str, best_known: float, seconds: float, gap: float) -> None:
    verdict, _ = run(parse_instance_file(DATA / path), seconds)
    assert verdict.cost <= best_known * (1 + gap) + 1e-6
    assert verify(compile_spec(parse_instance_file(DATA / path)), _).feasible
