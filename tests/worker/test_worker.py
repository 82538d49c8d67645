"""The worker end to end on real databases, with small real execute functions in place of the pipeline.

Each execute function below proposes routes, has the real verifier judge them and reports through the
callbacks exactly as the pipeline does, so what the worker stores is what a solve would produce.
"""

from __future__ import annotations

import itertools
import threading
import time
from collections.abc import Callable
from datetime import timedelta
from typing import Any

import pytest
from sqlalchemy.orm import Session, sessionmaker

from app.config import Settings
from app.pipeline import RunInput, RunOutcome
from app.problem.spec import ProblemSpec
from app.solve.types import Candidate, SolveCallbacks
from app.store import repository as repo
from app.store.models import utcnow
from app.verify import verify
from app.worker import Worker, start_in_process_workers

Store = sessionmaker[Session]
StopFn = Callable[[], bool]

SQUARE = {
    "name": "square",
    "locations": [
        {"label": "D", "x": 0, "y": 0},
        {"label": "A", "x": 0, "y": 3},
        {"label": "B", "x": 4, "y": 3},
        {"label": "C", "x": 4, "y": 0},
    ],
    "routes": {"count": 1, "start": "D"},
}
PROBLEM_INPUT = {"problem": SQUARE, "options": {"time_limit_s": 1.0}}
FAST = Settings(lease_s=5, heartbeat_s=0.1, sweep_interval_s=0.1, max_attempts=3)


def _candidate(problem: ProblemSpec, routes: list[list[str]], iteration: int, generator: str = "brute") -> Candidate:
    return Candidate(
        routes=routes,
        generator=generator,
        iteration=iteration,
        elapsed_s=0.01 * iteration,
        verdict=verify(problem, routes),
    )


def _best_document(candidate: Candidate) -> dict[str, Any]:
    return {
        "routes": [
            {"stops": ["D", *r, "D"], "cost": c}
            for r, c in zip(candidate.routes, candidate.verdict.route_costs, strict=True)
        ],
        "total_cost": candidate.verdict.cost,
        "feasible": candidate.verdict.feasible,
        "violations": [],
        "optimal": True,
        "lower_bound": None,
        "unassigned": [],
        "generator": candidate.generator,
    }


def brute_force(
    run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: StopFn
) -> RunOutcome:
    """Every tour of the stops, each verified and reported; the best feasible one is the answer."""
    assert problem is not None and isinstance(run_input, RunInput)
    best: Candidate | None = None
    history = []
    for i, order in enumerate(itertools.permutations(problem.stop_labels())):
        candidate = _candidate(problem, [list(order)], i)
        callbacks.on_candidate(candidate)
        if candidate.verdict.feasible and (best is None or candidate.verdict.cost < best.verdict.cost):
            best = candidate
            callbacks.on_best(candidate)
            history.append({"elapsed_s": candidate.elapsed_s, "best_cost": candidate.verdict.cost})
        callbacks.on_progress(i + 1, best.verdict.cost if best else None, candidate.elapsed_s)
    assert best is not None
    return RunOutcome(
        status="succeeded",
        problem=problem,
        best=_best_document(best),
        cost_history=history,
        reply=f"Total {best.verdict.cost}",
    )


def until_stopped(flag: threading.Event | None = None, status: str = "cancelled") -> Callable[..., RunOutcome]:
    """Proposes the same tour every 10 ms until should_stop; sets `flag` once it has started."""

    def execute(
        run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: StopFn
    ) -> RunOutcome:
        assert problem is not None
        candidate = _candidate(problem, [["A", "B", "C"]], 0)
        callbacks.on_best(candidate)
        deadline = time.monotonic() + 20
        while not stop() and time.monotonic() < deadline:
            callbacks.on_candidate(candidate)
            if flag is not None:
                flag.set()
            time.sleep(0.01)
        return RunOutcome(status=status, problem=problem, best=_best_document(candidate))  # type: ignore[arg-type]

    return execute


def _worker(store: Store, execute: Callable[..., RunOutcome], settings: Settings = FAST, **kw: Any) -> Worker:
    return Worker(store, settings, kw.pop("worker_id", "test-worker"), execute=execute, flush_every_s=0.05, **kw)


def _wait(condition: Callable[[], bool], timeout_s: float = 10.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "condition not met in time"
        time.sleep(0.01)


def test_a_run_is_processed_end_to_end(store: Store) -> None:
    """Every candidate stored in order with its verdict, the best and progress recorded, the events complete."""
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    assert _worker(store, brute_force).run_once() is True
    done = repo.get_run(store, run.id)
    assert done.status == "succeeded" and done.error is None
    assert done.best.total_cost == 14.0 and done.best_cost == 14.0
    assert done.candidates == 6 and done.elapsed_s > 0 and done.finished_at is not None
    assert done.cost_history[-1]["best_cost"] == 14.0 and done.problem["name"] == "square"
    candidates, _ = repo.list_candidates(store, run.id)
    assert [c.seq for c in candidates] == list(range(6))
    assert min(c.cost for c in candidates if c.feasible) == 14.0
    kinds = [e.type for e in repo.events_after(store, run.id, limit=1000)]
    assert kinds[:2] == ["status", "status"] and kinds[-2:] == ["status", "done"]
    assert {"candidate", "best", "progress"} <= set(kinds)
    assert _worker(store, brute_force).run_once() is False


def test_a_message_run_gets_no_problem_and_stores_what_was_understood(store: Store) -> None:
    """The pipeline interprets a message run itself; its question becomes the chat's assistant turn."""
    conversation = repo.create_conversation(store)
    message_input = {"message": "plan my day", "conversation_id": conversation.id}
    run = repo.create_run(store, message_input, None, conversation_id=conversation.id)
    seen: list[Any] = []

    def ask(run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: StopFn) -> RunOutcome:
        seen.append((run_input.message, problem))
        return RunOutcome(
            status="needs_input",
            problem=ProblemSpec.model_validate(SQUARE),
            template="tsp",
            pathway="matched",
            interpreter="builtin",
            question="Where do you start?",
            reply="Where do you start?",
        )

    _worker(store, ask).run_once()
    assert seen == [("plan my day", None)]
    done = repo.get_run(store, run.id)
    assert (done.status, done.question, done.template, done.pathway, done.interpreter) == (
        "needs_input",
        "Where do you start?",
        "tsp",
        "matched",
        "builtin",
    )
    assert done.problem["name"] == "square"
    assert [(m.role, m.text) for m in repo.list_messages(store, conversation.id)] == [
        ("assistant", "Where do you start?")
    ]


def test_the_outcome_s_notes_are_stored_with_its_result(store: Store) -> None:
    """RunOutcome.notes (assumptions, disagreements, the model's claims) reach the stored run, in order."""
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    notes = ["I took D as the depot (start and end).", "The model's own claim, NOT verified mathematically: <ok>."]

    def noted(run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: StopFn) -> RunOutcome:
        return brute_force(run_input, problem, callbacks, stop).model_copy(update={"notes": list(notes)})

    _worker(store, noted).run_once()
    done = repo.get_run(store, run.id)
    assert done.status == "succeeded" and done.notes == notes


def test_an_exception_in_the_pipeline_fails_the_run_with_a_short_reason(store: Store) -> None:
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)

    def explode(*_: Any) -> RunOutcome:
        raise ValueError("boom " * 500)

    _worker(store, explode).run_once()
    failed = repo.get_run(store, run.id)
    assert failed.status == "failed" and failed.error.startswith("ValueError: boom") and len(failed.error) <= 500
    assert failed.notes == []
    assert repo.events_after(store, run.id)[-1].type == "done"


def test_an_unreadable_stored_input_fails_the_run(store: Store) -> None:
    run = repo.create_run(store, {"nothing": "useful"})
    _worker(store, brute_force).run_once()
    failed = repo.get_run(store, run.id)
    assert failed.status == "failed" and "ValidationError" in failed.error


def test_candidates_and_progress_are_visible_while_the_run_is_going(store: Store) -> None:
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    started = threading.Event()
    worker = _worker(store, until_stopped(started))
    thread = threading.Thread(target=worker.run_once)
    thread.start()
    try:
        _wait(lambda: repo.get_run(store, run.id).candidates >= 3)
        assert len(repo.list_candidates(store, run.id)[0]) >= 3
        assert repo.get_run(store, run.id).best_cost == 14.0
    finally:
        repo.request_cancel(store, run.id)
        thread.join()


def test_a_large_batch_is_flushed_without_waiting_for_the_timer(store: Store) -> None:
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    flushed: list[int] = []

    def burst(run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: StopFn) -> RunOutcome:
        assert problem is not None
        candidate = _candidate(problem, [["A", "B", "C"]], 0)
        for _ in range(5):
            callbacks.on_candidate(candidate)
        flushed.append(len(repo.list_candidates(store, run.id)[0]))
        return RunOutcome(status="succeeded", problem=problem, best=_best_document(candidate))

    Worker(store, FAST, "w", execute=burst, flush_every_s=60, flush_max=2).run_once()
    assert flushed == [4]
    assert repo.get_run(store, run.id).candidates == 5


def test_cancel_stops_the_pipeline_and_keeps_the_best(store: Store) -> None:
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    started = threading.Event()
    thread = threading.Thread(target=_worker(store, until_stopped(started)).run_once)
    thread.start()
    started.wait(10)
    repo.request_cancel(store, run.id)
    thread.join(10)
    assert not thread.is_alive()
    cancelled = repo.get_run(store, run.id)
    assert cancelled.status == "cancelled" and cancelled.best.feasible is True
    assert cancelled.candidates == len(repo.list_candidates(store, run.id, limit=10_000)[0]) > 0


def test_a_worker_that_lost_its_lease_does_not_overwrite_the_new_owner(store: Store) -> None:
    """Worker A stalls past its lease; the sweeper requeues the run and B finishes it. A's late candidates
    are refused, its should_stop turns True, and B's result stands."""
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    stalled, resume = threading.Event(), threading.Event()
    a_saw_stop: list[bool] = []

    def slow(run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: StopFn) -> RunOutcome:
        assert problem is not None
        worse = _candidate(problem, [["A", "C", "B"]], 0, generator="A")
        stalled.set()
        resume.wait(10)
        callbacks.on_candidate(worse)
        _wait(stop, timeout_s=5)
        a_saw_stop.append(stop())
        return RunOutcome(status="succeeded", problem=problem, best=_best_document(worse), notes=["A's note"])

    no_heartbeat = Settings(lease_s=5, heartbeat_s=3600, sweep_interval_s=0.1)
    a = threading.Thread(target=_worker(store, slow, no_heartbeat, worker_id="A").run_once)
    a.start()
    stalled.wait(10)
    assert repo.requeue_expired(store, utcnow() + timedelta(seconds=10)) == {run.id: "queued"}
    assert _worker(store, brute_force, worker_id="B").run_once()
    resume.set()
    a.join(10)
    assert a_saw_stop == [True]
    final = repo.get_run(store, run.id)
    assert (final.status, final.worker_id, final.attempts, final.best.total_cost) == ("succeeded", "B", 2, 14.0)
    assert final.notes == []  # B's outcome had none; A's were fenced off with the rest of its result
    stored = repo.list_candidates(store, run.id)[0]
    assert len(stored) == 6 and {c.generator for c in stored} == {"brute"}


def test_heartbeats_keep_a_long_run_from_being_swept(store: Store) -> None:
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    short_lease = Settings(lease_s=0.5, heartbeat_s=0.05, sweep_interval_s=0.1)

    def long(run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: StopFn) -> RunOutcome:
        for _ in range(10):
            time.sleep(0.1)
            assert repo.requeue_expired(store) == {}
        return brute_force(run_input, problem, callbacks, stop)

    _worker(store, long, short_lease).run_once()
    done = repo.get_run(store, run.id)
    assert done.status == "succeeded" and done.attempts == 1


def test_stopping_hands_the_run_in_hand_back_to_the_queue(store: Store) -> None:
    """SIGTERM or server shutdown: the interrupted run is queued again, lease cleared, attempt not counted."""
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    started, stop = threading.Event(), threading.Event()
    worker = _worker(store, until_stopped(started, status="succeeded"))
    thread = threading.Thread(target=worker.run_forever, args=(stop,))
    thread.start()
    started.wait(10)
    stop.set()
    thread.join(10)
    assert not thread.is_alive()
    back = repo.get_run(store, run.id)
    assert (back.status, back.attempts, back.lease_expires_at, back.worker_id) == ("queued", 0, None, None)
    assert _worker(store, brute_force).run_once()
    assert repo.get_run(store, run.id).status == "succeeded"


def test_run_forever_recovers_a_dead_workers_run(store: Store) -> None:
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    assert repo.claim_next_run(store, "dead", lease_s=0.01) is not None
    stop = threading.Event()
    thread = threading.Thread(target=_worker(store, brute_force, idle_s=0.02).run_forever, args=(stop,))
    thread.start()
    try:
        _wait(lambda: repo.get_run(store, run.id).status == "succeeded")
    finally:
        stop.set()
        thread.join(10)
    assert repo.get_run(store, run.id).attempts == 2


@pytest.mark.parametrize("workers", [2])
def test_in_process_workers_drain_the_queue_and_stop(store: Store, workers: int) -> None:
    ids = [repo.create_run(store, PROBLEM_INPUT, SQUARE).id for _ in range(6)]
    pool = start_in_process_workers(workers, store, FAST, execute=brute_force)
    try:
        _wait(lambda: all(repo.get_run(store, i).status == "succeeded" for i in ids))
        assert pool.alive() == workers
    finally:
        pool.stop()
    assert pool.alive() == 0
    assert {repo.get_run(store, i).worker_id for i in ids} <= {w.worker_id for w in pool.workers}


def test_pool_stop_hands_back_a_run_whose_pipeline_ignores_should_stop(store: Store) -> None:
    """A pipeline stuck past the shutdown grace period: its run goes back to the queue, and the late
    finish of the stuck thread is refused."""
    run = repo.create_run(store, PROBLEM_INPUT, SQUARE)
    started, release = threading.Event(), threading.Event()

    def stubborn(
        run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, stop: StopFn
    ) -> RunOutcome:
        started.set()
        release.wait(10)
        return brute_force(run_input, problem, callbacks, stop)

    pool = start_in_process_workers(1, store, FAST, execute=stubborn)
    started.wait(10)
    pool.stop(timeout_s=0.2)
    assert repo.get_run(store, run.id).status == "queued"
    release.set()
    pool.threads[0].join(10)
    after = repo.get_run(store, run.id)
    assert (after.status, after.best, after.candidates) == ("queued", None, 0)
    assert repo.list_candidates(store, run.id) == ([], None)
