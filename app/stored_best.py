"""The best answer among a run's stored candidates, judged again by the verifier.

A retried attempt starts its search afresh, and a run abandoned after its last attempt has no outcome at all;
both still have every candidate their attempts stored. What they report is the best of those, as the verifier
judges it now on the run's problem, so a crash never loses an answer that was already found.
"""

from __future__ import annotations

from typing import Any

from app.pipeline import result_document
from app.problem.spec import ProblemSpec
from app.solve.portfolio import SolveResult
from app.solve.types import Candidate
from app.verify import compile_spec, verify


def best_document(problem: dict[str, Any], routes: list[list[str]], generator: str) -> dict[str, Any] | None:
    """The run document's `best` block for stored `routes` of the stored `problem`, None if not feasible."""
    spec = ProblemSpec.model_validate(problem)
    compiled = compile_spec(spec)
    verdict = verify(compiled, routes)
    if not verdict.feasible:
        return None
    candidate = Candidate(routes=routes, generator=generator, iteration=0, elapsed_s=0.0, verdict=verdict)
    return result_document(spec, SolveResult(best=candidate, problem=compiled))


def better(stored: dict[str, Any] | None, found: dict[str, Any] | None) -> bool:
    """Whether the stored best beats what this attempt found (a feasible answer first, then the lower cost)."""
    if stored is None:
        return False
    if found is None or not found.get("feasible"):
        return True
    return float(stored["total_cost"]) < float(found["total_cost"]) - 1e-9 * max(1.0, abs(float(found["total_cost"])))
