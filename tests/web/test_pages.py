"""Page routes rendered by the real app over SQLite: the context each page gets, and a few selectors."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from markupsafe import escape
from starlette.testclient import TestClient

from app.store import repository as repo
from app.store.db import SessionFactory
from app.web.pages import ChatPage, HistoryPage, RunPage
from tests.web.fixtures import XSS, store_finished_run, two_routes

Web = tuple[TestClient, SessionFactory]
DATA = Path(__file__).resolve().parents[1] / "data"
GOOD = [["A", "B"], ["C", "E"]]
OVER = [["A", "B", "C", "E"], []]  # one van carries 7 > 5 and the other stays empty: infeasible


def _no_inline_script(html: str) -> None:
    scripts = re.findall(r"<script\b[^>]*>(.*?)</script>", html, re.S)
    assert scripts and all(not body.strip() for body in scripts), "every script must be a file"
    assert all(" src=" in tag for tag in re.findall(r"<script\b[^>]*>", html))
    assert not re.search(r"\son[a-z]+=", html), "no inline event handlers"


def test_chat_page_lists_conversations_and_sends_the_strict_csp(web: Web) -> None:
    """The chat page names its conversation list and composer, and allows scripts from our origin only."""
    client, sessions = web
    conversation = repo.create_conversation(sessions, title="Route my Tuesday")
    store_finished_run(sessions, two_routes(), [GOOD], conversation_id=conversation.id)
    response = client.get("/")
    assert response.status_code == 200
    page = response.context["page"]
    assert isinstance(page, ChatPage)
    assert [c.title for c in page.conversations] == ["Route my Tuesday"]
    csp = response.headers["content-security-policy"]
    assert "script-src 'self'" in csp and "default-src 'none'" in csp and "unsafe-inline" not in csp
    html = response.text
    _no_inline_script(html)
    assert 'label for="message"' in html and 'id="file"' in html and 'id="time-limit"' in html
    assert "/vendor/plotly.min.js" in html
    opened = client.get(f"/?c={conversation.id}").context["page"]
    assert opened.conversation_id == conversation.id
    assert client.get("/?c=nope").context["page"].conversation_id is None


def test_history_lists_runs_newest_first_with_filters_and_pages(web: Web) -> None:
    """Rows show request, stops, best cost and status; status, text and template filters narrow them."""
    client, sessions = web
    first = store_finished_run(sessions, two_routes("first request"), [GOOD], template="multi_vehicle")
    second = store_finished_run(sessions, two_routes("second request"), [OVER])
    page = client.get("/runs").context["page"]
    assert isinstance(page, HistoryPage)
    assert [r.id for r in page.rows] == [second, first]
    row = page.rows[1]
    assert (row.request, row.stops, row.status, row.template) == ("first request", 4, "succeeded", "multi_vehicle")
    assert row.best_cost is not None and row.best_cost > 0
    assert [r.id for r in client.get("/runs?status=failed").context["page"].rows] == [second]
    assert [r.id for r in client.get("/runs?q=FIRST").context["page"].rows] == [first]
    assert [r.id for r in client.get("/runs?template=multi_vehicle").context["page"].rows] == [first]
    assert client.get("/runs?since=2999-01-01").context["page"].rows == []
    paged = client.get("/runs?limit=1").context["page"]
    assert [r.id for r in paged.rows] == [second] and paged.next_url is not None
    older = client.get(paged.next_url).context["page"]
    assert [r.id for r in older.rows] == [first] and older.next_url is None
    assert f'href="/runs/{first}"' in client.get("/runs").text


def test_run_detail_shows_spec_in_words_candidates_with_violations_and_downloads(web: Web) -> None:
    """The detail page has the constraints in words, every candidate with its violations, and the links."""
    client, sessions = web
    run_id = store_finished_run(sessions, two_routes(), [OVER, GOOD])
    response = client.get(f"/runs/{run_id}")
    assert response.status_code == 200
    page = response.context["page"]
    assert isinstance(page, RunPage)
    assert page.summary is not None
    sentences = [c["sentence"] for c in page.summary["constraints"]]
    assert sentences == [
        "No route may be longer than 40.",
        "Each vehicle carries at most 5; the demands on a route must fit.",
    ]
    assert [c["feasible"] for c in page.candidates] == [False, True]
    messages = [v["message"] for v in page.candidates[0]["violations"]]
    assert any("over the capacity of 5" in m for m in messages)
    assert '"max_route_length"' in page.spec_json
    html = response.text
    _no_inline_script(html)
    for ext in ("json", "csv", "geojson"):
        assert f'href="/runs/{run_id}/download.{ext}"' in html
    assert 'action="/runs/' + run_id + '/rerun"' in html
    missing = client.get("/runs/does-not-exist")
    assert missing.status_code == 404 and "There is no run" in missing.text


@pytest.mark.parametrize(
    ("file", "fmt", "title"),
    [
        ("A-n32-k5.vrp", "vrplib", "A-n32-k5 · CVRP · 31 stops"),
        ("C101.txt", "solomon", "C101 · VRPTW · 100 stops"),
        ("berlin52.tsp", "tsplib", "berlin52 · TSP · 51 stops"),
        ("gr17.tsp", "tsplib", "gr17 · TSP · 16 stops"),  # an explicit (symmetric) matrix
    ],
)
def test_an_uploaded_instance_titles_its_run_by_name_type_and_size(web: Web, file: str, fmt: str, title: str) -> None:
    """Not by the file's first lines (its NAME and COMMENT), which are what the run keeps as its request."""
    client, _ = web
    text = (DATA / file).read_text(encoding="utf-8")
    created = client.post("/api/v1/runs", json={"instance": {"format": fmt, "text": text}})
    assert created.status_code == 202, created.text
    response = client.get(f"/runs/{created.json()['id']}")
    page = response.context["page"]
    assert isinstance(page, RunPage) and page.instance_title == title
    html = response.text
    assert f"<title>{escape(title)} · Routewright</title>" in html
    assert re.search(r'id="instance-title">' + re.escape(str(escape(title))) + "</p>", html)
    first_line = text.strip().splitlines()[0]
    head = html[html.index('class="run-head"') : html.index("</header>")]
    assert first_line not in head and "COMMENT" not in head


def test_a_typed_problem_keeps_its_request_as_the_heading(web: Web) -> None:
    client, sessions = web
    run_id = store_finished_run(sessions, two_routes(), [GOOD], request_text="Two vans from D, please")
    response = client.get(f"/runs/{run_id}")
    assert response.context["page"].instance_title is None
    assert '<p class="request">Two vans from D, please</p>' in response.text
    assert f"<title>Run {run_id[:8]} · Routewright</title>" in response.text


def test_problem_types_as_instance_files_name_them() -> None:
    from app.problem.spec import ProblemSpec
    from app.web.summary import problem_type

    three = [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 1, "y": 0}, {"label": "B", "x": 0, "y": 1}]
    asymmetric = [[0, 1, 2], [3, 0, 1], [1, 2, 0]]
    tour = ProblemSpec.model_validate({"locations": three, "routes": {"count": 1, "start": "D"}})
    atsp = ProblemSpec.model_validate({**tour.model_dump(mode="json"), "metric": "matrix", "matrix": asymmetric})
    fleet = ProblemSpec.model_validate({"locations": three, "routes": {"count": 2, "start": "D"}})
    assert (problem_type(tour), problem_type(atsp), problem_type(fleet)) == ("TSP", "ATSP", "VRP")


def test_user_text_is_escaped_in_every_page(web: Web) -> None:
    """A request and a label carrying markup come back as text, never as tags."""
    client, sessions = web
    problem = two_routes(XSS)
    problem["locations"][1]["label"] = XSS
    run_id = store_finished_run(sessions, problem, [[[XSS, "B"], ["C", "E"]]])
    for path in ("/runs", f"/runs/{run_id}"):
        html = client.get(path).text
        assert "<img src=x" not in html and "<script>window" not in html
        assert "&lt;img src=x onerror=" in html


def test_the_run_page_shows_the_notes_under_the_answer_as_text(web: Web) -> None:
    """Notes hold model text: each one is a list item of the notes block, after the routes, escaped."""
    client, sessions = web
    notes = ["I took D as the depot (start and end).", f"The model's own claim, NOT verified mathematically: {XSS}"]
    run_id = store_finished_run(sessions, two_routes(), [GOOD], notes=notes)
    response = client.get(f"/runs/{run_id}")
    assert response.context["page"].run.notes == notes
    html = response.text
    block = html[html.index('id="run-notes"') : html.index('id="routes-figure"')]
    items = re.findall(r"<li>(.*?)</li>", block, re.S)
    assert items == [str(escape(note)) for note in notes] and "&lt;img src=x" in items[1]
    assert html.index('class="route-list"') < html.index('id="run-notes"')
    assert "<img src=x" not in html and "<script>window" not in html
    plain = store_finished_run(sessions, two_routes(), [GOOD])
    assert 'id="run-notes"' not in client.get(f"/runs/{plain}").text


def test_rerun_queues_the_same_problem_with_the_new_time_limit(web: Web) -> None:
    client, sessions = web
    run_id = store_finished_run(sessions, two_routes(), [GOOD])
    response = client.post(f"/runs/{run_id}/rerun", data={"time_limit_s": "7.5"}, follow_redirects=False)
    assert response.status_code == 303
    new_id = response.headers["location"].rsplit("/", 1)[1]
    new = client.get(f"/api/v1/runs/{new_id}").json()
    assert new["status"] == "queued" and new["progress"]["time_limit_s"] == 7.5
    assert new["problem"] == client.get(f"/api/v1/runs/{run_id}").json()["problem"]
    assert client.post(f"/runs/{run_id}/rerun", data={"time_limit_s": "0"}).status_code == 422


def test_view_json_lays_out_routes_with_legs_loads_and_the_cost_history(web: Web) -> None:
    """The figures' data: each route from depot to depot with leg lengths and loads; every candidate."""
    client, sessions = web
    run_id = store_finished_run(sessions, two_routes(), [OVER, GOOD])
    view = client.get(f"/runs/{run_id}/view.json").json()
    assert view["coords"] == "xy" and not view["large"]
    first = view["routes"][0]["points"]
    assert [p["label"] for p in first] == ["D", "A", "B", "D"]
    assert [p["leg"] for p in first] == [None, 5.0, 5.0, 6.0]
    assert [p["load"] for p in first] == [0.0, 2.0, 3.0, 3.0]
    assert first[0]["depot"] and first[-1]["depot"] and not first[1]["depot"]
    history = view["history"]
    assert [c["feasible"] for c in history["candidates"]] == [False, True]
    assert history["final"]["cost"] == view["run"]["best"]["total_cost"]
    assert client.get("/runs/nope/view.json").status_code == 404


def test_conversations_api_lists_and_returns_messages(web: Web) -> None:
    client, sessions = web
    conversation = repo.create_conversation(sessions, title="Deliveries")
    repo.add_message(sessions, conversation.id, "user", "visit A and B")
    run_id = store_finished_run(
        sessions, two_routes(), [GOOD], conversation_id=conversation.id, reply="Done: 2 routes."
    )
    listed = client.get("/api/v1/conversations").json()
    assert [(c["id"], c["title"], c["status"]) for c in listed["items"]] == [
        (conversation.id, "Deliveries", "succeeded")
    ]
    body = client.get(f"/api/v1/conversations/{conversation.id}").json()
    assert [(m["role"], m["text"]) for m in body["messages"]] == [
        ("user", "visit A and B"),
        ("assistant", "Done: 2 routes."),
    ]
    assert body["messages"][1]["run_id"] == run_id
    assert client.get(f"/runs/{run_id}/view.json").json()["reply"] == "Done: 2 routes."
    missing = client.get("/api/v1/conversations/nope")
    assert missing.status_code == 404 and missing.headers["content-type"].startswith("application/problem+json")


def test_vendored_assets_are_served_by_the_app(web: Web) -> None:
    """plotly.js and its stylesheet come from the installed package; topojson names are checked."""
    client, _ = web
    js = client.get("/vendor/plotly.min.js")
    assert js.status_code == 200 and js.headers["content-type"].startswith("text/javascript")
    css = client.get("/vendor/plotly.css").text
    assert ".js-plotly-plot .plotly .modebar{" in css
    assert client.get("/vendor/topojson/..%2Fsecrets.json").status_code == 404
    assert client.get("/static/css/app.css").status_code == 200


def test_downloads_are_the_document_one_row_per_visit_and_geojson(web: Web) -> None:
    client, sessions = web
    run_id = store_finished_run(sessions, two_routes(), [GOOD])
    document = client.get(f"/runs/{run_id}/download.json")
    assert "attachment" in document.headers["content-disposition"]
    assert document.json()["best"] == client.get(f"/api/v1/runs/{run_id}").json()["best"]
    lines = client.get(f"/runs/{run_id}/download.csv").text.splitlines()
    assert lines[0].startswith("route,order,label,depot,x,y")
    assert [line.split(",")[2] for line in lines[1:]] == ["D", "A", "B", "D", "D", "C", "E", "D"]
    geo = client.get(f"/runs/{run_id}/download.geojson").json()
    kinds = [f["geometry"]["type"] for f in geo["features"]]
    assert kinds.count("LineString") == 2 and kinds.count("Point") == 8
    assert geo["coordinates"] == "planar x/y"
    assert client.get("/runs/nope/download.csv").status_code == 404


def test_a_formula_in_a_label_is_defused_in_the_csv(web: Web) -> None:
    client, sessions = web
    problem = two_routes()
    problem["locations"][1]["label"] = "=HYPERLINK(1)"
    run_id = store_finished_run(sessions, problem, [[["=HYPERLINK(1)", "B"], ["C", "E"]]])
    assert "'=HYPERLINK(1)" in client.get(f"/runs/{run_id}/download.csv").text


def test_files_read_tells_the_chat_how_to_send_a_file(web: Web) -> None:
    client, _ = web
    csv_reading = client.post("/api/v1/files/read", json={"filename": "s.csv", "text": "label,x,y\nD,0,0\nA,1,2\n"})
    assert csv_reading.status_code == 200 and csv_reading.json()["kind"] == "problem"
    problem = csv_reading.json()["problem"]
    queued = client.post("/api/v1/runs", json={"problem": problem, "options": {"time_limit_s": 1}})
    assert queued.status_code == 202
    bad = client.post("/api/v1/files/read", json={"filename": "s.csv", "text": "just words"})
    assert bad.status_code == 422 and "s.csv" in bad.json()["detail"]
