"""Lower bounds: never above a proven optimum (DP on small problems, best-known costs on benchmarks), None
where validity is not proven, and close to the optimum on TSPLIB tours."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hs

from app.problem.instances import parse_instance_file
from app.problem.spec import ProblemSpec
from app.solve.bounds import forest_bound, k_tree, lower_bound, one_tree, radial_bound, route_counts
from app.solve.exact import solve_exact
from app.verify import compile_spec
from tests.solve.problems import scatter

DATA = Path(__file__).parent / "data"


@hs.composite
def bounded_specs(draw: hs.DrawFn, non_metric: bool = False) -> ProblemSpec:
    """Specs the bounds cover: one depot, every stop required, total distance; geometric or an explicit
    matrix that may be asymmetric and break the triangle inequality; closed or open; one route or many;
    with rules that only restrict (capacity, stop and length limits, windows, order).

    `non_metric`: always several routes over a matrix of short and very long legs, where splitting into
    more routes beats any single tour, so the shortcut through the depot is what keeps a bound valid."""
    n = draw(hs.integers(2 if non_metric else 1, 8))
    explicit = non_metric or draw(hs.booleans())
    legs = hs.integers(0, 9).map(lambda v: 1 + v if v < 3 else 90 + v) if non_metric else hs.integers(1, 99)
    locations: list[dict[str, Any]] = [{"label": "D", "x": 50.0, "y": 50.0}]
    for i in range(n):
        loc: dict[str, Any] = {"label": f"S{i}", "x": draw(hs.integers(0, 100)), "y": draw(hs.integers(0, 100))}
        loc["demand"] = draw(hs.integers(0, 5))
        if draw(hs.integers(0, 3)) == 0:
            opens = draw(hs.integers(0, 200))
            loc["window"] = (opens, opens + draw(hs.integers(20, 300)))
        locations.append(loc)
    data: dict[str, Any] = {"locations": locations}
    if explicit:
        size = n + 1
        cells = draw(hs.lists(legs, min_size=size * size, max_size=size * size))
        matrix = np.array(cells, dtype=float).reshape(size, size)
        if non_metric:  # the depot close to every stop, the stops often far from each other
            matrix[0, :] = draw(hs.lists(hs.sampled_from([1, 2, 3]), min_size=size, max_size=size))
            matrix[:, 0] = draw(hs.lists(hs.sampled_from([1, 2, 3]), min_size=size, max_size=size))
        np.fill_diagonal(matrix, 0.0)
        data.update(metric="matrix", matrix=matrix.tolist())
    shape = draw(
        hs.sampled_from(
            ["fixed", "free", "free_open"] if non_metric else ["tour", "path", "fixed", "free", "free_open"]
        )
    )
    data["routes"] = {
        "tour": {"start": "D"},
        "path": {"start": "D", "open_end": True},
        "fixed": {"start": "D", "count": draw(hs.integers(1, min(n, 3))), "empty_allowed": draw(hs.booleans())},
        "free": {"start": "D", "count": None, "min_count": draw(hs.integers(0, 1 if non_metric else min(n, 3)))},
        "free_open": {"start": "D", "count": None, "open_end": True, "min_count": draw(hs.integers(0, min(n, 2)))},
    }[shape]
    rules: list[dict[str, Any]] = []
    if draw(hs.booleans()):
        rules.append({"kind": "capacity", "capacity": draw(hs.integers(8, 16)) * (3 if non_metric else 1)})
    if not non_metric and draw(hs.integers(0, 3)) == 0:
        rules.append({"kind": "max_stops_per_route", "limit": draw(hs.integers(1, 4))})
    if draw(hs.integers(0, 3)) == 0:
        rules.append({"kind": "max_route_length", "limit": float(draw(hs.integers(100, 400)))})
    if any("window" in loc for loc in locations) and draw(hs.booleans()):
        rules.append({"kind": "time_windows", "speed": 2.0})
    if n >= 2 and draw(hs.integers(0, 3)) == 0:
        rules.append({"kind": "precedence", "before": "S0", "after": "S1"})
    data["constraints"] = rules
    return ProblemSpec.model_validate(data)


@settings(derandomize=True, max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(bounded_specs())
def test_the_bound_never_exceeds_the_proven_optimum(spec: ProblemSpec) -> None:
    _below_the_optimum(spec)


@settings(derandomize=True, max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(bounded_specs(non_metric=True))
def test_the_bound_holds_for_several_routes_without_the_triangle_inequality(spec: ProblemSpec) -> None:
    _below_the_optimum(spec)


def _below_the_optimum(spec: ProblemSpec) -> None:
    problem = compile_spec(spec)
    bound = lower_bound(problem, time_limit_s=0.5)
    found = solve_exact(problem)
    if bound is None:  # only when no number of routes can serve the stops
        assert route_counts(problem) is None and found is None
        return
    if found is None:
        return  # infeasible: any bound holds
    routes, optimum, proven = found
    assert proven
    assert 0.0 <= bound <= optimum + 1e-6 * max(1.0, optimum), (bound, optimum, routes)


@pytest.mark.parametrize(
    "changes",
    [
        {"prize": 10.0},
        {"constraints": [{"kind": "visit_exactly", "k": 3}]},
        {"constraints": [{"kind": "one_per_group", "groups": [["S0", "S1"]]}]},
        {"objective": "longest_route", "routes": {"start": "D", "count": 2}},
        {"objective": "longest_leg"},
        {"depots": ("D", "E"), "routes": {"start": "D", "end": "E"}},
        {"depots": ("D", "E"), "routes": {"each": [{"start": "D", "end": "D"}, {"start": "E", "end": "E"}]}},
        {"routes": {"each": [{"start": "D", "end": "D"}, {"start": "D", "end": None}]}},
    ],
    ids=["prizes", "exactly_k", "groups", "longest_route", "longest_leg", "far_end", "two_depots", "mixed_ends"],
)
def test_no_bound_where_its_validity_is_not_proven(changes: dict[str, Any]) -> None:
    """Skippable stops, max-type objectives, several depots or mixed ends: the bounds' arguments fail."""
    changes = dict(changes)
    depots = changes.pop("depots", ("D",))
    assert lower_bound(compile_spec(scatter(5, 3, depots=depots, **changes)), 0.2) is None


def test_no_bound_when_no_route_count_fits() -> None:
    """Four routes that must all visit a stop, three stops: no answer, so nothing to bound."""
    problem = compile_spec(scatter(3, 1, routes={"start": "D", "count": 4}))
    assert route_counts(problem) is None
    assert lower_bound(problem, 0.2) is None


@pytest.mark.parametrize(("name", "optimum"), [("eil51", 426), ("kroA100", 21282)])
def test_tsplib_tours_are_bounded_within_two_percent(name: str, optimum: int) -> None:
    """Held-Karp with subgradient steps reaches the known bounds (eil51 422.5, kroA100 20936.5), rounded up
    because every tour of integer legs has an integer length."""
    problem = compile_spec(parse_instance_file(DATA / f"{name}.tsp", "tsplib"))
    started = time.monotonic()
    bound = lower_bound(problem, time_limit_s=5.0)
    assert bound is not None
    assert 0.98 * optimum <= bound <= optimum
    print(
        f"{name}: bound {bound:g}, optimum {optimum}, gap {100 * (optimum - bound) / optimum:.2f}% "
        f"in {time.monotonic() - started:.2f} s"
    )


def test_the_time_cap_still_gives_a_valid_bound() -> None:
    """No time at all: one 1-tree, weaker but still below the optimum, and quick."""
    problem = compile_spec(parse_instance_file(DATA / "kroA100.tsp", "tsplib"))
    started = time.monotonic()
    bound = lower_bound(problem, time_limit_s=0.0)
    assert time.monotonic() - started < 2.0
    assert bound is not None and 0.8 * 21282 <= bound <= 21282


def test_cvrp_bound_is_below_the_best_known_cost() -> None:
    """A-n32-k5 (best known 784, five routes at least): the K-routes bound beats the radial one and stays
    below the optimum."""
    problem = compile_spec(parse_instance_file(DATA / "A-n32-k5.vrp", "vrplib"))
    bound = lower_bound(problem, time_limit_s=2.0)
    depot = problem.index_of[problem.spec.routes.start or ""]
    radial = radial_bound(problem.matrix, problem.demand, 100.0, closed=True, depot=depot)
    assert route_counts(problem) == (5, 7)
    assert bound is not None and radial < bound <= 784
    print(f"A-n32-k5: bound {bound:g} (radial {radial:.1f}), best known 784")


def test_relaxations_on_a_square() -> None:
    """Depot and four stops on a unit-spaced line: the 1-tree, the K-routes and the forest bounds by hand."""
    points = np.array([0.0, 1.0, 2.0, 3.0, 4.0])  # the depot at 0
    d = np.abs(points[:, None] - points[None, :])
    weight, degree = one_tree(d)
    assert weight == pytest.approx(3 + 1 + 2) and degree.sum() == 10  # path 1-2-3-4 plus edges 0-1, 0-2
    two, _ = k_tree(d, 2, 2)  # two routes: path 1-2-3-4 less its heaviest edge, depot edges 1, 1, 2, 2
    assert two == pytest.approx(2 + 6)
    assert forest_bound(d, 1, 1) == pytest.approx(3 + 1)  # one open route: the path from the depot
    demand = np.array([0.0, 1.0, 1.0, 1.0, 1.0])
    assert radial_bound(d, demand, capacity=2.0, closed=True) == pytest.approx(2 * (1 + 2 + 3 + 4) / 2)
