"""Random mixes of route shapes, rules and objectives on tiny problems: the DP agrees with brute force,
the portfolio finds a feasible answer exactly when one exists, and provable infeasibility is never wrong."""

from __future__ import annotations

import pytest

from app.solve.exact import plan, solve_exact
from app.solve.feasibility import infeasibility_reasons
from app.verify import compile_spec, verify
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
    proven = False
    if plan(problem) is not None:  # else a rule mix the DP does not model: the local search answers
        assert found is not None
        routes, cost, proven = found
        verdict = verify(problem, routes)
        assert verdict.feasible, verdict.messages()
        if proven:
            assert cost == pytest.approx(reference[0])
    solved = run(spec, limit=1.0)
    assert solved.result.best is not None and solved.result.best.verdict.feasible
    if proven:
        assert solved.result.optimal
