"""The ablation with no model (built-in interpreter, classical portfolio) on three dev cases, and the
measures and the doc section on their own."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from app.eval.ablation import Ablation, Arm, BuiltinSetup, CaseRecord, configured_setup, measure, run_ablation
from app.eval.report import ABLATION_END, ABLATION_START, ablation_section, existing_section, splice
from app.eval.report import main as report_main
from app.interpret.builtin import interpret
from app.verify import verify
from tests.eval.ablation_model import load_cases

BUILTIN_CASES = ("dev-tsp-01", "dev-md1-01", "dev-cap-03")


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Ablation:
    path = tmp_path_factory.mktemp("builtin") / "cases.jsonl"
    cases = load_cases(BUILTIN_CASES)
    path.write_text("".join(json.dumps(c) + "\n" for c in cases), encoding="utf-8")
    return run_ablation(path, 1.0, BuiltinSetup())


def test_no_model_means_the_builtin_setup() -> None:
    from app.config import Settings

    assert isinstance(configured_setup(Settings(llm_base_url=None, llm_model=None)), BuiltinSetup)


def test_every_arm_is_a_real_verified_answer(study: Ablation) -> None:
    cases = {c["id"]: c for c in load_cases(BUILTIN_CASES)}
    assert [r.id for r in study.records] == list(BUILTIN_CASES)
    for record in study.records:
        assert record.status == "run" and record.interpreter == "builtin", record
        spec = interpret([cases[record.id]["text"]]).spec
        assert spec is not None
        first, verified, refined = record.first, record.verified, record.refined
        assert first is not None and verified is not None and refined is not None
        assert first.generator == "construction" and first.candidates == 1
        # the first arm's own routes, judged again: its validity is the verifier's, not a label
        assert verify(spec, first.routes).feasible is first.feasible
        assert verified.feasible and refined.feasible
        assert refined.cost == pytest.approx(cases[record.id]["optimal_cost"], abs=1e-5)  # the exact DP's proof
        assert verified.cost >= refined.cost - 1e-9
        assert verified.candidates <= refined.candidates
        if first.feasible:
            assert first.cost >= refined.cost - 1e-9


def test_the_doc_section_has_the_records_numbers(study: Ablation) -> None:
    records = study.records
    runs = len(records)
    valid_first = sum(r.first.feasible for r in records)
    costs = [(r.verified.cost, r.refined.cost) for r in records]
    without = sum(a for a, _ in costs) / runs
    with_ = sum(b for _, b in costs) / runs
    improved = sum(b < a - 1e-9 for a, b in costs)
    lines = ablation_section(study)
    assert lines[0] == ABLATION_START and lines[-1] == ABLATION_END
    text = "\n".join(lines)
    share = f"{valid_first}/{runs} ({100.0 * valid_first / runs:.1f}%)"
    assert f"**Valid solutions: {share} without verification, {runs}/{runs} (100.0%) with verification**" in text
    assert f"| **all** | {runs} | {share} | {runs}/{runs} (100.0%) | {without:.2f} | {with_:.2f} |" in text
    assert f"{improved}/{runs} ({100.0 * improved / runs:.1f}%) |" in text
    assert "construction heuristic" in text and "Interpreter: built-in" in text


def _record(case_id: str, first: bool, without: float | None, with_: float | None) -> CaseRecord:
    def arm(cost: float | None) -> Arm:
        return Arm(feasible=cost is not None, cost=cost)

    return CaseRecord(
        id=case_id, status="run", first=Arm(feasible=first), verified=arm(without), refined=arm(with_), category="x"
    )


def test_measures_follow_the_paper_s_arithmetic() -> None:
    records = [
        _record("a", True, 300.0, 280.0),
        _record("b", False, 275.74, 265.32),
        _record("c", False, None, None),
        CaseRecord(id="d", status="clarify"),
    ]
    m = measure(records)
    assert (m.runs, m.valid_first, m.valid_verified, m.costed, m.improved) == (3, 1, 2, 2, 2)
    assert m.cost_without == pytest.approx(287.87) and m.cost_with == pytest.approx(272.66)
    assert round(100 * m.reduction, 2) == 5.28  # the paper's type-1 row: 287.87 -> 272.66 is 5.28 %


def test_splice_replaces_only_the_section(tmp_path: Path) -> None:
    section = [ABLATION_START, "new", ABLATION_END]
    text = f"# Evaluation\n\nbefore\n\n{ABLATION_START}\nold\n{ABLATION_END}\n\nafter\n"
    assert splice(text, section) == f"# Evaluation\n\nbefore\n\n{ABLATION_START}\nnew\n{ABLATION_END}\n\nafter\n"
    assert splice("", section) == f"# Evaluation\n\n{ABLATION_START}\nnew\n{ABLATION_END}\n"
    doc = tmp_path / "evaluation.md"
    doc.write_text(splice("# Evaluation\n\nold pass rates\n", section), encoding="utf-8")
    assert report_main(["--out", str(doc)]) == 0  # regenerating without --ablation keeps the section
    assert existing_section(doc) == section and "old pass rates" not in doc.read_text(encoding="utf-8")


def test_eval_needs_out_unless_it_is_the_ablation(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from app.config import get_settings
    from app.eval.cli import main as eval_main

    monkeypatch.delenv("ROUTEWRIGHT_LLM_BASE_URL", raising=False)  # the built-in setup, whatever the env says
    get_settings.cache_clear()
    cases = tmp_path / "cases.jsonl"
    cases.write_text('{"id": "a", "text": ""}\n', encoding="utf-8")
    with pytest.raises(SystemExit) as exit_:
        eval_main([str(cases)])
    assert exit_.value.code == 2
    doc = tmp_path / "docs" / "evaluation.md"
    try:
        assert eval_main([str(cases), "--ablation", "--doc", str(doc), "--time-limit", "0.5"]) == 0
    finally:
        get_settings.cache_clear()
    assert "- `a`: clarify" in doc.read_text(encoding="utf-8")  # no run, and the doc says why
