"""PyVRPGenerator: every kind it claims is solved feasibly (by the verifier and by direct checks), what it
cannot model is declined, and known instances come out near their best-known cost within a couple of seconds."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.problem.instances import parse_instance_file
from app.problem.spec import ProblemSpec
from app.solve.pyvrp_engine import (
    HISTORY_MAX,
    HISTORY_MIN,
    PyVRPGenerator,
    build_model,
    first_fit_decreasing,
    history_length,
    packing_fleet,
    power_scale,
    savings_routes,
    savings_start,
    spare_fleet_pays,
    why_not,
    with_spare_one,
)
from app.solve.types import Budget, Candidate
from app.verify import Verdict, compile_spec, verify
from tests.solve.problems import best_verified
from tests.solve.problems import integer_points as points

DATA = Path(__file__).resolve().parents[1] / "data"


def run(spec: ProblemSpec, seconds: float = 0.3, incumbents: list[Candidate] | None = None) -> tuple[Verdict, list]:
    """The best verified answer the generator yields within `seconds`; every proposal must be feasible."""
    return best_verified(PyVRPGenerator(seed=1), spec, seconds, incumbents, why_not)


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
    assert len(routes) >= 5  # total demand 50


def test_fractional_capacity_is_never_exceeded() -> None:
    demands = {f"loc_S{i}": {"demand": 0.35 + 0.1 * (i % 3)} for i in range(1, 13)}
    spec = points(
        12, routes={"count": None, "start": "D"}, constraints=[{"kind": "capacity", "capacity": 1.3}], **demands
    )
    run(spec)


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


def test_max_route_length_on_euclidean_floats() -> None:
    spec = points(16, routes={"count": None, "start": "D"}, constraints=[{"kind": "max_route_length", "limit": 150.5}])
    verdict, routes = run(spec)
    assert max(verdict.route_costs) <= 150.5
    assert len(routes) >= 2


def test_max_stops_per_route_as_a_load_dimension() -> None:
    spec = points(
        14,
        routes={"count": None, "start": "D"},
        constraints=[{"kind": "max_stops_per_route", "limit": 4}, {"kind": "capacity", "capacity": 100}],
        **{f"loc_S{i}": {"demand": 10.0} for i in range(1, 15)},
    )
    verdict, routes = run(spec)
    assert all(len(r) <= 4 for r in routes) and len(routes) >= 4


def test_optional_stops_by_prize() -> None:
    extras = {"loc_S1": {"prize": 1000.0}, "loc_S2": {"prize": 0.001}, "loc_S3": {"prize": 0.001}}
    verdict, routes = run(points(8, **extras))
    visited = {s for r in routes for s in r}
    assert "S1" in visited and not {"S2", "S3"} & visited
    assert set(verdict.unassigned) == {"S2", "S3"}


def test_one_per_group() -> None:
    groups = [["S1", "S2", "S3"], ["S4", "S5"]]
    verdict, routes = run(points(9, constraints=[{"kind": "one_per_group", "groups": groups}]))
    visited = {s for r in routes for s in r}
    assert [len(visited & set(g)) for g in groups] == [1, 1]
    assert {"S6", "S7", "S8", "S9"} <= visited


def test_depot_per_route_and_different_end() -> None:
    each = [{"start": "H1", "end": "H1"}, {"start": "H2", "end": "H3"}]
    spec = points(12, depots=("H1", "H2", "H3"), routes={"count": 2, "each": each, "empty_allowed": True})
    verdict, routes = run(spec)
    assert sum(len(r) for r in routes) == 12


def test_open_end_path() -> None:
    spec = points(12, routes={"count": 1, "start": "D", "open_end": True})
    verdict, routes = run(spec)
    problem = compile_spec(spec)
    m, idx = problem.matrix, problem.index_of
    nodes = ["D", *routes[0]]
    assert verdict.cost == pytest.approx(sum(m[idx[a], idx[b]] for a, b in zip(nodes, nodes[1:], strict=False)))


def test_open_end_per_route() -> None:
    each = [{"start": "H1", "end": None}, {"start": "H2", "end": "H2"}]
    spec = points(10, depots=("H1", "H2"), routes={"count": 2, "each": each, "empty_allowed": True})
    run(spec)


def test_fixed_count_with_empty_routes_allowed() -> None:
    demands = {f"loc_S{i}": {"demand": 1.0} for i in range(1, 11)}
    spec = points(
        10,
        routes={"count": 3, "start": "D", "empty_allowed": True},
        constraints=[{"kind": "capacity", "capacity": 4}],
        **demands,
    )
    verdict, routes = run(spec)
    assert len(routes) == 3


def test_warm_start_from_an_incumbent_is_no_worse() -> None:
    spec = points(
        30,
        routes={"count": None, "start": "D"},
        constraints=[{"kind": "capacity", "capacity": 8}],
        **{f"loc_S{i}": {"demand": 1.0} for i in range(1, 31)},
    )
    problem = compile_spec(spec)
    first, routes = run(spec, 0.3)
    incumbent = Candidate(routes=routes, generator="x", iteration=0, elapsed_s=0.0, verdict=first)
    again, _ = run(spec, 0.05, [incumbent])
    assert again.cost <= first.cost + 1e-9
    assert verify(problem, routes).feasible


def test_stop_flag_ends_the_search() -> None:
    problem = compile_spec(points(40))
    flag = {"stop": False}
    budget = Budget(time_limit_s=30.0, should_stop=lambda: flag["stop"])
    for _ in PyVRPGenerator().generate(problem, budget, []):
        flag["stop"] = True
    assert budget.elapsed() < 2.0


@pytest.mark.parametrize(
    "changes",
    [
        {"constraints": [{"kind": "precedence", "before": "S1", "after": "S2"}]},
        {"constraints": [{"kind": "assignment", "stop": "S1", "route": 1}]},
        {"constraints": [{"kind": "visit_exactly", "k": 3}]},
        {"objective": "longest_route"},
        {"objective": "longest_leg"},
        {"routes": {"count": 2, "start": "D"}},
        {"routes": {"count": None, "min_count": 2, "start": "D"}},
        {"constraints": [{"kind": "one_per_group", "groups": [["S1", "S2"], ["S2", "S3"]]}]},
        {"constraints": [{"kind": "time_windows", "speed": 1}, {"kind": "time_windows", "speed": 2}]},
    ],
)
def test_declines_what_it_cannot_model(changes: dict[str, Any]) -> None:
    problem = compile_spec(points(6, **changes))
    assert not PyVRPGenerator().supports(problem)
    assert why_not(problem)


def test_power_scale() -> None:
    assert power_scale(np.array([1.0, 2.0])) == 1
    assert power_scale(np.array([1.5, 2.3])) == 10
    assert power_scale(np.array([np.sqrt(2) * 100])) >= 1000


@pytest.mark.parametrize(
    ("path", "best_known", "seconds", "gap"),
    [("A-n32-k5.vrp", 784, 1.0, 0.01), ("C101.txt", 827.3, 1.5, 0.01), ("eil51.tsp", 426, 5.0, 0.01)],
)
def test_benchmarks_near_best_known(path: str, best_known: float, seconds: float, gap: float) -> None:
    verdict, _ = run(parse_instance_file(DATA / path), seconds)
    assert verdict.cost <= best_known * (1 + gap) + 1e-6


def test_the_acceptance_history_grows_with_the_iterations_the_budget_allows() -> None:
    assert history_length(0) == HISTORY_MIN  # a second of a hundred stops: a short memory, nearly greedy
    assert history_length(1_700) == HISTORY_MIN
    sizes = [history_length(n) for n in (5_000, 8_000, 20_000, 50_000)]
    assert sizes == sorted(sizes) and HISTORY_MIN < sizes[1] < sizes[-1] < HISTORY_MAX
    assert history_length(10_000_000) == HISTORY_MAX  # runs of minutes: PyVRP's own default


# --- the search fleet: one spare vehicle over the packing count ---------------------------------------


def load_spec(demands: list[float], capacity: float, max_count: int | None = None, **changes: Any) -> ProblemSpec:
    extra: dict[str, Any] = {f"loc_S{i}": {"demand": d} for i, d in enumerate(demands, start=1)}
    for key in [k for k in changes if k.startswith("loc_")]:
        extra[key] = {**extra.get(key, {}), **changes.pop(key)}
    routes = {"count": None, "start": "D", **({"max_count": max_count} if max_count is not None else {})}
    constraints = [{"kind": "capacity", "capacity": capacity}, *changes.pop("constraints", [])]
    return points(len(demands), routes=routes, constraints=constraints, **extra, **changes)


def fleet_of_model(spec: ProblemSpec) -> int:
    return build_model(compile_spec(spec)).data.vehicle_type(0).num_available


def test_packing_fleet_is_one_over_the_load_bound() -> None:
    spec = load_spec([3.0] * 20, capacity=10, max_count=15)  # 60 units: at least 6 routes (3 stops each: 7)
    model = build_model(compile_spec(spec))
    assert first_fit_decreasing(np.array([[3]] * 20), [10]) == 7
    assert packing_fleet(model.data) == 7
    assert with_spare_one(model) and model.data.vehicle_type(0).num_available == 7


def test_packing_fleet_takes_first_fit_where_loads_pack_badly() -> None:
    """Six loads of 6 in vehicles of 10: the bound says 4, but no two share a vehicle: first fit says 6."""
    spec = load_spec([6.0] * 6, capacity=10, max_count=9)
    assert packing_fleet(build_model(compile_spec(spec)).data) == 6


def test_packing_fleet_counts_every_load_dimension() -> None:
    """Stops of load 1 under a capacity of 100 but at most 3 stops a route: the stop count binds (4 + 1)."""
    spec = load_spec([1.0] * 12, capacity=100, max_count=10, constraints=[{"kind": "max_stops_per_route", "limit": 3}])
    assert packing_fleet(build_model(compile_spec(spec)).data) == 5


@pytest.mark.parametrize(
    "changes",
    [
        {"constraints": [{"kind": "max_route_length", "limit": 400.0}]},
        {"constraints": [{"kind": "time_windows", "speed": 1.0}], "loc_S1": {"window": (0.0, 500.0)}},
        {"loc_S2": {"prize": 5.0}},
    ],
    ids=["max-length", "time-windows", "optional-stop"],
)
def test_packing_fleet_only_where_loads_are_the_only_limit(changes: dict[str, Any]) -> None:
    """Where distances or clocks also limit a route, loads say nothing about how many routes fit."""
    spec = load_spec([2.0] * 10, capacity=10, max_count=8, **changes)
    model = build_model(compile_spec(spec))
    assert packing_fleet(model.data) is None
    assert not with_spare_one(model) and model.data.vehicle_type(0).num_available == 8


def test_a_fleet_already_tight_is_left_alone() -> None:
    spec = load_spec([3.0] * 20, capacity=10, max_count=7)
    model = build_model(compile_spec(spec))
    assert not with_spare_one(model) and model.data.vehicle_type(0).num_available == 7


def test_spare_fleet_search_is_feasible_within_the_packing_fleet() -> None:
    demands = [float(1 + (i * 7) % 9) for i in range(40)]  # 196 units in vehicles of 25: 8 at least
    spec = load_spec(demands, capacity=25, max_count=20)
    verdict, routes = best_verified(PyVRPGenerator(seed=3, spare_fleet=True), spec, 0.5, None, why_not)
    assert verdict.feasible and 8 <= len(routes) <= 9
    demand = {loc.label: loc.demand for loc in spec.locations}
    assert all(sum(demand[s] for s in r) <= 25 for r in routes)
    assert fleet_of_model(spec) == 20  # the spec's own fleet is untouched


def test_the_spare_fleet_waits_for_budgets_long_enough_to_repair_loads() -> None:
    """Measured: at 1 s it paid on 100-200 stops and lost from 300; at 5 s it paid up to 1,000."""
    assert spare_fleet_pays(1.0, 200) and spare_fleet_pays(5.0, 1000)
    assert not spare_fleet_pays(1.0, 300) and not spare_fleet_pays(1.0, 1000)


def test_savings_routes_serve_each_client_once_within_every_load() -> None:
    """Clarke and Wright's merges never overload a route in any dimension, and every client is on one route."""
    rng = np.random.default_rng(5)
    where = np.arange(1, 61)
    xy = rng.integers(0, 1000, size=(61, 2))
    dist = np.rint(np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))).astype(np.int64)
    demand = np.stack([rng.integers(1, 9, size=60), np.ones(60, dtype=np.int64)], axis=1)
    routes = savings_routes(dist, 0, where, demand, [20, 6], 10)
    assert sorted(c for r in routes for c in r) == list(range(60))
    assert all((demand[r].sum(axis=0) <= [20, 6]).all() for r in routes)
    assert len(routes) < 60  # it merged


def test_savings_never_reverse_a_route_on_a_one_way_matrix() -> None:
    """Three clients on a one-way ring (0 -> 1 -> 2 -> 3 -> 0 cheap, the other way dear): the savings route
    goes the cheap way round, which a reversal would spoil."""
    cheap, dear = 1, 100
    dist = np.full((4, 4), dear, dtype=np.int64)
    np.fill_diagonal(dist, 0)
    for a in range(4):
        dist[a, (a + 1) % 4] = cheap
    routes = savings_routes(dist, 0, np.array([1, 2, 3]), np.ones((3, 1), dtype=np.int64), [10], 2)
    assert routes == [[0, 1, 2]]


def test_a_load_bound_model_starts_from_a_feasible_savings_solution() -> None:
    demands = [float(1 + (i * 7) % 9) for i in range(40)]
    spec = load_spec(demands, capacity=25, max_count=20)
    model = build_model(compile_spec(spec))
    start = savings_start(model.data)
    assert start is not None and start.is_feasible()
    routes = model.routes(start)
    assert verify(compile_spec(spec), routes).feasible


def test_savings_start_only_where_loads_are_the_only_limit() -> None:
    spec = load_spec([2.0] * 10, capacity=10, max_count=8, constraints=[{"kind": "max_route_length", "limit": 400.0}])
    assert savings_start(build_model(compile_spec(spec)).data) is None
