"""A run's notes are part of its stored result: what the model and the built-in reading disagree on, what the
vocabulary cannot express and the model's own claim about it reach GET /api/v1/runs/{id}, not only the reply.

The app runs in-process with no worker threads; the test claims and runs each run with a real Worker and the
real pipeline, the model being a scripted server on loopback.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.config import Settings
from app.interpret.builtin import interpret
from app.main import create_app
from app.store import repository as repo
from app.store.db import migrate
from app.worker import Worker
from tests.llm.scripted import Reply, Script, ScriptedServer, purpose_of
from tests.loopback import LOOPBACK

REQUIREMENT = "keep to <b>quiet</b> streets & avoid <script>alert(1)</script>"
REQUEST = (
    f"Shortest round trip from Depot through A, B and C; {REQUIREMENT}.\nDepot (0, 0)\nA (0, 4)\nB (4, 4)\nC (4, 0)"
)
REASON = 'no leg crosses "<img src=x onerror=alert(2)>"'
# the model leaves C out: the cross-check with the built-in reading (four locations) must say so
MODEL_SPEC = {
    "locations": [{"label": "Depot", "x": 0, "y": 0}, {"label": "A", "x": 0, "y": 4}, {"label": "B", "x": 4, "y": 4}],
    "routes": {"count": 1, "start": "Depot"},
    "unverified_requirements": [REQUIREMENT],
}
CLAIM = {"checks": [{"number": 1, "met": True, "reason": REASON}]}

Api = tuple[TestClient, Worker]


def formulating_without_c() -> Script:
    """No template fits; the formulation drops C and keeps the requirement in words; the self-check says met."""

    def script(body: dict[str, Any], number: int) -> Reply:
        purpose = purpose_of(body)
        if purpose == "match":
            return Reply(json.dumps({"template": "none", "reason": "an extra requirement"}))
        if purpose == "self_check":
            return Reply(json.dumps(CLAIM))
        return Reply(json.dumps(MODEL_SPEC))

    return script


@pytest.fixture
def api(tmp_path: Path) -> Iterator[Api]:
    """The app over a migrated SQLite file, and a worker on the same database to run what is posted."""
    url = f"sqlite:///{tmp_path / 'notes.db'}"
    migrate(url)
    app = create_app(Settings(database_url=url), workers=0)
    with TestClient(app, base_url=LOOPBACK) as client:
        yield client, Worker(app.state.sessions, app.state.settings, "notes-test")


def _post_and_run(api: Api, body: dict[str, Any]) -> dict[str, Any]:
    client, worker = api
    created = client.post("/api/v1/runs", json={**body, "options": {"time_limit_s": 2}})
    assert created.status_code == 202, created.text
    assert created.json()["notes"] == []  # queued: no result, no notes yet
    assert worker.run_once() is True
    document = client.get(f"/api/v1/runs/{created.json()['id']}").json()
    assert document["status"] == "succeeded", document
    return document


def _reply_lines(api: Api, document: dict[str, Any]) -> list[str]:
    client, worker = api
    messages = repo.list_messages(worker.factory, document["conversation_id"])
    (reply,) = [m.text for m in messages if m.role == "assistant" and m.run_id == document["id"]]
    return reply.splitlines()


def test_a_model_run_s_disagreement_and_claims_are_in_its_document(model_at: Callable[..., None], api: Api) -> None:
    with ScriptedServer(formulating_without_c()) as model:
        model_at(model.url)
        document = _post_and_run(api, {"message": REQUEST})
    assert document["interpreter"] == "llm" and len(model.requests) == 3  # match, formulate, self-check
    notes = document["notes"]
    assert f"Not verified mathematically (the model was asked to respect it): {REQUIREMENT}" in notes
    assert (
        "The model and the built-in reading disagree on the number of locations: the model read 3, "
        "the built-in interpreter 4."
    ) in notes
    claim = (
        f'The model\'s own claim, NOT verified mathematically: the routes meet the requirement "{REQUIREMENT}" '
        f"({REASON})."
    )
    assert notes[-1] == claim  # the claim is about the final routes, so it comes last, as in the reply
    assert set(notes) <= set(_reply_lines(api, document))  # the same words the conversation shows
    listed = api[0].get("/api/v1/runs").json()["items"]
    assert [item["notes"] for item in listed] == [notes]


def test_builtin_runs_carry_their_own_notes_and_a_problem_run_none(model_at: Callable[..., None], api: Api) -> None:
    """No model configured (model_at clears it): a message run's notes are the built-in reading's, exactly."""
    message = "Round trip: Depot (0, 0), A (3, 4), B (6, 0), C (1, 1)."
    expected = interpret([message], None).notes
    assert expected  # this request makes the interpreter assume the depot, and say so
    document = _post_and_run(api, {"message": message})
    assert document["interpreter"] == "builtin" and document["notes"] == expected
    problem = {
        "locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 3, "y": 4}, {"label": "B", "x": 6, "y": 0}],
        "routes": {"count": 1, "start": "D"},
    }
    assert _post_and_run(api, {"problem": problem})["notes"] == []
