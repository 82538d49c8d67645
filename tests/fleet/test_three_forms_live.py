"""Issue 15's done-when: the same fleet problem asked in words, as a ProblemSpec and in VROOM's format gives
the same answer cost, through a real server on loopback (python -m app serve over a SQLite file).

The places are a 6 x 8 rectangle's corners around its centre, so every leg is a whole number (5, 6, 8 or 10)
and VROOM's integer matrix holds the same distances the words' coordinates give; times are minutes in all
three (the vans drive 1 unit per minute, VROOM's "seconds" are the same numbers).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests.api.conftest import LiveServer, serving, wait_for

WORDS = (
    "Depot (3, 4). Mill (0, 8) needs 4, Farm (6, 8) needs 4, Church (0, 0) needs 3, School (6, 0) needs 5. "
    "Each stop takes 10 minutes. Van A (cap 12) works 8:00-16:00 with a 30-minute lunch between 12 and 14, "
    "Van B (cap 6) works 8:00-9:00. The School is open 8:00-8:20 and 15:00-16:00. The vans drive 1 unit per "
    "minute."
)
POINTS = {"Depot": (3, 4), "Mill": (0, 8), "Farm": (6, 8), "Church": (0, 0), "School": (6, 0)}
NEEDS = {"Mill": 4, "Farm": 4, "Church": 3, "School": 5}
SCHOOL = [(480, 500), (900, 960)]


def _spec() -> dict[str, Any]:
    """The same problem written as a ProblemSpec by hand."""
    locations: list[dict[str, Any]] = [{"label": "Depot", "x": 3, "y": 4}]
    for label, need in NEEDS.items():
        x, y = POINTS[label]
        loc: dict[str, Any] = {"label": label, "x": x, "y": y, "delivery": [need], "service_time": 10}
        if label == "School":
            loc["windows"] = SCHOOL
        locations.append(loc)
    lunch = {"name": "lunch", "duration": 30, "windows": [[720, 810]]}
    return {
        "locations": locations,
        "routes": {
            "vehicles": [
                {
                    "name": "Van A",
                    "start": "Depot",
                    "end": "Depot",
                    "capacity": [12],
                    "shift": [480, 960],
                    "breaks": [lunch],
                },
                {"name": "Van B", "start": "Depot", "end": "Depot", "capacity": [6], "shift": [480, 540]},
            ]
        },
    }


def _vroom() -> dict[str, Any]:
    """The same problem in VROOM's input format: location i is POINTS' i-th place."""
    names = list(POINTS)
    matrix = [[round(math.dist(POINTS[a], POINTS[b])) for b in names] for a in names]
    assert all(
        math.dist(POINTS[a], POINTS[b]) == matrix[i][j] for i, a in enumerate(names) for j, b in enumerate(names)
    )
    jobs = []
    for k, (label, need) in enumerate(NEEDS.items(), start=1):
        job: dict[str, Any] = {"id": k, "location_index": names.index(label), "delivery": [need], "service": 10}
        if label == "School":
            job["time_windows"] = [list(w) for w in SCHOOL]
        jobs.append(job)
    return {
        "vehicles": [
            {
                "id": 1,
                "start_index": 0,
                "end_index": 0,
                "capacity": [12],
                "time_window": [480, 960],
                "breaks": [{"id": 1, "time_windows": [[720, 810]], "service": 30}],
            },
            {"id": 2, "start_index": 0, "end_index": 0, "capacity": [6], "time_window": [480, 540]},
        ],
        "jobs": jobs,
        "matrices": {"car": {"durations": matrix}},
    }


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    with serving(Path(tmp_path_factory.mktemp("three_forms")) / "routewright.db") as live:
        yield live


def _run(client: httpx.Client, body: dict[str, Any]) -> dict[str, Any]:
    created = client.post("/api/v1/runs", json={**body, "options": {"time_limit_s": 2}})
    assert created.status_code in (200, 201, 202), created.text
    run = wait_for(client, created.json()["id"], timeout=60)
    assert run["status"] == "succeeded", run
    return run


def test_words_spec_and_vroom_format_give_the_same_cost(server: LiveServer) -> None:
    with httpx.Client(base_url=server.url, timeout=60) as client:
        words = _run(client, {"message": WORDS})
        spec = _run(client, {"problem": _spec()})
        vroom = client.post("/api/v1/vroom", params={"time_limit_s": 2}, json=_vroom())
        assert vroom.status_code == 200, vroom.text
        stored = client.get(vroom.headers["location"]).json()
    restated = next(n for n in words["notes"] if n.startswith("I read 2 vehicles"))
    assert "Van A (carries 12, works 8:00-16:00, a 30-minute lunch starting between 12:00 and 13:30" in restated
    assert "Van B (carries 6, works 8:00-9:00)" in restated
    read = words["problem"]
    assert [v["name"] for v in read["routes"]["vehicles"]] == ["Van A", "Van B"]
    assert read["routes"]["vehicles"][0]["breaks"][0]["windows"] == [[720, 810]]
    assert next(loc for loc in read["locations"] if loc["label"] == "School")["windows"] == [list(w) for w in SCHOOL]
    for run in (words, spec, stored):
        assert run["best"]["feasible"], run["best"]["violations"]
        served = [stop for route in run["best"]["routes"] for stop in route["stops"][1:-1]]
        assert len(set(served)) == len(served) == 4  # every stop served: none left out makes a cost look cheap
    costs = {words["best"]["total_cost"], spec["best"]["total_cost"], stored["best"]["total_cost"]}
    assert len(costs) == 1, costs
    assert vroom.json()["summary"]["cost"] == round(words["best"]["total_cost"])
    assert vroom.json()["unassigned"] == []
