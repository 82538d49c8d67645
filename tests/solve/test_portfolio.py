"""The portfolio's contract: every proposal verified and reported, the best improving over time, proofs
ending the solve, cancellation keeping the best so far, and big problems solved within their limit."""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence

import numpy as np
import pytest

from app.pipeline import solve_problem
from app.problem.spec import ProblemSpec
from app.solve.portfolio import solve
from app.solve.pyvrp_engine import PyVRPGenerator
from app.solve.types import Budget, Candidate, Proposal, SolveCallbacks
from app.verify import Compiled, compile_spec, verify
from tests.solve.problems import feasible, run, scatter, tour_bound


def test_callbacks_hear_every_candidate_and_every_improvement() -> None:
    solved = run(
        scatter(
            60, 1, demand=9, routes={"start": "D", "count": None}, constraints=[{"kind": "capacity", "capacity": 40}]
        ),
        limit=1.5,
    )
    feasible(solved)
    result, seen = solved.result, solved.seen
    assert result.candidates == len(seen.candidates) >= 1
    for candidate in seen.candidates:
        assert candidate.verdict == verify(solved.problem, candidate.routes)
    costs = [c.verdict.cost for c in seen.bests]
    assert costs == sorted(costs, reverse=True) and len(set(costs)) == len(costs)
    assert [h["best_cost"] for h in result.cost_history] == costs
    assert all(set(h) == {"t", "iteration", "best_cost"} for h in result.cost_history)
    assert result.best is seen.bests[-1]
    assert seen.progress and seen.progress[-1][0] == result.candidates
    assert seen.progress[-1][1] == pytest.approx(result.best.verdict.cost)


def test_a_proof_ends_the_solve_at_once() -> None:
    """A small problem with a long limit: the DP's verified proof returns without using the limit."""
    solved = run(scatter(9, 2, routes={"start": "D", "count": 2}), limit=30.0)
    feasible(solved)
    assert solved.result.optimal and solved.result.best is not None and solved.result.best.proven_optimal
    assert solved.elapsed < 10.0


def test_no_proof_means_not_optimal() -> None:
    """Three days over 40 stops: beyond the DP, and the MILP proves only single tours; so no claim of
    optimality, only a lower bound."""
    solved = run(scatter(40, 3, routes={"count": 3, "start": "D"}), limit=0.5)
    feasible(solved)
    assert not solved.result.optimal
    # no proof, but a valid bound (app/solve/bounds.py) on how far the answer may be from the optimum
    assert solved.result.lower_bound is not None and solved.result.best is not None
    assert solved.result.lower_bound <= solved.result.best.verdict.cost


def test_milp_proves_a_40_stop_tour_and_the_bound_is_its_cost() -> None:
    """A plain 40-stop tour: the TSP engine finds it and the MILP proves it within the limit."""
    solved = run(scatter(40, 3), limit=5.0)
    feasible(solved)
    assert solved.result.optimal
    assert solved.result.lower_bound == pytest.approx(solved.result.best.verdict.cost)


def test_cancel_keeps_the_best_so_far() -> None:
    seen_any: list[bool] = []

    def stop() -> bool:
        return bool(seen_any)

    spec = scatter(300, 4)
    from app.solve.portfolio import solve
    from app.solve.types import SolveCallbacks
    from app.verify import compile_spec

    problem = compile_spec(spec)
    result = solve(problem, 60.0, SolveCallbacks(on_candidate=lambda c: seen_any.append(True)), stop)
    assert result.cancelled
    assert result.best is not None and result.best.verdict.feasible
    assert result.candidates >= 1
    assert result.best.elapsed_s < 30.0


def test_stopped_before_it_starts() -> None:
    solved = run(scatter(30, 5), limit=5.0, should_stop=lambda: True)
    assert solved.result.cancelled and solved.result.candidates == 0


def test_thousand_stop_tsp_within_its_limit() -> None:
    """A random 1,000-stop tour: the first answer comes early and the last is near the BHH estimate."""
    spec = scatter(1000, 6)
    limit = 4.0
    solved = run(spec, limit)
    routes = feasible(solved)
    assert sorted(routes[0]) == sorted(solved.problem.stops)
    points = np.array([[loc.x, loc.y] for loc in spec.locations])
    best = solved.result.best
    assert best is not None
    print(
        f"1000-stop tour {best.verdict.cost:.1f} vs BHH {tour_bound(points):.1f}, first at "
        f"{solved.seen.bests[0].elapsed_s:.2f} s, done in {solved.elapsed:.2f} s"
    )
    assert solved.seen.bests[0].elapsed_s < limit
    assert solved.elapsed < limit + 2.0
    assert best.verdict.cost < 1.15 * tour_bound(points)


def test_two_hundred_stop_cvrp_within_its_limit() -> None:
    spec = scatter(
        200, 7, demand=10, routes={"start": "D", "count": None}, constraints=[{"kind": "capacity", "capacity": 60}]
    )
    limit = 3.0
    solved = run(spec, limit)
    routes = feasible(solved)
    demand = {loc.label: loc.demand for loc in spec.locations}
    assert all(sum(demand[s] for s in r) <= 60 for r in routes)
    print(
        f"200-stop CVRP: {len(routes)} routes, {solved.result.best.verdict.cost:.1f}, first at "
        f"{solved.seen.bests[0].elapsed_s:.2f} s"
    )
    assert solved.elapsed < limit + 2.0


def test_infeasible_but_not_provably_so_reports_the_least_broken_answer() -> None:
    """Three loads of 6 with room for 10 on each of two vehicles pass the cheap checks but cannot fit."""
    spec = ProblemSpec.model_validate(
        {
            "locations": [{"label": "D", "x": 0, "y": 0}]
            + [{"label": s, "x": x, "y": 0, "demand": 6} for s, x in (("A", 1), ("B", 2), ("C", 3))],
            "routes": {"start": "D", "count": None, "max_count": 2},
            "constraints": [{"kind": "capacity", "capacity": 10}],
        }
    )
    solved = run(spec, limit=0.5)
    best = solved.result.best
    assert best is not None and not best.verdict.feasible
    assert any(v.kind == "capacity" for v in best.verdict.violations)
    assert not solved.result.optimal
    outcome = solve_problem(spec, 0.5)
    assert outcome.status == "failed"


def test_unassigned_reasons_name_the_rule() -> None:
    solved = run(scatter(20, 8, constraints=[{"kind": "visit_exactly", "k": 5}]), limit=0.5)
    feasible(solved)
    best = solved.result.best
    assert best is not None and len(best.verdict.unassigned) == 15
    assert "Exactly 5 of the 20 stops" in solved.result.unassigned_reason(best.verdict.unassigned[0])
    groups = [["S1", "S2", "S3"]]
    solved = run(scatter(20, 9, constraints=[{"kind": "one_per_group", "groups": groups}]), limit=0.5)
    feasible(solved)
    best = solved.result.best
    assert best is not None and len(best.verdict.unassigned) == 2
    chosen = next(s for s in groups[0] if s not in best.verdict.unassigned)
    reason = solved.result.unassigned_reason(best.verdict.unassigned[0])
    assert chosen in reason and "exactly one stop per group" in reason


def test_pipeline_runs_the_portfolio() -> None:
    outcome = solve_problem(scatter(25, 10, routes={"start": "D", "count": 2}), 1.0)
    assert outcome.status == "succeeded"
    assert outcome.best is not None and outcome.best["feasible"] and len(outcome.best["routes"]) == 2
    assert outcome.cost_history


def test_an_unproven_answer_states_a_lower_bound() -> None:
    """Past the DP's size and outside the MILP's plain tours, the answer still states its worst gap."""
    from app.problem.spec import ProblemSpec
    from app.solve.portfolio import solve
    from app.solve.types import SolveCallbacks
    from app.verify import compile_spec

    rng = __import__("random").Random(4)
    locations = [{"label": "D", "x": 50.0, "y": 50.0}] + [
        {"label": f"S{i}", "x": rng.uniform(0, 100), "y": rng.uniform(0, 100), "demand": 3.0} for i in range(40)
    ]
    spec = ProblemSpec.model_validate(
        {
            "locations": locations,
            "routes": {"count": None, "start": "D"},
            "constraints": [{"kind": "capacity", "capacity": 20.0}],
        }
    )
    result = solve(compile_spec(spec), 2.0, SolveCallbacks(), lambda: False, twins=False)
    assert result.best is not None and result.best.verdict.feasible and not result.optimal
    assert result.lower_bound is not None
    assert 0 < result.lower_bound <= result.best.verdict.cost


class TimedEngine:
    """A generator under PyVRP's name and declarations that searches (sleeps) until its budget says stop,
    proposing one answer first: every stop on one route (feasible here) or none (infeasible); it notes how
    long it was let run."""

    name = "pyvrp"
    traits = PyVRPGenerator.traits

    def __init__(self, feasible_first: bool):
        self.feasible_first = feasible_first
        self.ran_s: float | None = None

    def supports(self, problem: Compiled) -> bool:
        return True

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        yield Proposal(routes=[list(problem.stops)] if self.feasible_first else [], generator=self.name)
        while not budget.expired():
            time.sleep(0.005)
        self.ran_s = budget.elapsed()


class Follower:
    """The generator after it: notes whether it was given time."""

    name = "local_search"

    def __init__(self) -> None:
        self.budget_s: float | None = None

    def supports(self, problem: Compiled) -> bool:
        return True

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        self.budget_s = budget.time_limit_s
        yield from ()


@pytest.mark.parametrize("feasible_first", [True, False], ids=["feasible", "nothing-feasible"])
def test_pyvrp_keeps_the_time_once_feasible_and_hands_it_on_otherwise(feasible_first: bool) -> None:
    problem = compile_spec(scatter(12, 5))
    engine, follower = TimedEngine(feasible_first), Follower()
    solve(problem, 1.0, SolveCallbacks(), lambda: False, generators=[engine, follower])
    assert engine.ran_s is not None
    if feasible_first:
        assert engine.ran_s >= 0.9 and follower.budget_s is None  # all its time (less the bound's reserve)
    else:
        share = PyVRPGenerator.traits.share_until_feasible
        assert share is not None
        assert share - 0.05 <= engine.ran_s <= share + 0.05
        assert follower.budget_s is not None and follower.budget_s >= 0.05


class Recorder:
    """A generator under PyVRP's name and declarations (no twin here) that proposes one feasible answer, every
    stop on its own route, and notes the budget it was given."""

    name = "pyvrp"
    traits = PyVRPGenerator.traits

    def __init__(self) -> None:
        self.budget_s: float | None = None
        self.started_s: float | None = None

    def supports(self, problem: Compiled) -> bool:
        return True

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        self.budget_s = budget.time_limit_s
        yield Proposal(routes=[[s] for s in problem.stops], generator=self.name)


def test_the_bound_runs_first_and_hands_what_it_leaves_to_the_search() -> None:
    """A 30-stop capacity problem: the bound's share of 3 s is 1.35 s (the route bound's 1.2 s and the trees'
    0.15 s); the route bound converges in a fraction of that and the trees then take one relaxation, so the
    search that follows gets more than the limit less the share, and the answer states the bound."""
    from app.solve import bounds
    from app.solve.portfolio import BOUND_MAX_S, BOUND_SHARE, ROUTE_BOUND_MAX_S, ROUTE_BOUND_SHARE

    problem = compile_spec(
        scatter(30, 11, demand=9, routes={"start": "D", "count": None},
                constraints=[{"kind": "capacity", "capacity": 30}])
    )  # fmt: skip
    assert bounds.route_bound_applies(problem)
    engine = Recorder()
    result = solve(problem, 3.0, SolveCallbacks(), lambda: False, generators=[engine])
    reserve = min(ROUTE_BOUND_SHARE * 3.0, ROUTE_BOUND_MAX_S) + min(BOUND_SHARE * 3.0, BOUND_MAX_S)
    assert engine.budget_s is not None and engine.budget_s > 3.0 - reserve + 0.1
    assert result.best is not None and result.lower_bound is not None
    converged = bounds.route_lower_bound(problem, 30.0)
    assert converged is not None and converged.finished
    assert converged.bound - 1e-6 <= result.lower_bound <= result.best.verdict.cost  # the route bound, converged
