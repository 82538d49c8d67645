"""kill -9 at random points: three `python -m app worker` processes over 50 small runs, one SIGKILLed and
restarted every 1-3 s, then SQL invariants (tests/reliability/invariants.py): every run terminal exactly once,
no candidate stored twice, nothing left running, progress.candidates equal to the stored count.

Short leases (2 s, heartbeat 0.5 s, sweep every 0.5 s) let the sweeper hand a dead worker's run on quickly.
"""

from __future__ import annotations

import random
import signal
import time
from collections import Counter
from pathlib import Path

import pytest

from app.store import repository as repo
from app.store.db import make_engine, migrate, session_factory, write_session
from tests.reliability.conftest import reap, spawn
from tests.reliability.invariants import violations

RUNS = 50
WORKERS = 3
KILLING_S = 25.0
DEADLINE_S = 60.0
ENV = {
    "ROUTEWRIGHT_LEASE_S": "2",
    "ROUTEWRIGHT_HEARTBEAT_S": "0.5",
    "ROUTEWRIGHT_SWEEP_INTERVAL_S": "0.5",
    "ROUTEWRIGHT_MAX_ATTEMPTS": "4",
}


def _problem(rng: random.Random, i: int) -> dict[str, object]:
    stops = [{"label": f"S{j}", "x": rng.randint(0, 100), "y": rng.randint(0, 100)} for j in range(rng.randint(30, 50))]
    routes = {"count": rng.choice([2, 3]), "start": "D", "empty_allowed": True}  # too big to prove optimal fast
    return {"name": f"fault {i}", "locations": [{"label": "D", "x": 50, "y": 50}, *stops], "routes": routes}


def _fault_round(url: str, tmp_path: Path) -> None:
    migrate(url)
    rng = random.Random(7)
    engine = make_engine(url)
    sessions = session_factory(engine)
    log = tmp_path / "workers.log"
    env = {**ENV, "ROUTEWRIGHT_DATABASE_URL": url}
    workers = []
    try:
        with write_session(sessions) as session:
            ids = set()
            for i in range(RUNS):
                problem = _problem(rng, i)
                options = {"time_limit_s": rng.choice([0.5, 0.75, 1.0])}
                ids.add(repo.create_run(session, {"problem": problem, "options": options}, problem=problem).id)
        workers = [spawn(["-m", "app", "worker"], log, **env) for _ in range(WORKERS)]
        started = time.monotonic()
        kills = 0
        next_kill = started + rng.uniform(1.5, 3.0)
        while time.monotonic() - started < DEADLINE_S:
            with sessions() as session:
                left = [r for r in ids if (run := repo.get_run(session, r)) is not None and not run.terminal]
            if not left:
                break
            now = time.monotonic()
            if now - started < KILLING_S and now >= next_kill:
                victim = rng.randrange(WORKERS)
                workers[victim].kill()
                workers[victim].wait()
                workers[victim] = spawn(["-m", "app", "worker"], log, **env)
                kills += 1
                next_kill = now + rng.uniform(1.0, 3.0)
            time.sleep(0.2)
        assert not left, f"{len(left)} runs not terminal after {DEADLINE_S} s:\n{log.read_text()[-3000:]}"
        assert kills >= 3, f"only {kills} kills happened"
        for worker in workers:
            worker.terminate()
        # 0, or -SIGTERM for a worker restarted so recently it had not yet set its handler (it held no run)
        codes = [reap(w) for w in workers]
        assert set(codes) <= {0, -signal.SIGTERM}, f"a worker did not stop cleanly on SIGTERM: {codes}"
        assert violations(engine, ids) == []
        with sessions() as session:
            statuses = Counter(repo.get_run(session, r).status for r in ids)  # type: ignore[union-attr]
        assert statuses["succeeded"] > 0, statuses
    finally:
        for worker in workers:
            if worker.poll() is None:
                worker.kill()
                worker.wait()
        engine.dispose()


def test_kill_9_workers_sqlite(sqlite_url: str, tmp_path: Path) -> None:
    _fault_round(sqlite_url, tmp_path)


@pytest.mark.postgres
def test_kill_9_workers_postgres(postgres_url: str, tmp_path: Path) -> None:
    _fault_round(postgres_url, tmp_path)
