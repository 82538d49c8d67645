"""The guards in front of the API: body cap (also chunked), rate limit, API key, idempotent POSTs."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from app.config import Settings
from app.main import create_app
from app.store.db import migrate
from tests.loopback import LOOPBACK

PROBLEM = {
    "locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 1, "y": 1}],
    "routes": {"count": 1, "start": "D"},
}


def _client(tmp_path: Path, **overrides: object) -> TestClient:
    url = f"sqlite:///{tmp_path / 'guards.db'}"
    migrate(url)
    return TestClient(create_app(Settings(database_url=url, **overrides), workers=0), base_url=LOOPBACK)


@pytest.fixture
def client(tmp_path: Path) -> Iterator[TestClient]:
    with _client(tmp_path) as test_client:
        yield test_client


def test_body_over_the_cap_is_413_by_length_and_when_chunked(tmp_path: Path) -> None:
    with _client(tmp_path, max_body_bytes=4096) as client:
        big = b'{"message": "' + b"a" * 10_000 + b'"}'
        declared = client.post("/api/v1/runs", content=big, headers={"content-type": "application/json"})
        assert declared.status_code == 413
        assert declared.headers["content-type"] == "application/problem+json"
        assert "4096" in declared.json()["detail"]

        def chunks() -> Iterator[bytes]:
            yield b'{"message": "'
            for _ in range(10):
                yield b"b" * 1000
            yield b'"}'

        chunked = client.post("/api/v1/runs", content=chunks(), headers={"content-type": "application/json"})
        assert chunked.status_code == 413


def test_rate_limit_answers_429_with_retry_after(tmp_path: Path) -> None:
    with _client(tmp_path, rate_burst=5, rate_per_s=0.5) as client:
        statuses = [client.get("/api/v1/runs").status_code for _ in range(8)]
        assert statuses[:5] == [200] * 5
        assert statuses[5:] == [429] * 3
        refused = client.get("/api/v1/runs")
        assert int(refused.headers["retry-after"]) >= 1
        assert refused.json()["status"] == 429
        assert client.get("/healthz").status_code == 200  # probes are never limited


def test_api_key_is_required_when_configured(tmp_path: Path) -> None:
    with _client(tmp_path, api_key="s3cret-key") as client:
        missing = client.get("/api/v1/runs")
        assert missing.status_code == 401 and missing.headers["www-authenticate"] == "Bearer"
        wrong = client.get("/api/v1/runs", headers={"Authorization": "Bearer nope"})
        assert wrong.status_code == 401
        assert "s3cret-key" not in wrong.text
        right = client.get("/api/v1/runs", headers={"Authorization": "Bearer s3cret-key"})
        assert right.status_code == 200
        assert client.get("/healthz").status_code == 200


def test_same_idempotency_key_and_body_returns_the_same_run(client: TestClient) -> None:
    headers = {"Idempotency-Key": "order-1234"}
    first = client.post("/api/v1/runs", json={"problem": PROBLEM}, headers=headers)
    second = client.post("/api/v1/runs", json={"problem": PROBLEM}, headers=headers)
    assert first.status_code == second.status_code == 202
    assert first.json()["id"] == second.json()["id"]
    assert len(client.get("/api/v1/runs").json()["items"]) == 1
    other = client.post("/api/v1/runs", json={"problem": PROBLEM, "options": {"time_limit_s": 3}}, headers=headers)
    assert other.status_code == 422 and "Idempotency-Key" in other.json()["detail"]
    fresh = client.post("/api/v1/runs", json={"problem": PROBLEM}, headers={"Idempotency-Key": "order-9"})
    assert fresh.json()["id"] != first.json()["id"]
