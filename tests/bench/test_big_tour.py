"""The random tour's section: costs against LKH's median, peak memory, and only its own section rewritten."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.bench import big_tour
from app.bench.big_tour import LKH, OURS, TourOptions, median_cost, over, render
from app.bench.environment import REPO_ROOT, capture
from app.bench.harness import RunRecord


def _run(system: str, seed: int, cost: float | None, peak: float | None, status: str = "feasible") -> RunRecord:
    r = RunRecord("rand5000", system, 60.0 if system == LKH else 10.0, seed, status, cost=cost)
    r.peak_mb, r.load, r.wall_s = peak, 2.5, 10.2
    return r


def _options(out: Path) -> TourOptions:
    return TourOptions(5000, 5000, 10.0, 60.0, [1, 2, 3], [1], out, 30.0)


def test_the_median_against_lkh_and_the_largest_peak() -> None:
    records = [
        _run(LKH, 1, 1000.0, 300.0),
        _run(OURS, 1, 1010.0, 700.0),
        _run(OURS, 2, 1003.0, 740.0),
        _run(OURS, 3, None, 20.0, "timeout"),
    ]
    assert median_cost(records, LKH) == 1000.0 and median_cost(records, OURS) == pytest.approx(1006.5)
    assert over(1010.0, 1000.0) == pytest.approx(1.0) and over(None, 1000.0) is None
    text = render(capture(["solvers", "--random-tsp", "5000"], REPO_ROOT), _options(Path("x")), records)
    assert "| routewright | 10 | 1 | feasible | 1010 | 1.000 |" in text
    assert "median of 2 feasible of 3: 1006, 0.65 % above LKH's 1000" in text  # 1006.5 shown as 1006
    assert "peak memory at most 740 MB" in text and "| timeout |" in text


def test_no_lkh_tour_is_no_comparison() -> None:
    records = [_run(LKH, 1, None, None, "timeout"), _run(OURS, 1, 1010.0, 700.0)]
    text = render(capture(["solvers"], REPO_ROOT), _options(Path("x")), records)
    assert "No comparison yet: LKH has no feasible tour." in text


def test_writing_the_section_keeps_the_others(tmp_path: Path) -> None:
    out = tmp_path / "bench.md"
    out.write_text("# Benchmarks\n\n## Gap to best-known at 1 s\n\nkept\n\n## Load\n\nalso kept\n")
    big_tour.write_section(out, "## A random tour against LKH\n\nfirst\n")
    big_tour.write_section(out, "## A random tour against LKH\n\nsecond\n")
    text = out.read_text()
    assert "kept" in text and "also kept" in text and "second" in text and "first" not in text
    assert big_tour.read_section(out) == "## A random tour against LKH\n\nsecond"
