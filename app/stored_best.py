"""The best answer among a run's stored candidates, judged again by the verifier.

A retried attempt starts its search afresh, and a run abandoned after its last attempt has no outcome at all;
both still have every candidate their attempts stored. What they report is the best of those, as the verifier
judges it now on the run's problem, so a crash never loses an answer that was already found.
"""

from __future__ import annotations

from typing import Any

from app.pipeline import best_answer
from app.problem.spec import ProblemSpec
from app.result import BestAnswer
from app.solve.portfolio import SolveResult
from app.solve.types import Candidate
from app.verify import compile_spec, verify


def stored_answer(problem: dict[str, Any], routes: list[list[str]], generator: str) -> BestAnswer | None:
    """The best answer that stored `routes` are on the stored `problem`, None if they are not feasible."""
    spec = ProblemSpec.model_validate(problem)
    compiled = compile_spec(spec)
    verdict = verify(compiled, routes)
    if not verdict.feasible:
        return None
    candidate = Candidate(routes=routes, generator=generator, iteration=0, elapsed_s=0.0, verdict=verdict)
    return best_answer(spec, SolveResult(best=candidate, problem=compiled))
