"""The route bound (column generation, app/solve/bound_columns.py): never above the exact optimum on small
capacity and time-window problems of every shape, still valid when its time runs out, exact where theory says
the relaxation is, and within 1% of the proven optima of X-n101-k25 and R101 once it has converged."""

from __future__ import annotations

import math
import random
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hs

from app.problem.instances import parse_instance_file
from app.problem.spec import ProblemSpec
from app.solve import bounds
from app.solve.bound_columns import ColumnBound
from app.solve.bound_cuts import routes_needed, separate
from app.solve.exact import solve_exact
from app.solve.portfolio import solve
from app.solve.types import SolveCallbacks
from app.verify import Compiled, compile_spec, verify
from tests.solve.problems import scatter

DATA = Path(__file__).parent / "data"
X_N101_K25, R101 = 27591.0, 1637.7  # proven optima (CVRPLIB; DIMACS 2021 convention for R101)


@hs.composite
def route_specs(draw: hs.DrawFn) -> ProblemSpec:
    """Specs the route bound prices: one depot, every stop required, total distance, with a capacity (loads
    whole or not) or time windows (service times, a speed, a start and an end time) or both; geometric or an
    explicit matrix that may be asymmetric and break the triangle inequality; closed or open routes, a free or
    fixed count; and rules the pricing leaves out (stop and length limits, order)."""
    n = draw(hs.integers(1, 8))
    explicit = draw(hs.booleans())
    windows = draw(hs.integers(0, 2))  # 0: capacity only, 1: windows only, 2: both
    whole = draw(hs.booleans())
    locations: list[dict[str, Any]] = [{"label": "D", "x": 50.0, "y": 50.0}]
    for i in range(n):
        loc: dict[str, Any] = {"label": f"S{i}", "x": draw(hs.integers(0, 100)), "y": draw(hs.integers(0, 100))}
        loc["demand"] = draw(hs.integers(1, 6)) if whole else draw(hs.integers(5, 60)) / 10
        if windows:
            opens = draw(hs.integers(0, 150))
            loc["window"] = (opens, opens + draw(hs.integers(5, 120)))
            loc["service_time"] = draw(hs.sampled_from([0.0, 5.0, 10.0]))
        locations.append(loc)
    data: dict[str, Any] = {"locations": locations}
    if explicit:
        size = n + 1
        legs = hs.integers(0, 9).map(lambda v: 1 + v if v < 5 else 60 + 5 * v)  # short and long: no triangle rule
        cells = draw(hs.lists(legs, min_size=size**2, max_size=size**2))
        matrix = np.array(cells, dtype=float).reshape(size, size)
        np.fill_diagonal(matrix, 0.0)
        data.update(metric="matrix", matrix=matrix.tolist())
    shape = draw(hs.sampled_from(["free", "free_open", "fixed", "bounded"]))
    data["routes"] = {
        "free": {"start": "D", "count": None, "min_count": draw(hs.integers(0, min(n, 2)))},
        "free_open": {"start": "D", "count": None, "open_end": True},
        "fixed": {"start": "D", "count": draw(hs.integers(1, min(n, 3))), "empty_allowed": draw(hs.booleans())},
        "bounded": {"start": "D", "count": None, "max_count": draw(hs.integers(1, 3))},
    }[shape]
    rules: list[dict[str, Any]] = []
    if windows != 1:
        rules.append({"kind": "capacity", "capacity": draw(hs.integers(6, 14))})
    if windows:
        rule: dict[str, Any] = {"kind": "time_windows", "speed": draw(hs.sampled_from([1.0, 2.0]))}
        rule["start_time"] = draw(hs.sampled_from([0.0, 20.0]))
        if draw(hs.booleans()):
            rule["end_by"] = float(draw(hs.integers(150, 400)))
        rules.append(rule)
    if draw(hs.integers(0, 4)) == 0:
        rules.append({"kind": "max_stops_per_route", "limit": draw(hs.integers(1, 3))})
    if draw(hs.integers(0, 4)) == 0:
        rules.append({"kind": "max_route_length", "limit": float(draw(hs.integers(100, 300)))})
    if n >= 2 and draw(hs.integers(0, 4)) == 0:
        rules.append({"kind": "precedence", "before": "S0", "after": "S1"})
    data["constraints"] = rules
    return ProblemSpec.model_validate(data)


def _route_bound(problem: Compiled, seconds: float = 5.0) -> ColumnBound:
    found = bounds.route_lower_bound(problem, seconds)
    assert found is not None  # every spec drawn is one the pricing takes
    return found


@settings(derandomize=True, max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(route_specs())
def test_the_route_bound_never_exceeds_the_proven_optimum(spec: ProblemSpec) -> None:
    problem = compile_spec(spec)
    if bounds.route_counts(problem) is None:
        return  # no number of routes fits: nothing to bound (lower_bound says None)
    found = _route_bound(problem)
    exact = solve_exact(problem)
    if exact is None:
        return  # infeasible: any bound holds
    routes, optimum, proven = exact
    assert proven
    assert found.bound <= optimum + 1e-6 * max(1.0, optimum), (found, optimum, routes)
    if found.finished:  # converged: the Lagrangian value is the master's LP value (strong duality)
        assert found.bound == pytest.approx(found.master, rel=1e-6, abs=1e-4)
    stated = bounds.lower_bound(problem, 1.0)
    assert stated is not None and stated <= optimum + 1e-6 * max(1.0, optimum)


def test_with_capacity_cuts_it_stays_below_the_optimum() -> None:
    """Forty seeded CVRPs of 9 to 12 stops, near enough the DP's limit that the master's point crosses sets of
    stops too lightly: cuts are added on most, and the bound stays at or below the proven optimum."""
    with_cuts = 0
    for seed in range(40):
        rng = random.Random(seed)
        capacity = rng.randint(8, 14)
        spec = scatter(rng.randint(9, 12), seed, demand=6, routes={"start": "D", "count": None},
                       constraints=[{"kind": "capacity", "capacity": capacity}])  # fmt: skip
        problem = compile_spec(spec)
        found = _route_bound(problem)
        exact = solve_exact(problem)
        assert exact is not None and exact[2]
        assert found.bound <= exact[1] + 1e-6 * exact[1], (seed, found, exact)
        with_cuts += found.cuts > 0
    assert with_cuts >= 20


def test_it_is_exact_where_every_stop_needs_its_own_route() -> None:
    """Each load over half the capacity: the only routes are one-stop round trips, so the relaxation is the
    answer itself."""
    problem = compile_spec(scatter(9, 3, demand=1, routes={"start": "D", "count": None}))
    spec = problem.spec.model_copy(
        update={
            "locations": [
                loc.model_copy(update={"demand": 6.0 + i % 3}) if i else loc
                for i, loc in enumerate(problem.spec.locations)
            ]
        }
    )
    problem = compile_spec(
        ProblemSpec.model_validate({**spec.model_dump(), "constraints": [{"kind": "capacity", "capacity": 10.0}]})
    )
    found = _route_bound(problem)
    alone = [[s] for s in problem.stops]
    assert found.finished
    assert found.bound == pytest.approx(verify(problem, alone).cost, rel=1e-8)  # less the margin for rounding


@pytest.mark.parametrize("seed", [1, 3, 4, 8, 9])
def test_it_is_exact_for_one_route_through_windows(seed: int) -> None:
    """One route and at most nine stops: every ng-route remembers every stop, so priced routes are elementary,
    and one route covering each stop once is a tour: the relaxation's value is the optimum."""
    problem = compile_spec(
        scatter(7, seed, windows=True, service=5.0, routes={"start": "D", "count": 1},
                constraints=[{"kind": "time_windows", "speed": 1.0}])
    )  # fmt: skip
    exact = solve_exact(problem)
    assert exact is not None
    found = _route_bound(problem)
    assert found.finished
    assert found.bound == pytest.approx(exact[1], rel=1e-7)


def test_q_routes_are_exact_for_three_stops_on_one_route() -> None:
    """Three stops, one route, a capacity of exactly their loads: a q-route without 2-cycles through three
    stops visits each once, and no longer one fits, so the relaxation is the best tour."""
    problem = compile_spec(
        scatter(3, 8, demand=4, routes={"start": "D", "count": 1}, constraints=[{"kind": "capacity", "capacity": 1}])
    )
    total = float(problem.demand.sum())
    problem = compile_spec(
        ProblemSpec.model_validate(
            {**problem.spec.model_dump(), "constraints": [{"kind": "capacity", "capacity": total}]}
        )
    )
    exact = solve_exact(problem)
    assert exact is not None
    found = _route_bound(problem)
    assert found.finished and found.bound == pytest.approx(exact[1], rel=1e-8)


def test_a_bound_cut_short_is_still_below_the_optimum() -> None:
    """However early the time runs out, the bound stated is one a finished pricing round proved: it only rises,
    never past the proven optimum; with no time at all there is none."""
    problem = compile_spec(parse_instance_file(DATA / "X-n101-k25.vrp", "vrplib"))
    none = _route_bound(problem, 0.0)
    assert not math.isfinite(none.bound) and none.exact_rounds == 0
    for seconds in (0.02, 0.1, 0.3):
        found = _route_bound(problem, seconds)
        assert found.bound <= X_N101_K25
        steps = [b for _, b in found.history]
        assert steps == sorted(steps)


def test_a_stop_request_ends_it_at_once() -> None:
    problem = compile_spec(parse_instance_file(DATA / "R101.txt", "solomon"))
    started = time.monotonic()
    found = bounds.route_lower_bound(problem, 60.0, should_stop=lambda: time.monotonic() - started > 0.05)
    assert found is not None and not found.finished and found.bound <= R101


@pytest.mark.parametrize(
    ("name", "fmt", "optimum"), [("X-n101-k25.vrp", "vrplib", X_N101_K25), ("R101.txt", "solomon", R101)]
)
def test_the_benchmarks_are_bounded_within_one_percent(name: str, fmt: str, optimum: float) -> None:
    """Converged (given all the time it needs), on instances whose optimum is proven: q-routes with capacity
    cuts on X-n101-k25 (27,392 against 27,591), ng-routes on R101 (1,631.15 against 1,637.7)."""
    problem = compile_spec(parse_instance_file(DATA / name, fmt))
    found = _route_bound(problem, 120.0)
    assert found.finished
    assert 0.99 * optimum <= found.bound <= optimum
    stated = bounds.lower_bound(problem, 120.0)
    assert stated is not None and 0.99 * optimum <= stated <= optimum
    print(f"{name}: route bound {found.bound:.1f} of {optimum}, {found.rounds} pricing rounds, {found.cuts} cuts")


def _point(m: int, routes: list[list[int]]) -> np.ndarray:
    """The edge values of closed routes (node numbers, the depot 0 left out), as a symmetric matrix."""
    point = np.zeros((m, m))
    for route in routes:
        walk = [0, *route, 0]
        for a, b in zip(walk, walk[1:], strict=False):
            point[a, b] += 1.0
    return point + point.T


def test_capacity_cuts_are_violated_sets_and_never_cut_off_an_answer() -> None:
    """A point whose first route carries more than the capacity: the separation finds that route's stops (each
    set it returns falls short of 2 r(S)); an answer's own point violates no cut."""
    problem = compile_spec(parse_instance_file(DATA / "A-n32-k5.vrp", "vrplib"))
    depot = problem.index_of[problem.spec.routes.start or ""]
    nodes = [depot, *(problem.index_of[s] for s in problem.stops)]
    demand = problem.demand[nodes]
    m = len(nodes)
    heavy, load = [], 0.0
    for k in range(1, m):
        heavy.append(k)
        load += demand[k]
        if load > 100.0:
            break
    point = _point(m, [heavy, *([k] for k in range(1, m) if k not in heavy)])
    found = separate(point, demand, 100.0, set())
    assert any(set(np.nonzero(mask)[0]) == set(heavy) for mask, _ in found)
    for mask, need in found:
        assert not mask[0]
        assert float(point[mask][:, ~mask].sum()) < need - 1e-6
        assert need == 2 * routes_needed(float(demand[mask].sum()), 100.0)
    routes: list[list[int]] = [[]]  # a feasible answer: the stops in file order, a new route when one is full
    load = 0.0
    for k in range(1, m):
        if load + demand[k] > 100.0:
            routes.append([])
            load = 0.0
        routes[-1].append(k)
        load += demand[k]
    assert separate(_point(m, routes), demand, 100.0, set()) == []


def test_the_portfolio_states_the_route_bound_beside_its_answer() -> None:
    """A 30-stop capacity problem solved for 3 s: the bound runs first (beside the twin where there is one)
    and the answer states it, within 5% of its cost and never above."""
    spec = scatter(30, 11, demand=9, routes={"start": "D", "count": None},
                   constraints=[{"kind": "capacity", "capacity": 30}])  # fmt: skip
    problem = compile_spec(spec)
    assert bounds.route_bound_applies(problem)
    result = solve(problem, 3.0, SolveCallbacks(), lambda: False)
    assert result.best is not None and result.best.verdict.feasible and not result.optimal
    assert result.lower_bound is not None
    assert 0.95 * result.best.verdict.cost <= result.lower_bound <= result.best.verdict.cost
