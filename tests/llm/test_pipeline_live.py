"""The LLM pathway end to end: a real server whose worker talks to a scripted model on loopback."""

from __future__ import annotations

from pathlib import Path

import httpx
from sqlalchemy import create_engine, text

from app.library.loader import get_template
from tests.api.conftest import LiveServer, wait_for
from tests.llm.scripted import ScriptedServer, competent, status


def _llm_calls(db: Path) -> list[dict]:
    engine = create_engine(f"sqlite:///{db}")
    try:
        with engine.connect() as connection:
            rows = connection.execute(text("SELECT run_id, purpose, model, error FROM llm_calls ORDER BY id"))
            return [dict(row._mapping) for row in rows]
    finally:
        engine.dispose()


def _server(tmp_path: Path, model_url: str) -> LiveServer:
    env = {"ROUTEWRIGHT_LLM_BASE_URL": model_url, "ROUTEWRIGHT_LLM_MODEL": "scripted", "ROUTEWRIGHT_LLM_BUDGET_S": "5"}
    server = LiveServer(database_url=f"sqlite:///{tmp_path / 'llm.db'}", env=env)
    server.start()
    return server


def test_a_configured_model_interprets_and_every_call_is_stored(tmp_path: Path) -> None:
    template = get_template("multi_day_one_depot")
    with ScriptedServer(competent()) as model:
        server = _server(tmp_path, model.url)
        try:
            with httpx.Client(base_url=server.url, timeout=30) as client:
                run_id = client.post("/api/v1/runs", json={"message": template.example_request}).json()["id"]
                document = wait_for(client, run_id)
        finally:
            server.stop()
    assert document["status"] == "succeeded", document
    assert document["interpreter"] == "llm"
    assert (document["pathway"], document["template"]) == ("matched", template.id)
    assert document["best"]["feasible"] is True
    calls = _llm_calls(tmp_path / "llm.db")
    assert [c["purpose"] for c in calls] == ["interpret.match", "interpret.fill"]
    assert all(c["run_id"] == run_id and c["model"] == "scripted" and c["error"] is None for c in calls)
    assert len(model.requests) == 2


def test_a_model_that_is_down_falls_back_to_the_builtin_interpreter(tmp_path: Path) -> None:
    template = get_template("tsp")
    with ScriptedServer(status(500)) as model:
        server = _server(tmp_path, model.url)
        try:
            with httpx.Client(base_url=server.url, timeout=30) as client:
                run_id = client.post("/api/v1/runs", json={"message": template.example_request}).json()["id"]
                document = wait_for(client, run_id)
        finally:
            server.stop()
    assert document["status"] == "succeeded", document
    assert document["interpreter"] == "builtin"
    assert document["template"] == "tsp"
    calls = _llm_calls(tmp_path / "llm.db")
    assert calls and all(c["error"] for c in calls)
