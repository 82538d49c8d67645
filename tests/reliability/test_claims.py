"""Exclusive claims: 4 worker processes over 1,000 runs on SQLite, 8 on PostgreSQL; each run executed once.

The workers are real Worker objects (claim, lease, tender thread, fenced finish) with a trivial execute that
logs the run it was handed (tests/reliability/claim_worker.py), so the race is all in the claims.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest
from sqlalchemy import text

from app.store import repository as repo
from app.store.db import make_engine, migrate, session_factory, write_session
from tests.reliability.conftest import reap, spawn
from tests.reliability.invariants import violations

RUNS = 1000


def _claims_round(url: str, processes: int, tmp_path: Path) -> None:
    migrate(url)
    engine = make_engine(url)
    try:
        with write_session(session_factory(engine)) as session:
            ids = {repo.create_run(session, {"message": f"claim {i}"}).id for i in range(RUNS)}
        logs = [tmp_path / f"claims-{i}.log" for i in range(processes)]
        errs = [tmp_path / f"claims-{i}.err" for i in range(processes)]
        workers = [
            spawn(["-m", "tests.reliability.claim_worker", url, str(log)], err)
            for log, err in zip(logs, errs, strict=True)
        ]
        codes = [reap(w, timeout_s=120) for w in workers]
        stderr = "\n".join(e.read_text(errors="replace") for e in errs)
        assert codes == [0] * processes, stderr[-3000:]
        assert "database is locked" not in stderr, stderr[-3000:]
        executed = Counter(line for log in logs for line in log.read_text().splitlines())
        twice = {k: n for k, n in executed.items() if n != 1}
        assert not twice, f"executed more than once: {list(twice.items())[:10]}"
        assert len(executed) == RUNS
        with engine.connect() as db:
            attempts = Counter(db.execute(text("SELECT attempts FROM runs")).scalars())
            by_status = Counter(db.execute(text("SELECT status FROM runs")).scalars())
        assert attempts == {1: RUNS}, attempts
        assert by_status == {"succeeded": RUNS}, by_status
        assert violations(engine, ids) == []
        assert sum(1 for log in logs if log.exists() and log.read_text()) > 1, "one process took every run"
    finally:
        engine.dispose()


def test_exclusive_claims_sqlite(sqlite_url: str, tmp_path: Path) -> None:
    _claims_round(sqlite_url, 4, tmp_path)


@pytest.mark.postgres
def test_exclusive_claims_postgres(postgres_url: str, tmp_path: Path) -> None:
    _claims_round(postgres_url, 8, tmp_path)
