"""The pipeline in a child process that the worker can always stop.

Engines run native code: a C loop, PyVRP and OR-Tools. One that aborts (a C assertion), loops forever with
the GIL released (PyVRP on wrapped integers) or ignores the stop flag would take the worker, or the API
process that hosts it, down with it. So each run's pipeline runs in a child forked from a forkserver that
has the solvers imported already (a start costs milliseconds, not the second the imports take), and reports
back over a pipe: every candidate, best, progress and model call as it happens, then the outcome.

The parent forwards those to the worker's callbacks, so candidates are stored as they are found. When the
run should stop (cancel, lease lost, shutdown) or outlives its time limit by OVERRUN_S, the child is asked to
stop; if it has not returned CANCEL_GRACE_S later, its process group (twins included) is killed. A child that
dies or is killed ends its run `failed` or `cancelled` with the best verified candidate it had reported; the
worker itself never stops.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
import threading
import time
import traceback
from collections.abc import Callable
from multiprocessing.connection import Connection
from multiprocessing.context import ForkServerContext
from multiprocessing.synchronize import Event
from typing import TYPE_CHECKING, Any

from app.result import RunOutcome, RunStatus
from app.solve.types import Candidate, SolveCallbacks

if TYPE_CHECKING:
    from app.pipeline import RunInput
    from app.problem.spec import ProblemSpec

log = logging.getLogger("app.isolation")

OVERRUN_S = 3.0  # past the run's time limit (and the model's budget, when one reads the request)
CANCEL_GRACE_S = 1.0  # after a stop request, the child's time to return on its own before it is killed
POLL_S = 0.05
ENV_PREFIX = "ROUTEWRIGHT_"  # the settings' environment, handed to each child (app/config.py)
PRELOAD = ["app.pipeline", "app.interpret.builtin", "app.interpret.preload", "app.solve.portfolio"]

_context: ForkServerContext | None = None
_context_lock = threading.Lock()


def _forkserver() -> ForkServerContext:
    global _context
    with _context_lock:
        if _context is None:
            context = multiprocessing.get_context("forkserver")
            context.set_forkserver_preload(PRELOAD)
            _context = context
        return _context


def warm() -> None:
    """Start the forkserver (and its imports) now, so the first run does not wait for them."""
    from multiprocessing import forkserver

    _forkserver()
    forkserver.ensure_running()


# --- the child ----------------------------------------------------------------------------------------------


def _settings_environment() -> dict[str, str]:
    """The ROUTEWRIGHT_ variables Settings reads: handed to the child, not read as settings here."""
    return {name: value for name, value in os.environ.items() if name.startswith(ENV_PREFIX)}


def _adopt_environment(environment: dict[str, str]) -> None:
    """The parent's settings, not the forkserver's: the forkserver keeps the environment it started with."""
    from app.config import get_settings

    for name in [name for name in os.environ if name.startswith(ENV_PREFIX)]:
        del os.environ[name]
    os.environ.update(environment)
    get_settings.cache_clear()


def _child(
    conn: Connection, run_input: RunInput, problem: ProblemSpec | None, stop: Event, environment: dict[str, str]
) -> None:
    """Run the pipeline, sending each callback's arguments and then the outcome (or the error) to the parent."""
    os.setpgrp()  # the parent kills this group: the child and any twin it started
    _adopt_environment(environment)
    lock = threading.Lock()

    def send(kind: str, *payload: Any) -> None:
        with lock:
            conn.send((kind, payload))

    callbacks = SolveCallbacks(
        on_candidate=lambda c: send("candidate", c),
        on_best=lambda c: send("best", c),
        on_progress=lambda count, best, elapsed: send("progress", count, best, elapsed),
        on_interpreted=lambda reading: send("interpreted", reading),
        on_llm_call=lambda *args: send("llm_call", *args),
    )
    from app.pipeline import execute

    try:
        outcome = execute(run_input, problem, callbacks, stop.is_set)
    except BaseException as exc:  # noqa: BLE001 - reported to the parent, which fails the run with it
        send("error", f"{type(exc).__name__}: {exc}".strip().rstrip(":"), traceback.format_exc())
    else:
        send("outcome", outcome)
    finally:
        conn.close()


# --- the parent ---------------------------------------------------------------------------------------------


class EngineFailure(RuntimeError):
    """The child raised: the run fails with this message."""


class _Seen:
    """What the parent has heard of the search: enough to report the best verified answer if the child dies."""

    def __init__(self, problem: ProblemSpec | None) -> None:
        self.problem = problem
        self.best: Candidate | None = None
        self.count = 0

    def candidate(self, candidate: Candidate) -> None:
        self.count += 1
        best, verdict = self.best, candidate.verdict
        if best is None or (verdict.feasible and not best.verdict.feasible):
            self.best = candidate
        elif verdict.feasible == best.verdict.feasible and verdict.better_than(best.verdict):
            self.best = candidate  # the verifier's rank: a fleet answer serving more stops beats a cheaper one

    def interpreted(self, reading: dict[str, Any]) -> None:
        from app.problem.spec import ProblemSpec

        self.problem = ProblemSpec.model_validate(reading["problem"])


def _deadline_s(run_input: RunInput) -> float:
    from app.config import get_settings

    settings = get_settings()
    limit = float(run_input.options.time_limit_s) + OVERRUN_S
    if settings.llm_base_url and (run_input.message is not None or run_input.options.generators):
        limit += settings.llm_budget_s
    return limit


def execute(
    run_input: RunInput, problem: ProblemSpec | None, callbacks: SolveCallbacks, should_stop: Callable[[], bool]
) -> RunOutcome:
    """app.pipeline.execute's contract, run in a child that is stopped for certain: returns the RunOutcome, or
    one built here (failed or cancelled, with the best candidate reported) when the child had to be killed
    or died; raises EngineFailure when the child raised."""
    context = _forkserver()
    receive, send = context.Pipe(duplex=False)
    stop = context.Event()
    child = context.Process(target=_child, args=(send, run_input, problem, stop, _settings_environment()), daemon=True)
    child.start()
    send.close()
    seen = _Seen(problem if problem is not None else run_input.problem)
    started = time.monotonic()
    deadline = started + _deadline_s(run_input)
    asked: float | None = None
    reason: str | None = None
    closed = False
    try:
        while True:
            if closed:
                child.join(POLL_S)
            message = None if closed else _receive(receive)
            if message is not None:
                kind, payload = message
                if kind == "eof":
                    closed = True
                    continue
                if kind == "outcome":
                    outcome: RunOutcome = payload[0]
                    return outcome
                if kind == "error":
                    log.error("run pipeline raised in its child:\n%s", payload[1])
                    raise EngineFailure(payload[0])
                _forward(kind, payload, callbacks, seen)
                continue
            if closed and not child.is_alive():
                child.join()
                return _ended_without_outcome(seen, _exit_reason(child.exitcode), asked is not None, reason)
            now = time.monotonic()
            if asked is None:
                if should_stop():
                    asked, reason = now, "stopped"
                elif now > deadline:
                    asked, reason = now, "overran"
                if asked is not None:
                    stop.set()
            elif now - asked > CANCEL_GRACE_S or closed:
                _kill(child)
                return _ended_without_outcome(seen, "it did not stop when asked", True, reason)
    finally:
        _kill(child)
        receive.close()


def _receive(conn: Connection) -> tuple[str, tuple[Any, ...]] | None:
    """The next message within POLL_S; None when there is none yet, ("eof", ()) once the child's end closed."""
    try:
        if conn.poll(POLL_S):
            kind, payload = conn.recv()
            return str(kind), tuple(payload)
    except (EOFError, OSError):
        return "eof", ()
    return None


def _forward(kind: str, payload: tuple[Any, ...], callbacks: SolveCallbacks, seen: _Seen) -> None:
    if kind == "candidate":
        seen.candidate(payload[0])
        callbacks.on_candidate(payload[0])
    elif kind == "best":
        callbacks.on_best(payload[0])
    elif kind == "progress":
        callbacks.on_progress(*payload)
    elif kind == "interpreted":
        seen.interpreted(payload[0])
        callbacks.on_interpreted(payload[0])
    elif kind == "llm_call":
        callbacks.on_llm_call(*payload)


def _exit_reason(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"it was ended by signal {signal.Signals(-code).name}"
        except ValueError:
            return f"it was ended by signal {-code}"
    return f"it exited with code {code}"


def _kill(child: Any) -> None:
    """Kill the child's process group (it and its twins); reap the child."""
    if child.pid is None:
        return
    try:
        os.killpg(child.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    if child.is_alive():
        child.kill()
    child.join(5)


def _ended_without_outcome(seen: _Seen, how: str, asked: bool, reason: str | None) -> RunOutcome:
    """The outcome of a child that returned none: cancelled when the run was stopped, else failed with why,
    carrying the best verified candidate reported before it ended."""
    from app.pipeline import best_answer
    from app.solve.portfolio import SolveResult
    from app.verify import compile_spec

    best = None
    if seen.best is not None and seen.problem is not None:
        result = SolveResult(best=seen.best, candidates=seen.count, problem=compile_spec(seen.problem))
        best = best_answer(seen.problem, result)
    kept = " The best answer found before that is kept." if best is not None else ""
    if asked and reason == "stopped":
        return RunOutcome(
            status=RunStatus.cancelled, problem=seen.problem, best=best, candidates=seen.count, reply="Stopped." + kept
        )
    if reason == "overran":
        error = f"The search did not end within its time limit and {OVERRUN_S:g} s more, so it was stopped."
    else:
        error = f"The search stopped unexpectedly: {how}."
    log.warning("run ended without an outcome: %s", error)
    return RunOutcome(
        status=RunStatus.failed, problem=seen.problem, best=best, candidates=seen.count, error=error, reply=error + kept
    )
