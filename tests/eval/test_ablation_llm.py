"""The ablation end to end against a real chat-completions server on loopback: `python -m app eval --ablation`
with ROUTEWRIGHT_LLM_BASE_URL pointing at a scripted model whose plan fixes every number of the report."""

from __future__ import annotations

import json
from collections.abc import Iterator

import pytest

from app.cli import main as cli_main
from app.config import get_settings
from app.llm.breaker import reset_breakers
from tests.eval.ablation_model import (
    DPD_BEST,
    LLM_CASES,
    MD1_FIXED,
    TSP_BEST,
    TSP_FIRST,
    AblationModel,
    load_cases,
    route_cost,
)
from tests.llm.scripted import ScriptedServer


@pytest.fixture(scope="module")
def cases() -> list[dict]:
    return load_cases(LLM_CASES)


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory, cases: list[dict]) -> Iterator[dict]:
    """The CLI run once against the scripted model: the doc, the records and the requests the model got."""
    tmp = tmp_path_factory.mktemp("ablation")
    path = tmp / "cases.jsonl"
    path.write_text("".join(json.dumps(c) + "\n" for c in cases), encoding="utf-8")
    doc, records = tmp / "evaluation.md", tmp / "records.jsonl"
    doc.write_text("# Evaluation\n\nKept text.\n", encoding="utf-8")
    reset_breakers()
    with ScriptedServer(AblationModel(cases)) as model, pytest.MonkeyPatch.context() as env:
        env.setenv("ROUTEWRIGHT_LLM_BASE_URL", model.url)
        env.setenv("ROUTEWRIGHT_LLM_MODEL", "scripted")
        env.setenv("ROUTEWRIGHT_LLM_BUDGET_S", "10")
        get_settings.cache_clear()
        try:
            argv = ["eval", str(path), "--ablation", "--doc", str(doc), "--out", str(records), "--time-limit", "5"]
            assert cli_main(argv) == 0
        finally:
            get_settings.cache_clear()
            reset_breakers()
    rows = [json.loads(line) for line in records.read_text(encoding="utf-8").splitlines()]
    yield {"doc": doc.read_text(encoding="utf-8"), "records": {r["id"]: r for r in rows}, "requests": model.requests}


def test_every_case_is_read_by_the_model_and_runs(study: dict) -> None:
    records = study["records"]
    assert list(records) == list(LLM_CASES)
    for record in records.values():
        assert record["status"] == "run", record
        assert record["interpreter"] == "llm"
    assert {r["id"]: r["template"] for r in records.values()} == {
        "dev-tsp-01": "tsp",
        "dev-md1-01": "multi_day_one_depot",
        "dev-dpd-01": "multi_day_depot_per_day",
        "dev-ml-03": "max_route_length",
    }


def test_the_arms_follow_the_script(study: dict, cases: list[dict]) -> None:
    records, by_id = study["records"], {c["id"]: c for c in cases}
    first = {i: r["first"]["feasible"] for i, r in records.items()}
    assert first == {"dev-tsp-01": True, "dev-md1-01": False, "dev-dpd-01": True, "dev-ml-03": False}
    assert "H is never visited" in " ".join(records["dev-md1-01"]["first"]["violations"])
    refined = {i: r["refined"]["feasible"] for i, r in records.items()}
    assert refined == {"dev-tsp-01": True, "dev-md1-01": True, "dev-dpd-01": True, "dev-ml-03": False}
    tsp = records["dev-tsp-01"]
    assert tsp["verified"]["cost"] == pytest.approx(route_cost(by_id["dev-tsp-01"], TSP_FIRST))
    assert tsp["refined"]["cost"] == pytest.approx(route_cost(by_id["dev-tsp-01"], TSP_BEST))
    md1, md1_cost = records["dev-md1-01"], route_cost(by_id["dev-md1-01"], MD1_FIXED)
    assert md1["verified"]["cost"] == md1["refined"]["cost"] == pytest.approx(md1_cost)
    # model calls: one for the first answer; until the first feasible one; all 3 repair + 2 improve rounds
    calls = {i: tuple(r[arm]["model_calls"] for arm in ("first", "verified", "refined")) for i, r in records.items()}
    assert calls == {"dev-tsp-01": (1, 1, 5), "dev-md1-01": (1, 2, 5), "dev-dpd-01": (1, 1, 5), "dev-ml-03": (1, 3, 3)}
    assert len(study["requests"]) == 29 + 2 * len(records)  # and match + fill per case


def test_the_feedback_names_the_missing_city(study: dict) -> None:
    repairs = [
        r.body["messages"][-1]["content"]
        for r in study["requests"]
        if r.body["messages"][0]["content"].startswith("You plan routes")
        and "Stops to visit: A, B, C, D, E, F, G, H." in r.body["messages"][1]["content"]
        and r.body["messages"][-1]["content"].startswith("Your solution breaks")
    ]
    assert len(repairs) == 2  # the verified and the refined arm; the first arm never gets feedback
    assert all("H is never visited" in text for text in repairs)


def test_the_report_has_the_numbers_the_script_implies(study: dict, cases: list[dict]) -> None:
    by_id = {c["id"]: c for c in cases}
    tsp_first, tsp_best = route_cost(by_id["dev-tsp-01"], TSP_FIRST), route_cost(by_id["dev-tsp-01"], TSP_BEST)
    md1, dpd = route_cost(by_id["dev-md1-01"], MD1_FIXED), route_cost(by_id["dev-dpd-01"], DPD_BEST)
    without, with_ = (tsp_first + md1 + dpd) / 3, (tsp_best + md1 + dpd) / 3
    reduction = 100 * (without - with_) / without
    doc = study["doc"]
    assert doc.startswith("# Evaluation\n\nKept text.\n")
    assert "**Valid solutions: 2/4 (50.0%) without verification, 3/4 (75.0%) with verification**" in doc
    assert (
        f"| **all** | 4 | 2/4 (50.0%) | 3/4 (75.0%) | {without:.2f} | {with_:.2f} | {reduction:.2f}% | 1/3 (33.3%) |"
    ) in doc
    tsp_reduction = 100 * (tsp_first - tsp_best) / tsp_first
    row = f"| tsp | 1 | 1/1 (100.0%) | 1/1 (100.0%) | {tsp_first:.2f} | {tsp_best:.2f} | {tsp_reduction:.2f}% |"
    assert row in doc
    assert "| multi_day_one_depot | 1 | 0/1 (0.0%) | 1/1 (100.0%) |" in doc
    assert "| max_length | 1 | 0/1 (0.0%) | 0/1 (0.0%) | - | - | - | - |" in doc
    assert "| max_route_length | 1 | 0/1 (0.0%) | 0/1 (0.0%) |" in doc  # the per-template table
    assert "Interpreter: LLM (scripted)" in doc and "29 model calls in the arms" in doc
