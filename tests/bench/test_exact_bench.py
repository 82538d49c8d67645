"""`python -m app bench exact`: a quick run through the CLI on two small cases, and instances that are
feasible by construction for every case."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.bench.cli import main
from app.bench.exact import CASES, build
from app.solve.exact import solve_exact
from app.verify import compile_spec, verify


def test_the_subcommand_writes_the_table(tmp_path: Path) -> None:
    out = tmp_path / "benchmarks-exact.md"
    code = main(["exact", "--cases", "tsp,numbered_free_count", "--seeds", "1", "--stops", "6", "--out", str(out)])
    assert code == 0
    text = out.read_text()
    assert "| tsp | one closed tour | 1/1 |" in text
    assert "| numbered_free_count |" in text and "1/1" in text.split("| numbered_free_count |")[1].split("\n")[0]
    assert "Proven: 2 of 2 runs." in text


def test_unknown_cases_are_refused(tmp_path: Path) -> None:
    assert main(["exact", "--cases", "nope", "--out", str(tmp_path / "x.md")]) == 2
    assert not (tmp_path / "x.md").exists()


@pytest.mark.parametrize("case", sorted(CASES))
def test_every_case_has_a_feasible_answer(case: str) -> None:
    """Nine stops: the DP proves an answer the verifier accepts, so a case never measures a proof of
    infeasibility; the same seed builds the same instance."""
    spec = build(case, 1, stops=9)
    assert spec == build(case, 1, stops=9)
    assert len(spec.stop_labels()) == 9
    problem = compile_spec(spec)
    found = solve_exact(problem)
    assert found is not None, f"{case} has no feasible answer"
    assert found[2] and verify(problem, found[0]).feasible
