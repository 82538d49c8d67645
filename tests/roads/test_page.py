"""The run page of a run by road, in Debian's chromium: each route is drawn along the roads (the engine's
line, not the stop-to-stop legs) over the area's streets from the extract, at street scale, with nothing
asked of any other host."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests.api.conftest import LiveServer, serving
from tests.roads.conftest import HELSINKI, road_spec
from tests.web.browser import missing
from tests.web.conftest import browser, page  # noqa: F401  (the browser fixtures, on this module's server)

pytestmark = pytest.mark.skipif(missing() is not None, reason=missing() or "")


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory, helsinki_tiles: Path) -> Iterator[LiveServer]:
    database = tmp_path_factory.mktemp("roads-page") / "routewright.db"
    with serving(database, env={"ROUTEWRIGHT_ROADS_TILES": str(helsinki_tiles)}) as live:
        yield live


def test_the_run_page_draws_the_routes_along_the_roads(page: Any, server: LiveServer) -> None:  # noqa: F811
    with httpx.Client(base_url=server.url, timeout=60) as client:
        created = client.post("/api/v1/runs", json={"problem": road_spec(HELSINKI), "options": {"time_limit_s": 2}})
        assert created.status_code == 202, created.text
        run_id = created.json()["id"]
        deadline = time.monotonic() + 60
        while (document := client.get(f"/api/v1/runs/{run_id}").json())["status"] in ("queued", "running"):
            assert time.monotonic() < deadline, "run did not finish"
            time.sleep(0.2)
    assert document["status"] == "succeeded"
    road = document["best"]["routes"][0]["road"]
    page.goto(f"{server.url}/runs/{run_id}")
    figure = page.locator("#routes-figure")
    figure.locator("svg.main-svg").first.wait_for()
    drawn = figure.evaluate(
        "gd => gd.data.map(t => ({road: !!(t.meta && t.meta.road), n: (t.lon || t.x || []).length, mode: t.mode}))"
    )
    lines = [t for t in drawn if t["road"]]
    assert len(lines) == 1 and lines[0]["n"] == len(road) and lines[0]["mode"] == "lines"
    # under it, the area's streets from the extract: the first trace, grey, far more points than the route
    streets = figure.evaluate(
        "gd => ({first: !!(gd.data[0].meta && gd.data[0].meta.streets), n: (gd.data[0].lon || gd.data[0].x).length})"
    )
    assert streets["first"] and streets["n"] > 5 * len(road)
    assert len(road) > 3 * 10  # many more points than the eleven stops: it bends with the streets
    if page.evaluate("document.body.dataset.topojson") == "1":  # on the offline map, zoomed to the streets
        span = figure.evaluate("gd => gd.layout.geo.lonaxis.range[1] - gd.layout.geo.lonaxis.range[0]")
        assert span < 0.2
    assert page.guard.seen and all(url.startswith(server.url) for url in page.guard.seen)
