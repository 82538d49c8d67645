"""End to end in Debian's chromium against `python -m app serve` on loopback over a real SQLite file.

One server and one browser serve the module; each test gets its own browser context (conftest's `page`) whose
network is blocked except for the server, and asserts that nothing else was asked for.
"""

from __future__ import annotations

import csv
import io
import json
import random
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests.api.conftest import LiveServer, serving
from tests.web.browser import missing
from tests.web.fixtures import XSS, geo_trip, two_routes

pytestmark = pytest.mark.skipif(missing() is not None, reason=missing() or "")


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    with serving(tmp_path_factory.mktemp("web") / "routewright.db") as live:
        yield live


def _api(server: LiveServer) -> httpx.Client:
    return httpx.Client(base_url=server.url, timeout=30)


def _solved(server: LiveServer, problem: dict[str, Any], time_limit_s: float = 2) -> str:
    """A ProblemSpec run created through the API and waited for."""
    with _api(server) as client:
        created = client.post("/api/v1/runs", json={"problem": problem, "options": {"time_limit_s": time_limit_s}})
        assert created.status_code == 202, created.text
        run_id = created.json()["id"]
        deadline = time.monotonic() + 60
        while client.get(f"/api/v1/runs/{run_id}").json()["status"] in ("queued", "running"):
            assert time.monotonic() < deadline, "run did not finish"
            time.sleep(0.2)
    return str(run_id)


def _script_violations(tab: Any) -> list[dict[str, Any]]:
    return [v for v in tab.evaluate("window.__csp") if v["directive"].startswith("script-src")]


def _random_csv(n: int, seed: int = 3) -> str:
    rng = random.Random(seed)
    rows = ["label,x,y", "Depot,500,500"] + [f"S{i},{rng.randint(0, 1000)},{rng.randint(0, 1000)}" for i in range(n)]
    return "\n".join(rows) + "\n"


def test_chat_upload_streams_progress_then_draws_the_answer(page: Any, server: LiveServer) -> None:
    """Attach a CSV, press Enter: progress streams in (candidates, a bar against the time limit), then the
    routes in words, the total, the verified rules and Plotly's SVG with one trace per route."""
    page.goto(server.url + "/")
    page.set_input_files(
        "#file", files=[{"name": "stops.csv", "mimeType": "text/csv", "buffer": _random_csv(80).encode()}]
    )
    page.get_by_text("Attached: stops.csv").wait_for()
    page.fill("#time-limit", "3")
    page.focus("#message")
    page.keyboard.press("Enter")
    card = page.locator(".run-card").first
    card.wait_for()
    progress = card.locator(".live .progress-text")
    seen_live = False
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        status = card.get_attribute("data-status")
        if status in ("queued", "running") and "candidates" in (progress.text_content() or ""):
            seen_live = True
        if status in ("succeeded", "failed", "cancelled"):
            break
        time.sleep(0.1)
    assert card.get_attribute("data-status") == "succeeded"
    assert seen_live, "progress was never shown while the run was going"
    assert "candidates" in progress.text_content()
    assert card.locator(".route-list li").count() == 1
    assert "verified feasible" in card.locator(".total").text_content()
    assert card.locator(".checklist li.ok").count() >= 1
    figure = card.locator(".routes-figure")
    figure.locator("svg.main-svg").first.wait_for()
    names = figure.evaluate("gd => gd.data.map(t => t.name)")
    assert sum(1 for n in names if n.startswith("Route ")) == 1 and "Depot" in names
    assert _script_violations(page) == []


def test_the_composer_works_from_the_keyboard(page: Any, server: LiveServer) -> None:
    """Shift+Enter breaks the line without sending; Tab reaches the file, the time limit and Send; every
    control has a label."""
    page.goto(server.url + "/")
    page.focus("#message")
    page.keyboard.type("first line")
    page.keyboard.press("Shift+Enter")
    page.keyboard.type("second line")
    assert page.input_value("#message") == "first line\nsecond line"
    assert page.locator(".msg.user").count() == 0
    order = []
    for _ in range(3):
        page.keyboard.press("Tab")
        order.append(page.evaluate("document.activeElement.id"))
    assert order == ["file", "time-limit", "send"]
    for control in ("message", "file", "time-limit"):
        assert page.locator(f"label[for='{control}']").count() == 1
    page.set_viewport_size({"width": 375, "height": 740})
    assert page.evaluate("document.documentElement.scrollWidth") <= 375


def test_history_detail_and_csv_download(page: Any, server: LiveServer, tmp_path: Path) -> None:
    """Find a run in the history, open it: both figures, one trace per route, and a CSV that matches."""
    run_id = _solved(server, two_routes("history check two vans"))
    page.goto(server.url + "/runs?q=history+check")
    link = page.get_by_role("link", name="history check two vans")
    link.click()
    page.wait_for_url(f"**/runs/{run_id}")
    routes = page.locator("#routes-figure")
    routes.locator("svg.main-svg").first.wait_for()
    names = routes.evaluate("gd => gd.data.map(t => t.name)")
    assert sum(1 for n in names if n.startswith("Route ")) == 2
    assert routes.locator(".scatterlayer .trace").count() >= 3  # two routes and the depot
    page.locator("#history-figure svg.main-svg").first.wait_for()
    history = page.locator("#history-figure").evaluate("gd => gd.data.map(t => t.name)")
    assert "Best feasible" in history and any(n.startswith("Answer") for n in history)
    with page.expect_download() as waiting:
        page.click("#download-csv")
    rows = list(csv.DictReader(io.StringIO(Path(waiting.value.path()).read_text())))
    with _api(server) as client:
        best = client.get(f"/api/v1/runs/{run_id}").json()["best"]
    assert [r["label"] for r in rows] == [stop for route in best["routes"] for stop in route["stops"]]
    assert {r["route"] for r in rows} == {"1", "2"}
    assert page.locator("table.candidates tbody tr").count() >= 1
    for path in (f"/runs/{run_id}", "/runs"):
        page.set_viewport_size({"width": 375, "height": 740})
        page.goto(server.url + path)
        assert page.evaluate("document.documentElement.scrollWidth") <= 375, f"{path} overflows a phone"
    assert _script_violations(page) == []


def test_xss_payload_is_shown_as_text_and_runs_nothing(page: Any, server: LiveServer) -> None:
    """Markup in the request and in a label reaches every page as text; no element or script comes of it."""
    problem = two_routes(XSS)
    problem["locations"][1]["label"] = XSS
    run_id = _solved(server, problem)
    for path in ("/runs", f"/runs/{run_id}"):
        page.goto(server.url + path)
        page.get_by_text(XSS).first.wait_for()
        assert page.evaluate("window.__xss") is None
        assert page.locator("img[src='x']").count() == 0
    page.locator("#routes-figure svg.main-svg").first.wait_for()
    page.goto(server.url + "/")  # typed
    page.fill("#message", XSS)
    page.keyboard.press("Enter")
    page.locator(".msg.user .text", has_text="onerror").wait_for()
    page.goto(server.url + "/")  # and in an attached file's label
    upload = f'label,x,y\nD,0,0\n"{XSS.replace(chr(34), chr(34) * 2)}",3,4\nB,6,0\n'
    page.set_input_files("#file", files=[{"name": "xss.csv", "mimeType": "text/csv", "buffer": upload.encode()}])
    page.get_by_text("Attached: xss.csv").wait_for()
    page.click("#send")
    page.locator(".run-card[data-status='succeeded']").wait_for()
    page.locator(".run-card .route-list", has_text="onerror").wait_for()
    page.wait_for_timeout(300)
    assert page.evaluate("window.__xss") is None
    assert page.locator("img[src='x']").count() == 0
    assert _script_violations(page) == []


def test_geo_run_draws_an_offline_map_and_asks_nothing_outside(page: Any, server: LiveServer) -> None:
    """Lat/lon on a map: every page loads with the network closed but for the server (the guard asserts it),
    and the map's topojson, when installed, comes from the app's own path."""
    run_id = _solved(server, geo_trip())
    for path in ("/", "/runs", f"/runs/{run_id}"):
        page.goto(server.url + path)
        page.wait_for_load_state("networkidle")
    figure = page.locator("#routes-figure")
    figure.locator("svg.main-svg").first.wait_for()
    if page.evaluate("document.body.dataset.topojson") == "1":
        figure.locator(".geo .layer").first.wait_for()
        assert any("/vendor/topojson/world_50m.json" in url for url in page.guard.seen)
        assert figure.evaluate("gd => gd.data[0].type") == "scattergeo"
    else:
        assert figure.evaluate("gd => gd.data[0].type") == "scatter"
    assert page.guard.seen and all(url.startswith(server.url) for url in page.guard.seen)


def test_a_run_of_1200_stops_draws_quickly(page: Any, server: LiveServer) -> None:
    """A large answer: drawn within seconds, without per-stop text, still one trace per route."""
    rng = random.Random(11)
    places = [{"label": f"S{i}", "x": rng.uniform(0, 1000), "y": rng.uniform(0, 1000)} for i in range(1200)]
    problem = {
        "name": "big",
        "locations": [{"label": "D", "x": 500, "y": 500}, *places],
        "routes": {"count": 3, "start": "D"},
    }
    run_id = _solved(server, problem, time_limit_s=1)
    started = time.monotonic()
    page.goto(f"{server.url}/runs/{run_id}")
    figure = page.locator("#routes-figure")
    page.wait_for_function(
        "() => { const gd = document.getElementById('routes-figure');"
        " return gd._fullLayout && gd.querySelector('.legend .traces'); }"
    )
    assert time.monotonic() - started < 15
    assert figure.get_by_text("WebGL is not supported").count() == 0
    traces = figure.evaluate("gd => gd.data.map(t => [t.name, t.type, t.mode])")
    routes = [t for t in traces if t[0].startswith("Route ")]
    assert len(routes) == 3 and all("text" not in mode for _, _, mode in routes)
    assert {kind for _, kind, _ in routes} <= {"scatter", "scattergl"}
    started = time.monotonic()
    figure.evaluate("gd => Plotly.relayout(gd, {'xaxis.range': [100, 400]})")
    assert time.monotonic() - started < 3, "zooming a large figure should stay quick"


def test_progress_falls_back_to_polling_when_the_stream_is_cut(page: Any, server: LiveServer) -> None:
    """With the event stream refused, the card still follows the run to its answer by polling."""
    page.route("**/events*", lambda route: route.fulfill(status=503, body="no streams today"))
    page.goto(server.url + "/")
    page.set_input_files(
        "#file", files=[{"name": "few.csv", "mimeType": "text/csv", "buffer": _random_csv(6, seed=9).encode()}]
    )
    page.get_by_text("Attached: few.csv").wait_for()
    page.fill("#time-limit", "1")
    page.click("#send")
    page.locator(".run-card[data-status='succeeded'] .route-list li").first.wait_for()


def test_an_example_is_one_click_away(page: Any, server: LiveServer) -> None:
    """Clicking a template's example asks it and answers it (in words, or as the template's own problem)."""
    page.goto(server.url + "/")
    examples = page.locator("button.example")
    if examples.count() == 0:
        pytest.skip("the template library (app.library.loader) has not landed: no examples to click")
    page.fill("#time-limit", "2")
    request = examples.first.get_attribute("data-request")
    examples.first.click()
    page.locator(".msg.user .text", has_text=request[:30]).wait_for()
    card = page.locator(".run-card").first
    card.locator(".answer").wait_for(timeout=30_000)
    assert card.get_attribute("data-status") in ("succeeded", "needs_input")


def test_a_follow_up_continues_the_same_conversation(page: Any, server: LiveServer) -> None:
    """Two messages, one conversation: the second run is asked in the first one's conversation."""
    page.goto(server.url + "/")
    page.fill("#time-limit", "2")
    page.fill("#message", "Visit A (3,4), B (6,0) and C (2,7), starting and ending at the depot D (0,0).")
    page.keyboard.press("Enter")
    page.locator(".run-card").first.wait_for()
    page.wait_for_url("**/?c=*")
    conversation = page.url.split("c=", 1)[1]
    page.locator(".run-card[data-status='succeeded'], .run-card[data-status='needs_input']").first.wait_for()
    page.fill("#message", "Now also visit E at (5,5).")
    page.keyboard.press("Enter")
    page.locator(".run-card").nth(1).wait_for()
    page.locator(".run-card").nth(1).locator(".answer").wait_for()
    assert page.url.split("c=", 1)[1] == conversation
    with _api(server) as client:
        messages = client.get(f"/api/v1/conversations/{conversation}").json()["messages"]
    assert [m["role"] for m in messages if m["role"] == "user"] == ["user", "user"]
    page.reload()
    page.locator(".run-card").nth(1).wait_for()
    assert json.loads(json.dumps(page.locator(".msg.user .text").all_text_contents()))[0].startswith("Visit A")
