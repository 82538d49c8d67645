"""VROOM-format input with places as [lon, lat] and no matrices, measured by the road engine as VROOM asks
OSRM: read into a fleet spec of metric 'road', answered in road seconds and metres, in process and through
`python -m app serve` on loopback with the embedded tiles, a real valhalla_service, a broken engine and none."""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from app.config import get_settings
from app.pipeline import RunInput, execute
from app.problem.spec import Metric, Profile
from app.result import RunStatus
from app.solve.types import SolveCallbacks
from app.vroom.input import VroomInput, VroomInputError, read_vroom
from app.vroom.output import vroom_solution
from tests.api.conftest import LiveServer, serving
from tests.roads.conftest import FAR_FROM_ROADS, HELSINKI
from tests.roads.test_server import garbage, hang_up, loopback

STATION = HELSINKI["Railway station"]
STOPS = [point for label, point in HELSINKI.items() if label != "Railway station"][:6]


def lonlat(point: tuple[float, float]) -> list[float]:
    return [point[1], point[0]]


def coordinates_input(profile: str = "car") -> dict[str, Any]:
    """Two vans from the railway station (one back there, one open-ended), six jobs of one box each."""
    return {
        "vehicles": [
            {"id": 1, "profile": profile, "start": lonlat(STATION), "end": lonlat(STATION), "capacity": [4]},
            {"id": 2, "profile": profile, "start": lonlat(STATION), "capacity": [4], "costs": {"per_km": 100}},
        ],
        "jobs": [
            {"id": 10 + k, "location": lonlat(point), "delivery": [1], "service": 60} for k, point in enumerate(STOPS)
        ],
    }


def test_coordinates_without_matrices_read_as_a_road_fleet() -> None:
    problem = read_vroom(VroomInput.model_validate(coordinates_input("bike")))
    spec = problem.spec
    assert spec.metric is Metric.road and spec.matrix is None and spec.profile is Profile.bicycle
    assert problem.by_road and problem.metres == 1000.0 and problem.has_distances
    depots = [loc for loc in spec.locations if loc.label.startswith("depot")]
    assert len(depots) == 1 and (depots[0].lat, depots[0].lon) == STATION  # one depot for one coordinate
    assert spec.location("job 12").lat == STOPS[2][0] and spec.location("job 12").lon == STOPS[2][1]
    assert problem.fields is not None and problem.fields["job 12"] == "jobs[2].location"
    assert spec.routes.vehicles is not None and spec.routes.vehicles[1].cost_per_distance == 100  # per road km


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda d: d["jobs"][3].pop("location"), "jobs[3].location"),
        (lambda d: d["jobs"][1].update(location=[24.94]), "jobs[1].location"),
        (lambda d: d["jobs"][0].update(location=[60.17, 124.94]), "jobs[0].location"),
        (lambda d: d["vehicles"][0].pop("start"), "vehicles[0].start"),
        (lambda d: d["vehicles"][1].update(end=[200, 60]), "vehicles[1].end"),
        (lambda d: [v.update(profile="hovercraft") for v in d["vehicles"]], "vehicles[0].profile"),
        (lambda d: d["vehicles"][1].update(profile="foot"), "vehicles[].profile"),
    ],
)
def test_bad_coordinates_and_profiles_name_their_field(change: Callable[[dict[str, Any]], object], field: str) -> None:
    data = coordinates_input()
    change(data)
    with pytest.raises(VroomInputError) as caught:
        read_vroom(VroomInput.model_validate(data))
    assert caught.value.field == field


def legs_of(route: dict[str, Any], spec_matrix: np.ndarray, index: dict[str, int]) -> list[tuple[int, int]]:
    labels = ["depot 0" if s["type"] in ("start", "end") else f"job {s['id']}" for s in route["steps"]]
    nodes = [index[label] for label in labels]
    return list(zip(nodes, nodes[1:], strict=False))


def check_answer(body: dict[str, Any], problem: dict[str, Any]) -> None:
    """VROOM's answer over the run's road numbers: durations in road seconds, distances in road metres, each
    step placed by its coordinates, the cost per_hour on the seconds plus per_km on the km."""
    assert body["code"] == 0 and body["summary"]["unassigned"] == 0
    km, seconds = np.array(problem["matrix"]), np.array(problem["durations"])
    index = {loc["label"]: i for i, loc in enumerate(problem["locations"])}
    for route in body["routes"]:
        legs = legs_of(route, km, index)
        travel = sum(seconds[a, b] for a, b in legs)
        metres = sum(km[a, b] for a, b in legs) * 1000
        assert route["duration"] == round(travel) and route["distance"] == round(metres)
        per_km = 100 if route["vehicle"] == 2 else 0
        assert route["cost"] == round(travel + metres * per_km / 1000)
        assert all("location" in s and "location_index" not in s for s in route["steps"])
        assert route["steps"][0]["location"] == lonlat(STATION)
    assert body["summary"]["distance"] == sum(r["distance"] for r in body["routes"])


def test_a_run_answers_in_road_seconds_and_metres(monkeypatch: pytest.MonkeyPatch, helsinki_tiles: Path) -> None:
    monkeypatch.setenv("ROUTEWRIGHT_ROADS_TILES", str(helsinki_tiles))
    get_settings.cache_clear()
    try:
        problem = read_vroom(VroomInput.model_validate(coordinates_input()))
        outcome = execute(RunInput(problem=problem.spec), None, SolveCallbacks(), lambda: False)
    finally:
        get_settings.cache_clear()
    assert outcome.status is RunStatus.succeeded and outcome.best is not None and outcome.problem is not None
    assert outcome.problem.metric is Metric.road and outcome.problem.durations is not None
    resolved = dataclasses.replace(problem, spec=outcome.problem)
    routes = [[s for s in r.stops if s in problem.tasks] for r in outcome.best.routes]
    body = vroom_solution(resolved, routes)
    check_answer(body, outcome.problem.model_dump(mode="json"))
    # VROOM rounds each route's cost: the verifier's route costs, rounded, are the answer's
    assert body["summary"]["cost"] == sum(round(r.cost) for r in outcome.best.routes if len(r.stops) > 1)


def post(server: LiveServer, data: dict[str, Any]) -> httpx.Response:
    return httpx.post(f"{server.url}/api/v1/vroom", params={"time_limit_s": 1}, json=data, timeout=90)


def run_problem(server: LiveServer, response: httpx.Response) -> dict[str, Any]:
    run = httpx.get(f"{server.url}{response.headers['location']}", timeout=10).json()
    assert isinstance(run["problem"], dict)
    return run["problem"]


def test_through_the_server_with_the_embedded_engine(tmp_path: Path, helsinki_tiles: Path) -> None:
    with serving(tmp_path / "rw.db", env={"ROUTEWRIGHT_ROADS_TILES": str(helsinki_tiles)}) as server:
        response = post(server, coordinates_input())
        assert response.status_code == 200, response.text
        body = response.json()
        problem = run_problem(server, response)
        off = coordinates_input()
        off["jobs"][4]["location"] = lonlat(FAR_FROM_ROADS)
        refused = post(server, off)
    check_answer(body, problem)
    assert problem["metric"] == "road"
    assert any("Valhalla 3.9" in n and "embedded" in n and "by car" in n for n in body["notes"])
    assert refused.status_code == 422, refused.text
    detail = refused.json()
    assert detail["code"] == 3 and detail["field"] == "jobs[4].location" and "'job 14'" in detail["error"]


def test_through_a_real_valhalla_service(tmp_path: Path, valhalla_service: str) -> None:
    env = {"ROUTEWRIGHT_ROADS_URL": valhalla_service}
    with serving(tmp_path / "rw.db", env=env) as server:
        response = post(server, coordinates_input())
        assert response.status_code == 200, response.text
        body = response.json()
        problem = run_problem(server, response)
        walked = post(server, coordinates_input("foot"))
        assert walked.status_code == 200, walked.text
        walking = run_problem(server, walked)
    check_answer(body, problem)
    assert any(f"Valhalla at {valhalla_service}" in n for n in body["notes"])
    assert walking["profile"] == "foot" and any("on foot" in n for n in walked.json()["notes"])
    assert walked.json()["summary"]["duration"] > 2 * body["summary"]["duration"]  # walking takes longer


@pytest.mark.parametrize("answer", [hang_up, garbage], ids=["hangs-up", "answers-garbage"])
def test_an_engine_that_fails_answers_with_the_fallback_named(tmp_path: Path, answer: Callable[..., None]) -> None:
    with loopback(answer) as engine_url:
        env = {"ROUTEWRIGHT_ROADS_URL": engine_url, "ROUTEWRIGHT_ROADS_TIMEOUT_S": "3"}
        with serving(tmp_path / "rw.db", env=env) as server:
            response = post(server, coordinates_input())
            assert response.status_code == 200, response.text
            problem = run_problem(server, response)
    body = response.json()
    assert body["code"] == 0 and body["summary"]["unassigned"] == 0
    assert problem["metric"] == "haversine_km"
    named = [n for n in body["notes"] if f"Valhalla at {engine_url}" in n]
    assert named and "great-circle kilometres" in named[0] and "40 km/h" in named[0]


def test_no_engine_is_a_422_naming_the_matrices(tmp_path: Path) -> None:
    with serving(tmp_path / "rw.db") as server:
        response = post(server, coordinates_input())
        with_matrices = copy.deepcopy(coordinates_input())
        with_matrices["matrices"] = {"car": {"durations": [[0, 5], [5, 0]]}}
        for k, job in enumerate(with_matrices["jobs"]):
            job["location_index"] = 1
            job["id"] = 100 + k
        for vehicle in with_matrices["vehicles"]:
            vehicle.update(start_index=0, end_index=0)
        with_matrices["vehicles"][1]["costs"] = {}  # per_km needs a distances matrix
        indexed = post(server, with_matrices)
    assert response.status_code == 422, response.text
    detail = response.json()
    assert detail["field"] == "matrices" and detail["code"] == 2 and "no road engine is configured" in detail["error"]
    assert indexed.status_code == 200, indexed.text  # matrices given: indices read, coordinates only echoed
    jobs = [s for r in indexed.json()["routes"] for s in r["steps"] if s["type"] == "job"]
    echoed = {job["id"]: job["location"] for job in with_matrices["jobs"]}
    assert len(jobs) == 6 and all(s["location_index"] == 1 and s["location"] == echoed[s["id"]] for s in jobs)
