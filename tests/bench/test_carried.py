"""`--keep-others`: runs read back from a report's 'Every run' table are the runs that were written there."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.bench.carried import read_runs
from app.bench.catalog import Instance
from app.bench.environment import REPO_ROOT, capture
from app.bench.harness import RunRecord
from app.bench.report import cells, render


def _records() -> list[RunRecord]:
    ours = RunRecord("eil51", "routewright", 1.0, 1, "feasible", cost=426.0, gap=0.0, first_feasible_s=0.003)
    ours.wall_s, ours.process_s, ours.notes = 0.36, 1.6, {"generator": "tsp", "lower_bound": 421.5}
    ours.load = 3.25
    peer = RunRecord("eil51", "pyvrp", 1.0, 1, "feasible", cost=428.0, gap=0.4672, first_feasible_s=0.01)
    peer.wall_s, peer.process_s, peer.notes = 1.01, 1.5, {"iterations": 2500}
    late = RunRecord("eil51", "vroom", 1.0, 1, "timeout", message="no answer within 31 s (limit 1 + slack 30); killed")
    return [ours, peer, late]


def test_a_report_reads_back_into_its_runs(tmp_path: Path) -> None:
    out = tmp_path / "bench.md"
    env = capture(["solvers"], REPO_ROOT)
    eil51 = Instance("eil51", "tsp", tmp_path / "eil51.tsp", 426.0, True)
    written = _records()
    out.write_text(render(env, [eil51], ["routewright", "pyvrp", "vroom"], [1.0], [1], written, [], []))
    back = read_runs(out)
    assert [(r.instance, r.system, r.limit, r.seed, r.status) for r in back] == [
        (r.instance, r.system, r.limit, r.seed, r.status) for r in written
    ]
    assert [r.cost for r in back] == [426.0, 428.0, None]
    assert [r.load for r in back] == [3.25, None, None]
    assert back[0].notes == {"lower_bound": 421.5} and back[1].notes == {}
    assert back[2].message.startswith("no answer within 31 s")
    assert all(r.measured == f"{env.date} at {env.git.split()[0]}" for r in back)
    # read back, the tables say what they said: gaps, and Routewright's bound gap (426 - 421.5) / 426
    again = cells(back)
    assert again[("eil51", 1.0, "pyvrp")].median_gap == pytest.approx(0.4672, abs=5e-4)  # the table's 3 decimals
    assert again[("eil51", 1.0, "routewright")].bound_text() == "1.06 %"
    rerendered = render(env, [eil51], ["routewright", "pyvrp", "vroom"], [1.0], [1], back, [], [])
    assert "Kept from the earlier report" in rerendered and f"measured {env.date}" in rerendered


def test_no_report_or_no_table_is_no_runs(tmp_path: Path) -> None:
    assert read_runs(tmp_path / "missing.md") == []
    (tmp_path / "other.md").write_text("# Benchmarks\n\n## Load\n\n| a | b |\n")
    assert read_runs(tmp_path / "other.md") == []
