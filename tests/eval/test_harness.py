"""The evaluation harness: input forms, answer lines, crash isolation, and an end-to-end run over a few dev
cases (tests/data/nl) with the real pipeline, scored with the cases' own ground truth."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from app.eval.cases import turns_of
from app.eval.cli import main
from app.eval.harness import answer, run_cases
from app.problem.spec import ProblemSpec
from app.result import BestAnswer, RouteResult, RunOutcome, RunStatus

CASES = Path(__file__).resolve().parents[1] / "data" / "nl" / "cases.jsonl"
SHARED_CHECKER = Path(__file__).resolve().parents[3] / "shared" / "nl-cases" / "check.py"


def _fake_solver(spec: ProblemSpec, time_limit_s: float) -> RunOutcome:
    """Visits the stops in listed order on route 1 (enough to test the answer's shape)."""
    ends = spec.routes.ends(0)
    stops = [ends.start, *spec.stop_labels()] + ([ends.end] if ends.end else [])
    route = RouteResult(stops=stops, cost=1.0)
    best = BestAnswer(routes=[route], total_cost=1.0, feasible=True, violations=[], optimal=False, unassigned=[])
    return RunOutcome(status=RunStatus.succeeded, best=best)


def test_turns_of_reads_text_or_turns() -> None:
    assert turns_of({"id": "a", "text": "hi"}) == ["hi"]
    assert turns_of({"id": "a", "turns": ["one", "two"], "text": "ignored"}) == ["one", "two"]
    assert turns_of({"id": "a"}) == [""]


def test_answer_line_has_every_field() -> None:
    line = answer({"id": "x", "text": "Tour from Depot.\nDepot (0,0)\nA (1,1)\nB (2,2)", "extra": 1}, 1.0, _fake_solver)
    assert line["outcome"] == "solved" and line["routes"] == [["Depot", "A", "B", "Depot"]]
    assert set(line) >= {"id", "outcome", "routes", "total_cost", "pathway", "template"}


def test_questions_and_errors_become_outcomes() -> None:
    assert answer({"id": "q", "text": ""}, 1.0, _fake_solver)["outcome"] == "clarify"
    assert answer({"id": "e", "text": "qwrtzp xkcd vbnm"}, 1.0, _fake_solver)["outcome"] == "error"


def test_a_crashing_solver_is_that_case_s_error() -> None:
    def broken(spec: ProblemSpec, time_limit_s: float) -> RunOutcome:
        raise RuntimeError("boom")

    line = answer({"id": "x", "text": "Tour from Depot.\nDepot (0,0)\nA (1,1)"}, 1.0, broken)
    assert line["outcome"] == "error" and "boom" in line["message"]


def test_main_writes_one_line_per_case_and_exits_0(tmp_path: Path) -> None:
    cases = tmp_path / "cases.jsonl"
    cases.write_text('{"id": "a", "text": ""}\nnot json\n{"id": "b", "turns": ["x", "y"]}\n')
    out = tmp_path / "answers.jsonl"
    assert run_cases(cases, out, 0.5, _fake_solver) == 3
    assert [json.loads(line)["id"] for line in out.read_text().splitlines()] == ["a", "line-2", "b"]
    assert main([str(tmp_path / "missing.jsonl"), "--out", str(out)]) == 2


def _route_cost(case: dict, routes: list[list[str]]) -> float:
    """The answer's objective from the case's own coordinates (euclidean or R = 6371 km)."""
    where = {loc["label"].casefold(): loc for loc in case["locations"]}

    def dist(a: str, b: str) -> float:
        p, q = where[a.casefold()], where[b.casefold()]
        if case["metric"] == "euclidean":
            return math.dist((p["x"], p["y"]), (q["x"], q["y"]))
        la1, lo1, la2, lo2 = map(math.radians, (p["lat"], p["lon"], q["lat"], q["lon"]))
        h = math.sin((la2 - la1) / 2) ** 2 + math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2
        return 2 * 6371.0 * math.asin(math.sqrt(min(1.0, h)))

    lengths = [sum(dist(a, b) for a, b in zip(r, r[1:], strict=False)) for r in routes]
    return max(lengths) if case["expect"]["objective"] == "max_route_length" else sum(lengths)


@pytest.fixture(scope="module")
def solved(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The harness run once over tests/data/nl with the real pipeline (1 s per case)."""
    pytest.importorskip("app.solve.portfolio", reason="the solver portfolio is not installed")
    out = tmp_path_factory.mktemp("eval") / "answers.jsonl"
    run_cases(CASES, out, 1.0)
    return out


def test_end_to_end_over_dev_cases(solved: Path) -> None:
    out = solved
    cases = {c["id"]: c for c in map(json.loads, CASES.read_text().splitlines())}
    answers = {a["id"]: a for a in map(json.loads, out.read_text().splitlines())}
    assert set(answers) == set(cases)
    for case_id, case in cases.items():
        want = case["expect"].get("outcome", "solved")
        got = answers[case_id]
        if want in ("error", "clarify"):
            assert got["outcome"] in [want, *case["expect"].get("also_accept", [])], case_id
            continue
        assert got["outcome"] == "solved", (case_id, got.get("message"))
        cost = _route_cost(case, got["routes"])
        assert cost <= case["optimal_cost"] * 1.01 + 1e-6, (case_id, cost, case["optimal_cost"])


def test_shared_checker_agrees_when_present(solved: Path) -> None:
    if not SHARED_CHECKER.exists():
        pytest.skip("../shared/nl-cases/check.py is not here (the shared folder is optional)")
    import subprocess
    import sys

    out = solved
    result = subprocess.run(
        [sys.executable, str(SHARED_CHECKER), str(CASES), str(out)], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip().splitlines()[-1].endswith(" 0 failed"), result.stdout
