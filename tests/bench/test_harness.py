"""The benchmark command end to end on small instances (shape and judging, never timings)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from app.bench import cli
from app.bench.catalog import discover, select
from app.bench.cli import load_spec
from app.bench.convention import prepare
from app.bench.harness import RunRecord, gap_percent
from app.bench.report import Cell
from app.verify import verify


def _table(text: str, limit: str) -> list[list[str]]:
    """The rows of the per-limit table, split into cells (header first)."""
    section = text.split(f"## Gap to best-known at {limit} s", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("|") and not line.startswith("|---")]
    return [[c.strip() for c in row.strip("|").split("|")] for row in rows]


def _bench(data_dir: Path, out: Path, instances: str, systems: list[str], slack: float) -> list[RunRecord]:
    argv = [
        "solvers",
        "--instances",
        instances,
        "--limits",
        "0.5",
        "--seeds",
        "1",
        "--systems",
        ",".join(systems),
        "--out",
        str(out),
        "--slack",
        str(slack),
        "--data",
        str(data_dir),
    ]
    return cli.run_benchmark(cli._parse(argv), select(discover(data_dir), instances), ["bench", *argv], load_spec)


def test_a_hung_peer_is_killed_at_the_limit_plus_slack(data_dir: Path, tmp_path: Path, fake_systems: list[str]) -> None:
    [record] = _bench(data_dir, tmp_path / "bench.md", "eil51", ["hang"], slack=1.5)
    assert record.status == "timeout" and "killed" in record.message
    assert "| eil51 |" in (tmp_path / "bench.md").read_text()


def test_only_the_verifier_is_trusted(data_dir: Path, tmp_path: Path, fake_systems: list[str]) -> None:
    out = tmp_path / "bench.md"
    systems = ["liar", "crash"]
    records = _bench(data_dir, out, "eil51,A-n32-k5", systems, slack=30)
    by = {(r.instance, r.system): r for r in records}
    tour = by[("eil51", "liar")]
    eil51 = select(discover(data_dir), "eil51")[0]
    cost = verify(prepare(eil51, load_spec(eil51)).compiled, tour.routes).cost
    assert tour.status == "feasible" and tour.cost == cost > eil51.bks  # its claimed cost of 0 is ignored
    assert tour.gap == pytest.approx(gap_percent(cost, 426))
    assert by[("A-n32-k5", "liar")].status == "infeasible"  # one route over capacity, whatever it claims
    assert by[("A-n32-k5", "liar")].gap is None
    assert by[("eil51", "crash")].status == "error" and "peer fell over" in by[("eil51", "crash")].message

    text = out.read_text()
    assert text.startswith("# Benchmarks") and "Partial" not in text
    rows = _table(text, "0.5")
    assert rows[0][:3] == ["instance", "n", "BKS"] and rows[0][3:5] == systems
    assert [r[0] for r in rows[1:]] == ["eil51", "A-n32-k5"]
    assert rows[1][3].startswith(f"{tour.gap:.2f} %")
    assert rows[2][3] == "infeasible" and rows[1][4] == "error"
    assert "python -m app bench solvers --instances eil51,A-n32-k5" in text


@pytest.mark.skipif(
    importlib.util.find_spec("app.solve.portfolio") is None,
    reason="Routewright's solver (app/solve/portfolio.py) has not landed yet",
)
def test_routewright_and_two_peers_on_eil51(data_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "bench.md"
    systems = ["routewright", "pyvrp", "ortools"]
    argv = [
        "solvers",
        "--instances",
        "eil51",
        "--limits",
        "1",
        "--seeds",
        "1",
        "--systems",
        ",".join(systems),
        "--out",
        str(out),
        "--data",
        str(data_dir),
    ]
    records = cli.run_benchmark(cli._parse(argv), select(discover(data_dir), "eil51"), ["bench", *argv], load_spec)
    assert [r.system for r in records] == systems
    eil51 = select(discover(data_dir), "eil51")[0]
    compiled = prepare(eil51, load_spec(eil51)).compiled
    for r in records:
        assert r.status == "feasible", (r.system, r.status, r.message)
        assert r.cost == verify(compiled, r.routes).cost
        assert r.gap == pytest.approx(gap_percent(r.cost, eil51.bks)) and r.gap >= 0
    rows = _table(out.read_text(), "1")
    header = ["instance", "n", "BKS", *systems, "bound gap", "best peer", "RW gap / best peer's", "RW ≤ best?"]
    assert rows[0] == header
    assert len(rows) == 2 and rows[1][0] == "eil51" and len(rows[1]) == len(rows[0])
    ours = [r for r in records if r.system == "routewright"]
    assert ours[0].notes.get("lower_bound") is not None  # the TSP engine states a bound on eil51
    assert rows[1][6] == Cell(ours).bound_text() and rows[1][6].endswith(" %")
    assert rows[1][7].split()[0] in ("pyvrp", "ortools") and rows[1][9] in ("✓", "✗")


def test_the_report_keeps_the_load_section(data_dir: Path, tmp_path: Path, fake_systems: list[str]) -> None:
    """`bench load` writes a 'Load' section into the same file; rewriting the solver tables keeps it."""
    out = tmp_path / "bench.md"
    out.write_text(
        "# Benchmarks\n\n## Gap to best-known at 9 s\n\nold\n\n## Load\n\n| p50 | 12 ms |\n\n"
        "## A random tour against LKH\n\n| lkh-timed | 60 |\n"
    )
    _bench(data_dir, out, "eil51", ["liar"], slack=30)
    text = out.read_text()
    assert "## Gap to best-known at 0.5 s" in text and "old" not in text
    assert text.count("## Load") == 1 and "| p50 | 12 ms |" in text
    assert text.count("## A random tour against LKH") == 1 and "| lkh-timed | 60 |" in text
