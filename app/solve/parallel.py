"""A second copy of a randomised engine, with another seed, in a child process on the other core.

PyVRP's search and the TSP engine are single-threaded and their results vary by seed; two independent
searches for the same wall-clock time give the better of two draws. The child is a fresh
`python -m app.solve.parallel` (no fork of a threaded server, no re-import of anyone's __main__), started by
a thread so that the parent's own search begins at once; its start-up (about half a second) comes out of
its own time. It gets the spec as JSON, not the compiled problem (a 5,000-stop matrix is 200 MB; compiling
again is cheaper than sending it), and sends back routes as JSON lines: the parent verifies every one like
any other proposal. `ROUTEWRIGHT_SOLVER_PROCESSES` sets how many searches run at once (default: the number of
cores this process may use, at most 2; 1 turns the twin off).
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import queue
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from typing import IO, Any

from app.problem.spec import ProblemSpec
from app.solve.types import Budget, Proposal

log = logging.getLogger("app.solve")

ENV = "ROUTEWRIGHT_SOLVER_PROCESSES"
TWINNED = frozenset({"pyvrp", "tsp"})
MIN_SECONDS = 0.5  # below this a child's start-up eats what it could search
WAIT_PAST_LIMIT_S = 0.15  # for the child's last answer, which it sends as its budget ends


def processes() -> int:
    """How many searches may run at once: the environment's setting, else the usable cores (at most 2)."""
    raw = os.environ.get(ENV, "").strip()
    if raw:
        try:
            return max(1, int(raw))
        except ValueError:
            log.warning("%s=%r is not a whole number; using 1", ENV, raw)
            return 1
    return max(1, min(2, len(os.sched_getaffinity(0))))


def _engine(name: str, seed: int) -> Any:
    if name == "pyvrp":
        from app.solve.pyvrp_engine import PyVRPGenerator

        return PyVRPGenerator(seed=seed)
    if name == "tsp":
        from app.solve.tsp_engine import TSPGenerator

        return TSPGenerator(seed=seed)
    raise ValueError(f"no twin for engine {name!r}")


def child_main(stdin: IO[str], stdout: IO[str]) -> None:
    """The child: read one request line (engine, seed, spec, deadline; time.monotonic() is one clock for
    every process on the machine), run the engine until the deadline, write each proposal as a JSON line,
    then {"done": true}."""
    from app.verify import compile_spec

    try:
        request = json.loads(stdin.readline())
        budget = Budget(time_limit_s=float(request["deadline"]) - time.monotonic())
        problem = compile_spec(ProblemSpec.model_validate(request["spec"]))
        for proposal in _engine(request["engine"], int(request["seed"])).generate(problem, budget, []):
            stdout.write(json.dumps({"routes": proposal.routes, "iteration": proposal.iteration}) + "\n")
            stdout.flush()
    except Exception as exc:  # the parent logs it; its own search goes on
        stdout.write(json.dumps({"error": f"{type(exc).__name__}: {exc}"}) + "\n")
    stdout.write(json.dumps({"done": True}) + "\n")
    stdout.flush()


class Twin:
    """A child search running beside the parent's; `take()` returns what it has sent so far."""

    def __init__(self, name: str, seed: int, spec: ProblemSpec, budget: Budget):
        self.name = name
        self.seed = seed
        self.budget = budget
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
            }
            with self._lock:
                if self._stopped:
                    return
                self._process = subprocess.Popen(
                    [sys.executable, "-m", "app.solve.parallel"],
                    stdin=subprocess.PIPE,
                    stdout=subprocess.PIPE,
                    stderr=subprocess.DEVNULL,
                    text=True,
                    env={**os.environ, ENV: "1"},
                )
            process = self._process
            assert process.stdin is not None and process.stdout is not None
            process.stdin.write(json.dumps(request) + "\n")
            process.stdin.close()
            for line in process.stdout:
                message = json.loads(line)
                if "routes" in message:
                    routes = [[str(s) for s in r] for r in message["routes"]]
                    self.found.put(Proposal(routes=routes, generator=self.name, iteration=int(message["iteration"])))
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
                for pipe in (self._process.stdin, self._process.stdout):
                    if pipe is not None:
                        with contextlib.suppress(OSError):
                            pipe.close()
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


def with_twin(name: str, own: Iterator[Proposal], spec: ProblemSpec, budget: Budget, seed: int) -> Iterator[Proposal]:
    """The parent's proposals with the twin's interleaved (each time the parent yields, and at the end)."""
    twin = Twin(name, seed + 7919, spec, budget)
    try:
        for proposal in own:
            yield proposal
            yield from twin.take()
        twin.wait(time.monotonic() + max(0.0, budget.remaining()) + WAIT_PAST_LIMIT_S)
        yield from twin.take()
    finally:
        twin.stop()


if __name__ == "__main__":
    child_main(sys.stdin, sys.stdout)
