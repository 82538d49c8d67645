"""The sweeper runs on a timer, not only between runs: a dead worker's run is requeued (and then claimed)
within 60 s even while every live worker is busy in a long solve, and an API process with no workers
sweeps too. Short leases (4 s, heartbeat 0.5 s, sweep every 1 s) keep the test quick; the figure that
matters in production is lease_s + sweep_interval_s (30 + 10 s).

The lease is 4 s, not 2: the busy run (three fixed routes) is OR-Tools', whose solve holds the GIL and lets
other threads in only at its solution callbacks (measured: a 10 ms ticker thread ran 84 times in 6 s, gaps up
to 0.23 s), so each database round trip of the busy worker's heartbeat waits that long; on a slower machine
a beat with a flush took over 2 s once (the busy run's own lease expired; seen in a full CI run, not alone).
"""

from __future__ import annotations

import random
import signal
import subprocess
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import httpx
import pytest

from app.store import repository as repo
from app.store.db import SessionFactory, make_engine, migrate, session_factory
from app.store.repository import RunRecord
from tests.reliability.conftest import reap, spawn

REQUEUE_WITHIN_S = 60.0
ENV = {
    "ROUTEWRIGHT_LEASE_S": "4",
    "ROUTEWRIGHT_HEARTBEAT_S": "0.5",
    "ROUTEWRIGHT_SWEEP_INTERVAL_S": "1",
    "ROUTEWRIGHT_MAX_ATTEMPTS": "3",
}


def _long_problem(seed: int) -> dict[str, object]:
    """Too big to prove optimal, so its solve runs for the whole time limit."""
    rng = random.Random(seed)
    stops = [{"label": f"S{j}", "x": rng.randint(0, 1000), "y": rng.randint(0, 1000)} for j in range(120)]
    return {"locations": [{"label": "D", "x": 500, "y": 500}, *stops], "routes": {"count": 3, "start": "D"}}


def _queue_long_run(sessions: SessionFactory, seed: int) -> str:
    problem = _long_problem(seed)
    return repo.create_run(sessions, {"problem": problem, "options": {"time_limit_s": 120}}, problem=problem).id


def _wait(sessions: SessionFactory, run_id: str, ok: Callable[[RunRecord], bool], timeout_s: float, log: Path) -> float:
    """Seconds until the run satisfies `ok`; fails with the workers' log after `timeout_s`."""
    started = time.monotonic()
    while True:
        run = repo.get_run(sessions, run_id)
        assert run is not None
        if ok(run):
            return time.monotonic() - started
        assert time.monotonic() - started < timeout_s, f"run {run_id} still {run.status}:\n{log.read_text()[-3000:]}"
        time.sleep(0.1)


@pytest.fixture(params=["sqlite", pytest.param("postgres", marks=pytest.mark.postgres)])
def database(request: pytest.FixtureRequest, sqlite_url: str) -> Iterator[str]:
    url = sqlite_url if request.param == "sqlite" else request.getfixturevalue("postgres_url")
    migrate(url)
    yield url


def test_a_dead_workers_run_is_requeued_while_the_other_worker_is_busy(database: str, tmp_path: Path) -> None:
    engine = make_engine(database)
    sessions = session_factory(engine)
    log = tmp_path / "workers.log"
    env = {**ENV, "ROUTEWRIGHT_DATABASE_URL": database}
    processes: list[subprocess.Popen[bytes]] = []
    try:
        busy_run = _queue_long_run(sessions, 1)
        processes.append(spawn(["-m", "app", "worker"], log, **env))
        _wait(sessions, busy_run, lambda r: r.status == "running", 60, log)
        busy_worker = repo.get_run(sessions, busy_run).worker_id  # type: ignore[union-attr]

        orphan = _queue_long_run(sessions, 2)
        victim = spawn(["-m", "app", "worker"], log, **env)
        processes.append(victim)
        _wait(sessions, orphan, lambda r: r.status == "running", 60, log)
        victim.send_signal(signal.SIGKILL)
        victim.wait()
        killed = time.monotonic()

        # only the busy worker is alive: its sweeper thread must requeue the orphan during its own solve
        _wait(sessions, orphan, lambda r: r.status == "queued", REQUEUE_WITHIN_S, log)
        requeued_s = time.monotonic() - killed
        busy = repo.get_run(sessions, busy_run)
        assert busy is not None and (busy.status, busy.worker_id, busy.attempts) == ("running", busy_worker, 1), (
            log.read_text()[-3000:]
        )
        reasons = [e.data.get("reason") for e in repo.events_after(sessions, orphan) if e.type == "status"]
        assert "lease expired" in reasons

        processes.append(spawn(["-m", "app", "worker"], log, **env))  # a worker that comes free takes it
        _wait(sessions, orphan, lambda r: r.status == "running" and r.attempts == 2, REQUEUE_WITHIN_S, log)
        assert time.monotonic() - killed < REQUEUE_WITHIN_S
        assert requeued_s < REQUEUE_WITHIN_S
    finally:
        for run_id in repo.list_runs(sessions)[0]:
            repo.request_cancel(sessions, run_id.id)
        for process in processes:
            if process.poll() is None:
                process.terminate()
            reap(process)
        engine.dispose()


def test_an_api_process_with_no_workers_sweeps(database: str, tmp_path: Path) -> None:
    """`serve --workers 0` alone: a run whose worker vanished is requeued by the API process's sweeper."""
    engine = make_engine(database)
    sessions = session_factory(engine)
    log = tmp_path / "api.log"
    port = _free_port()
    env = {**ENV, "ROUTEWRIGHT_DATABASE_URL": database}
    api = spawn(["-m", "app", "serve", "--port", str(port), "--workers", "0"], log, **env)
    try:
        _wait_healthy(f"http://127.0.0.1:{port}", api, log)
        run = repo.create_run(sessions, {"message": "x"})
        assert repo.claim_next_run(sessions, "vanished-worker", lease_s=1.0) is not None
        took = _wait(sessions, run.id, lambda r: r.status == "queued", 20, log)
        assert took < 20
    finally:
        api.terminate()
        reap(api)
        engine.dispose()


def _free_port() -> int:
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _wait_healthy(url: str, process: subprocess.Popen[bytes], log: Path) -> None:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        assert process.poll() is None, log.read_text()[-3000:]
        try:
            if httpx.get(f"{url}/healthz", timeout=1).status_code == 200:
                return
        except httpx.HTTPError:
            pass
        time.sleep(0.1)
    raise AssertionError(f"the API did not start:\n{log.read_text()[-3000:]}")
