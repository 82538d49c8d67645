"""The study (`python -m app eval --study`) on a tiny set made by the same command code: the doc section, the
figures, the measures, the shared run beyond the DP, `make eval`'s path (report --ablation), and the LLM
rows' plumbing against a scripted model on loopback (its numbers prove the plumbing, not a model)."""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from app.cli import main as cli_main
from app.config import get_settings
from app.eval.report import ABLATION_END, ABLATION_START
from app.eval.report import main as report_main
from app.eval.study.figures import Series, line_chart
from app.eval.study.problems import TYPES
from app.eval.study.reference import SET_FILE, problem_of, read_set, write_set
from app.eval.study.run import Answer, Attempt, LlmRunner, measure, run_request
from app.eval.study.section import END, START
from app.llm.breaker import reset_breakers
from app.verify import compile_spec, verify
from tests.llm.scripted import Reply, ScriptedServer


@pytest.fixture(scope="module")
def tiny_set(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Every type at 6 stops, two seeds: the DP proves each best known answer at once."""
    path = tmp_path_factory.mktemp("study") / "set.jsonl"
    write_set(path, 1.0, sizes=(6,))
    return path


@pytest.fixture(scope="module")
def run(tiny_set: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    tmp = tmp_path_factory.mktemp("doc")
    doc, records = tmp / "evaluation.md", tmp / "records.jsonl"
    doc.write_text("# Evaluation\n\nKept text.\n", encoding="utf-8")
    argv = ["eval", "--study", "--set", str(tiny_set), "--doc", str(doc), "--out", str(records), "--time-limit", "0.3"]
    assert cli_main(argv) == 0
    rows = [json.loads(line) for line in records.read_text(encoding="utf-8").splitlines()]
    return {"doc": doc.read_text(encoding="utf-8"), "folder": tmp, "records": rows}


def test_the_tiny_set_is_every_type_proven(tiny_set: Path) -> None:
    references = read_set(tiny_set)
    assert [r.kind for r in references] == [kind for kind in TYPES for _ in (1, 2)]
    assert all(r.proven and r.stops == 6 for r in references)


def test_the_doc_keeps_its_text_and_gains_the_table(run: dict[str, Any]) -> None:
    doc = run["doc"]
    assert doc.startswith("# Evaluation\n\nKept text.\n") and START in doc and END in doc
    header = next(line for line in doc.splitlines() if line.startswith("| generator | problem type | stops |"))
    assert "average cost reduction" in header and "gap to best known" in header
    rows = [line for line in doc.splitlines() if re.match(r"^\| [^|]+ \| [^|]+ \| 6 \|", line)]
    assert len(rows) == 6 * 4  # generator x problem type at one size
    llm = [row for row in rows if row.startswith(("| LLM ", "| portfolio, then LLM population"))]
    assert len(llm) == 3 * 4 and all("not measured" in row for row in llm)
    assert all("- (one shot)" in row for row in rows if row.startswith("| construction heuristic |"))
    assert "| portfolio as shipped | TSP | 6 | 2 | 2/2 (100%) | 2/2 (100%) |" in doc


def test_the_figures_are_written_beside_the_doc_and_shown(run: dict[str, Any]) -> None:
    for name in ("study-validity.svg", "study-gap.svg"):
        svg = (run["folder"] / name).read_text(encoding="utf-8")
        assert svg.startswith("<svg") and "portfolio as shipped" in svg and "<circle" in svg
        assert f"]({name})" in run["doc"]


def test_no_answer_beats_a_proven_optimum_and_the_shipped_portfolio_reaches_it(run: dict[str, Any]) -> None:
    for record in run["records"]:
        for name, attempt in record["attempts"].items():
            final = attempt["final"]
            if final and final["cost"] is not None:
                assert final["cost"] >= record["best_cost"] - 1e-6, (record["id"], name)
        shipped = record["attempts"]["portfolio"]
        assert shipped["final"]["cost"] == pytest.approx(record["best_cost"])  # the DP proves 6 stops
        assert shipped["first"]["generator"] == "exact" and shipped["shared"] is None


def test_the_construction_is_one_shot(run: dict[str, Any]) -> None:
    for record in run["records"]:
        attempt = record["attempts"]["construction"]
        assert attempt["first"] == attempt["final"] and attempt["candidates"] == 1


def test_beyond_the_dp_the_shipped_run_is_the_one_without_it() -> None:
    reference = next(r for r in read_set(SET_FILE) if r.id == "one_depot-15-s1")
    record = run_request(reference, 0.3, None)
    shared = record.attempts["portfolio"]
    assert shared.shared == "portfolio_no_dp" and shared.final == record.attempts["portfolio_no_dp"].final
    assert record.attempts["llm"].status == "not measured"
    assert shared.final is not None and shared.final.feasible


def _attempt(first: float | None, first_feasible: float | None, final: float | None) -> Attempt:
    def answer(cost: float | None) -> Answer | None:
        return None if cost is None else Answer(cost >= 0, cost if cost >= 0 else None, "g")

    return Attempt("g", first=answer(first), first_feasible=answer(first_feasible), final=answer(final))


def test_the_measures_follow_the_papers_definitions() -> None:
    pairs = [
        (_attempt(-1, 120.0, 100.0), 100.0),  # first answer broken; iteration 120 -> 100, at the best known
        (_attempt(80.0, 80.0, 80.0), 50.0),  # valid at once, no improvement, 60% above the best known
        (Attempt("g", status="not measured"), 10.0),  # does not count
    ]
    m = measure(pairs)
    assert (m.runs, m.valid_first, m.valid_verified, m.costed, m.improved) == (2, 1, 2, 2, 1)
    assert m.cost_first_feasible == pytest.approx(100.0) and m.cost_final == pytest.approx(90.0)
    assert m.reduction == pytest.approx(0.10)
    assert m.gap == pytest.approx(0.30) and m.gap_first == pytest.approx((0.2 + 0.6) / 2)


def test_a_chart_draws_a_marker_per_value_and_skips_missing_ones() -> None:
    svg = line_chart("t", "x", "y", [1, 2, 3], [Series("a", "#000", [1.0, None, 3.0]), Series("b", "#111", [2.0] * 3)])
    assert svg.count("<circle") == 5 and svg.count("<polyline") == 2 and ">a</text>" in svg


def test_make_evals_report_runs_the_study_and_keeps_the_ablation(tiny_set: Path, tmp_path: Path) -> None:
    doc = tmp_path / "evaluation.md"
    doc.write_text(f"# Evaluation\n\n{ABLATION_START}\nkept ablation\n{ABLATION_END}\n", encoding="utf-8")
    argv = ["--out", str(doc), "--ablation", "--study-file", str(tiny_set), "--time-limit", "0.2"]
    assert report_main(argv) == 0
    text = doc.read_text(encoding="utf-8")
    assert "kept ablation" in text and text.index(ABLATION_END) < text.index(START) < text.index(END)
    assert (tmp_path / "study-gap.svg").exists()
    assert report_main(["--out", str(doc)]) == 0  # without --ablation both sections are kept as they are
    again = doc.read_text(encoding="utf-8")
    assert again[again.index(START) :] == text[text.index(START) :]


# --- the LLM rows' plumbing ---------------------------------------------------------------------------


class TourModel:
    """A scripted route writer for one plain tour: it first leaves out the last stop, then (told so) visits
    every stop in listed order, then (asked to improve) gives the tour it was handed as the best."""

    def __init__(self, best: list[str]) -> None:
        self.best = best

    def __call__(self, body: dict[str, Any], number: int) -> Reply:
        messages = body["messages"]
        stops = re.search(r"Stops to visit: (.*)\.", messages[1]["content"])
        assert stops is not None
        listed = stops.group(1).split(", ")
        last = messages[-1]["content"]
        if len(messages) == 2:
            route = listed[:-1]
        elif last.startswith("Earlier candidates"):
            route = self.best
        else:
            route = listed
        return Reply("Route 1: " + " -> ".join(["D", *route, "D"]))


@pytest.fixture
def model_env(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    reset_breakers()
    get_settings.cache_clear()
    yield
    get_settings.cache_clear()
    reset_breakers()


def test_the_llm_rows_measure_first_answer_repair_and_self_comparison(
    tiny_set: Path, monkeypatch: pytest.MonkeyPatch, model_env: None
) -> None:
    reference = read_set(tiny_set)[0]
    assert reference.kind == "tsp"
    with ScriptedServer(TourModel(reference.routes[0])) as model:
        monkeypatch.setenv("ROUTEWRIGHT_LLM_BASE_URL", model.url)
        monkeypatch.setenv("ROUTEWRIGHT_LLM_MODEL", "scripted")
        monkeypatch.setenv("ROUTEWRIGHT_LLM_BUDGET_S", "10")
        get_settings.cache_clear()
        runner = LlmRunner(get_settings())
        record = run_request(reference, 1.0, runner)
    attempt = record.attempts["llm"]  # it runs first: the first requests are its own
    assert attempt.status == "run" and attempt.model_calls >= 3
    sampled = [r for r in model.requests if r.body.get("temperature") == 0.7]
    population, hybrid = record.attempts["llm_population"], record.attempts["llm_hybrid"]
    assert len(model.requests) == attempt.model_calls + len(sampled)  # the product's generator sets none
    assert population.model_calls == len(sampled) > 0 and population.final and population.final.feasible
    assert hybrid.model_calls == 0 and hybrid.model_improved is None  # the DP's proof ended it first
    assert attempt.first is not None and not attempt.first.feasible  # the first answer misses a stop
    assert "never visited" in model.requests[1].body["messages"][-1]["content"]  # violations went back in words
    problem = compile_spec(problem_of(reference).spec)
    listed = verify(problem, [list(problem.stops)]).cost
    assert attempt.first_feasible is not None and attempt.first_feasible.cost == pytest.approx(listed)
    assert attempt.final is not None and attempt.final.cost == pytest.approx(reference.best_cost)
    assert measure([(attempt, reference.best_cost)]).improved == (1 if listed > reference.best_cost + 1e-9 else 0)


def test_the_hybrid_counts_a_model_candidate_only_when_it_beats_the_solvers() -> None:
    from app.eval.study.run import model_improved
    from app.solve.types import Candidate

    problem = compile_spec(problem_of(read_set(SET_FILE)[0]).spec)
    stops = list(problem.stops)
    good, poor = [stops], [list(reversed(stops[:2])) + stops[2:]]
    ordered = sorted((good, poor), key=lambda routes: verify(problem, routes).cost)

    def candidate(generator: str, routes: list[list[str]]) -> Candidate:
        return Candidate(
            routes=routes, generator=generator, iteration=0, elapsed_s=0.0, verdict=verify(problem, routes)
        )

    cheap, dear = ordered
    assert verify(problem, cheap).cost < verify(problem, dear).cost
    assert model_improved([candidate("tsp", dear), candidate("llm_population", cheap)]) is True
    assert model_improved([candidate("tsp", cheap), candidate("llm_population", dear)]) is False
    assert model_improved([candidate("llm_population", cheap), candidate("tsp", dear)]) is None  # never after


def test_a_missing_set_file_is_an_error_not_an_empty_study(tmp_path: Path) -> None:
    from app.eval.study.run import run_study

    with pytest.raises(FileNotFoundError, match="--study-set"):
        run_study(tmp_path / "absent.jsonl", 0.1)
