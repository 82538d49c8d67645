"""Retention: `python -m app prune --older-than-days N` deletes runs that ended long ago, and nothing else."""

from __future__ import annotations

import os
import subprocess
import sys
from datetime import timedelta
from pathlib import Path

from sqlalchemy import func, select, update
from sqlalchemy.orm import Session, sessionmaker

from app.store import repository as repo
from app.store.db import make_engine, migrate, session_factory
from app.store.models import CandidateRow, MessageRow, RunEventRow, RunRow, utcnow
from app.store.repository import NewCandidate, NewEvent, Progress

Store = sessionmaker[Session]
PROBLEM = {"locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 1, "y": 1}], "routes": {"start": "D"}}


def _finished(store: Store, days_ago: float, conversation_id: str | None = None) -> str:
    run = repo.create_run(store, {"problem": PROBLEM}, PROBLEM, conversation_id=conversation_id)
    claim = repo.claim_next_run(store, "w", 30)
    assert claim is not None and claim.run_id == run.id
    candidate = NewCandidate(0, [["A"]], 2.8, True, [], "exact", 0, 0.0)
    repo.add_candidates(store, run.id, claim.lease_token, [candidate], Progress(1), [NewEvent("progress", {})])
    assert repo.finish_run(store, run.id, claim.lease_token, "succeeded", reply="done")
    with store.begin() as session:
        session.execute(
            update(RunRow).where(RunRow.id == run.id).values(finished_at=utcnow() - timedelta(days=days_ago))
        )
    return run.id


def _count(store: Store, row: type, run_id: str) -> int:
    with store() as session:
        return int(session.scalar(select(func.count()).select_from(row).where(row.run_id == run_id)) or 0)


def test_prune_deletes_old_ended_runs_with_their_rows_and_keeps_the_rest(store: Store) -> None:
    conversation = repo.create_conversation(store)
    old = _finished(store, days_ago=40, conversation_id=conversation.id)
    repo.add_message(store, conversation.id, "user", "the request", run_id=old)
    recent = _finished(store, days_ago=2)
    waiting = repo.create_run(store, {"problem": PROBLEM}, PROBLEM).id  # queued: never pruned

    assert repo.prune_runs(store, utcnow() - timedelta(days=30), dry_run=True) == 1
    assert repo.get_run(store, old) is not None  # a dry run deletes nothing
    assert repo.prune_runs(store, utcnow() - timedelta(days=30)) == 1

    assert repo.get_run(store, old) is None
    assert _count(store, CandidateRow, old) == _count(store, RunEventRow, old) == 0
    assert repo.get_run(store, recent) is not None and _count(store, CandidateRow, recent) == 1
    assert repo.get_run(store, waiting) is not None
    messages = repo.list_messages(store, conversation.id)
    assert [m.text for m in messages if m.role == "user"] == ["the request"]  # what the user wrote stays
    with store() as session:
        assert session.scalar(select(func.count()).select_from(MessageRow).where(MessageRow.run_id == old)) == 0


def test_the_prune_command_reports_what_it_deleted(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'rw.db'}"
    migrate(url)
    engine = make_engine(url)
    try:
        store = session_factory(engine)
        _finished(store, days_ago=10)
        _finished(store, days_ago=1)
    finally:
        engine.dispose()
    env = {**os.environ, "ROUTEWRIGHT_DATABASE_URL": url}
    command = [sys.executable, "-m", "app", "prune", "--older-than-days", "7"]
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=60, check=True)
    assert done.stdout.startswith("deleted 1 runs")
    again = subprocess.run(command, env=env, capture_output=True, text=True, timeout=60, check=True)
    assert again.stdout.startswith("deleted 0 runs")
    refused = subprocess.run([*command[:-1], "0"], env=env, capture_output=True, text=True, timeout=60)
    assert refused.returncode == 2
