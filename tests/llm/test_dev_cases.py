"""The shared dev cases through the pipeline with a scripted model: a competent one must do at least as well as
the built-in interpreter under check.py's rule, and one making the paper's typical mistakes must never get an
unverified or silently wrong answer through."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from app.interpret.builtin import interpret
from app.pipeline import RunOutcome
from app.problem.spec import ProblemSpec
from app.solve.types import Candidate
from app.verify import compile_spec, verify
from tests.llm.cases import DATA, answer_line, load_cases, run_case, score, turns
from tests.llm.conftest import CallLog
from tests.llm.dev_models import blundering_for, competent_for, mistake_of
from tests.llm.scripted import ScriptedServer, purpose_of

SHARED = Path(__file__).resolve().parents[3] / "shared" / "nl-cases"


def test_the_copied_cases_and_scorer_match_the_shared_originals() -> None:
    if not SHARED.is_dir():
        pytest.skip("../shared/nl-cases is not here (the copies in tests/llm/data stand alone)")
    assert (DATA / "dev.jsonl").read_text() == (SHARED / "dev.jsonl").read_text()
    lines = (DATA / "check.py").read_text().splitlines(keepends=True)
    assert lines[0] == "# ruff: noqa\n" and "".join(lines[3:]) == (SHARED / "check.py").read_text()


def _builtin_refuses(case: dict[str, Any]) -> bool:
    """The built-in interpreter's own error (a refusal or a proven conflict) is final: no model is asked."""
    return interpret(turns(case)).error is not None


def test_a_competent_model_passes_the_dev_cases_at_least_as_well_as_the_builtin(
    model_at: Callable[..., None],
) -> None:
    cases = load_cases()
    builtin = {c["id"]: run_case(c)[0] for c in cases}  # no model configured yet
    assert {o.interpreter for o in builtin.values()} == {"builtin"}
    logs = {c["id"]: CallLog() for c in cases}
    with ScriptedServer(competent_for(cases)) as server:
        model_at(server.url)
        llm = {c["id"]: run_case(c, logs[c["id"]])[0] for c in cases}
    builtin_passed = {c["id"] for c in cases if score(c, answer_line(c, builtin[c["id"]]))[0]}
    llm_failures = {c["id"]: score(c, answer_line(c, llm[c["id"]])) for c in cases}
    llm_passed = {case_id for case_id, (ok, _) in llm_failures.items() if ok}
    assert len(llm_passed) >= len(builtin_passed), {k: v for k, v in llm_failures.items() if not v[0]}
    for case in cases:
        outcome, log = llm[case["id"]], logs[case["id"]]
        if _builtin_refuses(case):
            assert outcome.interpreter == "builtin" and not log, case["id"]
            continue
        assert outcome.interpreter == "llm", (case["id"], outcome.notes, outcome.reply)
        assert [c["purpose"] for c in log][0] == "interpret.match" and all(c["error"] is None for c in log)
        asked = outcome.status == "needs_input"
        assert len(log) == (1 if asked else 2), (case["id"], [c["purpose"] for c in log])
    assert len(server.requests) == sum(len(log) for log in logs.values())


def _recheck(outcome: RunOutcome) -> bool:
    """The verifier's verdict on the answer's routes, rebuilt from the document (stops between the ends)."""
    problem = outcome.problem
    assert isinstance(problem, ProblemSpec) and outcome.best is not None
    routes = []
    for index, route in enumerate(outcome.best["routes"]):
        ends = problem.routes.ends(min(index, problem.route_slots() - 1))
        stops = route["stops"][1:]
        routes.append(stops[:-1] if ends.end is not None and stops else stops)
    return verify(compile_spec(problem), routes).feasible


CAUGHT_BY = {
    "missing city": "disagree on the places",
    "wrong depot": "disagree on the depots",
    "wrong count": "disagree on the number of routes",
}


def _reported(outcome: RunOutcome) -> bool:
    """Does the result say the answer may not be the request's: not solved, infeasible, or readings disagree?"""
    infeasible = outcome.best is not None and not outcome.best["feasible"]
    return outcome.status != "succeeded" or infeasible or any("disagree" in n for n in outcome.notes)


def test_a_model_making_the_papers_mistakes_never_gets_a_wrong_answer_through_unreported(
    model_at: Callable[..., None],
) -> None:
    """Missing, repeated cities, wrong depots and counts, in the interpretation and in the routes the model
    writes: every answer is verified, and every answer that is wrong for the request says so."""
    cases = load_cases()
    results: dict[str, tuple[RunOutcome, list[Candidate], CallLog]] = {}
    with ScriptedServer(blundering_for(cases)) as server:
        model_at(server.url)
        for case in cases:
            log = CallLog()
            results[case["id"]] = (*run_case(case, log, generators=["llm"]), log)
    wrong = 0
    for case in cases:
        outcome, seen, log = results[case["id"]]
        if outcome.best is not None:
            assert outcome.best["feasible"] == _recheck(outcome), case["id"]
        if outcome.status == "succeeded":
            assert outcome.best is not None and outcome.best["feasible"] and not outcome.best["violations"]
        if not score(case, answer_line(case, outcome))[0]:
            wrong += 1
            assert _reported(outcome), (case["id"], outcome.reply)
        _check_interpretation_mistake(case, cases, outcome, log)
        llm_candidates = [c for c in seen if c.generator == "llm"]
        assert all(not c.verdict.feasible and c.verdict.violations for c in llm_candidates), case["id"]
        if outcome.problem is not None and outcome.status != "needs_input" and outcome.interpreter == "llm":
            assert llm_candidates, case["id"]  # the LLM route generator took part in every solved model reading
    assert wrong >= 5, "the mistakes should have made several answers wrong for the request"
    route_repairs = [r for r in server.requests if purpose_of(r.body) == "routes" and len(r.body["messages"]) > 2]
    assert route_repairs and all("breaks these constraints" in r.body["messages"][-1]["content"] for r in route_repairs)
    said = "\n".join(r.body["messages"][-1]["content"] for r in route_repairs)
    assert "is never visited" in said and "is visited twice" in said and "one too many" in said


def _check_interpretation_mistake(
    case: dict[str, Any], cases: list[dict[str, Any]], outcome: RunOutcome, log: CallLog
) -> None:
    """The mistake the model made in reading this case was caught: by the cross-check or by a repair."""
    if _builtin_refuses(case) or outcome.status == "needs_input":
        return
    kind = mistake_of(case, cases)
    if kind == "repeated city":
        repairs = [c for c in log if c["purpose"].endswith(".repair")]
        assert repairs and "appears more than once" in repairs[0]["messages"][-1]["content"], case["id"]
        assert outcome.interpreter == "llm" and not any("disagree" in n for n in outcome.notes), outcome.notes
        return
    assert outcome.interpreter == "llm", (case["id"], outcome.notes)
    assert any(CAUGHT_BY[kind] in note for note in outcome.notes), (case["id"], kind, outcome.notes)
