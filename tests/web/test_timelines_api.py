"""GET /api/v1/runs/{id}/timelines over the whole app and a real SQLite file: what the run page's timeline
draws, for a client; null for a run without vehicles, a 404 naming the id, the API key asked for."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

from starlette.exceptions import StarletteDeprecationWarning

from app.config import Settings
from app.main import create_app
from app.store.db import SessionFactory, migrate
from tests.loopback import LOOPBACK
from tests.web.fixtures import two_routes
from tests.web.fleet_problem import VANS, two_vans_with_lunch

with warnings.catch_warnings():
    warnings.simplefilter("ignore", StarletteDeprecationWarning)
    from starlette.testclient import TestClient


def _queued(client: TestClient, problem: dict[str, Any]) -> str:
    created = client.post("/api/v1/runs", json={"problem": problem})
    assert created.status_code == 202, created.text
    return str(created.json()["id"])


def test_a_fleet_run_before_its_answer_lists_every_vehicle_unused(web: tuple[TestClient, SessionFactory]) -> None:
    """No worker runs here: the run stays queued, its vehicles are listed by name, unused, nothing left out."""
    client, _ = web
    run_id = _queued(client, two_vans_with_lunch())
    answer = client.get(f"/api/v1/runs/{run_id}/timelines")
    assert answer.status_code == 200
    body = answer.json()
    assert (body["run"], body["status"]) == (run_id, "queued")
    fleet = body["fleet"]
    assert [v["name"] for v in fleet["vehicles"]] == list(VANS)
    assert [v["used"] for v in fleet["vehicles"]] == [False, False] and fleet["answered"] is False
    assert [v["start"] for v in fleet["vehicles"]] == [8.0, 8.0]  # their shifts' start
    assert fleet["unassigned"] == [] and fleet["dims"] == 1
    assert client.get(f"/runs/{run_id}/view.json").json()["fleet"] == fleet  # the page draws the same


def test_a_run_without_vehicles_has_no_timelines_and_an_unknown_run_is_a_404(
    web: tuple[TestClient, SessionFactory],
) -> None:
    client, _ = web
    plain = client.get(f"/api/v1/runs/{_queued(client, two_routes('no vans'))}/timelines")
    assert plain.status_code == 200 and plain.json()["fleet"] is None
    missing = client.get("/api/v1/runs/nope/timelines")
    assert missing.status_code == 404 and missing.headers["content-type"].startswith("application/problem+json")
    assert "nope" in missing.json()["detail"]
    paths = client.get("/openapi.json").json()["paths"]
    assert "/api/v1/runs/{run_id}/timelines" in paths


def test_with_a_key_the_timelines_ask_for_it(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'keyed.db'}"
    migrate(url)
    app = create_app(Settings(database_url=url, api_key="s3cret"), workers=0)
    key = {"Authorization": "Bearer s3cret"}
    with TestClient(app, base_url=LOOPBACK) as client:
        created = client.post("/api/v1/runs", json={"problem": two_vans_with_lunch()}, headers=key)
        run_id = created.json()["id"]
        assert client.get(f"/api/v1/runs/{run_id}/timelines").status_code == 401
        assert client.get(f"/api/v1/runs/{run_id}/timelines", headers=key).status_code == 200
