"""Random mixes of route shapes, rules and objectives on tiny problems: the DP agrees with brute force,
the portfolio finds a feasible answer exactly when one exists, and provable infeasibility is never wrong."""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hs

from app.problem.spec import ProblemSpec
from app.solve.exact import plan, solve_exact
from app.verify import compile_spec, verify
from app.verify.prover import infeasibility_reasons
from tests.solve.brute import brute_force
from tests.solve.problems import random_small, run


@pytest.mark.parametrize("seed", range(16))
def test_random_mix_matches_brute_force(seed: int) -> None:
    spec = random_small(seed, most=4)
    problem = compile_spec(spec)
    reference = brute_force(problem)
    if infeasibility_reasons(problem):
        assert reference is None, "a feasible problem was reported infeasible"
        return
    found = solve_exact(problem)
    if reference is None:
        assert found is None or not verify(problem, found[0]).feasible
        return
    assert plan(problem) is not None
    assert found is not None
    routes, cost, proven = found
    verdict = verify(problem, routes)
    assert verdict.feasible, verdict.messages()
    assert proven
    assert cost == pytest.approx(reference[0])
    solved = run(spec, limit=1.0)
    assert solved.result.best is not None and solved.result.best.verdict.feasible
    assert solved.result.optimal


# --- property: every rule mix the DP accepts, against brute force ----------------------------------------

COORD = hs.integers(0, 60)


@hs.composite
def tiny_specs(draw: hs.DrawFn, focus: str | None = None) -> ProblemSpec:
    """Up to 4 stops with any mix of the vocabulary: several time-window rules, length limits beside the
    longest-leg objective, free counts whose route numbers matter, open ends and depots per route.

    `focus` forces one of the shapes the DP once declined: "ordered_free" (a free count of at least two
    routes whose numbers matter) or "bottleneck" (the longest leg under a length limit)."""
    n = draw(hs.integers(2, 3) if focus == "ordered_free" else hs.integers(2 if focus else 1, 4))
    depots = ["D"] if draw(hs.booleans()) else ["D", "E"]
    locations: list[dict[str, Any]] = [{"label": d, "x": draw(COORD), "y": draw(COORD)} for d in depots]
    for i in range(n):
        loc: dict[str, Any] = {"label": f"S{i}", "x": draw(COORD), "y": draw(COORD), "demand": draw(hs.integers(0, 4))}
        if draw(hs.integers(0, 4)) == 0:
            loc["prize"] = float(draw(hs.integers(0, 60)))
        if draw(hs.booleans()):
            opens = draw(hs.integers(0, 120))
            loc["window"] = (opens, opens + draw(hs.integers(0, 120)))
            loc["service_time"] = float(draw(hs.integers(0, 10)))
        locations.append(loc)
    routes = draw(_routes(depots))
    constraints = draw(_constraints(n))
    objective = draw(hs.sampled_from(["total_distance", "longest_route", "longest_leg"]))
    if focus == "ordered_free":
        routes = {"start": "D", "count": None, "min_count": draw(hs.integers(2, 3)), "max_count": None}
        routes["open_end"] = draw(hs.booleans())
        constraints.append(
            {"kind": "assignment", "stop": "S0", "route": draw(hs.integers(1, 3))}
            if draw(hs.booleans())
            else {"kind": "precedence", "before": "S1", "after": "S0"}
        )
    elif focus == "bottleneck":
        objective = "longest_leg"
        constraints.append({"kind": "max_route_length", "limit": float(draw(hs.integers(40, 250)))})
    return ProblemSpec.model_validate(
        {"locations": locations, "routes": routes, "constraints": constraints, "objective": objective}
    )


@hs.composite
def _routes(draw: hs.DrawFn, depots: list[str]) -> dict[str, Any]:
    shape = draw(hs.sampled_from(["each", "fixed", "free"] if len(depots) > 1 else ["fixed", "free", "free"]))
    if shape == "each":
        count = draw(hs.integers(1, 3))
        each = [
            {"start": draw(hs.sampled_from(depots)), "end": draw(hs.sampled_from([*depots, None]))}
            for _ in range(count)
        ]
        return {"each": each, "empty_allowed": draw(hs.booleans())}
    if shape == "fixed":
        return {
            "start": "D",
            "count": draw(hs.integers(1, 3)),
            "empty_allowed": draw(hs.booleans()),
            "open_end": draw(hs.booleans()),
        }
    return {
        "start": "D",
        "count": None,
        "min_count": draw(hs.integers(0, 3)),
        "max_count": draw(hs.sampled_from([None, 3, 4])),
        "open_end": draw(hs.booleans()),
    }


@hs.composite
def _constraints(draw: hs.DrawFn, n: int) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    for _ in range(draw(hs.integers(0, 2))):
        out.append(
            {
                "kind": "time_windows",
                "speed": draw(hs.sampled_from([0.5, 1.0, 2.0])),
                "start_time": float(draw(hs.sampled_from([0, 10, 40]))),
                "end_by": draw(hs.sampled_from([None, 150.0, 300.0])),
            }
        )
    stop = hs.integers(0, n - 1).map(lambda i: f"S{i}")
    kinds = draw(hs.lists(hs.sampled_from(["length", "stops", "capacity", "order", "pin", "k", "group"]), max_size=3))
    for kind in kinds:
        if kind == "length":
            out.append({"kind": "max_route_length", "limit": float(draw(hs.integers(40, 250)))})
        elif kind == "stops":
            out.append({"kind": "max_stops_per_route", "limit": draw(hs.integers(1, 3))})
        elif kind == "capacity":
            out.append({"kind": "capacity", "capacity": float(draw(hs.integers(3, 8)))})
        elif kind == "order" and n >= 2:
            a, b = draw(hs.lists(stop, min_size=2, max_size=2, unique=True))
            out.append({"kind": "precedence", "before": a, "after": b, "same_route": draw(hs.booleans())})
        elif kind == "pin":
            out.append({"kind": "assignment", "stop": draw(stop), "route": draw(hs.integers(1, 3))})
        elif kind == "k":
            out.append({"kind": "visit_exactly", "k": draw(hs.integers(0, n))})
        elif kind == "group":
            members = draw(hs.lists(stop, min_size=1, max_size=min(n, 3), unique=True))
            out.append({"kind": "one_per_group", "groups": [members]})
    return out


@settings(derandomize=True, max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(tiny_specs())
def test_dp_is_exact_on_every_rule_mix(spec: ProblemSpec) -> None:
    """Whatever the mix, the DP claims a proof, and its answer costs exactly what the best answer does
    (or it finds none exactly when there is none)."""
    _agrees_with_brute_force(spec)


@settings(derandomize=True, max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(tiny_specs(focus="ordered_free"))
def test_dp_is_exact_on_free_counts_whose_numbers_matter(spec: ProblemSpec) -> None:
    """At least two routes, a stop assigned to a day or an order across days: empty days count."""
    _agrees_with_brute_force(spec)


@settings(derandomize=True, max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(tiny_specs(focus="bottleneck"))
def test_dp_is_exact_on_the_longest_leg_under_a_length_limit(spec: ProblemSpec) -> None:
    _agrees_with_brute_force(spec)


def _agrees_with_brute_force(spec: ProblemSpec) -> None:
    problem = compile_spec(spec)
    assert plan(problem) is not None and plan(problem).proof  # type: ignore[union-attr]
    found = solve_exact(problem)
    reference = brute_force(problem)
    if reference is None:
        assert found is None, f"the DP found {found} where brute force finds none: {spec.model_dump_json()}"
        return
    assert found is not None, f"the DP found nothing; brute force found {reference}"
    routes, cost, proven = found
    verdict = verify(problem, routes)
    assert proven and verdict.feasible, verdict.messages()
    assert verdict.cost == pytest.approx(cost)
    assert cost == pytest.approx(reference[0]), (reference, routes)
