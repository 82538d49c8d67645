"""The chat's "let the model propose routes too" over the real app and SQLite (no browser): offered only with a
model, the API's 4xx naming options.generators, what the run page's figures get (each generator's cost
history, the first feasible answer beside the final one) and a re-run that asks the model again."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from starlette.exceptions import StarletteDeprecationWarning

from app.config import Settings
from app.main import create_app
from app.pipeline import RunInput
from app.store import repository as repo
from app.store.db import SessionFactory, migrate
from tests.loopback import LOOPBACK
from tests.web.fixtures import store_finished_run, two_routes

with warnings.catch_warnings():
    warnings.simplefilter("ignore", StarletteDeprecationWarning)
    from starlette.testclient import TestClient

Web = tuple[TestClient, SessionFactory]
GOOD = [["A", "B"], ["C", "E"]]  # 16 + 15.83
WORSE = [["A", "C"], ["B", "E"]]  # feasible too (loads 5 and 2), 35.66
OVER = [["A", "B", "C", "E"], []]  # 7 > 5 in one van: infeasible


def _app(folder: Path, **settings: Any) -> Iterator[Web]:
    folder.mkdir()
    url = f"sqlite:///{folder / 'web.db'}"
    migrate(url)
    app = create_app(Settings(database_url=url, **settings), workers=0)
    with TestClient(app, base_url=LOOPBACK) as client:
        yield client, app.state.sessions


@pytest.fixture
def with_model(tmp_path: Path) -> Iterator[Web]:
    """The app with a model configured (never called here: no run is worked on without workers)."""
    yield from _app(tmp_path / "with_model", llm_base_url="http://127.0.0.1:9/v1", llm_model="scripted-model")


@pytest.fixture
def without_model(tmp_path: Path) -> Iterator[Web]:
    yield from _app(tmp_path / "without_model")


def _problem_body(**options: Any) -> dict[str, Any]:
    return {"problem": two_routes(), "options": {"time_limit_s": 1, **options}}


def test_the_option_is_offered_only_with_a_model(with_model: Web, without_model: Web) -> None:
    html = with_model[0].get("/").text
    assert 'id="model-routes"' in html and "Let the model propose routes too" in html
    assert "scripted-model" in html  # the help names the model that will write the routes
    assert with_model[0].get("/").context["page"].model == "scripted-model"
    bare = without_model[0].get("/")
    assert bare.context["page"].model is None
    assert 'id="model-routes"' not in bare.text and "propose routes" not in bare.text


def test_without_a_model_asking_for_its_routes_is_a_422_naming_the_field(without_model: Web) -> None:
    client, sessions = without_model
    for path in ("/api/v1/runs", "/api/v1/solve"):
        response = client.post(path, json=_problem_body(generators=["llm_population"]))
        assert response.status_code == 422, response.text
        problem = response.json()
        assert problem["field"] == "options.generators"
        assert problem["detail"].startswith("options.generators: 'llm_population' need a language model")
    assert repo.list_runs(sessions, cursor=None, limit=10)[0] == []  # nothing was queued
    assert client.post("/api/v1/runs", json=_problem_body()).status_code == 202  # the classical run still is


def test_a_bad_value_is_a_422_naming_the_field(with_model: Web) -> None:
    client, _ = with_model
    response = client.post("/api/v1/runs", json=_problem_body(generators=["gpt-4"]))
    assert response.status_code == 422
    assert response.json()["errors"][0]["field"] == "options.generators[0]"
    response = client.post("/api/v1/runs", json=_problem_body(generators="llm_population"))
    assert response.status_code == 422 and response.json()["errors"][0]["field"] == "options.generators"
    response = client.post("/api/v1/runs", json=_problem_body(generators=["llm_population"], population_size=0))
    assert response.status_code == 422 and response.json()["errors"][0]["field"] == "options.population_size"


def test_the_option_is_stored_with_the_run_and_the_run_page_says_so(with_model: Web) -> None:
    client, sessions = with_model
    created = client.post("/api/v1/runs", json=_problem_body(generators=["llm_population"]))
    assert created.status_code == 202, created.text
    run = repo.get_run(sessions, created.json()["id"])
    assert run is not None
    assert RunInput.model_validate(run.input).options.generators == ["llm_population"]
    page = client.get(f"/runs/{run.id}")
    assert page.context["page"].generators == ["llm_population"]
    assert "asked (llm_population)" in page.text


def _run_asked(sessions: SessionFactory, candidates: list[list[list[str]]]) -> str:
    """A finished run stored as a worker would, its input asking for the model's routes."""
    options = {"time_limit_s": 1, "generators": ["llm_population"], "population_size": 3}
    return store_finished_run(sessions, two_routes(), candidates, options=options)


def test_a_rerun_asks_the_model_again_while_one_is_configured(with_model: Web, without_model: Web) -> None:
    for (client, sessions), expected in ((with_model, ["llm_population"]), (without_model, None)):
        run_id = _run_asked(sessions, [GOOD])
        response = client.post(f"/runs/{run_id}/rerun", data={"time_limit_s": "3"}, follow_redirects=False)
        assert response.status_code == 303
        again = repo.get_run(sessions, response.headers["location"].rsplit("/", 1)[-1])
        assert again is not None
        options = RunInput.model_validate(again.input).options
        assert (options.time_limit_s, options.generators) == (3, expected)
        assert options.population_size == (3 if expected else 4)


def test_view_json_has_each_generators_history_and_the_before_after_pair(without_model: Web) -> None:
    """Candidates alternate construct / local_search (fixtures): construct proposes the broken one and the
    dear one, local_search the cheap one; each generator's line falls where it beat itself, and the pair
    shows the first feasible answer (35.66) beside the final one (31.83)."""
    client, sessions = without_model
    run_id = store_finished_run(sessions, two_routes(), [OVER, WORSE, WORSE, GOOD])
    view = client.get(f"/runs/{run_id}/view.json").json()
    own = {g["generator"]: g for g in view["history"]["generators"]}
    assert list(own) == ["construct", "local_search"]
    assert (own["construct"]["candidates"], own["local_search"]["candidates"]) == (2, 2)
    assert [p["seq"] for p in own["local_search"]["points"]] == [1, 3, None]  # 35.66, then 31.83, to the end
    assert own["local_search"]["points"][-1]["t"] == 0.5 and own["local_search"]["points"][-1]["cost"] < 32
    assert [p["seq"] for p in own["construct"]["points"]] == [2, None]
    pair = view["before_after"]
    assert pair is not None
    assert round(pair["first"]["cost"], 2) == 35.66 and pair["first"]["seq"] == 1
    assert [p["label"] for p in pair["first"]["routes"][0]["points"]] == ["D", "A", "C", "D"]
    assert pair["final"]["cost"] == view["run"]["best"]["total_cost"]
    assert pair["final"]["routes"] == view["routes"]
    assert round(pair["reduction_pct"], 1) == round(100 * (35.66 - 31.83) / 35.66, 1)


def test_no_before_after_pair_when_the_first_feasible_answer_was_the_final_one(without_model: Web) -> None:
    client, sessions = without_model
    for candidates in ([OVER, GOOD, WORSE], [OVER]):
        run_id = store_finished_run(sessions, two_routes(), candidates)
        assert client.get(f"/runs/{run_id}/view.json").json()["before_after"] is None
