"""The fleet engine (OR-Tools) through the portfolio: each new kind honoured where it binds, every answer
judged by the verifier, and tiny mixed problems solved as well as trying every answer."""

from __future__ import annotations

import random
from typing import Any

import pytest

from app.problem.spec import ProblemSpec
from app.solve.portfolio import SolveResult, default_generators, solve
from app.solve.registry import ENTRIES
from app.solve.types import SolveCallbacks
from app.verify import compile_spec, verify
from tests.fleet.brute import best_by_brute_force
from tests.fleet.problems import depot_line, van


def run(spec: ProblemSpec, seconds: float = 1.0) -> SolveResult:
    result = solve(compile_spec(spec), seconds, SolveCallbacks(), lambda: False)
    assert result.best is not None and result.best.verdict.feasible, result.best
    again = verify(spec, result.best.routes)  # what the portfolio reports is the verifier's judgement
    assert again.feasible and again.rank == result.best.verdict.rank
    return result


def routes_of(result: SolveResult) -> list[list[str]]:
    assert result.best is not None
    return result.best.routes


def test_only_the_fleet_engine_takes_fleet_problems() -> None:
    """Every other generator of the registry declines a fleet problem, and the fleet engine any other."""
    fleet = compile_spec(depot_line())
    plain = compile_spec(
        ProblemSpec.model_validate(
            {"locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 1, "y": 0}], "routes": {"start": "D"}}
        )
    )
    for e in ENTRIES:
        gen = e.make()
        assert gen.supports(fleet) == (e.name == "ortools_fleet"), e.name
        if e.name == "ortools_fleet":
            assert not gen.supports(plain)
    assert [g.name for g in default_generators(fleet) if g.supports(fleet)] == ["ortools_fleet"]


def test_capacity_in_two_dimensions_splits_the_load() -> None:
    """Weight fits one van, volume does not: two vans go out, each within both dimensions."""
    spec = depot_line(
        vehicles=[van(capacity=[10, 2]), van(capacity=[10, 2])],
        locations={"A": {"delivery": [1, 1]}, "B": {"delivery": [1, 1]}, "C": {"delivery": [1, 1]}},
    )
    result = run(spec)
    assert sorted(len(r) for r in routes_of(result) if r) == [1, 2]
    assert result.best is not None and not result.best.verdict.unassigned


def test_skills_put_the_stop_on_the_vehicle_that_has_them() -> None:
    spec = depot_line(
        vehicles=[van(name="bike"), van(name="fridge", skills=["cold"])], locations={"C": {"skills": ["cold"]}}
    )
    routes = routes_of(run(spec))
    assert len(routes) == 2 and "C" in routes[1] and "C" not in routes[0]


def test_several_windows_order_the_route() -> None:
    """A's only windows are late; B and C must come first in their early windows."""
    spec = depot_line(
        locations={"A": {"windows": [[0, 0.5], [20, 30]]}, "B": {"windows": [[0, 2]]}, "C": {"windows": [[2, 4]]}}
    )
    assert routes_of(run(spec)) == [["B", "C", "A"]]


def test_shift_leaves_out_what_does_not_fit_with_its_reason() -> None:
    """A 5-unit shift reaches A and B and back, but not C."""
    spec = depot_line(vehicles=[van(shift=[100, 105])], locations={"C": {"x": 3}})
    result = run(spec)
    assert result.best is not None and result.best.verdict.unassigned == ["C"]
    assert "shift" in result.unassigned_reason("C")


def test_pickup_and_delivery_on_one_vehicle_pickup_first() -> None:
    """The shipment goes C -> A, against the way the line runs."""
    pair = [{"kind": "pickup_delivery", "pickup": "C", "delivery": "A", "amount": [1]}]
    spec = depot_line(vehicles=[van(capacity=[1]), van(capacity=[1])], constraints=pair)
    routes = [r for r in routes_of(run(spec)) if "A" in r]
    assert len(routes) == 1 and routes[0].index("C") < routes[0].index("A")


def test_priority_decides_what_is_left_out() -> None:
    """Room for one stop: the one with the priority goes, though the other is nearer."""
    spec = depot_line(vehicles=[van(max_tasks=1)], locations={"C": {"priority": 3}})
    assert routes_of(run(spec)) == [["C"]]


def test_fixed_cost_keeps_the_second_vehicle_home() -> None:
    """Two vehicles at opposite ends would be shorter, but the second one's fixed cost is higher."""
    spec = depot_line(
        vehicles=[van(fixed_cost=0), {"start": "E", "end": "E", "fixed_cost": 50}],
        locations={"E": {"x": 4, "y": 0}},
    )
    routes = routes_of(run(spec))
    assert routes == [["A", "B", "C"]] or routes == [["C", "B", "A"]]


def test_limits_max_tasks_travel_time_and_distance() -> None:
    """Each limit lets the van serve two stops: the cheapest two (A, B: 4 there and back), C left out."""
    for limit in ({"max_tasks": 2}, {"max_travel_time": 4}, {"max_distance": 5}):
        result = run(depot_line(vehicles=[van(**limit)]))
        assert result.best is not None and result.best.verdict.unassigned == ["C"], limit
        assert routes_of(result) == [["A", "B"]] or routes_of(result) == [["B", "A"]]
        reason = result.unassigned_reason("C")
        assert "could be served alone" in reason or next(iter(limit)) in reason, reason


def test_open_end_and_durations() -> None:
    """An open van ends at its last stop; travel time comes from the durations matrix."""
    durations = [[abs(i - j) * 10 for j in range(4)] for i in range(4)]
    spec = depot_line(vehicles=[{"start": "D", "end": None, "shift": [0, 25]}], durations=durations)
    result = run(spec)
    assert result.best is not None and result.best.verdict.unassigned == ["C"]  # C is at 30


def _mixed(seed: int) -> ProblemSpec:
    """Four stops and two vehicles with a random mix of every kind; durations apart from distances."""
    rng = random.Random(seed)
    labels = ["D", "E", "A", "B", "C", "F"]
    xy = {label: (rng.randint(0, 20), rng.randint(0, 20)) for label in labels}
    locations: list[dict[str, Any]] = [{"label": label, "x": xy[label][0], "y": xy[label][1]} for label in labels]
    for loc in locations[2:]:
        loc["delivery"] = [rng.randint(0, 3), rng.randint(0, 2)]
        loc["service_time"] = rng.randint(0, 5)
        if rng.random() < 0.5:
            a = rng.randint(0, 40)
            loc["windows"] = [[a, a + 10], [a + 30, a + 45]]
        if rng.random() < 0.3:
            loc["skills"] = ["s"]
        loc["priority"] = rng.choice([0, 0, 5])
    n = len(labels)
    durations = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(n):
            d = abs(xy[labels[i]][0] - xy[labels[j]][0]) + abs(xy[labels[i]][1] - xy[labels[j]][1])
            durations[i][j] = float(2 * d)
    vehicles = [
        {
            "name": "one",
            "start": "D",
            "end": "D",
            "capacity": [4, 3],
            "shift": [0, 120],
            "skills": ["s"],
            "fixed_cost": 10,
        },
        {"name": "two", "start": "E", "end": None, "capacity": [5, 2], "max_tasks": 2, "cost_per_time": 0.5},
    ]
    return ProblemSpec.model_validate(
        {
            "locations": locations,
            "durations": durations,
            "routes": {"vehicles": vehicles},
            "constraints": [{"kind": "pickup_delivery", "pickup": "C", "delivery": "F", "amount": [1, 1]}],
        }
    )


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_tiny_mixed_problems_match_trying_everything(seed: int) -> None:
    """On four stops and two vehicles mixing every kind, the engine's answer ranks with the best there is."""
    spec = _mixed(seed)
    _, best = best_by_brute_force(compile_spec(spec))
    found = run(spec, seconds=1.5)
    assert found.best is not None
    got = found.best.verdict
    assert got.rank[:2] == best.rank[:2]
    assert got.cost == pytest.approx(best.cost, rel=1e-9), (found.best.routes, got.rank, best.rank)


def test_breaks_are_taken_where_the_route_stays_on_time() -> None:
    """Lunch (2 units, start 3-5) and a shift of 0-12 leave room for A, B and C on the line (6 of driving):
    the engine serves all three and the verifier places the lunch; a lunch that fills the shift leaves
    stops out instead of breaking a rule."""
    lunch = {"name": "lunch", "duration": 2, "windows": [[3, 5]]}
    result = run(depot_line(vehicles=[van(shift=[0, 12], breaks=[lunch])]))
    assert result.best is not None and not result.best.verdict.unassigned
    problem = compile_spec(depot_line(vehicles=[van(shift=[0, 12], breaks=[lunch])]))
    timeline = problem.fleet.timeline(0, result.best.routes[0])  # type: ignore[union-attr]
    assert len(timeline.breaks) == 1 and 3 <= timeline.breaks[0].begin <= 5
    long = {"duration": 9, "windows": [[0, 1]]}
    result = run(depot_line(vehicles=[van(shift=[0, 12], breaks=[long])]))
    assert result.best is not None and result.best.routes == [["A"]]  # 9 of break leave 3 units: A only
