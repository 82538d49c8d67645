"""When the run's child dies, the parent reports the best candidate it heard of; for fleets "best" is the
verifier's rank (most stops served, then cost), not the lowest cost, which the empty answer always has."""

from __future__ import annotations

from app.isolation import _Seen
from app.solve.types import Candidate
from app.verify.verifier import Verdict


def _candidate(cost: float, unassigned: int, feasible: bool = True) -> Candidate:
    verdict = Verdict(feasible, cost, [cost], [], penalty=(0.0, float(unassigned)))
    return Candidate(routes=[[]], generator="test", iteration=0, elapsed_s=0.0, verdict=verdict)


def test_serving_more_stops_beats_a_cheaper_answer_that_serves_fewer() -> None:
    seen = _Seen(None)
    serving, empty = _candidate(120.0, 0), _candidate(0.0, 5)
    seen.candidate(serving)
    seen.candidate(empty)
    assert seen.best is serving
    seen.candidate(_candidate(100.0, 0))
    assert seen.best is not None and seen.best.verdict.cost == 100.0


def test_a_feasible_answer_beats_any_infeasible_one() -> None:
    seen = _Seen(None)
    infeasible = _candidate(1.0, 0, feasible=False)
    seen.candidate(infeasible)
    feasible = _candidate(500.0, 3)
    seen.candidate(feasible)
    seen.candidate(_candidate(0.5, 0, feasible=False))
    assert seen.best is feasible
