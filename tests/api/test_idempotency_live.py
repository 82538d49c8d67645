"""Idempotency-Key through real `python -m app serve` processes, on SQLite and PostgreSQL.

Two API processes share one database. Concurrent POSTs with one key make one run and store the user's
message once; every loser answers the same run (202) or 409 with Retry-After. A reservation held open (as by
a creator that died mid-creation) gets 409 until it is old enough to take over.
"""

from __future__ import annotations

import threading
import time
from collections import Counter
from collections.abc import Iterator

import httpx
import pytest
from sqlalchemy import text

from app.api.idempotency import digest
from app.pipeline import RunRequest
from app.store import idempotency as keys
from app.store.db import make_engine, migrate, session_factory
from tests.api.conftest import LiveServer

ROUNDS = 8
RACERS = 8  # threads per key, split across both servers
TAKEOVER_S = 3.0
PROBLEM = {
    "locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 3, "y": 4}],
    "routes": {"count": 1, "start": "D"},
}


@pytest.fixture(params=["sqlite", pytest.param("postgres", marks=pytest.mark.postgres)])
def database(request: pytest.FixtureRequest, sqlite_url: str) -> str:
    return sqlite_url if request.param == "sqlite" else request.getfixturevalue("postgres_url")


@pytest.fixture
def servers(database: str) -> Iterator[list[LiveServer]]:
    """Two API processes (no workers, so runs stay queued) on one database, migrated once up front."""
    migrate(database)
    env = {"ROUTEWRIGHT_IDEMPOTENCY_TAKEOVER_S": str(TAKEOVER_S), "ROUTEWRIGHT_RATE_BURST": "100000"}
    started = []
    try:
        for _ in range(2):
            server = LiveServer(database_url=database, workers=0, env=env)
            server.start()
            started.append(server)
        yield started
    finally:
        for server in started:
            server.stop()


def _race(urls: list[str], key: str, body: dict) -> list[httpx.Response]:
    """RACERS clients, connected and warmed up first, POST the same key and body at one instant."""
    barrier = threading.Barrier(RACERS)
    responses: list[httpx.Response] = []
    lock = threading.Lock()

    def post(url: str) -> None:
        with httpx.Client(base_url=url, timeout=60) as client:
            client.get("/healthz")
            barrier.wait()
            response = client.post("/api/v1/runs", json=body, headers={"Idempotency-Key": key})
        with lock:
            responses.append(response)

    threads = [threading.Thread(target=post, args=(urls[i % len(urls)],)) for i in range(RACERS)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=90)
    assert len(responses) == RACERS
    return responses


def _assert_409(response: httpx.Response) -> None:
    assert response.headers["content-type"] == "application/problem+json"
    assert int(response.headers["retry-after"]) >= 1
    assert response.json()["field"] == "Idempotency-Key" and response.json()["status"] == 409


def test_concurrent_posts_with_one_key_make_one_run_and_one_message(servers: list[LiveServer], database: str) -> None:
    urls = [s.url for s in servers]
    with httpx.Client(base_url=urls[0], timeout=30) as client:
        opened = client.post("/api/v1/runs", json={"message": "Tour from the Depot: Depot (0, 0), A (3, 4)"})
        conversation = opened.json()["conversation_id"]
    statuses: Counter[int] = Counter()
    engine = make_engine(database)
    try:
        for i in range(ROUNDS):
            key, message = f"race-{i}", f"now also visit B{i} (6, {i})"
            responses = _race(urls, key, {"message": message, "conversation_id": conversation})
            statuses.update(r.status_code for r in responses)
            assert {r.status_code for r in responses} <= {202, 409}, [r.text for r in responses]
            created = {r.json()["id"] for r in responses if r.status_code == 202}
            assert len(created) == 1, created
            for refused in (r for r in responses if r.status_code == 409):
                _assert_409(refused)
            with engine.connect() as db:
                runs = db.execute(text("SELECT id FROM runs WHERE idempotency_key = :k"), {"k": key}).scalars().all()
                said = db.execute(
                    text("SELECT count(*) FROM messages WHERE conversation_id = :c AND role = 'user' AND text = :t"),
                    {"c": conversation, "t": message},
                ).scalar_one()
                reserved = db.execute(
                    text("SELECT run_id FROM idempotency_keys WHERE key = :k"), {"k": key}
                ).scalar_one()
            assert runs == list(created) == [reserved]
            assert said == 1, f"the user's message was stored {said} times"
            again = httpx.post(
                f"{urls[1]}/api/v1/runs",
                json={"message": message, "conversation_id": conversation},
                headers={"Idempotency-Key": key},
                timeout=30,
            )
            assert again.status_code == 202 and again.json()["id"] in created
    finally:
        engine.dispose()
    assert statuses[202] >= ROUNDS, statuses


def test_a_reservation_held_open_gets_409_until_it_is_taken_over(servers: list[LiveServer], database: str) -> None:
    """The first POST's creation is held open by reserving the key directly, as a creator that died
    between reserving and creating would leave it."""
    body = {"problem": PROBLEM, "options": {"time_limit_s": 2}}
    engine = make_engine(database)
    try:
        held = keys.reserve(session_factory(engine), "held", digest(RunRequest.model_validate(body)), TAKEOVER_S)
        reserved_at = time.monotonic()
        assert held.state == "reserved"
        for server in servers:
            busy = httpx.post(f"{server.url}/api/v1/runs", json=body, headers={"Idempotency-Key": "held"}, timeout=30)
            assert busy.status_code == 409, busy.text
            _assert_409(busy)
        other = httpx.post(
            f"{servers[0].url}/api/v1/runs", json={"problem": PROBLEM}, headers={"Idempotency-Key": "held"}, timeout=30
        )
        assert other.status_code == 422 and "Idempotency-Key" in other.json()["detail"]
        assert httpx.get(f"{servers[0].url}/api/v1/runs", timeout=30).json()["items"] == []
        time.sleep(max(0.0, TAKEOVER_S + 0.5 - (time.monotonic() - reserved_at)))
        taken = httpx.post(f"{servers[1].url}/api/v1/runs", json=body, headers={"Idempotency-Key": "held"}, timeout=30)
        assert taken.status_code == 202, taken.text
        same = httpx.post(f"{servers[0].url}/api/v1/runs", json=body, headers={"Idempotency-Key": "held"}, timeout=30)
        assert same.status_code == 202 and same.json()["id"] == taken.json()["id"]
        with engine.connect() as db:
            assert db.execute(text("SELECT count(*) FROM runs")).scalar_one() == 1
    finally:
        engine.dispose()
