"""The one prover: the interpreter and the portfolio hear the same sentences, and only valid bounds prove."""

from __future__ import annotations

from typing import Any

from app.problem.spec import ProblemSpec
from app.verify import compile_spec, find_conflict, infeasibility_reasons


def _spec(**data: Any) -> ProblemSpec:
    base: dict[str, Any] = {
        "locations": [
            {"label": "D", "x": 0, "y": 0},
            *({"label": s, "x": 10 * (i + 1), "y": 0} for i, s in enumerate("ABC")),
        ],
        "routes": {"start": "D"},
    }
    return ProblemSpec.model_validate({**base, **data})


def test_both_callers_get_the_same_sentences() -> None:
    spec = _spec(constraints=[{"kind": "max_route_length", "limit": 50}])
    reasons = infeasibility_reasons(compile_spec(spec))
    assert reasons and find_conflict(spec) == " ".join(reasons)
    assert find_conflict(_spec()) is None


def test_a_cycle_among_stops_all_of_which_must_be_visited_is_proven() -> None:
    """visit_exactly makes every stop optional in the verifier's sense, but asking for all of them visits all."""
    cycle = [{"kind": "precedence", "before": a, "after": b} for a, b in ("AB", "BC", "CA")]
    assert "circle" in (find_conflict(_spec(constraints=[*cycle, {"kind": "visit_exactly", "k": 3}])) or "")
    assert find_conflict(_spec(constraints=[*cycle, {"kind": "visit_exactly", "k": 2}])) is None
    groups = {"kind": "one_per_group", "groups": [["A"], ["B", "C"]]}  # A must be visited; B or C may not
    assert find_conflict(_spec(constraints=[*cycle, groups])) is None
    alone = {"kind": "one_per_group", "groups": [["A"], ["B"], ["C"]]}
    assert "cycle" in (find_conflict(_spec(constraints=[*cycle, alone])) or "")


def test_an_explicit_matrix_is_bounded_by_shortest_paths_not_legs() -> None:
    """D-A is 100 directly but 2 via B: a route reaches A over the legs it drives, so 100 proves nothing."""
    far = 100.0
    matrix = [[0, far, 1, 1], [far, 0, 1, 1], [1, 1, 0, far], [1, 1, far, 0]]
    data: dict[str, Any] = {"locations": [{"label": s} for s in "DABC"], "metric": "matrix", "matrix": matrix}
    assert find_conflict(_spec(**data, constraints=[{"kind": "max_route_length", "limit": 10}])) is None
    assert "route length limit" in (
        find_conflict(_spec(**data, constraints=[{"kind": "max_route_length", "limit": 3}])) or ""
    )


def test_an_open_route_has_no_return_deadline() -> None:
    """end_by is the latest arrival back at the end depot; a route that ends at its last stop has none."""
    spec = _spec(
        routes={"start": "D", "open_end": True},
        constraints=[{"kind": "time_windows", "end_by": 5}],
    )
    assert find_conflict(spec) is None
