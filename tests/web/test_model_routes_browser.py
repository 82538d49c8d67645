"""'Let the model propose routes too' end to end: Debian's chromium on the chat page of `python -m app serve`,
whose worker talks to a scripted OpenAI-compatible model on loopback (tests/llm/scripted.py).

The model reads the tsp template's example request as a competent model would, then breeds routes: its
seeds are a tour that misses G, the tour in label order (feasible, dear) and one that visits A twice; the
first "improve" of round 1 is a cheaper tour, the first of round 2 the optimum, every other offspring visits
A twice. So the first feasible answer is the model's dear seed, and the final one a later round's optimum.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from sqlalchemy import create_engine, text

from app.library.loader import get_template
from app.verify import compile_spec, verify
from tests.api.conftest import LiveServer, serving
from tests.llm.scripted import Reply, ScriptedServer, competent, purpose_of
from tests.web.browser import NetworkGuard, missing

pytestmark = pytest.mark.skipif(missing() is not None, reason=missing() or "")

TEMPLATE = get_template("tsp")
PROBLEM = compile_spec(TEMPLATE.example_spec)
STOPS = list(PROBLEM.stops)
DEAR = STOPS  # label order: feasible, 43.25
MID = ["A", "F", "E", "C", "B", "G"]
BEST = list(min(itertools.permutations(STOPS), key=lambda r: verify(PROBLEM, [list(r)]).cost))
BUDGET_S = 6.0  # ROUTEWRIGHT_LLM_BUDGET_S of the server: all model work of one run
SLOW_S = 2.0  # how long each route answer takes in the budget test


def cost(routes: list[str]) -> float:
    return verify(PROBLEM, [routes]).cost


def tour(stops: list[str]) -> str:
    return "Route 1: " + " -> ".join(["Depot", *stops, "Depot"])


class Model:
    """The scripted model (see the module's docstring); `slow` makes every route answer take SLOW_S."""

    def __init__(self) -> None:
        self.reads = competent()
        self.seeds = 0
        self.bred = 0
        self.slow = False

    def reset(self, slow: bool = False) -> None:
        self.seeds, self.bred, self.slow = 0, 0, slow

    def __call__(self, body: dict[str, Any], number: int) -> Reply:
        if purpose_of(body) != "routes":
            return self.reads(body, number)
        delay = SLOW_S if self.slow else 0.0
        if len(body["messages"]) == 2:  # a seed: the formulation alone
            self.seeds += 1
            seed = [STOPS[:-1], DEAR, ["A", *STOPS], STOPS[:-1]][(self.seeds - 1) % 4]
            return Reply(tour(seed), delay_s=delay)
        self.bred += 1
        first_of_round = (self.bred - 1) % 4 == 0 and "Improve candidate 1" in body["messages"][-1]["content"]
        round_number = (self.bred - 1) // 4 + 1
        if first_of_round and round_number in (1, 2):
            return Reply(tour(MID if round_number == 1 else BEST), delay_s=delay)
        return Reply(tour(["A", *STOPS]), delay_s=delay)


@pytest.fixture(scope="module")
def model() -> Iterator[tuple[Model, ScriptedServer]]:
    script = Model()
    with ScriptedServer(script) as server:
        yield script, server


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory, model: tuple[Model, ScriptedServer]) -> Iterator[LiveServer]:
    """The module's server (conftest's `page` guards it), with the scripted model configured."""
    env = {
        "ROUTEWRIGHT_LLM_BASE_URL": model[1].url,
        "ROUTEWRIGHT_LLM_MODEL": "scripted",
        "ROUTEWRIGHT_LLM_BUDGET_S": str(BUDGET_S),
    }
    with serving(tmp_path_factory.mktemp("model") / "routewright.db", env=env) as live:
        yield live


def _ask_in_the_chat(page: Any, server: LiveServer, time_limit_s: float, model_routes: bool) -> str:
    """Type the tsp example into the chat, tick the option (or not), send; the finished run's id."""
    page.goto(server.url + "/")
    page.fill("#message", TEMPLATE.example_request)
    page.fill("#time-limit", str(time_limit_s))
    if model_routes:
        page.get_by_label("Let the model propose routes too").check()
    page.focus("#message")
    page.keyboard.press("Enter")
    card = page.locator(".run-card").last
    card.wait_for()
    deadline = time.monotonic() + 90
    while card.get_attribute("data-status") in (None, "queued", "running"):
        assert time.monotonic() < deadline, "the run did not finish"
        time.sleep(0.2)
    assert card.get_attribute("data-status") == "succeeded", card.text_content()
    return str(card.get_attribute("data-run-id"))


def _route_requests(server: ScriptedServer, since: int) -> list[Any]:
    return [r for r in server.requests[since:] if purpose_of(r.body) == "routes"]


def _llm_calls(server: LiveServer, run_id: str) -> list[dict[str, Any]]:
    engine = create_engine(server.database_url)
    try:
        with engine.connect() as connection:
            query = text("SELECT purpose, error, temperature FROM llm_calls WHERE run_id = :run ORDER BY id")
            return [dict(row._mapping) for row in connection.execute(query, {"run": run_id})]
    finally:
        engine.dispose()


def test_the_model_breeds_routes_the_verifier_keeps_its_later_improvement_and_the_page_draws_it(
    page: Any, server: LiveServer, model: tuple[Model, ScriptedServer]
) -> None:
    script, scripted = model
    assert cost(DEAR) > cost(MID) > cost(BEST)
    script.reset()
    before = len(scripted.requests)
    run_id = _ask_in_the_chat(page, server, time_limit_s=8, model_routes=True)

    routes = _route_requests(scripted, before)
    bred = [r.body["messages"][-1]["content"] for r in routes if len(r.body["messages"]) > 2]
    assert len(routes) - len(bred) == 4 and len(bred) >= 8  # four seeds, then at least two rounds of four
    assert "G is never visited" in bred[0]  # a broken seed's violation, in the verifier's words
    assert f"feasible, cost {cost(DEAR):.2f}" in bred[0]
    assert bred[4].index(f"feasible, cost {cost(MID):.2f}") < bred[4].index(f"feasible, cost {cost(DEAR):.2f}")
    with httpx.Client(base_url=server.url, timeout=30) as client:
        document = client.get(f"/api/v1/runs/{run_id}").json()
        candidates = client.get(f"/api/v1/runs/{run_id}/candidates", params={"limit": 200}).json()["items"]
    best = document["best"]
    assert best["generator"] == "llm_population" and abs(best["total_cost"] - cost(BEST)) < 1e-9
    ours = [c for c in candidates if c["generator"] == "llm_population"]
    kept = next(c for c in ours if abs(c["cost"] - best["total_cost"]) < 1e-9 and c["feasible"])
    assert kept["iteration"] == 2  # round 2's improvement is the answer,
    assert any(c["iteration"] > 2 and not c["feasible"] for c in ours)  # though round 3 proposed worse
    assert candidates[0]["generator"] == "llm_population"  # the model's routes came first, then the solvers'
    assert {c["generator"] for c in candidates} - {"llm_population"}
    calls = _llm_calls(server, run_id)
    assert [c["purpose"] for c in calls][:2] == ["interpret.match", "interpret.fill"]
    assert {c["temperature"] for c in calls if c["purpose"].startswith("generate.population")} == {0.7}

    page.locator(".run-card").last.get_by_role("link", name="Details, every candidate and downloads").click()
    page.wait_for_url(f"**/runs/{run_id}")
    assert page.locator("#fact-generators").text_content() == "asked (llm_population)"
    history = page.locator("#history-figure")
    history.locator("svg.main-svg").first.wait_for()
    lines = history.evaluate(
        "gd => gd.data.filter(t => t.meta && t.meta.history)"
        ".map(t => ({name: t.name, color: t.line.color, costs: t.y}))"
    )
    by_name = {line["name"]: line for line in lines}
    assert "llm_population" in by_name and len(by_name) >= 2  # the model's line and the solvers'
    assert len({line["color"] for line in lines}) == len(lines)  # each generator in its own colour
    costs = by_name["llm_population"]["costs"]
    assert [round(c, 2) for c in costs[:3]] == [round(cost(x), 2) for x in (DEAR, MID, BEST)]
    legend = history.locator(".legend .traces text.legendtext").all_text_contents()
    assert "llm_population" in legend and "Best feasible" in legend

    pair = page.locator("#before-after")
    assert pair.is_visible()
    first_caption = page.locator("#first-caption").text_content() or ""
    final_caption = page.locator("#final-caption").text_content() or ""
    assert f"cost {cost(DEAR):.6g}," in first_caption and "llm_population" in first_caption, first_caption
    assert f"cost {cost(BEST):.6g}" in final_caption, final_caption
    for which, stops in (("first", DEAR), ("final", BEST)):
        figure = page.locator(f"#{which}-figure")
        figure.locator("svg.main-svg").first.wait_for()
        drawn = figure.evaluate("gd => gd.data.filter(t => t.meta && t.meta.route).map(t => t.x.length)")
        assert drawn == [len(stops) + 2]  # one route, depot to depot
        title = figure.evaluate("gd => gd.layout.title.text")
        assert title.endswith(f"cost {cost(stops):.6g}"), title  # as RW.num writes it
        assert page.locator(f"#{which}-routes li").all_text_contents() == [
            "Route 1: " + " → ".join(["Depot", *stops, "Depot"])
        ]


def test_without_the_option_the_model_writes_no_routes(
    page: Any, server: LiveServer, model: tuple[Model, ScriptedServer]
) -> None:
    script, scripted = model
    script.reset()
    before = len(scripted.requests)
    run_id = _ask_in_the_chat(page, server, time_limit_s=2, model_routes=False)
    assert _route_requests(scripted, before) == [] and len(scripted.requests) > before  # it only read the request
    page.goto(f"{server.url}/runs/{run_id}")
    page.locator("#history-figure svg.main-svg").first.wait_for()
    assert page.locator("#fact-generators").count() == 0
    assert "llm_population" not in page.locator("#history-figure").evaluate("gd => gd.data.map(t => t.name)")


def test_the_budget_holds_when_the_model_is_slow(
    page: Any, server: LiveServer, model: tuple[Model, ScriptedServer]
) -> None:
    """Every route answer takes SLOW_S: within ROUTEWRIGHT_LLM_BUDGET_S the model is asked for at most
    BUDGET_S // SLOW_S + 1 of the 16 answers its rounds would ask for, the call the budget cut is stored with
    its error, and the solvers answer."""
    script, scripted = model
    script.reset(slow=True)
    before = len(scripted.requests)
    run_id = _ask_in_the_chat(page, server, time_limit_s=14, model_routes=True)  # half of it is over BUDGET_S
    routes = _route_requests(scripted, before)
    assert 1 <= len(routes) <= int(BUDGET_S // SLOW_S) + 1 < 16
    assert all(len(r.body["messages"]) == 2 for r in routes)  # no time was left to breed
    calls = [c for c in _llm_calls(server, run_id) if c["purpose"].startswith("generate.population")]
    assert len(calls) == len(routes) and calls[-1]["error"] and "deadline" in calls[-1]["error"]
    with httpx.Client(base_url=server.url, timeout=30) as client:
        document = client.get(f"/api/v1/runs/{run_id}").json()
    assert document["best"]["feasible"] and abs(document["best"]["total_cost"] - cost(BEST)) < 1e-9
    assert document["best"]["generator"] != "llm_population"


def test_the_option_is_offered_only_with_a_model(browser: Any, page: Any, server: LiveServer, tmp_path: Path) -> None:
    """The page with a model shows the option with its help; a server without one does not offer it."""
    page.goto(server.url + "/")
    option = page.get_by_label("Let the model propose routes too")
    assert option.is_visible() and not option.is_checked()
    assert "the model (scripted)" in (page.locator("#model-routes-help").text_content() or "")
    with serving(tmp_path / "bare.db") as bare:
        guard = NetworkGuard(bare.url)
        context = browser.new_context()
        context.route("**/*", guard.handle)
        try:
            tab = context.new_page()
            tab.goto(bare.url + "/")
            tab.locator("#message").wait_for()
            assert tab.locator("#model-routes").count() == 0
            assert tab.get_by_text("propose routes").count() == 0
            answer = tab.evaluate(
                "() => fetch('/api/v1/runs', {method: 'POST', headers: {'Content-Type': 'application/json'},"
                " body: JSON.stringify({message: 'x', options: {generators: ['llm_population']}})})"
                ".then(r => r.json().then(b => [r.status, b.field]))"
            )
        finally:
            context.close()
        assert guard.blocked == []
    assert answer == [422, "options.generators"]
