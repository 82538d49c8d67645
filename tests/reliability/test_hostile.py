"""200 hostile inputs against the real app on SQLite and PostgreSQL: never a 500, never a hang.

Every case is either refused with a 4xx problem+json (the status the corpus expects, where it says) or
accepted, and then a real Worker (the real pipeline, with each run's time limit cut to 0.3 s) takes it to a
terminal status that carries its reason: an error for failed, a question for needs_input, a best answer for
succeeded.
"""

from __future__ import annotations

import subprocess
import sys
import time
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.config import Settings
from app.main import create_app
from app.store import repository as repo
from app.store.db import make_engine, migrate, session_factory
from app.worker import Worker, _pipeline_execute
from tests.loopback import LOOPBACK
from tests.reliability.hostile import load_cases, problem_violation

TIME_LIMIT_S = 0.3
RUN_WALL_S = 30.0  # a run that takes longer than this (limit plus start-up and model building) counts as a hang


def _bounded_execute(run_input: Any, problem: Any, callbacks: Any, should_stop: Any) -> Any:
    """The real pipeline with the time limit cut short and a watchdog, so no case can hold the suite."""
    options = run_input.options.model_copy(update={"time_limit_s": min(run_input.options.time_limit_s, TIME_LIMIT_S)})
    deadline = time.monotonic() + RUN_WALL_S
    bounded = run_input.model_copy(update={"options": options})
    return _pipeline_execute(bounded, problem, callbacks, lambda: should_stop() or time.monotonic() > deadline)


def _reason_missing(run: repo.RunRecord) -> str | None:
    if run.status == "failed" and not run.error:
        return "failed without an error"
    if run.status == "needs_input" and not run.question:
        return "needs_input without a question"
    if run.status == "succeeded" and not (run.best and run.best.get("feasible")):
        return "succeeded without a feasible best"
    if run.status not in ("failed", "needs_input", "succeeded"):
        return f"not terminal: {run.status}"
    return None


def _hostile_round(url: str) -> None:
    migrate(url)
    settings = Settings(database_url=url, rate_burst=100_000, rate_per_s=100_000.0, lease_s=60.0)
    failures: list[str] = []
    accepted: dict[str, str] = {}
    with TestClient(create_app(settings, workers=0), raise_server_exceptions=False, base_url=LOOPBACK) as client:
        for case in load_cases():
            response = client.post("/api/v1/runs", content=case.content(), headers=case.headers)
            try:
                payload: Any = response.json()
            except ValueError:
                payload = response.text
            why = problem_violation(case, response.status_code, response.headers.get("content-type", ""), payload)
            if why is not None:
                failures.append(f"{case.id}: {why}")
            elif response.status_code == 202:
                accepted[payload["id"]] = case.id
                if client.get(f"/api/v1/runs/{payload['id']}").status_code != 200:
                    failures.append(f"{case.id}: the accepted run cannot be read back")
    engine = make_engine(url)
    try:
        sessions = session_factory(engine)
        worker = Worker(sessions, settings, "hostile", execute=_bounded_execute)
        started = time.monotonic()
        while worker.run_once():
            assert time.monotonic() - started < RUN_WALL_S * 4, "the worker did not drain the accepted runs"
        for run_id, case_id in accepted.items():
            run = repo.get_run(sessions, run_id)
            assert run is not None
            if (why := _reason_missing(run)) is not None:
                failures.append(f"{case_id}: {why}")
    finally:
        engine.dispose()
    assert not failures, "\n".join(failures)
    assert accepted, "no case was accepted: the corpus no longer reaches the worker"


def test_hostile_corpus_sqlite(sqlite_url: str) -> None:
    _hostile_round(sqlite_url)


@pytest.mark.postgres
def test_hostile_corpus_postgres(postgres_url: str) -> None:
    _hostile_round(postgres_url)


def test_long_message_is_read_in_linear_time() -> None:
    """A 100,000-character message (the API takes 200,000) must be screened for injection within 5 s."""
    code = "from app.interpret.refusals import strip_injection; strip_injection('a' * 100_000)"
    try:
        subprocess.run([sys.executable, "-c", code], timeout=5, check=True)
    except subprocess.TimeoutExpired as exc:
        raise AssertionError("strip_injection took over 5 s on a 100,000-character message") from exc
