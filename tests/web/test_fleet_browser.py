"""A fleet run's page in Debian's chromium against `python -m app serve` on loopback: each vehicle's day as a
timeline (one row per vehicle, named as the request names it), the stops left out with their reasons.

The problem (tests/web/fleet_problem.py) is posted as a ProblemSpec and, another day, in VROOM's format;
what the page draws is compared with the run's view JSON and with the VROOM answer.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import httpx
import pytest

from tests.api.conftest import LiveServer, serving, wait_for
from tests.web.browser import missing
from tests.web.fixtures import XSS, two_routes
from tests.web.fleet_problem import UNSERVABLE, VANS, two_vans_with_lunch, vroom_day

pytestmark = pytest.mark.skipif(missing() is not None, reason=missing() or "")

KINDS = ["travel", "waiting", "service", "break"]  # the timeline's bar traces, in this order


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    with serving(tmp_path_factory.mktemp("fleet") / "routewright.db") as live:
        yield live


def _run(server: LiveServer, problem: dict[str, Any]) -> str:
    with httpx.Client(base_url=server.url, timeout=60) as client:
        created = client.post("/api/v1/runs", json={"problem": problem, "options": {"time_limit_s": 1}})
        assert created.status_code == 202, created.text
        document = wait_for(client, created.json()["id"])
    assert document["status"] == "succeeded", document
    return str(document["id"])


def _view(server: LiveServer, run_id: str) -> dict[str, Any]:
    with httpx.Client(base_url=server.url, timeout=30) as client:
        view: dict[str, Any] = client.get(f"/runs/{run_id}/view.json").json()
    return view


def _timeline(page: Any) -> Any:
    figure = page.locator("#timeline-figure")
    figure.locator("svg.main-svg").first.wait_for()
    figure.locator(".barlayer .point").first.wait_for()
    return figure


def _rows(figure: Any) -> list[str]:
    """The vehicle names on the timeline's rows, top to bottom, as drawn (the y axis's tick labels)."""
    ticks = figure.evaluate(
        "gd => Array.from(gd.querySelectorAll('.ytick text')).map(t => [t.getBoundingClientRect().top, t.textContent])"
    )
    return [name for _, name in sorted(ticks)]


def _bars(figure: Any, kind: str) -> list[dict[str, Any]]:
    """The bars of one kind as drawn: each one's row (by the trace's data) and its width on screen."""
    index = KINDS.index(kind)
    rows = figure.evaluate(f"gd => gd.data[{index}].y")
    assert figure.evaluate(f"gd => gd.data[{index}].meta.kind") == kind
    widths = (
        figure.locator(".barlayer .trace")
        .nth(index)
        .locator(".point path")
        .evaluate_all("paths => paths.map(p => p.getBoundingClientRect().width)")
    )
    assert len(widths) == len(rows)
    return [{"row": row, "width": width} for row, width in zip(rows, widths, strict=True)]


def _hover(page: Any, figure: Any, kind: str) -> str:
    """Hover over the first bar of a kind; the text Plotly shows."""
    bar = figure.locator(".barlayer .trace").nth(KINDS.index(kind)).locator(".point path").first
    figure.scroll_into_view_if_needed()
    box = bar.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    label = figure.locator(".hoverlayer .hovertext")
    label.first.wait_for()
    text = str(label.first.text_content())
    page.mouse.move(0, 0)
    return text


def test_a_fleet_run_shows_each_vehicles_day_and_the_stops_left_out(page: Any, server: LiveServer) -> None:
    """Two named vans with lunch, a florist opening late, a crane yard nobody can serve: one timeline row per
    van with its name, a break bar on each (both vans are used), waiting, hover text with the arrival, wait,
    service and load, and the crane yard left out for want of a skill."""
    run_id = _run(server, two_vans_with_lunch())
    page.goto(f"{server.url}/runs/{run_id}")
    figure = _timeline(page)
    assert _rows(figure) == list(VANS)
    breaks = _bars(figure, "break")
    assert sorted(b["row"] for b in breaks) == sorted(VANS) and all(b["width"] > 1 for b in breaks)
    waiting = _bars(figure, "waiting")
    assert waiting and all(b["width"] > 1 for b in waiting)
    service = _hover(page, figure, "service")
    assert "service at" in service and "arrives" in service and "load after" in service
    assert "waiting for" in _hover(page, figure, "waiting")
    assert "break: lunch" in _hover(page, figure, "break")

    view = _view(server, run_id)
    fleet = view["fleet"]
    with httpx.Client(base_url=server.url, timeout=30) as client:
        assert client.get(f"/api/v1/runs/{run_id}/timelines").json()["fleet"] == fleet  # a client's copy
    drawn = {kind: len(_bars(figure, kind)) for kind in KINDS}
    assert drawn == {kind: sum(s["kind"] == kind for d in fleet["vehicles"] for s in d["segments"]) for kind in KINDS}
    for day in fleet["vehicles"]:
        total = sum(s["end"] - s["start"] for s in day["segments"])
        assert abs(total - (day["finish"] - day["start"])) < 1e-9
    florist = [s for d in fleet["vehicles"] for s in d["stops"] if s["label"] == "Florist"]
    assert florist and florist[0]["begin"] >= 14

    left_out = page.locator("#unassigned li")
    assert left_out.count() == 1
    assert UNSERVABLE in left_out.first.text_content() and "skill" in left_out.first.locator(".reason").text_content()
    assert page.locator("#vehicle-days tbody th").all_text_contents() == list(VANS)
    assert page.locator(".route-list .vehicle-name").all_text_contents() == list(VANS)
    assert (
        page.locator("#routes-figure").evaluate('gd => gd.data.filter(t => t.name.includes("Ada\'s van")).length') == 1
    )
    page.set_viewport_size({"width": 375, "height": 740})
    page.wait_for_timeout(300)
    assert page.evaluate("document.documentElement.scrollWidth") <= 375
    violations = [v for v in page.evaluate("window.__csp") if v["directive"].startswith("script-src")]
    assert violations == []


def test_a_vroom_run_names_its_vehicles_by_their_description(page: Any, server: LiveServer) -> None:
    """Posted to /api/v1/vroom: the rows are named by the vehicles' descriptions, the job needing skill 4 is
    left out saying so, and each row starts when the VROOM answer's start step does."""
    with httpx.Client(base_url=server.url, timeout=60) as client:
        answer = client.post("/api/v1/vroom", params={"time_limit_s": 1}, json=vroom_day())
    assert answer.status_code == 200, answer.text
    run_id = answer.headers["location"].rsplit("/", 1)[1]
    page.goto(f"{server.url}/runs/{run_id}")
    figure = _timeline(page)
    assert _rows(figure) == ["North van", "South van"]
    assert any(b["row"] == "North van" for b in _bars(figure, "break"))
    reason = page.locator("#unassigned li .reason").first.text_content()
    assert "skill" in reason
    assert [u["reason"] for u in answer.json()["unassigned"]] == [reason]
    days = {d["name"]: d for d in _view(server, run_id)["fleet"]["vehicles"]}
    names = {7: "North van", 9: "South van"}
    for route in answer.json()["routes"]:
        day = days[names[route["vehicle"]]]
        assert round(day["start"]) == route["steps"][0]["arrival"]
        assert (
            round(sum(s["end"] - s["start"] for s in day["segments"] if s["kind"] == "waiting"))
            == route["waiting_time"]
        )


def test_a_run_without_vehicles_keeps_its_page(page: Any, server: LiveServer) -> None:
    """No routes.vehicles: no timeline, no vehicle table, the view says fleet null; the map is drawn as before."""
    run_id = _run(server, two_routes("no fleet here"))
    page.goto(f"{server.url}/runs/{run_id}")
    page.locator("#routes-figure svg.main-svg").first.wait_for()
    assert page.locator("#timeline-figure").count() == 0 and page.locator("#vehicle-days").count() == 0
    assert _view(server, run_id)["fleet"] is None


def test_markup_in_a_vehicle_name_and_a_stop_label_is_text(page: Any, server: LiveServer) -> None:
    """A vehicle named, and a stop labelled, with markup: the row, the table, the hover text and the reason
    show it as text, and nothing of it runs."""
    problem = two_vans_with_lunch()
    problem["routes"]["vehicles"][0]["name"] = XSS
    run_id = _run(server, problem)
    page.goto(f"{server.url}/runs/{run_id}")
    figure = _timeline(page)
    assert _rows(figure) == [XSS, VANS[1]]
    assert page.locator("#vehicle-days tbody th").first.text_content() == XSS
    assert _hover(page, figure, "travel").startswith(XSS)  # the first van's first drive
    page.wait_for_timeout(300)
    assert page.evaluate("window.__xss") is None
    assert page.locator("img[src='x']").count() == 0


def test_the_chat_card_of_a_fleet_run_names_its_vehicles_and_draws_their_day(page: Any, server: LiveServer) -> None:
    """The chat's run card (static/js/runcard.js) for a fleet run: each route with its vehicle's name, and
    the day per vehicle under the answer, one row each."""
    run_id = _run(server, two_vans_with_lunch())
    page.goto(server.url + "/")
    page.evaluate(
        "id => { var card = new RW.RunCard(id); document.getElementById('messages').appendChild(card.node);"
        " return card.load().then(function () { return null; }); }",
        run_id,
    )
    card = page.locator(f".run-card[data-run-id='{run_id}']")
    assert card.locator(".route-list .vehicle-name").all_text_contents() == list(VANS)
    figure = card.locator(".timeline-figure")
    figure.locator(".barlayer .point").first.wait_for()
    assert _rows(figure) == list(VANS)
    assert sorted(b["row"] for b in _bars(figure, "break")) == sorted(VANS)
