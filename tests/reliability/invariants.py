"""What must hold in the store after any number of crashes: checked with SQL, not through the app's code."""

from __future__ import annotations

import json
from collections import Counter
from typing import Any

from sqlalchemy import Engine, text

TERMINAL = {"succeeded", "failed", "needs_input", "cancelled"}


def _data(value: Any) -> dict[str, Any]:
    return json.loads(value) if isinstance(value, str) else value


def violations(engine: Engine, run_ids: set[str]) -> list[str]:
    """Every broken invariant, in words; empty when the store is sound."""
    found: list[str] = []
    with engine.connect() as db:
        runs = {r.id: r for r in db.execute(text("SELECT id, status, candidates, error FROM runs"))}
        missing = run_ids - runs.keys()
        found += [f"run {r} is gone" for r in sorted(missing)]
        for run in runs.values():
            if run.status not in TERMINAL:
                found.append(f"run {run.id} left {run.status}")
            if run.status == "failed" and not run.error:
                found.append(f"run {run.id} failed without a reason")
        done = Counter(r.run_id for r in db.execute(text("SELECT run_id FROM run_events WHERE type = 'done'")))
        terminal_events: Counter[str] = Counter()
        seqs: dict[str, list[int]] = {}
        for event in db.execute(text("SELECT run_id, seq, type, data FROM run_events ORDER BY run_id, seq")):
            seqs.setdefault(event.run_id, []).append(event.seq)
            if event.type == "status" and _data(event.data).get("status") in TERMINAL:
                terminal_events[event.run_id] += 1
        for run_id in runs:
            if done[run_id] != 1:
                found.append(f"run {run_id} has {done[run_id]} 'done' events")
            if terminal_events[run_id] != 1:
                found.append(f"run {run_id} has {terminal_events[run_id]} terminal status events")
            if seqs.get(run_id) != list(range(1, len(seqs.get(run_id, [])) + 1)):
                found.append(f"run {run_id} event seqs are not 1..n: {seqs.get(run_id)}")
        duplicates = db.execute(
            text("SELECT run_id, seq, count(*) AS n FROM candidates GROUP BY run_id, seq HAVING count(*) > 1")
        ).all()
        found += [f"candidate ({d.run_id}, {d.seq}) stored {d.n} times" for d in duplicates]
        stored = dict(db.execute(text("SELECT run_id, count(*) FROM candidates GROUP BY run_id")).all())
        for run in runs.values():
            if run.status == "succeeded" and run.candidates != stored.get(run.id, 0):
                found.append(f"run {run.id}: progress.candidates {run.candidates} but {stored.get(run.id, 0)} stored")
    return found
