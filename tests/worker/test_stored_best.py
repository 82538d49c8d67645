"""A crash never loses an answer: a retried attempt, or a run abandoned after its last, reports the best
feasible candidate any attempt stored, judged again by the verifier. Real store, real worker and sweeper."""

from __future__ import annotations

from datetime import timedelta

from sqlalchemy.orm import Session, sessionmaker

from app.config import Settings
from app.pipeline import RunInput, RunOutcome
from app.problem.spec import ProblemSpec
from app.solve.types import SolveCallbacks
from app.store import repository as repo
from app.store.models import utcnow
from app.store.repository import NewCandidate, Progress
from app.verify import verify
from app.worker import Worker, best_of_stored
from tests.worker.test_worker import SQUARE, _best_document, _candidate

Store = sessionmaker[Session]
SETTINGS = Settings(lease_s=5, heartbeat_s=0.1, sweep_interval_s=0.1, max_attempts=2)
SPEC = ProblemSpec.model_validate(SQUARE)
SHORT = [["A", "B", "C"]]  # the square's perimeter, 14
LONG = [["B", "A", "C"]]  # crosses itself, 18


def _attempt_that_died(store: Store, routes: list[list[str]], run_id: str) -> None:
    """A worker claims the run, stores one verified candidate, and dies: its lease expires."""
    claim = repo.claim_next_run(store, "dead-worker", SETTINGS.lease_s)
    assert claim is not None and claim.run_id == run_id
    verdict = verify(SPEC, routes)
    stored = NewCandidate(claim.next_seq, routes, verdict.cost, verdict.feasible, [], "tsp", 0, 0.1)
    assert repo.add_candidates(store, run_id, claim.lease_token, [stored], Progress(claim.next_seq + 1), [])


def _expire(store: Store) -> dict[str, str]:
    return repo.requeue_expired(store, now=utcnow() + timedelta(seconds=60), max_attempts=2, best_of=best_of_stored)


def test_a_retried_attempt_keeps_the_better_answer_an_earlier_one_stored(store: Store) -> None:
    run = repo.create_run(store, {"problem": SQUARE, "options": {"time_limit_s": 1.0}}, SQUARE)
    _attempt_that_died(store, SHORT, run.id)
    assert _expire(store) == {run.id: "queued"}

    def worse(run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: object) -> RunOutcome:
        assert problem is not None
        found = _candidate(problem, LONG, 0)
        callbacks.on_candidate(found)
        return RunOutcome(status="succeeded", problem=problem, best=_best_document(found))

    assert Worker(store, SETTINGS, "second", execute=worse, flush_every_s=0.05).run_once()
    done = repo.get_run(store, run.id)
    assert done.status == "succeeded"
    assert done.best is not None and done.best.total_cost == verify(SPEC, SHORT).cost == 14
    assert [r.stops for r in done.best.routes] == [["D", "A", "B", "C", "D"]]
    assert done.candidates == 2  # the first attempt's candidate and the second's, both kept


def test_a_failing_retry_still_reports_the_earlier_best(store: Store) -> None:
    run = repo.create_run(store, {"problem": SQUARE, "options": {"time_limit_s": 1.0}}, SQUARE)
    _attempt_that_died(store, LONG, run.id)
    _expire(store)

    def explode(*_: object) -> RunOutcome:
        raise RuntimeError("engine fell over")

    Worker(store, SETTINGS, "second", execute=explode, flush_every_s=0.05).run_once()
    done = repo.get_run(store, run.id)
    assert done.status == "failed" and "engine fell over" in (done.error or "")
    assert done.best is not None and done.best.feasible and done.best.total_cost == 18


def test_a_run_abandoned_after_its_last_attempt_reports_its_best_stored_answer(store: Store) -> None:
    run = repo.create_run(store, {"problem": SQUARE, "options": {"time_limit_s": 1.0}}, SQUARE)
    _attempt_that_died(store, LONG, run.id)
    assert _expire(store) == {run.id: "queued"}
    _attempt_that_died(store, SHORT, run.id)
    assert _expire(store) == {run.id: "failed"}
    done = repo.get_run(store, run.id)
    assert "abandoned 2 times" in (done.error or "")
    assert done.best is not None and done.best.total_cost == 14 and done.best.generator == "tsp"
