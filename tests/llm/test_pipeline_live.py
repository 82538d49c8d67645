"""The LLM pathway end to end: a real server whose worker talks to a scripted model on loopback."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import httpx
from sqlalchemy import create_engine, text

from app.library.loader import get_template
from tests.api.conftest import LiveServer, wait_for
from tests.llm.scripted import Reply, ScriptedServer, competent, status


def _llm_calls(db: Path) -> list[dict]:
    engine = create_engine(f"sqlite:///{db}")
    try:
        with engine.connect() as connection:
            rows = connection.execute(text("SELECT run_id, purpose, model, error FROM llm_calls ORDER BY id"))
            return [dict(row._mapping) for row in rows]
    finally:
        engine.dispose()


def _server(tmp_path: Path, model_url: str, budget_s: float = 5) -> LiveServer:
    env = {
        "ROUTEWRIGHT_LLM_BASE_URL": model_url,
        "ROUTEWRIGHT_LLM_MODEL": "scripted",
        "ROUTEWRIGHT_LLM_BUDGET_S": str(budget_s),
    }
    server = LiveServer(database_url=f"sqlite:///{tmp_path / 'llm.db'}", env=env)
    server.start()
    return server


def _run_message(tmp_path: Path, model_url: str, message: str) -> tuple[str, dict[str, Any]]:
    """POST one message to a fresh server pointed at the model; its run's id and finished document."""
    server = _server(tmp_path, model_url)
    try:
        with httpx.Client(base_url=server.url, timeout=30) as client:
            run_id = client.post("/api/v1/runs", json={"message": message}).json()["id"]
            return run_id, wait_for(client, run_id)
    finally:
        server.stop()


def test_a_configured_model_interprets_and_every_call_is_stored(tmp_path: Path) -> None:
    template = get_template("multi_day_one_depot")
    with ScriptedServer(competent()) as model:
        run_id, document = _run_message(tmp_path, model.url, template.example_request)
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
        _, document = _run_message(tmp_path, model.url, template.example_request)
    assert document["status"] == "succeeded", document
    assert document["interpreter"] == "builtin"
    assert document["template"] == "tsp"
    calls = _llm_calls(tmp_path / "llm.db")
    assert calls and all(c["error"] for c in calls)


def test_a_model_that_is_down_leaves_the_builtin_question_about_an_unread_rule(tmp_path: Path) -> None:
    """The model may read what the built-in readers cannot, so it is asked; when it cannot be used, the
    unread sentence is asked about, not planned without."""
    message = "Round trip from Depot (0, 0) through A (0, 4), B (4, 4), C (4, 0). Never more than 2 coffee breaks."
    with ScriptedServer(status(500)) as model:
        _, document = _run_message(tmp_path, model.url, message)
    assert document["status"] == "needs_input", document
    assert "coffee breaks" in document["question"]
    assert document["best"] is None


SLOW = "Shortest round trip from Depot, please: Depot (0, 0), A (0, 4), B (4, 4), C (4, 0)."
DRIP = "Shortest round trip from Depot, please: Depot (0, 0), A (0, 5), B (5, 5), C (5, 0)."


def _slow_or_dripping(body: dict[str, Any], number: int) -> Reply:
    """Answers the SLOW request after 20 s and drips the DRIP one a byte every 0.2 s (about a minute in all)."""
    answer = json.dumps({"template": "tsp", "reason": "a plain tour, once this answer has arrived"})
    if SLOW in json.dumps(body["messages"]):
        return Reply(answer, delay_s=20.0)
    return Reply(answer, drip_s=0.2)


def test_a_slow_or_dripping_model_cannot_hold_a_run_past_its_budget(tmp_path: Path) -> None:
    """With ROUTEWRIGHT_LLM_BUDGET_S=3, a run whose model is slow or drips its answer still ends within the
    budget plus the solve time (and some slack) of its POST, through the real API, the built-in interpreter
    answering; the route generator asked for gets no time beyond the same budget."""
    # slack for a loaded machine (runs took 10.1-11.7 s there); still far below the 20 s the slow model waits
    budget_s, time_limit_s, slack_s = 3.0, 2.0, 9.0
    with ScriptedServer(_slow_or_dripping) as model:
        server = _server(tmp_path, model.url, budget_s=budget_s)
        try:
            with httpx.Client(base_url=server.url, timeout=30) as client:
                documents = []
                for message in (SLOW, DRIP):
                    posted = time.monotonic()
                    options = {"time_limit_s": time_limit_s, "generators": ["llm"]}
                    run_id = client.post("/api/v1/runs", json={"message": message, "options": options}).json()["id"]
                    documents.append((wait_for(client, run_id, timeout=60), time.monotonic() - posted))
        finally:
            server.stop()
    for document, took in documents:
        assert took < budget_s + time_limit_s + slack_s, took
        assert document["status"] == "succeeded" and document["interpreter"] == "builtin", document
        assert document["best"]["feasible"] is True and document["best"]["generator"] != "llm"
    calls = _llm_calls(tmp_path / "llm.db")
    assert [c["purpose"] for c in calls] == ["interpret.match", "interpret.match"]
    assert all("deadline" in c["error"] for c in calls), calls
    assert len({c["run_id"] for c in calls}) == 2 and len(model.requests) == 2
