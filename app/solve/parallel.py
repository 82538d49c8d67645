"""A second copy of a randomised engine, with another seed, in a child process on the other core.

PyVRP's search and the TSP engine are single-threaded and their results vary by seed; two independent
searches for the same wall-clock time give the better of two draws. The child is a fresh
`python -m app.solve.parallel` (no fork of a threaded server, no re-import of anyone's __main__), started by
a thread so that the parent's own search begins at once. Its start-up (a third of a second of imports) would
come out of its own time, most of a 1 s limit: so after a twin has run, the process keeps one child started
ahead, its imports done, waiting for the next request (a worker's later runs start theirs at once; a process
that never runs a twin never starts one). It gets the spec as JSON, not the
compiled problem (a 5,000-stop matrix is 200 MB; compiling again is cheaper than sending it), and sends
back routes as JSON lines: the parent verifies every one like any other proposal.
`ROUTEWRIGHT_SOLVER_PROCESSES` sets how many searches run at once (default: the number of cores this process
may use, at most 2; 1 turns the twin off).
"""

from __future__ import annotations

import atexit
import contextlib
import importlib
import json
import logging
import math
import os
import queue
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from typing import IO

from app.config import get_settings
from app.problem.spec import ProblemSpec
from app.solve import registry
from app.solve.types import Budget, Generator, Proposal, traits_of

log = logging.getLogger("app.solve")

ENV = "ROUTEWRIGHT_SOLVER_PROCESSES"  # Settings.solver_processes; a child is told through its environment
MIN_SECONDS = 0.5  # below this a child's start-up eats what it could search
WAIT_PAST_LIMIT_S = 0.15  # for the child's last answer, which it sends as its budget ends
COLD_START_S = 1.5  # a fresh child's start-up and imports on the 2-core machine, with room for load


def processes() -> int:
    """How many searches may run at once: the setting, else the usable cores (at most 2)."""
    configured = get_settings().solver_processes
    return configured if configured is not None else max(1, min(2, len(os.sched_getaffinity(0))))


def _engine(name: str, seed: int) -> Generator:
    """The registry's generator of that name, when it declares that a twin helps it."""
    found = registry.entry(name)
    engine = found.make(seed) if found is not None else None
    if engine is None or not traits_of(engine).twin:
        raise ValueError(f"no twin for engine {name!r}")
    return engine


def child_main(stdin: IO[str], stdout: IO[str], engines: Sequence[str] = ()) -> None:
    """The child: import the `engines` (by name; the parent names those that take twins), say {"ready":
    true}, read one request line (engine, seed, spec, deadline; time.monotonic() is one clock for every
    process on the machine; optionally bound_s), run the engine until the deadline, write each proposal as a
    JSON line, then {"done": true}. With bound_s it first runs the route bound (app/solve/bounds.py) for at
    most that long and writes {"lower_bound": value}, so the bound's time comes out of the twin's search, not
    the parent's. A closed stdin (the parent is gone before asking) ends it quietly."""
    from app.solve import bounds
    from app.verify import compile_spec

    for name in engines:  # imported ahead: a warm child starts at once
        found = registry.entry(name)
        if found is not None:
            importlib.import_module(found.module)

    stdout.write(json.dumps({"ready": True}) + "\n")
    stdout.flush()
    line = stdin.readline()
    if not line.strip():
        return
    try:
        request = json.loads(line)
        budget = Budget(time_limit_s=float(request["deadline"]) - time.monotonic())
        problem = compile_spec(ProblemSpec.model_validate(request["spec"]))
        bound_s = float(request.get("bound_s") or 0.0)
        if bound_s > 0.0:
            found_bound = bounds.route_lower_bound(problem, min(bound_s, budget.remaining()))
            if found_bound is not None and math.isfinite(found_bound.bound):
                stdout.write(json.dumps({"lower_bound": found_bound.bound}) + "\n")
                stdout.flush()
        for proposal in _engine(request["engine"], int(request["seed"])).generate(problem, budget, []):
            stdout.write(json.dumps({"routes": proposal.routes, "iteration": proposal.iteration}) + "\n")
            stdout.flush()
    except Exception as exc:  # the parent logs it; its own search goes on
        stdout.write(json.dumps({"error": f"{type(exc).__name__}: {exc}"}) + "\n")
    stdout.write(json.dumps({"done": True}) + "\n")
    stdout.flush()


def _spawn(engines: Sequence[str]) -> subprocess.Popen[str]:
    """A child that imports the named engines ahead of its request."""
    return subprocess.Popen(
        [sys.executable, "-m", "app.solve.parallel", *engines],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        env={**os.environ, ENV: "1"},  # the child's Settings come from its environment: it never twins itself
    )


class _Standby:
    """At most one idle child, started ahead and reused by the next twin; started again after each twin's
    search (and by `keep_warm()`), and killed at exit."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._process: subprocess.Popen[str] | None = None
        self._exit_hook = False

    def warm(self, wait: bool = False) -> None:
        """Start the idle child if there is none, every engine that takes twins imported ahead (the next twin
        may be any of them); with `wait`, until its imports are done (it says so)."""
        with self._lock:
            if not self._exit_hook:
                self._exit_hook = True
                atexit.register(self.close)
            if self._process is None or self._process.poll() is not None:
                self._process = _spawn(registry.twin_names())
                if wait:
                    assert self._process.stdout is not None
                    self._process.stdout.readline()  # {"ready": true}, or "" if it died (take() sees that)

    def ready(self) -> bool:
        """Whether an idle child is alive (its imports done, or under way)."""
        with self._lock:
            return self._process is not None and self._process.poll() is None

    def take(self) -> subprocess.Popen[str] | None:
        """The idle child, if one is alive, for one twin; None means start a fresh one."""
        with self._lock:
            process, self._process = self._process, None
        if process is not None and process.poll() is None:
            return process
        if process is not None:
            _discard(process)
        return None

    def close(self) -> None:
        with self._lock:
            process, self._process = self._process, None
        if process is not None:
            _discard(process)


def _discard(process: subprocess.Popen[str]) -> None:
    if process.poll() is None:
        process.kill()
    process.wait(2.0)
    _close_pipes(process)


def _close_pipes(process: subprocess.Popen[str]) -> None:
    for pipe in (process.stdin, process.stdout):
        if pipe is not None:
            with contextlib.suppress(OSError):
                pipe.close()


_standby = _Standby()


def keep_warm(wait: bool = False) -> None:
    """Start the idle twin child now, when twins run at all (the benchmark does before its clock, as a worker
    that has run a twin before has it)."""
    if processes() >= 2:
        _standby.warm(wait)


def warm_child() -> bool:
    """Whether the next twin will start from a warm child rather than a fresh process, which spends about a
    second (COLD_START_S, more under load) importing before it can do anything."""
    return _standby.ready()


def starts_in_time(seconds: float) -> bool:
    """Whether a twin for a search of `seconds` would search at all: a warm child starts at once, a fresh one
    spends its first COLD_START_S importing, meanwhile taking CPU from the parent (at 1 s on X-n1001-k43 the
    parent's first answer came at 0.97 s with a fresh child starting beside it, at 0.39 s alone)."""
    return warm_child() or seconds >= COLD_START_S


class Twin:
    """A child search running beside the parent's; `take()` returns what it has sent so far."""

    def __init__(
        self,
        name: str,
        seed: int,
        spec: ProblemSpec,
        budget: Budget,
        bound_s: float = 0.0,
        on_bound: Callable[[float], None] | None = None,
    ):
        self.name = name
        self.seed = seed
        self.budget = budget
        self.bound_s = bound_s  # the child bounds first, for at most this long (child_main)
        self.on_bound = on_bound  # hears its bound, from the reader thread
        self.found: queue.Queue[Proposal] = queue.Queue()
        self.finished = threading.Event()
        self._lock = threading.Lock()
        self._stopped = False
        self._process: subprocess.Popen[str] | None = None
        self._thread = threading.Thread(target=self._run, args=(spec,), daemon=True)
        self._thread.start()

    def _run(self, spec: ProblemSpec) -> None:
        try:
            seconds = self.budget.remaining()
            if seconds < MIN_SECONDS or self.budget.should_stop():
                return
            request = {
                "engine": self.name,
                "seed": self.seed,
                "spec": spec.model_dump(mode="json"),
                "deadline": time.monotonic() + seconds,
                "bound_s": self.bound_s,
            }
            with self._lock:
                if self._stopped:
                    return
                # a fresh child that bounds first imports its engine after the bound, not before
                self._process = _standby.take() or _spawn(() if self.bound_s > 0 else (self.name,))
            process = self._process
            assert process.stdin is not None and process.stdout is not None
            process.stdin.write(json.dumps(request) + "\n")
            process.stdin.close()
            for line in process.stdout:
                message = json.loads(line)
                if message.get("ready"):
                    continue
                if "routes" in message:
                    routes = [[str(s) for s in r] for r in message["routes"]]
                    self.found.put(Proposal(routes=routes, generator=self.name, iteration=int(message["iteration"])))
                elif "lower_bound" in message:
                    if self.on_bound is not None:
                        self.on_bound(float(message["lower_bound"]))
                elif "error" in message:
                    log.warning("the %s twin (seed %d): %s", self.name, self.seed, message["error"])
                elif message.get("done"):
                    break
        except Exception:
            if not self._stopped:
                log.exception("the %s twin (seed %d) failed", self.name, self.seed)
        finally:
            self.stop()
            if self._process is not None:  # the reader owns the pipes: it closes them
                _close_pipes(self._process)
            self.finished.set()

    def take(self) -> list[Proposal]:
        out = []
        while True:
            try:
                out.append(self.found.get_nowait())
            except queue.Empty:
                return out

    def wait(self, until: float) -> None:
        """Wait for the child to finish, at most until the monotonic time `until` or a cancellation."""
        while not self.budget.should_stop():
            left = until - time.monotonic()
            if left <= 0 or self.finished.wait(min(left, 0.05)):
                return

    def stop(self) -> None:
        with self._lock:
            self._stopped = True
            process = self._process
        if process is not None and process.poll() is None:
            process.kill()
            process.wait(2.0)


def with_twin(
    name: str,
    own: Iterator[Proposal],
    spec: ProblemSpec,
    budget: Budget,
    seed: int,
    first: Callable[[], None] | None = None,
    bound_s: float = 0.0,
    on_bound: Callable[[float], None] | None = None,
) -> Iterator[Proposal]:
    """The parent's proposals with the twin's interleaved (each time the parent yields, and at the end).
    `first` runs in the parent once the twin has started, before the parent's own search (the portfolio's
    tree bounds); with `bound_s` the twin runs the route bound before its search and `on_bound` hears it."""
    twin = Twin(name, seed + 7919, spec, budget, bound_s, on_bound)
    try:
        if first is not None:
            first()
        for proposal in own:
            yield proposal
            yield from twin.take()
        twin.wait(time.monotonic() + max(0.0, budget.remaining()) + WAIT_PAST_LIMIT_S)
        yield from twin.take()
    finally:
        twin.stop()
        _standby.warm()  # for the next twin; after the search, as its imports would take CPU from the two


if __name__ == "__main__":
    child_main(sys.stdin, sys.stdout, sys.argv[1:])
