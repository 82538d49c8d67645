"""Provable infeasibility is reported before any search, naming the constraint in words."""

from __future__ import annotations

from typing import Any

import pytest

from app.verify import compile_spec
from app.verify.prover import infeasibility_reasons
from tests.solve.problems import run, scatter


def _line(**changes: Any) -> Any:
    """Depot D at 0 and stops A, B, C at x = 10, 20, 30 on a line."""
    locations = [
        {"label": "D", "x": 0, "y": 0},
        {"label": "A", "x": 10, "y": 0},
        {"label": "B", "x": 20, "y": 0},
        {"label": "C", "x": 30, "y": 0},
    ]
    for loc in locations:
        loc.update(changes.pop(loc["label"], {}))
    data: dict[str, Any] = {"locations": locations, "routes": {"start": "D"}}
    data.update(changes)
    from app.problem.spec import ProblemSpec

    return ProblemSpec.model_validate(data)


CASES: dict[str, tuple[dict[str, Any], tuple[str, ...]]] = {
    "demand over capacity": (
        {
            "B": {"demand": 12},
            "routes": {"start": "D", "count": None},
            "constraints": [{"kind": "capacity", "capacity": 10}],
        },
        ("B needs 12", "capacity of 10"),
    ),
    "total demand over the fleet": (
        {
            "A": {"demand": 6},
            "B": {"demand": 6},
            "C": {"demand": 6},
            "routes": {"start": "D", "count": None, "max_count": 2},
            "constraints": [{"kind": "capacity", "capacity": 8}],
        },
        ("add up to 18", "2 vehicles of capacity 8"),
    ),
    "round trip over the length limit": (
        {"routes": {"start": "D", "count": None}, "constraints": [{"kind": "max_route_length", "limit": 50}]},
        ("C cannot fit", "60", "route length limit of 50"),
    ),
    "window out of reach": (
        {"C": {"window": (0, 20)}, "constraints": [{"kind": "time_windows", "speed": 1.0}]},
        ("C's time window [0, 20] cannot be met", "arrives at 30"),
    ),
    "window closes before the start": (
        {"A": {"window": (0, 5)}, "constraints": [{"kind": "time_windows", "start_time": 8.0}]},
        ("closes before routes leave D at 8",),
    ),
    "no way back by the end of the day": (
        {"C": {"window": (50, 60), "service_time": 5}, "constraints": [{"kind": "time_windows", "end_by": 70}]},
        ("back at D by 70", "returns at 85"),
    ),
    "assignment beyond the route count": (
        {"routes": {"start": "D", "count": 2}, "constraints": [{"kind": "assignment", "stop": "A", "route": 3}]},
        ("A must be on route 3", "at most 2 routes"),
    ),
    "two assignments for one stop": (
        {
            "routes": {"start": "D", "count": 2},
            "constraints": [
                {"kind": "assignment", "stop": "A", "route": 1},
                {"kind": "assignment", "stop": "A", "route": 2},
            ],
        },
        ("A must be on route 1 and on route 2",),
    ),
    "precedence cycle": (
        {
            "constraints": [
                {"kind": "precedence", "before": "A", "after": "B"},
                {"kind": "precedence", "before": "B", "after": "C"},
                {"kind": "precedence", "before": "C", "after": "A"},
            ]
        },
        ("cycle", "A before B", "C before A"),
    ),
    "precedence against assignments": (
        {
            "routes": {"start": "D", "count": 2},
            "constraints": [
                {"kind": "precedence", "before": "A", "after": "B"},
                {"kind": "assignment", "stop": "A", "route": 2},
                {"kind": "assignment", "stop": "B", "route": 1},
            ],
        },
        ("A must come before B", "earlier route 1"),
    ),
    "same route against assignments": (
        {
            "routes": {"start": "D", "count": 2},
            "constraints": [
                {"kind": "precedence", "before": "A", "after": "B", "same_route": True},
                {"kind": "assignment", "stop": "A", "route": 1},
                {"kind": "assignment", "stop": "B", "route": 2},
            ],
        },
        ("must share a route",),
    ),
    "visit more than there are": (
        {"constraints": [{"kind": "visit_exactly", "k": 4}]},
        ("Exactly 4 stops must be visited", "only 3 stops"),
    ),
    "more non-empty routes than stops": (
        {"routes": {"start": "D", "count": 4}},
        ("All 4 routes must visit at least one stop", "at most 3 stops"),
    ),
    "too few stop slots": (
        {
            "routes": {"start": "D", "count": None, "max_count": 1},
            "constraints": [{"kind": "max_stops_per_route", "limit": 2}],
        },
        ("At least 3 stops must be visited", "at most 2 stops hold only 2"),
    ),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_infeasibility_is_named(name: str) -> None:
    changes, words = CASES[name]
    spec = _line(**changes)
    reasons = infeasibility_reasons(compile_spec(spec))
    text = " ".join(reasons)
    for word in words:
        assert word in text, text


@pytest.mark.parametrize("name", sorted(CASES))
def test_portfolio_fails_with_the_reason_without_searching(name: str) -> None:
    changes, words = CASES[name]
    solved = run(_line(**changes), limit=5.0)
    assert solved.result.best is None
    assert solved.result.candidates == 0 and not solved.seen.candidates
    assert solved.result.infeasible_reason is not None and words[0] in solved.result.infeasible_reason


def test_feasible_problems_have_no_reasons() -> None:
    """The checks are necessary conditions only: ordinary problems of every shape pass them."""
    specs = [
        scatter(
            20, 1, demand=9, routes={"start": "D", "count": None}, constraints=[{"kind": "capacity", "capacity": 30}]
        ),
        scatter(20, 2, windows=True, constraints=[{"kind": "time_windows", "end_by": 1000}]),
        scatter(
            10, 3, routes={"start": "D", "count": 3}, constraints=[{"kind": "assignment", "stop": "S1", "route": 3}]
        ),
        _line(constraints=[{"kind": "precedence", "before": "A", "after": "B"}, {"kind": "visit_exactly", "k": 3}]),
    ]
    for spec in specs:
        assert infeasibility_reasons(compile_spec(spec)) == []


def test_an_optional_stop_out_of_reach_is_not_a_reason() -> None:
    """A prize-collecting stop too heavy for any vehicle is simply left out."""
    spec = _line(
        B={"demand": 12, "prize": 5.0},
        routes={"start": "D", "count": None},
        constraints=[{"kind": "capacity", "capacity": 10}],
    )
    assert infeasibility_reasons(compile_spec(spec)) == []
    solved = run(spec, limit=2.0)
    assert solved.result.best is not None and solved.result.best.verdict.feasible
    assert solved.result.best.verdict.unassigned == ["B"]


def test_a_matrix_without_the_triangle_inequality_is_not_misjudged() -> None:
    """D-A is 100 directly but 2 via B: a length limit of 10 rules out no stop, and a tour fits."""
    from app.problem.spec import ProblemSpec

    far = 100.0
    matrix = [
        [0, far, 1, 1],  # D
        [far, 0, 1, 1],  # A
        [1, 1, 0, far],  # B
        [1, 1, far, 0],  # C
    ]
    spec = ProblemSpec.model_validate(
        {
            "locations": [{"label": s} for s in "DABC"],
            "metric": "matrix",
            "matrix": matrix,
            "routes": {"start": "D"},
            "constraints": [{"kind": "max_route_length", "limit": 10}],
        }
    )
    assert infeasibility_reasons(compile_spec(spec)) == []
    solved = run(spec, limit=2.0)
    assert solved.result.best is not None and solved.result.best.verdict.feasible
    assert solved.result.best.verdict.cost == 4.0
