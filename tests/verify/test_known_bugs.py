"""Verifier and spec bugs found while proving the verifier, pinned as strict xfails.

Each test states the behaviour the documented rules call for. When the bug is fixed the test passes,
strict xfail turns that into a failure, and the marker is removed: the test then guards the fix.
"""

from __future__ import annotations

from typing import Any

import pytest
from pydantic import ValidationError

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


@pytest.mark.xfail(strict=True, raises=ValidationError, reason="spec.py: RoutesSpec.count defaults to 1")
def test_each_without_count_fixes_the_count() -> None:
    """`each` "gives every route its own ends ... and then fixes the count", so count may be left out.

    Today the default count=1 is compared with len(each) and two routes in `each` are refused.
    """
    routes = RoutesSpec.model_validate({"each": [{"start": "S", "end": "S"}, {"start": "E", "end": "E"}]})
    assert routes.count == 2


@pytest.mark.xfail(strict=True, reason="verify.py: an empty route is measured, a route left out is not")
def test_empty_route_written_or_left_out_is_the_same_answer() -> None:
    """With empty routes allowed, writing day 2 as [] or leaving it out is the same answer.

    Today the written-out empty route S -> E costs 10 and the left-out one costs nothing.
    """
    spec = _spec({"count": 2, "start": "S", "end": "E", "empty_allowed": True})
    left_out, written = verify(spec, [["A"]]), verify(spec, [["A"], []])
    assert (left_out.feasible, left_out.cost) == (written.feasible, written.cost)


@pytest.mark.xfail(strict=True, reason="verify.py measures an empty route; constraints.py TimeWindows skips it")
def test_empty_route_is_either_driven_or_not() -> None:
    """An empty route S -> E (10 long) with end_by 5 is either driven (it counts 10 and is late, so
    infeasible) or unused (it counts 0 and is fine). Today it counts 10 yet is never late."""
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


@pytest.mark.xfail(strict=True, reason="spec.py: open_end silently drops routes.end, which becomes a stop")
def test_open_end_with_an_end_is_refused() -> None:
    """open_end with an end given is contradictory. Today the end is dropped without a word and E turns
    into a stop every answer must visit."""
    with pytest.raises(ValidationError, match="open_end"):
        _spec({"start": "S", "end": "E", "open_end": True})


@pytest.mark.xfail(strict=True, reason="constraints.py: Precedence accepts before == after")
def test_precedence_of_a_stop_on_itself_is_refused() -> None:
    """ "A before A" can never hold, so every answer visiting A would be infeasible; it should be refused
    when the spec is built."""
    with pytest.raises(ValidationError, match="precedence"):
        _spec({"start": "S"}, [{"kind": "precedence", "before": "A", "after": "A"}])
