"""Hostile numbers and engines that would not stop, against a real server on loopback.

Numbers past what the engines compute exactly are refused with the field named (a 40-location matrix of
1e301 aborted the C tour engine and the API process with it; 1e19 wrapped PyVRP's int64 and it never
returned). Every run's pipeline runs in a child process: a search that crashes, freezes or is cancelled
ends its run with a reason and the best verified answer it had, and the server keeps answering.
"""

from __future__ import annotations

import os
import random
import signal
import time
from pathlib import Path

import httpx
import pytest

from tests.api.conftest import LiveServer, wait_for


def _healthy(client: httpx.Client) -> bool:
    return client.get("/healthz", timeout=5).status_code == 200


def _parent_of(pid: int) -> int | None:
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return int(fields[1])


def _run_children(server_pid: int) -> list[int]:
    """The server's descendants that lead their own process group: the children running runs' pipelines."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        pid, ancestor = int(entry.name), _parent_of(int(entry.name))
        while ancestor not in (None, 0, 1, server_pid):
            ancestor = _parent_of(ancestor)
        if ancestor == server_pid:
            try:
                if os.getpgid(pid) == pid:
                    found.append(pid)
            except ProcessLookupError:
                continue
    return found


def _tour(n: int, seed: int) -> dict:
    rng = random.Random(seed)
    locations = [{"label": f"P{i}", "x": rng.random() * 1000, "y": rng.random() * 1000} for i in range(n)]
    return {"locations": locations, "routes": {"start": "P0"}}


def _cvrp(n: int, seed: int) -> dict:
    rng = random.Random(seed)
    locations = [
        {
            "label": f"C{i}",
            "x": rng.random() * 1000,
            "y": rng.random() * 1000,
            "demand": 0 if i == 0 else rng.randint(1, 9),
        }
        for i in range(n)
    ]
    return {
        "locations": locations,
        "routes": {"count": None, "start": "C0"},
        "constraints": [{"kind": "capacity", "capacity": 40}],
    }


def _searching(client: httpx.Client, problem: dict, limit: float) -> str:
    """A run created and searching: it has stored at least one candidate."""
    response = client.post("/api/v1/runs", json={"problem": problem, "options": {"time_limit_s": limit}})
    assert response.status_code == 202, response.text
    run_id = response.json()["id"]
    deadline = time.monotonic() + 30
    while client.get(f"/api/v1/runs/{run_id}").json()["progress"]["candidates"] == 0:
        assert time.monotonic() < deadline, "no candidate within 30 s"
        time.sleep(0.05)
    return run_id


@pytest.mark.parametrize(
    ("problem", "field"),
    [
        (
            {
                "locations": [{"label": f"L{i}"} for i in range(40)],
                "metric": "matrix",
                "matrix": [[0.0 if i == j else 1e301 for j in range(40)] for i in range(40)],
                "routes": {"start": "L0"},
            },
            "matrix[0][1]",
        ),
        (
            {
                "locations": [{"label": f"L{i}", "demand": 0 if i == 0 else 1} for i in range(30)],
                "metric": "matrix",
                "matrix": [[0.0 if i == j else 1e19 for j in range(30)] for i in range(30)],
                "routes": {"count": None, "start": "L0"},
                "constraints": [{"kind": "capacity", "capacity": 5}],
            },
            "matrix[0][1]",
        ),
        ({**_cvrp(10, 1), "constraints": [{"kind": "capacity", "capacity": 1e19}]}, "capacity"),
        ({**_tour(5, 1), "constraints": [{"kind": "max_stops_per_route", "limit": 10**30}]}, "limit"),
        (
            {**_tour(5, 1), "constraints": [{"kind": "time_windows", "speed": 1e-300}]},
            "speed",
        ),
    ],
    ids=["matrix-1e301", "matrix-1e19-capacity", "capacity-1e19", "stops-10e30", "speed-1e-300"],
)
def test_numbers_beyond_exact_arithmetic_are_refused_naming_the_field(
    live_server: LiveServer, problem: dict, field: str
) -> None:
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        response = client.post("/api/v1/runs", json={"problem": problem, "options": {"time_limit_s": 1}})
        assert response.status_code == 422, response.text
        assert field in response.json()["detail"]
        assert _healthy(client)


def test_a_crashing_search_fails_its_run_and_keeps_its_best_while_the_server_answers(
    live_server: LiveServer,
) -> None:
    """SIGABRT, as the C engine's heap corruption raised, in the run's child: the run fails with the signal
    named and the best verified tour it had; the next run is solved."""
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        run_id = _searching(client, _tour(600, 2), limit=60)
        children = _run_children(live_server.process.pid)
        assert len(children) == 1, children
        os.kill(children[0], signal.SIGABRT)
        final = wait_for(client, run_id, timeout=10)
        assert final["status"] == "failed"
        assert "SIGABRT" in final["error"]
        assert final["best"] is not None and final["best"]["feasible"] is True
        assert len(final["best"]["routes"][0]["stops"]) == 601
        assert _healthy(client)
        after = client.post("/api/v1/solve", json={"problem": _tour(8, 3), "options": {"time_limit_s": 1}})
        assert after.status_code == 200 and after.json()["status"] == "succeeded"


def test_a_search_that_never_returns_is_stopped_after_its_limit(live_server: LiveServer) -> None:
    """A frozen child (SIGSTOP: it neither returns nor heeds the stop flag, as PyVRP on wrapped numbers did)
    is killed: the run ends failed within its limit plus 5 s, with its best kept."""
    limit = 2.0
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        run_id = _searching(client, _cvrp(150, 4), limit=limit)
        searching = time.monotonic()  # the search began a little before its first candidate was seen
        (child,) = _run_children(live_server.process.pid)
        os.kill(child, signal.SIGSTOP)
        final = wait_for(client, run_id, timeout=limit + 15)
        assert time.monotonic() - searching < limit + 5
        assert final["status"] == "failed"
        assert "time limit" in final["error"]
        assert final["best"] is not None and final["best"]["feasible"] is True
        assert _run_children(live_server.process.pid) == []
        assert _healthy(client)


@pytest.mark.parametrize("engine", ["tsp", "pyvrp"])
def test_delete_cancels_a_running_search_within_two_seconds(live_server: LiveServer, engine: str) -> None:
    problem = _tour(2000, 5) if engine == "tsp" else _cvrp(400, 5)
    with httpx.Client(base_url=live_server.url, timeout=30) as client:
        run_id = _searching(client, problem, limit=120)
        asked = time.monotonic()
        assert client.delete(f"/api/v1/runs/{run_id}").status_code == 200
        final = wait_for(client, run_id, timeout=10)
        took = time.monotonic() - asked
        assert final["status"] == "cancelled"
        assert took < 2.0, f"cancelled after {took:.2f} s"
        assert final["best"] is not None and final["best"]["feasible"] is True
        assert final["best"]["generator"]
        assert _healthy(client)
