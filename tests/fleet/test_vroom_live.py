"""POST /api/v1/vroom through a real server on loopback (python -m app serve over a SQLite file)."""

from __future__ import annotations

import copy
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests.api.conftest import LiveServer, serving
from tests.fleet.test_vroom_format import EXAMPLE_2, MIXED


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    with serving(Path(tmp_path_factory.mktemp("vroom")) / "routewright.db") as live:
        yield live


def post(server: LiveServer, data: dict[str, Any], limit: float = 1.0) -> httpx.Response:
    return httpx.post(f"{server.url}/api/v1/vroom", params={"time_limit_s": limit}, json=data, timeout=60)


def test_answers_in_vroom_s_format_and_stores_the_run(server: LiveServer) -> None:
    """200 with VROOM's output; the Location names a stored, succeeded run of the same answer."""
    response = post(server, EXAMPLE_2)
    assert response.status_code == 200, response.text
    body = response.json()
    assert body["code"] == 0 and body["summary"]["cost"] == 5461 and body["unassigned"] == []
    assert [s["type"] for s in body["routes"][0]["steps"]] == ["start", "job", "job", "end"]
    location = response.headers["location"]
    assert location.startswith("/api/v1/runs/")
    run = httpx.get(f"{server.url}{location}", timeout=10).json()
    assert run["status"] == "succeeded" and run["best"]["feasible"]
    assert run["best"]["total_cost"] == 5461
    assert run["problem"]["routes"]["vehicles"][0]["name"] == "vehicle 0"


def test_shipments_windows_and_a_skill_nobody_has(server: LiveServer) -> None:
    """The shipment is served pickup first; a job needing a skill no vehicle has is unassigned, saying so."""
    data = copy.deepcopy(MIXED)
    data["jobs"].append({"id": 77, "location_index": 2, "skills": [9]})
    response = post(server, data)
    assert response.status_code == 200, response.text
    body = response.json()
    assert [(u["id"], u["type"]) for u in body["unassigned"]] == [(77, "job")]
    assert "skill" in body["unassigned"][0]["reason"]
    steps = [(s["type"], s.get("id")) for r in body["routes"] for s in r["steps"]]
    assert steps.index(("pickup", 5)) < steps.index(("delivery", 5))
    job10 = next(s for r in body["routes"] for s in r["steps"] if s.get("id") == 10 and s["type"] == "job")
    assert 500 <= job10["arrival"] + job10["waiting_time"] <= 600


def test_breaks_come_back_as_break_steps(server: LiveServer) -> None:
    """A driver's break is a step of type break, taken once, within its window, its service counted."""
    data = copy.deepcopy(MIXED)
    data["vehicles"][0]["breaks"] = [{"id": 3, "time_windows": [[0, 400]], "service": 50}]
    response = post(server, data)
    assert response.status_code == 200, response.text
    body = response.json()
    route = next(r for r in body["routes"] if r["vehicle"] == 1)
    breaks = [s for s in route["steps"] if s["type"] == "break"]
    assert [b["id"] for b in breaks] == [3] and 0 <= breaks[0]["arrival"] + breaks[0]["waiting_time"] <= 400
    assert route["service"] == 50 + sum(s["service"] for s in route["steps"] if s["type"] != "break")


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda d: d["jobs"][0].update(location_index=3), "jobs[0].location_index"),
        (lambda d: d["jobs"][0].update(priority=101), "jobs[0].priority"),
        (lambda d: d["vehicles"][0].update(breaks=[{"id": 1, "max_load": [2]}]), "vehicles[0].breaks[0].max_load"),
        (lambda d: d.pop("vehicles"), "vehicles"),
    ],
)
def test_malformed_input_is_a_422_naming_the_field(server: LiveServer, change: Any, field: str) -> None:
    data = copy.deepcopy(MIXED)
    change(data)
    response = post(server, data)
    assert response.status_code == 422
    assert response.headers["content-type"].startswith("application/problem+json")
    assert response.json()["detail"].startswith(field)
