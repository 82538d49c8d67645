"""`bench bounds`: the stated lower bounds of real CLI solves, beside the trees' alone and the converged route
bound, written to their own section of docs/benchmarks.md that `bench solvers` keeps."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.bench import bounds as bench_bounds
from app.bench.catalog import discover, select
from tests.bench.test_harness import _bench


def test_one_run_states_a_bound_below_its_answer(data_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A-n32-k5 for 4 s: the answer states the route bound (within 2% of the best known 784, which is proven),
    never above its cost; alone the trees give far less; the converged route bound is below the optimum."""
    assert bench_bounds.main(["--instances", "A-n32-k5", "--limit", "4", "--runs", "1", "--data", str(data_dir),
                              "--no-write"]) == 0  # fmt: skip
    section = capsys.readouterr().out
    assert section.startswith(bench_bounds.SECTION)
    row = next(line for line in section.splitlines() if line.startswith("| A-n32-k5 "))
    cells = [c.strip() for c in row.strip("|").split("|")]
    cost, bound, trees, converged = (float(cells[i].replace(",", "")) for i in (2, 3, 6, 8))
    assert cost >= 784 and 0.98 * 784 <= bound <= cost
    assert trees < bound and converged <= 784


def test_the_section_is_replaced_in_place_and_kept_by_bench_solvers(data_dir: Path, tmp_path: Path,
                                                                  fake_systems: list[str]) -> None:  # fmt: skip
    out = tmp_path / "bench.md"
    out.write_text("# Benchmarks\n\n## Gap to best-known at 9 s\n\nold\n\n## Lower bounds\n\nbefore\n\n## Load\n\nx\n")
    bench_bounds.write_section(out, "## Lower bounds\n\n| A-n32-k5 | after |\n")
    text = out.read_text()
    assert "before" not in text and "| A-n32-k5 | after |" in text and text.index("Lower") < text.index("## Load")
    assert bench_bounds.read_section(out) == "## Lower bounds\n\n| A-n32-k5 | after |"
    _bench(data_dir, out, "eil51", ["liar"], slack=30)
    text = out.read_text()
    assert "old" not in text and text.count("## Lower bounds") == 1 and "| A-n32-k5 | after |" in text
    assert select(discover(data_dir), "A-n32-k5")[0].bks == 784
