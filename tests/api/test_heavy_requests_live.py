"""Requests that once made one call do unbounded work, or a 500, against a real server on loopback."""

from __future__ import annotations

import base64
import json
import time
from typing import Any

import httpx
import pytest

from tests.api.conftest import LiveServer, serving, wait_for


@pytest.mark.parametrize("unit", ["1 ", "1\t"], ids=["spaces", "tabs"])
def test_a_message_of_fifty_thousand_characters_is_read_within_seconds(live_server: LiveServer, unit: str) -> None:
    """The inline reader re-read the whole stretch before every skipped number: 4 s at 12,000 characters,
    projected 70-80 s at the 50,000 cap. Now the POST answers at once and the run ends or asks in 10 s."""
    message = (unit * 25_000)[:50_000]
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        posted = time.monotonic()
        response = client.post("/api/v1/runs", json={"message": message, "options": {"time_limit_s": 2}})
        assert response.status_code == 202, response.text
        assert time.monotonic() - posted < 2.0
        final = wait_for(client, response.json()["id"], timeout=10)
        assert time.monotonic() - posted < 10.0
        assert final["status"] in ("needs_input", "failed", "succeeded")
        assert final["question"] or final["error"] or final["best"]
        assert client.get("/healthz").status_code == 200


def _cursor(*parts: object) -> str:
    return base64.urlsafe_b64encode(json.dumps(list(parts)).encode()).decode().rstrip("=")


def test_oversized_sequence_numbers_are_refused_not_a_500(live_server: LiveServer) -> None:
    """A cursor, `after` or Last-Event-ID past int64 reached SQLite as an OverflowError: a 500."""
    problem = {
        "locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 3, "y": 4}, {"label": "B", "x": 6, "y": 0}],
        "routes": {"start": "D"},
    }
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        run_id = client.post("/api/v1/solve", json={"problem": problem, "options": {"time_limit_s": 1}}).json()["id"]
        huge = 10**30
        answers = [
            client.get(f"/api/v1/runs/{run_id}/candidates", params={"cursor": _cursor(huge)}),
            client.get(f"/api/v1/runs/{run_id}/candidates", params={"cursor": _cursor(-(2**70))}),
            client.get(f"/api/v1/runs/{run_id}/events", params={"after": huge}),
            client.get(f"/api/v1/runs/{run_id}/events", headers={"Last-Event-ID": str(huge)}),
        ]
        for answer in answers:
            assert 400 <= answer.status_code < 500, (answer.request.url, answer.status_code, answer.text)
            assert answer.headers["content-type"].startswith("application/problem+json")
        assert "Last-Event-ID" in answers[-1].json()["detail"]
        assert client.get(f"/api/v1/runs/{run_id}/candidates", params={"cursor": _cursor(0)}).status_code == 200


def test_event_streams_per_client_are_capped_and_given_back(tmp_path: Any) -> None:
    """Each open stream polls the database four times a second: one client may hold only so many."""
    problem = {
        "locations": [{"label": f"P{i}", "x": (i * 37) % 101, "y": (i * 53) % 97} for i in range(300)],
        "routes": {"start": "P0"},
    }
    with serving(tmp_path / "sse.db", {"ROUTEWRIGHT_EVENT_STREAMS_PER_CLIENT": "2"}) as server:
        with httpx.Client(base_url=server.url, timeout=30) as client:
            run_id = client.post("/api/v1/runs", json={"problem": problem, "options": {"time_limit_s": 60}}).json()[
                "id"
            ]
            path = f"/api/v1/runs/{run_id}/events"
            with client.stream("GET", path) as first, client.stream("GET", path) as second:
                assert first.status_code == second.status_code == 200
                refused = client.get(path)
                assert refused.status_code == 429 and "2 event streams" in refused.json()["detail"]
            deadline = time.monotonic() + 5  # both given back once the server sees them closed (it looks 4x a second)
            while True:
                with client.stream("GET", path) as again:
                    if again.status_code == 200 or time.monotonic() > deadline:
                        assert again.status_code == 200
                        break
                time.sleep(0.1)
            client.delete(f"/api/v1/runs/{run_id}")


def _geo_tsplib(n: int, seed: int) -> str:
    import random

    rng = random.Random(seed)
    rows = "\n".join(f"{i} {rng.uniform(30, 60):.2f} {rng.uniform(-10, 30):.2f}" for i in range(1, n + 1))
    return f"NAME : geo{n}\nTYPE : TSP\nDIMENSION : {n}\nEDGE_WEIGHT_TYPE : GEO\nNODE_COORD_SECTION\n{rows}\nEOF\n"


def test_a_thousand_node_geo_run_is_stored_and_served_compactly(live_server: LiveServer) -> None:
    """A 17 KB GEO file was stored as an 8.6 MB matrix and its run page weighed 15 MB."""
    text = _geo_tsplib(1000, 6)
    with httpx.Client(base_url=live_server.url, timeout=60) as client:
        created = client.post(
            "/api/v1/runs", json={"instance": {"format": "tsplib", "text": text}, "options": {"time_limit_s": 2}}
        )
        assert created.status_code == 202, created.text
        final = wait_for(client, created.json()["id"], timeout=60)
        assert final["status"] == "succeeded" and final["problem"]["metric"] == "tsplib_geo"
        asked = time.monotonic()
        document = client.get(f"/api/v1/runs/{final['id']}")
        took = time.monotonic() - asked
        assert document.status_code == 200 and len(document.content) < 1_000_000 and took < 1.0
        page = client.get(f"/runs/{final['id']}", headers={"accept": "text/html"})
        assert page.status_code == 200 and len(page.content) < 1_500_000, len(page.content)
