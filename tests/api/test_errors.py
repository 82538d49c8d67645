"""Garbage and malformed input: always a 4xx problem+json naming the field or line, never a 500."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from app.config import Settings
from app.main import create_app
from app.store.db import migrate
from tests.loopback import LOOPBACK

GOOD_PROBLEM = {
    "locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 1, "y": 1}],
    "routes": {"count": 1, "start": "D"},
}


@pytest.fixture
def client(tmp_path: Path) -> Iterator[TestClient]:
    url = f"sqlite:///{tmp_path / 'api.db'}"
    migrate(url)
    with TestClient(create_app(Settings(database_url=url), workers=0), base_url=LOOPBACK) as test_client:
        yield test_client


def _assert_problem(response, status: int, mentions: str) -> dict:  # type: ignore[no-untyped-def]
    assert response.status_code == status, response.text
    assert response.headers["content-type"].startswith("application/problem+json")
    body = response.json()
    assert body["status"] == status and body["title"] and body["detail"]
    assert mentions in body["detail"], body
    return body


@pytest.mark.parametrize(
    ("body", "mentions"),
    [
        ({}, "exactly one of"),
        ({"problem": GOOD_PROBLEM, "message": "hi"}, "exactly one of"),
        ({"problem": {**GOOD_PROBLEM, "locations": []}}, "problem.locations"),
        ({"problem": {**GOOD_PROBLEM, "locations": [{"label": "D", "x": "abc", "y": 0}]}}, "problem.locations[0].x"),
        ({"problem": {**GOOD_PROBLEM, "routes": {"count": 1, "start": "Nowhere"}}}, "'Nowhere' is not a location"),
        ({"problem": {**GOOD_PROBLEM, "constraints": [{"kind": "teleport"}]}}, "problem.constraints[0]"),
        ({"problem": {**GOOD_PROBLEM, "constraints": [{"kind": "capacity", "capacity": -3}]}}, "capacity"),
        ({"problem": GOOD_PROBLEM, "options": {"time_limit_s": 0}}, "options.time_limit_s"),
        ({"problem": GOOD_PROBLEM, "options": {"time_limit_s": 99999}}, "options.time_limit_s"),
        ({"instance": {"format": "gpx", "text": "x"}}, "instance.format"),
        ({"instance": {"format": "tsplib", "text": ""}}, "instance.text"),
        ({"problem": GOOD_PROBLEM, "unexpected": 1}, "unexpected"),
    ],
)
def test_invalid_bodies_name_the_field(client: TestClient, body: dict, mentions: str) -> None:
    body_out = _assert_problem(client.post("/api/v1/runs", json=body), 422, mentions)
    assert body_out["errors"] and all("field" in e and "message" in e for e in body_out["errors"])


def test_unreadable_instance_names_the_line(client: TestClient) -> None:
    text = (
        "NAME : bad\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\n"
        "NODE_COORD_SECTION\n1 0 0\n2 abc 1\n3 4 4\nEOF\n"
    )
    body = _assert_problem(
        client.post("/api/v1/runs", json={"instance": {"format": "tsplib", "text": text}}), 422, "line 7"
    )
    assert body["line"] == 7


@pytest.mark.parametrize(
    "raw",
    [b"not json at all", b'{"problem": ', b"[1, 2, 3]", b"\xff\xfe\x00garbage", b"null"],
)
def test_garbage_bodies_are_4xx(client: TestClient, raw: bytes) -> None:
    response = client.post("/api/v1/runs", content=raw, headers={"content-type": "application/json"})
    assert 400 <= response.status_code < 500
    assert response.headers["content-type"].startswith("application/problem+json")


def test_unknown_run_and_bad_cursor(client: TestClient) -> None:
    _assert_problem(client.get("/api/v1/runs/doesnotexist"), 404, "doesnotexist")
    _assert_problem(client.get("/api/v1/runs/doesnotexist/candidates"), 404, "doesnotexist")
    _assert_problem(client.delete("/api/v1/runs/doesnotexist"), 404, "doesnotexist")
    _assert_problem(client.get("/api/v1/runs", params={"cursor": "%%%not-a-cursor"}), 422, "cursor")
    _assert_problem(client.get("/api/v1/templates", params={"cursor": "zzz"}), 422, "cursor")
    _assert_problem(client.get("/api/v1/runs", params={"limit": 0}), 422, "limit")
    _assert_problem(client.get("/no/such/page"), 404, "Not Found")


def test_queued_run_is_listed_and_readable(client: TestClient) -> None:
    """With no worker, a run stays queued and its document has every documented key."""
    created = client.post("/api/v1/runs", json={"problem": GOOD_PROBLEM})
    assert created.status_code == 202
    document = client.get(f"/api/v1/runs/{created.json()['id']}").json()
    assert document["status"] == "queued"
    expected = {
        "id",
        "status",
        "problem",
        "template",
        "pathway",
        "progress",
        "best",
        "cost_history",
        "notes",
        "question",
        "error",
    }
    assert expected <= set(document)
    assert document["notes"] == []
    assert set(document["progress"]) >= {"candidates", "best_cost", "elapsed_s"}
    page = client.get("/api/v1/runs").json()
    assert [item["id"] for item in page["items"]] == [document["id"]] and page["next"] is None


def test_health_and_readiness(client: TestClient) -> None:
    assert client.get("/healthz").json() == {"status": "ok"}
    assert client.get("/livez").status_code == 200
    ready = client.get("/readyz")
    assert ready.status_code == 200 and ready.json()["database"] == "ok"
    assert "workers" in ready.json()
    assert ready.json()["workers"]["sweeper"] is True  # expired leases are swept here even with no workers


def test_readyz_is_503_before_migrations(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'fresh.db'}"
    with TestClient(create_app(Settings(database_url=url), workers=0), base_url=LOOPBACK) as fresh:
        response = fresh.get("/readyz")
        assert response.status_code == 503 and response.json()["status"] == "not ready"


def test_templates_are_listed_in_pages(client: TestClient) -> None:
    first = client.get("/api/v1/templates", params={"limit": 3}).json()
    assert len(first["items"]) == 3 and first["next"]
    seen = [t["id"] for t in first["items"]]
    cursor = first["next"]
    while cursor:
        page = client.get("/api/v1/templates", params={"limit": 3, "cursor": cursor}).json()
        seen += [t["id"] for t in page["items"]]
        cursor = page["next"]
    assert len(seen) == len(set(seen)) >= 8
    assert {"tsp", "multi_day_one_depot", "multi_day_depot_per_day", "open_path", "balanced_days"} <= set(seen)


def test_openapi_documents_the_api(client: TestClient) -> None:
    paths = client.get("/openapi.json").json()["paths"]
    for path in (
        "/api/v1/runs",
        "/api/v1/runs/{run_id}",
        "/api/v1/runs/{run_id}/candidates",
        "/api/v1/runs/{run_id}/events",
        "/api/v1/solve",
        "/api/v1/templates",
        "/healthz",
        "/readyz",
    ):
        assert path in paths
    notes = client.get("/openapi.json").json()["components"]["schemas"]["RunDocument"]["properties"]["notes"]
    assert notes["type"] == "array" and notes["items"] == {"type": "string"}
    assert "NOT verified mathematically" in notes["description"]
