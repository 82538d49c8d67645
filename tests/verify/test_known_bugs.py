"""Verifier and spec bugs found while proving the verifier: the fixed ones guard their fix; the open ones
were strict xfails until fixed."""

from __future__ import annotations

from typing import Any

import pytest
from pydantic import ValidationError

from app.pipeline import solve_problem
from app.problem.spec import ProblemSpec, RoutesSpec
from app.verify import verify
from tests.verify import reference


def _spec(routes: dict[str, Any], constraints: list[dict[str, Any]] | None = None) -> ProblemSpec:
    """Start S at 0, end E at 10, stop A at 2, on a line."""
    return ProblemSpec.model_validate(
        {
            "locations": [
                {"label": "S", "x": 0, "y": 0},
                {"label": "E", "x": 10, "y": 0},
                {"label": "A", "x": 2, "y": 0},
            ],
            "routes": routes,
            "constraints": constraints or [],
        }
    )


def test_each_without_count_fixes_the_count() -> None:
    """`each` "gives every route its own ends ... and then fixes the count", so count may be left out."""
    routes = RoutesSpec.model_validate({"each": [{"start": "S", "end": "S"}, {"start": "E", "end": "E"}]})
    assert routes.count == 2


def test_empty_route_written_or_left_out_is_the_same_answer() -> None:
    """With empty routes allowed, writing day 2 as [] or leaving it out is the same answer."""
    spec = _spec({"count": 2, "start": "S", "end": "E", "empty_allowed": True})
    left_out, written = verify(spec, [["A"]]), verify(spec, [["A"], []])
    assert (left_out.feasible, left_out.cost) == (written.feasible, written.cost)


def test_empty_route_is_either_driven_or_not() -> None:
    """An empty route S -> E (10 long) with end_by 5 is either driven (it counts 10 and is late, so
    infeasible) or unused (it counts 0 and is fine)."""
    spec = _spec(
        {"count": 2, "each": [{"start": "S", "end": "S"}, {"start": "S", "end": "E"}], "empty_allowed": True},
        [{"kind": "time_windows", "end_by": 5}],
    )
    verdict = verify(spec, [["A"], []])
    assert verdict.feasible == (verdict.route_costs[1] == 0.0)


def test_reference_treats_an_empty_route_as_unused() -> None:
    """The reference's choice (an empty route is unused) is the fix proposed for the two tests above."""
    spec = _spec({"count": 2, "start": "S", "end": "E", "empty_allowed": True})
    assert reference.reference_check(spec, [["A"]]) == reference.reference_check(spec, [["A"], []]) == (True, 10.0)


def test_open_end_with_an_end_is_refused() -> None:
    """open_end with an end given is contradictory."""
    with pytest.raises(ValidationError, match="open_end"):
        _spec({"start": "S", "end": "E", "open_end": True})


def test_precedence_of_a_stop_on_itself_is_refused() -> None:
    """ "A before A" can never hold, so every answer visiting A would be infeasible; it should be refused
    when the spec is built."""
    with pytest.raises(ValidationError, match="precedence"):
        _spec({"start": "S"}, [{"kind": "precedence", "before": "A", "after": "A"}])


# --- found later, fixed the same way -----------------------------------------------------------------


@pytest.mark.parametrize(
    "constraint",
    [
        {"kind": "precedence", "before": "S", "after": "A"},
        {"kind": "assignment", "stop": "S", "route": 1},
        {"kind": "one_per_group", "groups": [["S"], ["A"]]},
    ],
    ids=["precedence", "assignment", "one_per_group"],
)
def test_constraint_naming_a_depot_is_refused(constraint: dict[str, Any]) -> None:
    """A depot is never a stop, so "S before A" and "S on day 1" are silently always kept, and a group
    {S} can never be kept. The spec should refuse them, naming the depot."""
    with pytest.raises(ValidationError, match="'S'"):
        _spec({"start": "S", "count": 2}, [constraint])


def test_assignment_past_the_last_route_fails_naming_it() -> None:
    """With exactly two routes, "A on route 5" can never hold. It is a well-formed request that cannot be
    satisfied, so the run fails before any search, naming the constraint (not a schema error)."""
    outcome = solve_problem(_spec({"start": "S", "count": 2}, [{"kind": "assignment", "stop": "A", "route": 5}]), 1.0)
    assert outcome.status == "failed"
    assert outcome.error is not None and "route 5" in outcome.error and outcome.best is None


def test_empty_group_is_refused() -> None:
    """An empty group can never have exactly one stop visited; it should be refused, not always broken."""
    with pytest.raises(ValidationError, match="groups"):
        _spec({"start": "S"}, [{"kind": "one_per_group", "groups": [[], ["A"]]}])
