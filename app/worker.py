"""The worker: claims queued runs, runs the pipeline and stores what its callbacks report.

A claimed run is leased. While the pipeline runs, a tender thread flushes buffered candidates (with progress
and events) every `flush_every_s`, extends the lease every `heartbeat_s` and checks for a cancel request; if
the lease is lost (another worker now owns the run) or a cancel is requested, `should_stop` turns True and
the pipeline winds down. Every write is fenced by the lease token, so a worker that lost its lease can never
overwrite the new owner's result. On shutdown (SIGTERM, or the API server stopping) a run cut short is handed
back to the queue; nothing is left `running`. Runs whose worker died are requeued by the sweeper: an idle
worker sweeps before each claim, and every worker process (and the API process) runs app.store.sweeper's
timer thread, so a dead worker's run is requeued even while every live worker is busy in a long solve.
"""

from __future__ import annotations

import logging
import os
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from types import FrameType
from typing import TYPE_CHECKING, Any, TypeAlias

from pydantic import ValidationError

from app.config import Settings, get_settings
from app.result import BestAnswer, RunOutcome, RunStatus
from app.solve.types import Candidate, SolveCallbacks
from app.store import repository as repo
from app.store.db import SessionFactory, make_engine, session_factory
from app.store.repository import Claim, NewCandidate, NewEvent, Progress
from app.store.sweeper import Sweeper, sweep

if TYPE_CHECKING:
    from app.pipeline import RunInput
    from app.problem.spec import ProblemSpec

log = logging.getLogger("app.worker")  # also when run as python -m app.worker

# app.pipeline.execute's signature (app.pipeline is imported only when a run needs it: it loads the solvers)
Execute: TypeAlias = "Callable[[RunInput, ProblemSpec | None, SolveCallbacks, Callable[[], bool]], RunOutcome]"
MAX_ERROR_CHARS = 500


def _pipeline_execute(
    run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, should_stop: Callable[[], bool]
) -> RunOutcome:
    """app.pipeline.execute, imported when first used so the store and its tests do not need the solvers."""
    from app.pipeline import execute

    return execute(run_input, problem, callbacks, should_stop)


def _isolated_execute(
    run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, should_stop: Callable[[], bool]
) -> RunOutcome:
    """The pipeline in a child process that is killed when it overruns or ignores a stop (app/isolation.py)."""
    from app import isolation

    return isolation.execute(run_input, problem, callbacks, should_stop)


def default_execute(settings: Settings) -> Execute:
    return _isolated_execute if settings.isolate_runs else _pipeline_execute


def _parse(claim: Claim) -> tuple[RunInput, ProblemSpec | None]:
    """The stored input as a RunInput and the stored problem as a ProblemSpec (None for a message run)."""
    from app.pipeline import RunInput
    from app.problem.spec import MAX_LOCATIONS, ProblemSpec

    # Runs stored before ProblemSpec had its cap may hold up to 100,000 locations (an 80 GB matrix): refuse
    # them with a reason before validating or allocating anything.
    stored = claim.problem if claim.problem is not None else claim.input.get("problem")
    count = len(stored.get("locations") or []) if isinstance(stored, dict) else 0
    if count > MAX_LOCATIONS:
        raise ValueError(f"problem.locations: {count} locations is more than the {MAX_LOCATIONS} a run may have")
    problem = ProblemSpec.model_validate(claim.problem) if claim.problem is not None else None
    return RunInput.model_validate(claim.input), problem


def best_of_stored(problem: dict[str, Any], routes: list[list[str]], generator: str) -> BestAnswer | None:
    """app.stored_best.stored_answer, imported when first used (it needs the verifier and the solvers' types)."""
    from app.stored_best import stored_answer

    return stored_answer(problem, routes, generator)


def _short_error(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".strip().rstrip(":")
    return text if len(text) <= MAX_ERROR_CHARS else text[: MAX_ERROR_CHARS - 1] + "…"


def _new_candidate(seq: int, candidate: Candidate) -> NewCandidate:
    verdict = candidate.verdict
    return NewCandidate(
        seq=seq,
        routes=[list(route) for route in candidate.routes],
        cost=verdict.cost,
        feasible=verdict.feasible,
        violations=[v.as_dict() for v in verdict.violations],
        generator=candidate.generator,
        iteration=candidate.iteration,
        elapsed_s=candidate.elapsed_s,
    )


def _best_event(candidate: Candidate) -> NewEvent:
    data = {
        "cost": candidate.verdict.cost,
        "feasible": candidate.verdict.feasible,
        "generator": candidate.generator,
        "iteration": candidate.iteration,
        "elapsed_s": candidate.elapsed_s,
        "routes": candidate.routes,
    }
    return NewEvent("best", data)


def _candidate_event(batch: list[NewCandidate]) -> NewEvent:
    """One event per flushed batch (not per candidate, which could be thousands a second), without routes."""
    items = [
        {"seq": c.seq, "cost": c.cost, "feasible": c.feasible, "generator": c.generator, "elapsed_s": c.elapsed_s}
        for c in batch
    ]
    return NewEvent("candidate", {"count": len(batch), "items": items})


@dataclass
class _RunState:
    """One claimed run in progress: the candidate buffer, progress so far and why it should stop.

    The pipeline thread calls the callbacks; the tender thread flushes and heartbeats. A lock keeps seqs in
    order and a batch from being written twice at once."""

    factory: SessionFactory
    claim: Claim
    settings: Settings
    stopping: threading.Event
    flush_max: int
    lock: threading.Lock = field(default_factory=threading.Lock)
    buffer: list[NewCandidate] = field(default_factory=list)
    events: list[NewEvent] = field(default_factory=list)
    best_cost: float | None = None
    elapsed_s: float = 0.0
    started: float = field(default_factory=time.monotonic)
    last_beat: float = field(default_factory=time.monotonic)
    lost: threading.Event = field(default_factory=threading.Event)
    cancelled: threading.Event = field(default_factory=threading.Event)
    interrupted: bool = False
    next_seq: int = 0  # the seq the next candidate gets
    stored: int = 0  # candidates known stored (this attempt's flushed ones and earlier attempts')

    def __post_init__(self) -> None:
        self.next_seq = self.stored = self.claim.next_seq

    # --- callbacks (pipeline thread) ---

    def callbacks(self) -> SolveCallbacks:
        return SolveCallbacks(
            on_candidate=self.on_candidate,
            on_best=self.on_best,
            on_progress=self.on_progress,
            on_interpreted=self.on_interpreted,
            on_llm_call=self.on_llm_call,
        )

    def on_llm_call(
        self,
        purpose: str,
        model: str,
        messages: Any,
        response: str | None,
        prompt_tokens: int | None,
        completion_tokens: int | None,
        latency_s: float,
        error: str | None,
        temperature: float | None = None,
    ) -> None:
        """Every model call of the run is stored in llm_calls, successes and failures alike, with the
        temperature of a call that set one."""
        repo.record_llm_call(
            self.factory,
            run_id=self.claim.run_id,
            purpose=purpose,
            model=model,
            messages=messages,
            response=response,
            prompt_tokens=prompt_tokens,
            completion_tokens=completion_tokens,
            latency_s=latency_s,
            error=error,
            temperature=temperature,
        )

    def on_interpreted(self, reading: dict[str, Any]) -> None:
        """Store the interpretation now, not at the end, so the page shows it while the search runs."""
        with self.lock:
            if not self.lost.is_set() and not repo.record_interpretation(
                self.factory, self.claim.run_id, self.claim.lease_token, reading
            ):
                self.lost.set()

    def on_candidate(self, candidate: Candidate) -> None:
        with self.lock:
            self.buffer.append(_new_candidate(self.next_seq, candidate))
            self.next_seq += 1
            self.elapsed_s = max(self.elapsed_s, candidate.elapsed_s)
            if len(self.buffer) >= self.flush_max:
                self._flush_locked()

    def on_best(self, candidate: Candidate) -> None:
        with self.lock:
            if candidate.verdict.feasible:
                self.best_cost = candidate.verdict.cost
            self.events.append(_best_event(candidate))

    def on_progress(self, count: int, best: float | None, elapsed: float) -> None:
        with self.lock:
            self.elapsed_s = max(self.elapsed_s, elapsed)
            if best is not None:
                self.best_cost = best

    def should_stop(self) -> bool:
        if self.stopping.is_set():
            self.interrupted = True  # the result is cut short: hand the run back rather than finish it
            return True
        return self.lost.is_set() or self.cancelled.is_set()

    # --- storing (both threads) ---

    def progress(self, candidates: int | None = None) -> Progress:
        elapsed = max(self.elapsed_s, time.monotonic() - self.started)
        count = self.stored if candidates is None else candidates
        return Progress(candidates=count, best_cost=self.best_cost, elapsed_s=elapsed)

    def flush(self) -> None:
        with self.lock:
            self._flush_locked()

    def _flush_locked(self) -> None:
        """Write the buffer, progress and events in one fenced transaction. On a database error keep them for
        the next try: seqs make a retried batch harmless."""
        if self.lost.is_set() or not (self.buffer or self.events):
            return
        progress = self.progress(candidates=self.next_seq)
        events = [*self.events, _candidate_event(self.buffer)] if self.buffer else list(self.events)
        events.append(NewEvent("progress", vars(progress)))
        try:
            ok = repo.add_candidates(
                self.factory, self.claim.run_id, self.claim.lease_token, self.buffer, progress, events
            )
        except Exception:  # noqa: BLE001 - the database may be briefly away; the tender retries
            log.warning("run %s: storing %d candidates failed; will retry", self.claim.run_id, len(self.buffer))
            return
        self.buffer, self.events = [], []
        self.stored = progress.candidates
        if not ok:
            self._lose("candidates were refused")

    def beat(self) -> None:
        """Extend the lease; losing it (or the database for longer than the lease) stops the run."""
        try:
            ok = repo.heartbeat(
                self.factory, self.claim.run_id, self.claim.lease_token, self.settings.lease_s, self.progress()
            )
        except Exception:  # noqa: BLE001 - retried on the next beat until the lease would have expired
            log.warning("run %s: heartbeat failed", self.claim.run_id, exc_info=True)
            if time.monotonic() - self.last_beat > self.settings.lease_s:
                self._lose("no heartbeat within the lease")
            return
        self.last_beat = time.monotonic()
        if not ok:
            self._lose("the heartbeat was refused")

    def check_cancel(self) -> None:
        try:
            if repo.cancel_requested(self.factory, self.claim.run_id):
                self.cancelled.set()
        except Exception:  # noqa: BLE001 - checked again on the next tick
            log.debug("run %s: cancel check failed", self.claim.run_id, exc_info=True)

    def _lose(self, why: str) -> None:
        if not self.lost.is_set():
            log.warning("run %s: lease lost (%s); stopping without writing more", self.claim.run_id, why)
        self.lost.set()


class Worker:
    """Claims runs one at a time and processes them; `run_forever` also sweeps expired leases."""

    def __init__(
        self,
        session_factory: SessionFactory,
        settings: Settings,
        worker_id: str | None = None,
        *,
        execute: Execute | None = None,
        flush_every_s: float = 0.5,
        flush_max: int = 200,
        idle_s: float = 0.5,
    ) -> None:
        self.factory = session_factory
        self.settings = settings
        self.worker_id = worker_id or f"{socket.gethostname()}:{os.getpid()}:{threading.get_ident()}"
        self.execute = execute or default_execute(settings)
        self.flush_every_s = flush_every_s
        self.flush_max = flush_max
        self.idle_s = idle_s
        self.stopping = threading.Event()
        self.current: _RunState | None = None

    def run_once(self) -> bool:
        """Claim one queued run and see it to the end; False when the queue was empty."""
        claim = repo.claim_next_run(self.factory, self.worker_id, self.settings.lease_s)
        if claim is None:
            return False
        log.info("run %s: claimed by %s (attempt %d)", claim.run_id, self.worker_id, claim.attempts)
        self._process(claim)
        return True

    def sweep(self) -> dict[str, RunStatus]:
        """Requeue (or fail, after max_attempts) runs whose worker stopped heartbeating. An idle worker sweeps
        before it claims; the process's Sweeper thread sweeps on a timer however long the run in hand takes."""
        return sweep(self.factory, self.settings.max_attempts, best_of_stored)

    def hand_back(self) -> None:
        """Give the run in hand back to the queue now (a pipeline that ignored should_stop at shutdown);
        the thread still running it can write nothing more."""
        state = self.current
        if state is None or state.lost.is_set():
            return
        state.lost.set()
        if _retry(lambda: repo.release_run(self.factory, state.claim.run_id, state.claim.lease_token)):
            log.warning("run %s: handed back while its pipeline was still running", state.claim.run_id)

    def run_forever(self, stop: threading.Event) -> None:
        """Sweep and claim until `stop` is set; a run in hand when it is set is handed back or finished."""
        self.stopping = stop
        next_sweep = 0.0
        while not stop.is_set():
            worked = False
            try:
                if time.monotonic() >= next_sweep:
                    self.sweep()
                    next_sweep = time.monotonic() + self.settings.sweep_interval_s
                worked = self.run_once()
            except Exception:  # noqa: BLE001 - a worker outlives database hiccups
                log.exception("worker %s: loop error", self.worker_id)
            if not worked:
                stop.wait(self.idle_s)

    # --- one run ---

    def _process(self, claim: Claim) -> None:
        state = _RunState(self.factory, claim, self.settings, self.stopping, self.flush_max)
        self.current = state
        try:
            outcome, error = self._run_pipeline(claim, state)
            state.flush()
            self._conclude(state, outcome, error)
        finally:
            self.current = None

    def _run_pipeline(self, claim: Claim, state: _RunState) -> tuple[object, str | None]:
        """The pipeline's outcome, or None and a short error; the tender runs alongside it."""
        done = threading.Event()
        tender = threading.Thread(target=self._tend, args=(state, done), name=f"tend-{claim.run_id[:8]}", daemon=True)
        tender.start()
        try:
            return self._execute(claim, state), None
        except Exception as exc:  # noqa: BLE001 - any pipeline failure fails the run, never loses it
            log.exception("run %s: the pipeline raised", claim.run_id)
            return None, _short_error(exc)
        finally:
            done.set()
            tender.join()

    def _execute(self, claim: Claim, state: _RunState) -> RunOutcome:
        run_input, problem = _parse(claim)
        return self.execute(run_input, problem, state.callbacks(), state.should_stop)

    def _tend(self, state: _RunState, done: threading.Event) -> None:
        tick = min(self.flush_every_s, self.settings.heartbeat_s)
        while not done.wait(tick) and not state.lost.is_set():
            # the lease first: a busy solve starves this thread of the GIL, so each database call here can take
            # a second or more, and a flush of many candidates before the beat could let the lease run out
            if time.monotonic() - state.last_beat >= self.settings.heartbeat_s:
                state.beat()
            state.flush()
            state.check_cancel()

    def _conclude(self, state: _RunState, outcome: object, error: str | None) -> None:
        """Finish the run with its outcome, or hand it back if shutdown cut it short."""
        run_id, token = state.claim.run_id, state.claim.lease_token
        if state.lost.is_set():
            return
        if state.interrupted and not state.cancelled.is_set():
            if _retry(lambda: repo.release_run(self.factory, run_id, token)):
                log.info("run %s: handed back to the queue (worker stopping)", run_id)
            return
        outcome = _valid_outcome(outcome, error, state.progress().elapsed_s)
        problem = outcome.problem.model_dump(mode="json") if outcome.problem is not None else None
        if state.claim.next_seq > 0:  # earlier attempts stored candidates: a better one among them is the best
            outcome, problem = _with_stored_best(self.factory, state.claim, outcome, problem)
        if not _retry(lambda: _finish(self.factory, run_id, token, outcome, problem)):
            log.warning("run %s: finished, but the lease was no longer ours; result discarded", run_id)
            return
        log.info("run %s: %s", run_id, outcome.status)


def _valid_outcome(outcome: object, error: str | None, elapsed_s: float) -> RunOutcome:
    """The pipeline's RunOutcome (one of another type read by its attributes), or a failed one with the error
    that stopped the pipeline or the reason the outcome is not valid."""
    valid = outcome if isinstance(outcome, RunOutcome) else None
    if valid is None and outcome is not None:
        try:
            valid = RunOutcome.model_validate(outcome, from_attributes=True)
        except ValidationError as exc:
            log.warning("the pipeline returned an invalid outcome: %s", exc)
    if valid is None:
        reason = error or f"The pipeline returned no valid outcome ({type(outcome).__name__})."
        return RunOutcome(status=RunStatus.failed, error=reason, reply=reason, elapsed_s=elapsed_s)
    return valid if valid.elapsed_s else valid.model_copy(update={"elapsed_s": elapsed_s})


def _finish(
    factory: SessionFactory, run_id: str, token: str, outcome: RunOutcome, problem: dict[str, Any] | None
) -> bool:
    """Store the outcome as the run's result (`problem`: the outcome's, or the stored one, as JSON)."""
    return repo.finish_run(
        factory,
        run_id,
        token,
        outcome.status,
        problem=problem,
        template=outcome.template,
        pathway=outcome.pathway,
        interpreter=outcome.interpreter,
        best=outcome.best,
        cost_history=outcome.cost_history,
        notes=outcome.notes,
        question=outcome.question,
        error=outcome.error,
        reply=outcome.reply,
        elapsed_s=outcome.elapsed_s,
    )


def _with_stored_best(
    factory: SessionFactory, claim: Claim, outcome: RunOutcome, problem: dict[str, Any] | None
) -> tuple[RunOutcome, dict[str, Any] | None]:
    """The outcome with the best stored candidate of every attempt as its best where that beats this
    attempt's own (a retried search starts afresh), and the problem it was judged on; a run that failed with
    it in hand says so in its reply."""
    judged_on = problem or claim.problem
    try:
        stored = repo.best_stored_candidate(factory, claim.run_id)
        best = best_of_stored(judged_on, stored.routes, stored.generator) if stored and judged_on else None
    except Exception:  # noqa: BLE001 - the attempt's own result still stands
        log.warning("run %s: the stored candidates could not be judged again", claim.run_id, exc_info=True)
        return outcome, problem
    if best is None or not best.beats(outcome.best):
        return outcome, problem
    update: dict[str, Any] = {"best": best}
    if outcome.status == RunStatus.failed:
        note = " The best answer an earlier attempt found is kept."
        update["reply"] = (outcome.reply or outcome.error or "") + note
    return outcome.model_copy(update=update), judged_on


def _retry(write: Callable[[], bool], attempts: int = 3, delay_s: float = 0.5) -> bool:
    """A final write, retried through brief database errors; if all fail the lease expires and the sweeper
    requeues the run, so it is never lost."""
    for attempt in range(1, attempts + 1):
        try:
            return write()
        except Exception:  # noqa: BLE001 - logged; the last failure leaves recovery to the sweeper
            log.warning("final write failed (attempt %d of %d)", attempt, attempts, exc_info=True)
            time.sleep(delay_s * attempt)
    return False


# --- running workers ----------------------------------------------------------------------------------------


class WorkerPool:
    """In-process worker threads (the API server's); `stop()` hands back or finishes what they hold."""

    def __init__(self, workers: list[Worker]) -> None:
        self.workers = workers
        self.stop_event = threading.Event()
        self.threads = [
            threading.Thread(target=w.run_forever, args=(self.stop_event,), name=f"worker-{i}", daemon=True)
            for i, w in enumerate(workers)
        ]
        for thread in self.threads:
            thread.start()

    def alive(self) -> int:
        return sum(thread.is_alive() for thread in self.threads)

    def stop(self, timeout_s: float = 30.0) -> None:
        """Ask every worker to stop, wait up to `timeout_s`, then hand back any run still in hand."""
        self.stop_event.set()
        deadline = time.monotonic() + timeout_s
        for thread in self.threads:
            thread.join(max(0.0, deadline - time.monotonic()))
        for worker, thread in zip(self.workers, self.threads, strict=True):
            if thread.is_alive():
                worker.hand_back()


def _warm_isolation(settings: Settings, execute: Execute | None) -> None:
    """Start the forkserver the runs' children come from in the background, so the first run does not wait
    for the solvers' imports."""
    if execute is None and settings.isolate_runs:
        from app import isolation

        threading.Thread(target=isolation.warm, name="forkserver-warm", daemon=True).start()


SWITCH_INTERVAL_S = 0.001  # Python's default is 0.005


def _responsive_threads() -> None:
    """A solve keeps the GIL busy; the heartbeat and sweeper threads get it back only every switch interval,
    once per database round trip, so one heartbeat took a second and more under load (a 2 s lease expired
    in tests/reliability/test_sweeper.py). A shorter interval costs the solve nothing measurable: switches
    happen only while another thread waits."""
    sys.setswitchinterval(SWITCH_INTERVAL_S)


def start_in_process_workers(
    n: int, session_factory: SessionFactory, settings: Settings, *, execute: Execute | None = None
) -> WorkerPool:
    """Start `n` worker threads sharing the app's session factory (`execute` defaults to the pipeline's)."""
    base = f"{socket.gethostname()}:{os.getpid()}"
    _responsive_threads()
    _warm_isolation(settings, execute)
    return WorkerPool([Worker(session_factory, settings, f"{base}:t{i}", execute=execute) for i in range(n)])


def run_worker_process(settings: Settings) -> None:
    """One worker in this process until SIGTERM or SIGINT; the database must already be migrated."""
    engine = make_engine(settings.database_url)
    stop = threading.Event()
    _responsive_threads()

    def _on_signal(signum: int, _frame: FrameType | None) -> None:
        log.info("signal %d: stopping after the run in hand", signum)
        stop.set()

    previous = {sig: signal.signal(sig, _on_signal) for sig in (signal.SIGTERM, signal.SIGINT)}
    factory = session_factory(engine)
    _warm_isolation(settings, None)
    sweeper = Sweeper(factory, settings.sweep_interval_s, settings.max_attempts, best_of_stored).start()
    try:
        Worker(factory, settings).run_forever(stop)
    finally:
        sweeper.stop()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        engine.dispose()


def main() -> None:
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    run_worker_process(get_settings())


if __name__ == "__main__":
    main()
