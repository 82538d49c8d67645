"""End to end through a real server on loopback: a TSPLIB text in, the proven optimal tour out."""

from __future__ import annotations

import itertools
import json
import math
import random

import httpx

from tests.api.conftest import LiveServer, wait_for


def _tsplib(points: list[tuple[int, int]]) -> str:
    rows = "\n".join(f"{i} {x} {y}" for i, (x, y) in enumerate(points, start=1))
    return (
        f"NAME : rand{len(points)}\nTYPE : TSP\nDIMENSION : {len(points)}\nEDGE_WEIGHT_TYPE : EUC_2D\n"
        f"NODE_COORD_SECTION\n{rows}\nEOF\n"
    )


def _nint(a: tuple[int, int], b: tuple[int, int]) -> int:
    return int(math.floor(math.hypot(a[0] - b[0], a[1] - b[1]) + 0.5))


def _held_karp(points: list[tuple[int, int]]) -> int:
    """Optimal closed tour length from node 0, by the textbook subset DP (independent of the app)."""
    n = len(points)
    d = [[_nint(p, q) for q in points] for p in points]
    best = {(1 << k, k): d[0][k] for k in range(1, n)}
    for size in range(2, n):
        for subset in itertools.combinations(range(1, n), size):
            mask = sum(1 << k for k in subset)
            for k in subset:
                prev = mask & ~(1 << k)
                best[(mask, k)] = min(best[(prev, j)] + d[j][k] for j in subset if j != k)
    full = (1 << n) - 2
    return min(best[(full, k)] + d[k][0] for k in range(1, n))


def _tour_length(points: list[tuple[int, int]], stops: list[str]) -> int:
    order = [int(s) - 1 for s in stops]
    return sum(_nint(points[a], points[b]) for a, b in itertools.pairwise(order))


def test_tsplib_text_is_solved_to_the_proven_optimum_and_survives_a_restart(live_server: LiveServer) -> None:
    """12 stops: the answer is the optimum of an independent Held-Karp, every candidate is listed with its
    verdict, and the run is still there after the server restarts."""
    rng = random.Random(7)
    points = [(rng.randint(0, 1000), rng.randint(0, 1000)) for _ in range(12)]
    optimum = _held_karp(points)
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        response = client.post(
            "/api/v1/runs",
            json={"instance": {"format": "tsplib", "text": _tsplib(points)}, "options": {"time_limit_s": 5}},
        )
        assert response.status_code == 202, response.text
        created = response.json()
        assert created["status"] in ("queued", "running")
        assert response.headers["location"] == f"/api/v1/runs/{created['id']}"
        document = wait_for(client, created["id"])
        assert document["status"] == "succeeded", document
        best = document["best"]
        assert best["feasible"] is True and best["violations"] == []
        assert best["optimal"] is True
        (route,) = best["routes"]
        assert route["stops"][0] == route["stops"][-1] == "1"
        assert sorted(route["stops"][1:-1], key=int) == [str(i) for i in range(2, 13)]
        assert _tour_length(points, route["stops"]) == optimum == best["total_cost"]
        assert document["progress"]["candidates"] >= 1
        assert document["cost_history"] and document["cost_history"][-1]["best_cost"] == optimum

        candidates = _all_candidates(client, created["id"])
        assert len(candidates) == document["progress"]["candidates"]
        assert all({"feasible", "violations", "cost", "generator", "iteration"} <= set(c) for c in candidates)
        assert min(c["cost"] for c in candidates if c["feasible"]) == optimum

    live_server.restart()
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        again = client.get(f"/api/v1/runs/{created['id']}").json()
        assert again["status"] == "succeeded"
        assert again["best"]["total_cost"] == optimum
        listed = client.get("/api/v1/runs").json()
        assert created["id"] in [item["id"] for item in listed["items"]]


def _all_candidates(client: httpx.Client, run_id: str) -> list[dict]:
    items: list[dict] = []
    cursor = None
    while True:
        params = {"limit": 2} | ({"cursor": cursor} if cursor else {})
        page = client.get(f"/api/v1/runs/{run_id}/candidates", params=params).json()
        items += page["items"]
        cursor = page["next"]
        if cursor is None:
            return items


def test_events_stream_reports_progress_and_resumes_after_an_id(live_server: LiveServer) -> None:
    """The SSE stream ends with 'done'; reconnecting with Last-Event-ID replays only later events."""
    problem = {
        "locations": [{"label": f"P{i}", "x": i * 7 % 11, "y": i * 5 % 13} for i in range(9)],
        "routes": {"count": 2, "start": "P0"},
        "constraints": [{"kind": "max_stops_per_route", "limit": 5}],
    }
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        run_id = client.post("/api/v1/runs", json={"problem": problem, "options": {"time_limit_s": 2}}).json()["id"]
        events = _read_events(client, f"/api/v1/runs/{run_id}/events", {})
        kinds = [e["event"] for e in events]
        assert kinds[-1] == "done"
        assert "status" in kinds
        ids = [int(e["id"]) for e in events if "id" in e]
        assert ids == sorted(ids) and len(set(ids)) == len(ids)
        resumed = _read_events(client, f"/api/v1/runs/{run_id}/events", {"Last-Event-ID": str(ids[0])})
        assert [int(e["id"]) for e in resumed if "id" in e] == ids[1:]
        final = wait_for(client, run_id)
        assert final["status"] == "succeeded"
        assert all(len(r["stops"]) - 2 <= 5 for r in final["best"]["routes"])


def _read_events(client: httpx.Client, path: str, headers: dict[str, str]) -> list[dict[str, str]]:
    events: list[dict[str, str]] = []
    current: dict[str, str] = {}
    with client.stream("GET", path, headers=headers, timeout=60) as response:
        assert response.status_code == 200
        assert response.headers["content-type"].startswith("text/event-stream")
        for line in response.iter_lines():
            if not line:
                if "event" in current:
                    events.append(current)
                    if current["event"] == "done":
                        break
                current = {}
                continue
            if line.startswith(":"):
                continue
            key, _, value = line.partition(": ")
            current[key] = value
    for event in events:
        json.loads(event["data"])
    return events


def test_solve_answers_synchronously_and_delete_keeps_the_best(live_server: LiveServer) -> None:
    """/solve returns the finished document; DELETE on a long run cancels it and keeps what it found."""
    rng = random.Random(3)
    big = {
        "locations": [{"label": str(i), "x": rng.random() * 100, "y": rng.random() * 100} for i in range(300)],
        "routes": {"count": 1, "start": "0"},
    }
    small = {"locations": big["locations"][:6], "routes": {"count": 1, "start": "0"}}
    with httpx.Client(base_url=live_server.url, timeout=60) as client:
        solved = client.post("/api/v1/solve", json={"problem": small, "options": {"time_limit_s": 2}})
        assert solved.status_code == 200
        assert solved.json()["status"] == "succeeded" and solved.json()["best"]["optimal"] is True

        run_id = client.post("/api/v1/runs", json={"problem": big, "options": {"time_limit_s": 60}}).json()["id"]
        deadline_doc = None
        for _ in range(200):
            deadline_doc = client.get(f"/api/v1/runs/{run_id}").json()
            if deadline_doc["progress"]["candidates"] > 0:
                break
            import time

            time.sleep(0.1)
        assert client.delete(f"/api/v1/runs/{run_id}").status_code == 200
        final = wait_for(client, run_id, timeout=30)
        assert final["status"] == "cancelled"
        assert final["best"] is not None and final["best"]["feasible"] is True
        assert final["progress"]["elapsed_s"] < 60
