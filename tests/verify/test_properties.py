"""The verifier agrees with the independent reference checker on random specs and random answers."""

from __future__ import annotations

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from app.verify import verify
from tests.verify import reference
from tests.verify.strategies import (
    KINDS,
    candidates,
    clean_candidates,
    specs,
    tight_constraint,
    tight_windows,
    with_constraints,
)

AGREEMENT = settings(max_examples=300, derandomize=True, deadline=None, database=None)


@AGREEMENT
@given(data=st.data())
def test_verifier_agrees_with_reference(data: st.DataObject) -> None:
    """Feasibility agrees exactly and cost within 1e-6, for plausible and garbage answers alike."""
    spec = data.draw(specs(), label="spec")
    routes = data.draw(candidates(spec), label="routes")
    verdict = verify(spec, routes)
    feasible, cost = reference.reference_check(spec, routes)
    event("feasible" if feasible else "infeasible")
    assert verdict.feasible == feasible, (
        f"verifier says feasible={verdict.feasible}, reference {feasible}; violations: {verdict.messages()}"
    )
    assert abs(verdict.cost - cost) <= 1e-6, f"verifier cost {verdict.cost}, reference {cost}"


@AGREEMENT
@given(data=st.data())
def test_verdict_is_consistent(data: st.DataObject) -> None:
    """Feasible exactly when no violation is named; every violation says something and names a known kind."""
    spec = data.draw(specs(), label="spec")
    routes = data.draw(candidates(spec), label="routes")
    verdict = verify(spec, routes)
    assert verdict.feasible == (not verdict.violations)
    structural = {"visit_once", "unknown_stop", "depot_inside_route", "route_count", "empty_route"}
    kinds = {c.kind for c in spec.constraints} | structural
    for v in verdict.violations:
        assert v.message.strip() and v.kind in kinds
        assert v.route is None or v.route >= 1
    laid, _ = reference.lay_out(spec, routes)
    visited = {label for r in laid for label in r.stops}
    assert verdict.unassigned == [s for s in reference.stops(spec) if s not in visited]


@pytest.mark.parametrize("kind", KINDS)
@settings(AGREEMENT, max_examples=80)
@given(data=st.data())
def test_verifier_agrees_on_tight_constraints(kind: str, data: st.DataObject) -> None:
    """Structurally sound answers with a constraint of `kind` set on, just inside and just outside what
    they reach (sometimes with one more of any kind), so the kind decides and its boundary is exercised."""
    base = data.draw(specs(fewest=4), label="base spec")
    routes = data.draw(clean_candidates(base), label="routes")
    tight = [data.draw(tight_constraint(base, routes, kind), label="constraint")]
    tight += data.draw(st.lists(tight_constraint(base, routes), max_size=1), label="another")
    spec = with_constraints(base, tight)
    verdict = verify(spec, routes)
    feasible, cost = reference.reference_check(spec, routes)
    event("feasible" if feasible else "infeasible")
    assert verdict.feasible == feasible, (
        f"verifier says feasible={verdict.feasible}, reference {feasible}; violations: {verdict.messages()}"
    )
    assert abs(verdict.cost - cost) <= 1e-6, f"verifier cost {verdict.cost}, reference {cost}"


@AGREEMENT
@given(data=st.data())
def test_verifier_agrees_on_tight_windows(data: st.DataObject) -> None:
    """Windows that close right at the moment of arrival: travel time, service time and the start time
    all move the verdict, so a schedule computed differently shows."""
    base = data.draw(specs(fewest=4), label="base spec")
    routes = data.draw(clean_candidates(base), label="routes")
    spec = data.draw(tight_windows(base, routes), label="spec")
    verdict = verify(spec, routes)
    feasible, cost = reference.reference_check(spec, routes)
    event("feasible" if feasible else "infeasible")
    assert verdict.feasible == feasible, (
        f"verifier says feasible={verdict.feasible}, reference {feasible}; violations: {verdict.messages()}"
    )
    assert abs(verdict.cost - cost) <= 1e-6, f"verifier cost {verdict.cost}, reference {cost}"
