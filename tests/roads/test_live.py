"""By road through a real `python -m app serve` on loopback: the run document's routes follow the roads,
the GeoJSON download has them as LineStrings, and a server whose tiles are gone still answers, saying so."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import httpx
import numpy as np
import pytest

from app.roads.embedded import great_circle_km
from tests.api.conftest import serving
from tests.roads.conftest import HELSINKI, road_spec, stop, valhalla_serving
from tests.roads.test_server import garbage, hang_up, loopback


def _solve(url: str, spec: dict[str, object]) -> dict[str, object]:
    with httpx.Client(base_url=url, timeout=90) as client:
        response = client.post("/api/v1/solve", json={"problem": spec, "options": {"time_limit_s": 3}})
        assert response.status_code == 200, response.text
        document: dict[str, object] = response.json()
        geo = client.get(f"/runs/{document['id']}/download.geojson")
        assert geo.status_code == 200
        document["geojson"] = geo.json()
        return document


def test_ten_places_by_road_through_the_server(tmp_path: Path, helsinki_tiles: Path) -> None:
    with serving(tmp_path / "rw.db", env={"ROUTEWRIGHT_ROADS_TILES": str(helsinki_tiles)}) as server:
        document = _solve(server.url, road_spec(HELSINKI))
    assert document["status"] == "succeeded"
    best = document["best"]
    problem = document["problem"]
    assert isinstance(best, dict) and isinstance(problem, dict)
    assert best["optimal"] is True
    km = np.array(problem["matrix"])
    index = {loc["label"]: i for i, loc in enumerate(problem["locations"])}
    stops = best["routes"][0]["stops"]
    assert stops[0] == stops[-1] == "Railway station" and len(stops) == 11
    legs = sum(km[index[a], index[b]] for a, b in zip(stops, stops[1:], strict=False))
    assert best["total_cost"] == pytest.approx(legs, rel=0.005)
    assert any("road kilometres" in note for note in document["notes"])  # type: ignore[union-attr]

    lines = [f for f in document["geojson"]["features"] if f["geometry"]["type"] == "LineString"]  # type: ignore[index]
    assert len(lines) == 1 and lines[0]["properties"]["road"] is True
    line = lines[0]["geometry"]["coordinates"]
    assert len(line) >= 3 * (len(stops) - 1)  # at least three points a leg on average
    for lon, lat in line:  # [lon, lat], inside central Helsinki
        assert 24.90 < lon < 24.98 and 60.15 < lat < 60.18
    # it follows the roads: the line is about as long as the road km, and longer than the straight legs
    length = sum(great_circle_km((a[1], a[0]), (b[1], b[0])) for a, b in zip(line, line[1:], strict=False))
    straight = sum(great_circle_km(HELSINKI[a], HELSINKI[b]) for a, b in zip(stops, stops[1:], strict=False))
    assert length == pytest.approx(best["total_cost"], rel=0.1)
    assert length > straight * 1.1


def test_a_server_whose_tiles_are_gone_answers_with_the_fallback_named(tmp_path: Path) -> None:
    with serving(tmp_path / "rw.db", env={"ROUTEWRIGHT_ROADS_TILES": str(tmp_path / "gone")}) as server:
        document = _solve(server.url, road_spec(dict(list(HELSINKI.items())[:5])))
    assert document["status"] == "succeeded"
    assert document["problem"]["metric"] == "haversine_km"  # type: ignore[index]
    notes = document["notes"]
    assert isinstance(notes, list)
    assert any("no routing tiles at" in n and "great-circle kilometres" in n for n in notes)
    lines = [f for f in document["geojson"]["features"] if f["geometry"]["type"] == "LineString"]  # type: ignore[index]
    assert lines and lines[0]["properties"]["road"] is False


def test_by_road_through_a_routing_server_and_after_it_stopped(tmp_path: Path, helsinki_tiles: Path) -> None:
    places = dict(list(HELSINKI.items())[:6])
    (tmp_path / "service").mkdir()
    with valhalla_serving(helsinki_tiles, tmp_path / "service") as (engine_url, process):
        env = {"ROUTEWRIGHT_ROADS_URL": engine_url, "ROUTEWRIGHT_ROADS_TIMEOUT_S": "3"}
        with serving(tmp_path / "rw.db", env=env) as server:
            by_road = _solve(server.url, road_spec(places))
            stop(process)
            after = _solve(server.url, road_spec(places))
    assert by_road["status"] == "succeeded" and by_road["problem"]["metric"] == "road"  # type: ignore[index]
    assert any(f"Valhalla at {engine_url}" in n for n in by_road["notes"])  # type: ignore[union-attr]
    lines = [f for f in by_road["geojson"]["features"] if f["geometry"]["type"] == "LineString"]  # type: ignore[index]
    assert lines[0]["properties"]["road"] is True and len(lines[0]["geometry"]["coordinates"]) >= 3 * 6
    assert after["status"] == "succeeded" and after["problem"]["metric"] == "haversine_km"  # type: ignore[index]
    named = [n for n in after["notes"] if f"Valhalla at {engine_url}" in n]  # type: ignore[union-attr]
    assert named and "gave no answer" in named[0] and "great-circle kilometres" in named[0]


@pytest.mark.parametrize("answer", [hang_up, garbage], ids=["hangs-up-mid-question", "answers-garbage"])
def test_an_engine_that_fails_mid_run_gives_a_finished_run_naming_the_fallback(
    tmp_path: Path, answer: Callable[..., None]
) -> None:
    with loopback(answer) as engine_url:
        env = {"ROUTEWRIGHT_ROADS_URL": engine_url, "ROUTEWRIGHT_ROADS_TIMEOUT_S": "3"}
        with serving(tmp_path / "rw.db", env=env) as server:
            document = _solve(server.url, road_spec(dict(list(HELSINKI.items())[:5])))
    assert document["status"] == "succeeded"
    assert document["problem"]["metric"] == "haversine_km"  # type: ignore[index]
    named = [n for n in document["notes"] if f"Valhalla at {engine_url}" in n]  # type: ignore[union-attr]
    assert named and "great-circle kilometres" in named[0]
