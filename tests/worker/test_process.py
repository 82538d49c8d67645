"""`python -m app.worker` as a real process: it sweeps on start and exits cleanly on SIGTERM."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from app.store import repository as repo
from app.store.db import make_engine, migrate, session_factory

REPO_ROOT = Path(__file__).resolve().parents[2]


def test_worker_process_sweeps_then_stops_on_sigterm(sqlite_url: str, tmp_path: Path) -> None:
    """A run abandoned by a dead worker is failed by the new process's sweeper (max_attempts 1), and SIGTERM
    ends the idle process with status 0."""
    migrate(sqlite_url)
    engine = make_engine(sqlite_url)
    store = session_factory(engine)
    run = repo.create_run(store, {"message": "x"})
    assert repo.claim_next_run(store, "dead", lease_s=0.01) is not None
    env = {**os.environ, "ROUTEWRIGHT_DATABASE_URL": sqlite_url, "ROUTEWRIGHT_MAX_ATTEMPTS": "1"}
    log = tmp_path / "worker.log"
    with log.open("wb") as err:
        process = subprocess.Popen([sys.executable, "-m", "app.worker"], cwd=REPO_ROOT, env=env, stderr=err)
    try:
        deadline = time.monotonic() + 20
        while repo.get_run(store, run.id).status != "failed":
            assert time.monotonic() < deadline and process.poll() is None, log.read_text()
            time.sleep(0.05)
        process.send_signal(signal.SIGTERM)
        assert process.wait(timeout=10) == 0, log.read_text()
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        engine.dispose()
    assert "abandoned 1 times" in repo.get_run(store, run.id).error
