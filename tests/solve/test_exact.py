"""The subset DP: optimal against brute force on tiny problems, for each route shape, rule and objective."""

from __future__ import annotations

import time
from itertools import permutations

import numpy as np
import pytest

from app.problem.constraints import TimeWindows
from app.solve.exact import ExactGenerator, plan, solve_exact
from app.solve.exact.routes import essential_clocks
from app.verify import compile_spec, verify
from tests.solve.brute import brute_force
from tests.solve.problems import feasible, run, scatter


def _permutation_best(problem) -> float:
    """The shortest route over every order of the stops, from the matrix (numpy over all permutations)."""
    ends = problem.spec.routes.ends(0)
    stops = [problem.index_of[s] for s in problem.stops]
    orders = np.array(list(permutations(stops)))
    m = problem.matrix
    cost = m[problem.index_of[ends.start], orders[:, 0]] + m[orders[:, :-1], orders[:, 1:]].sum(axis=1)
    if ends.end is not None:
        cost += m[orders[:, -1], problem.index_of[ends.end]]
    return float(cost.min())


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize(
    "shape",
    [
        {"start": "D"},  # closed tour
        {"start": "D", "end": "E"},  # path with a fixed far end
        {"start": "D", "open_end": True},  # open path
    ],
)
@pytest.mark.parametrize("n", [7, 8])
def test_held_karp_matches_brute_force(n: int, shape: dict, seed: int) -> None:
    """One route through 7-8 stops: the DP's cost is the best over every permutation."""
    problem = compile_spec(scatter(n, seed, depots=("D", "E"), routes=shape))
    found = solve_exact(problem)
    assert found is not None
    routes, cost, proven = found
    assert proven
    assert verify(problem, routes).feasible
    assert verify(problem, routes).cost == pytest.approx(cost)
    assert cost == pytest.approx(_permutation_best(problem))


def test_twelve_stop_tsp_is_proven_optimal_by_the_portfolio() -> None:
    """The portfolio ends on the DP's proof: optimal, with the lower bound equal to the cost."""
    solved = run(scatter(12, 7), limit=10.0)
    feasible(solved)
    best = solved.result.best
    assert best is not None and best.generator == "exact" and best.proven_optimal
    assert solved.result.optimal
    assert solved.result.lower_bound == pytest.approx(best.verdict.cost)
    print(f"12-stop proof in {solved.elapsed:.3f} s")


def test_sixteen_stop_tsp_is_in_reach() -> None:
    """The DP handles one route through 16 stops (2^16 x 16 states)."""
    problem = compile_spec(scatter(16, 4))
    assert plan(problem) is not None
    started = time.monotonic()
    found = solve_exact(problem)
    assert found is not None and found[2]
    print(f"16-stop DP in {time.monotonic() - started:.3f} s")


def test_too_big_is_declined() -> None:
    assert not ExactGenerator().supports(compile_spec(scatter(40, 1)))
    assert not ExactGenerator().supports(compile_spec(scatter(20, 1, routes={"start": "D", "count": 2})))


TINY = {
    "capacity": {
        "demand": 5,
        "routes": {"start": "D", "count": None},
        "constraints": [{"kind": "capacity", "capacity": 8}],
    },
    "max_route_length": {
        "routes": {"start": "D", "count": 3, "empty_allowed": True},
        "constraints": [{"kind": "max_route_length", "limit": 160}],
    },
    "max_stops_per_route": {
        "routes": {"start": "D", "count": None, "max_count": 3},
        "constraints": [{"kind": "max_stops_per_route", "limit": 2}],
    },
    "time_windows": {
        "windows": True,
        "service": 5.0,
        "routes": {"start": "D", "count": None},
        "constraints": [{"kind": "time_windows", "speed": 1.0, "end_by": 500.0}],
    },
    "precedence_same_route": {
        "routes": {"start": "D", "count": 2},
        "constraints": [{"kind": "precedence", "before": "S3", "after": "S0", "same_route": True}],
    },
    "precedence_across_days": {
        "routes": {"start": "D", "count": 2},
        "constraints": [
            {"kind": "precedence", "before": "S3", "after": "S0"},
            {"kind": "precedence", "before": "S1", "after": "S2"},
        ],
    },
    "assignment": {
        "routes": {"start": "D", "count": 3, "empty_allowed": True},
        "constraints": [
            {"kind": "assignment", "stop": "S0", "route": 3},
            {"kind": "assignment", "stop": "S1", "route": 3},
        ],
    },
    "visit_exactly": {"routes": {"start": "D"}, "constraints": [{"kind": "visit_exactly", "k": 3}]},
    "one_per_group": {
        "routes": {"start": "D"},
        "constraints": [{"kind": "one_per_group", "groups": [["S0", "S1"], ["S2", "S3", "S4"]]}],
    },
    "prizes": {"prize": 30.0, "routes": {"start": "D"}},
    "each_day_its_depots": {
        "depots": ("D", "E"),
        "routes": {"count": None, "each": [{"start": "D", "end": "E"}, {"start": "E", "end": None}]},
    },
    "free_count_min": {"routes": {"start": "D", "count": None, "min_count": 2}},
    "longest_route": {"routes": {"start": "D", "count": 2}, "objective": "longest_route"},
    "longest_leg": {"routes": {"start": "D", "count": 2}, "objective": "longest_leg"},
    "several_time_windows": {
        "windows": True,
        "service": 5.0,
        "routes": {"start": "D", "count": None},
        "constraints": [
            {"kind": "time_windows", "speed": 1.0, "end_by": 500.0},
            {"kind": "time_windows", "speed": 2.0, "start_time": 60.0, "end_by": 420.0},
        ],
    },
    "time_windows_longest_leg": {
        "windows": True,
        "routes": {"start": "D", "count": 2, "empty_allowed": True},
        "constraints": [{"kind": "time_windows", "speed": 1.0}],
        "objective": "longest_leg",
    },
    "length_limit_longest_leg": {
        "routes": {"start": "D", "count": 2},
        "constraints": [{"kind": "max_route_length", "limit": 150}],
        "objective": "longest_leg",
    },
    "windows_length_limit_longest_leg": {
        "windows": True,
        "routes": {"start": "D", "count": None},
        "constraints": [{"kind": "time_windows", "speed": 2.0}, {"kind": "max_route_length", "limit": 170}],
        "objective": "longest_leg",
    },
    "longest_route_capacity": {
        "demand": 5,
        "routes": {"start": "D", "count": 3, "empty_allowed": True},
        "constraints": [{"kind": "capacity", "capacity": 9}],
        "objective": "longest_route",
    },
}


@pytest.mark.parametrize("name", sorted(TINY))
def test_subset_dp_matches_brute_force(name: str) -> None:
    """Five stops, each rule or objective: the DP's proven answer costs what the best of all answers does."""
    options = dict(TINY[name])
    spec = scatter(5, 11 + sorted(TINY).index(name), depots=options.pop("depots", ("D",)), **options)
    problem = compile_spec(spec)
    found = solve_exact(problem)
    reference = brute_force(problem)
    assert reference is not None
    assert found is not None
    routes, cost, proven = found
    assert proven
    verdict = verify(problem, routes)
    assert verdict.feasible, verdict.messages()
    assert verdict.cost == pytest.approx(cost)
    assert cost == pytest.approx(reference[0])


FREE_ORDERED = {
    "assigned_to_day_three": [{"kind": "assignment", "stop": "S0", "route": 3}],
    "order_across_days": [
        {"kind": "precedence", "before": "S2", "after": "S0"},
        {"kind": "max_stops_per_route", "limit": 2},
    ],
    # S0 on day 2, the others after it, one stop a day: [[], [S0], [S1], [S2]], four days for three stops
    "empty_day_then_one_stop_a_day": [
        {"kind": "assignment", "stop": "S0", "route": 2},
        {"kind": "precedence", "before": "S0", "after": "S1"},
        {"kind": "precedence", "before": "S0", "after": "S2"},
        {"kind": "max_stops_per_route", "limit": 1},
    ],
}


@pytest.mark.parametrize("name", sorted(FREE_ORDERED))
@pytest.mark.parametrize("min_count", [2, 3])
def test_free_count_with_numbered_days_is_exact(name: str, min_count: int) -> None:
    """A free count of at least two days where day numbers matter: empty days may be needed before an
    assigned one, and more days than stops."""
    routes = {"start": "D", "count": None, "min_count": min_count}
    problem = compile_spec(scatter(3, 5, routes=routes, constraints=FREE_ORDERED[name]))
    found = solve_exact(problem)
    reference = brute_force(problem)
    assert reference is not None and found is not None
    routes_found, cost, proven = found
    assert proven and verify(problem, routes_found).feasible
    assert cost == pytest.approx(reference[0])


def test_redundant_time_window_rules_are_folded() -> None:
    """A rule that leaves no earlier, drives no faster and returns no later than another is implied by it;
    equal rules keep one copy; rules that each bind somewhere both stay."""
    slow_late = TimeWindows(speed=1.0, start_time=10.0, end_by=100.0)
    fast_early = TimeWindows(speed=2.0, start_time=0.0, end_by=200.0)
    tight_return = TimeWindows(speed=2.0, start_time=0.0, end_by=50.0)
    assert essential_clocks([fast_early, slow_late]) == [slow_late]
    assert essential_clocks([slow_late, slow_late.model_copy()]) == [slow_late]
    assert essential_clocks([slow_late, tight_return]) == [slow_late, tight_return]


def test_time_window_labels_match_brute_force_on_one_route() -> None:
    """Windows on a single route of 7 stops: Pareto labels find the best schedule-feasible order."""
    spec = scatter(7, 5, windows=True, service=3.0, constraints=[{"kind": "time_windows", "speed": 2.0}])
    problem = compile_spec(spec)
    found = solve_exact(problem)
    feasible_costs = [v.cost for p in permutations(problem.stops) if (v := verify(problem, [list(p)])).feasible]
    assert found is not None and found[2]
    assert found[1] == pytest.approx(min(feasible_costs))
