"""Every constraint kind, route shape and objective: the portfolio's answer on a problem too big for the DP
is feasible to the verifier and visibly honours the rule (checked directly on the routes)."""

from __future__ import annotations

import pytest

from app.problem.constraints import TimeWindows
from app.verify import verify
from tests.solve.problems import feasible, length, run, scatter

N = 25  # too many stops for the exact DP: the local search must do it
LIMIT = 0.6


def test_capacity() -> None:
    spec = scatter(
        N, 1, demand=9, routes={"start": "D", "count": None}, constraints=[{"kind": "capacity", "capacity": 25}]
    )
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    demand = {loc.label: loc.demand for loc in spec.locations}
    assert all(sum(demand[s] for s in r) <= 25 for r in routes)
    assert sorted(s for r in routes for s in r) == sorted(solved.problem.stops)


def test_capacity_with_a_fixed_fleet() -> None:
    spec = scatter(
        N, 2, demand=9, routes={"start": "D", "count": 7}, constraints=[{"kind": "capacity", "capacity": 25}]
    )
    routes = feasible(run(spec, LIMIT))
    demand = {loc.label: loc.demand for loc in spec.locations}
    assert len(routes) == 7 and all(routes)
    assert all(sum(demand[s] for s in r) <= 25 for r in routes)


def test_max_route_length() -> None:
    spec = scatter(N, 3, routes={"start": "D", "count": None}, constraints=[{"kind": "max_route_length", "limit": 140}])
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    assert all(length(solved.problem, "D", r, "D") <= 140 + 1e-9 for r in routes)


def test_max_stops_per_route() -> None:
    spec = scatter(
        N, 4, routes={"start": "D", "count": None}, constraints=[{"kind": "max_stops_per_route", "limit": 4}]
    )
    routes = feasible(run(spec, LIMIT))
    assert all(len(r) <= 4 for r in routes) and len(routes) >= 7


def test_time_windows() -> None:
    spec = scatter(
        N,
        5,
        windows=True,
        service=5.0,
        routes={"start": "D", "count": None},
        constraints=[{"kind": "time_windows", "speed": 2.0, "start_time": 10.0, "end_by": 600.0}],
    )
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    tw = spec.constraints[0]
    assert isinstance(tw, TimeWindows)
    for r in routes:
        clock, here = tw.start_time, "D"
        for s in r:
            loc = spec.location(s)
            arrive = clock + length(solved.problem, here, [], s) / tw.speed
            assert loc.window is not None and max(arrive, loc.window[0]) <= loc.window[1] + 1e-9
            clock, here = max(arrive, loc.window[0]) + loc.service_time, s
        assert clock + length(solved.problem, here, [], "D") / tw.speed <= 600.0 + 1e-9


def test_precedence_on_the_same_route() -> None:
    spec = scatter(
        N,
        6,
        routes={"start": "D", "count": 3},
        constraints=[
            {"kind": "precedence", "before": "S1", "after": "S2", "same_route": True},
            {"kind": "precedence", "before": "S7", "after": "S3", "same_route": True},
        ],
    )
    routes = feasible(run(spec, LIMIT))
    where = {s: (i, r.index(s)) for i, r in enumerate(routes) for s in r}
    for before, after in (("S1", "S2"), ("S7", "S3")):
        assert where[before][0] == where[after][0] and where[before][1] < where[after][1]


def test_precedence_across_days() -> None:
    spec = scatter(
        N,
        7,
        routes={"start": "D", "count": 3},
        constraints=[
            {"kind": "precedence", "before": "S1", "after": "S2"},
            {"kind": "precedence", "before": "S2", "after": "S3"},
            {"kind": "precedence", "before": "S9", "after": "S4"},
        ],
    )
    routes = feasible(run(spec, LIMIT))
    where = {s: (i, r.index(s)) for i, r in enumerate(routes) for s in r}
    assert where["S1"] < where["S2"] < where["S3"] and where["S9"] < where["S4"]


def test_assignment() -> None:
    spec = scatter(
        N,
        8,
        routes={"start": "D", "count": 3},
        constraints=[
            {"kind": "assignment", "stop": "S1", "route": 3},
            {"kind": "assignment", "stop": "S2", "route": 3},
            {"kind": "assignment", "stop": "S3", "route": 1},
        ],
    )
    routes = feasible(run(spec, LIMIT))
    assert "S1" in routes[2] and "S2" in routes[2] and "S3" in routes[0]


def test_assignment_with_a_free_count() -> None:
    """A stop pinned to route 4 makes the answer list at least four routes."""
    spec = scatter(
        N, 9, routes={"start": "D", "count": None}, constraints=[{"kind": "assignment", "stop": "S5", "route": 4}]
    )
    routes = feasible(run(spec, LIMIT))
    assert len(routes) >= 4 and "S5" in routes[3]


def test_visit_exactly() -> None:
    spec = scatter(N, 10, constraints=[{"kind": "visit_exactly", "k": 8}])
    routes = feasible(run(spec, LIMIT))
    assert sum(len(r) for r in routes) == 8


def test_one_per_group() -> None:
    groups = [["S1", "S2", "S3"], ["S4", "S5"], ["S6", "S7", "S8", "S9"]]
    spec = scatter(N, 11, constraints=[{"kind": "one_per_group", "groups": groups}])
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    visited = {s for r in routes for s in r}
    assert all(len(visited & set(g)) == 1 for g in groups)
    grouped = {s for g in groups for s in g}
    assert all(s in visited for s in solved.problem.stops if s not in grouped)


def test_optional_stops_with_prizes() -> None:
    spec = scatter(N, 12, prize=25.0)
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    best = solved.result.best
    assert best is not None
    skipped = best.verdict.unassigned
    assert skipped and len(skipped) < N
    assert best.verdict.cost == pytest.approx(length(solved.problem, "D", routes[0], "D") + 25.0 * len(skipped))
    for stop in skipped:
        assert "prize of 25" in solved.result.unassigned_reason(stop)


def test_fixed_end_path() -> None:
    spec = scatter(N, 13, depots=("A", "B"), routes={"start": "A", "end": "B"})
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    assert solved.result.best is not None
    assert solved.result.best.verdict.cost == pytest.approx(length(solved.problem, "A", routes[0], "B"))


def test_open_routes() -> None:
    spec = scatter(N, 14, routes={"start": "D", "count": 2, "open_end": True})
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    assert solved.result.best is not None
    assert solved.result.best.verdict.cost == pytest.approx(sum(length(solved.problem, "D", r, None) for r in routes))


def test_each_route_its_own_ends() -> None:
    """Three days from three hotels, the last one ending wherever it ends, none over 250."""
    spec = scatter(
        N,
        15,
        depots=("H1", "H2", "H3"),
        routes={
            "count": None,
            "each": [{"start": "H1", "end": "H2"}, {"start": "H2", "end": "H3"}, {"start": "H3", "end": None}],
        },
        constraints=[{"kind": "max_route_length", "limit": 250}],
    )
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    ends = [("H1", "H2"), ("H2", "H3"), ("H3", None)]
    assert len(routes) == 3
    assert all(length(solved.problem, s, r, e) <= 250 + 1e-9 for r, (s, e) in zip(routes, ends, strict=True))


def test_empty_routes_allowed() -> None:
    spec = scatter(N, 16, routes={"start": "D", "count": 6, "empty_allowed": True})
    routes = feasible(run(spec, LIMIT))
    assert len(routes) <= 6


def test_free_count_between_bounds() -> None:
    spec = scatter(N, 17, routes={"start": "D", "count": None, "min_count": 3, "max_count": 4})
    routes = feasible(run(spec, LIMIT))
    assert 3 <= sum(1 for r in routes if r) and len(routes) <= 4


def test_longest_route_balances() -> None:
    """Minimising the longest route gives a smaller maximum than minimising the total."""
    common = {"routes": {"start": "D", "count": 4}}
    balanced = run(scatter(N, 18, objective="longest_route", **common), LIMIT)
    total = run(scatter(N, 18, **common), LIMIT)
    feasible(balanced)
    feasible(total)
    assert balanced.result.best is not None and total.result.best is not None
    best = balanced.result.best.verdict
    assert best.cost == pytest.approx(max(best.route_costs))
    assert best.cost <= max(total.result.best.verdict.route_costs) + 1e-9


def test_longest_leg() -> None:
    """The bottleneck objective: the answer's cost is its longest leg, no longer than a plain tour's."""
    spec = scatter(N, 19, objective="longest_leg")
    solved = run(spec, LIMIT)
    routes = feasible(solved)
    path = ["D", *routes[0], "D"]
    legs = [length(solved.problem, a, [], b) for a, b in zip(path, path[1:], strict=False)]
    assert solved.result.best is not None
    assert solved.result.best.verdict.cost == pytest.approx(max(legs))
    plain = run(scatter(N, 19), LIMIT).result.best
    assert plain is not None
    plain_path = ["D", *plain.routes[0], "D"]
    plain_legs = [length(solved.problem, a, [], b) for a, b in zip(plain_path, plain_path[1:], strict=False)]
    assert max(legs) <= max(plain_legs) + 1e-9


def test_everything_at_once() -> None:
    """Capacity, windows, an assignment, an order rule and prizes together, on a fixed fleet."""
    spec = scatter(
        N,
        20,
        demand=6,
        windows=True,
        service=2.0,
        routes={"start": "D", "count": 5},
        constraints=[
            {"kind": "capacity", "capacity": 40},
            {"kind": "time_windows", "end_by": 800},
            {"kind": "assignment", "stop": "S0", "route": 2},
            {"kind": "precedence", "before": "S3", "after": "S4"},
        ],
    )
    solved = run(spec, 1.0)
    routes = feasible(solved)
    assert "S0" in routes[1]
    assert verify(solved.problem, routes).feasible
