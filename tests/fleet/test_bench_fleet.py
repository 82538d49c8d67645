"""`python -m app bench fleet`: both systems on a generated input, the section written, the rest of the doc kept."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.bench.cli import main

pytest.importorskip("vroom")


def test_bench_fleet_writes_its_section_and_keeps_the_rest(tmp_path: Path) -> None:
    out = tmp_path / "benchmarks.md"
    out.write_text("# Benchmarks\n\n## Gap to best-known at 1 s\n\nkept\n\n## Load\n\nalso kept\n")
    assert main(["fleet", "--sizes", "6", "--seeds", "1", "--limit", "0.5", "--out", str(out)]) == 0
    text = out.read_text()
    assert "## Gap to best-known at 1 s\n\nkept" in text and "## Load\n\nalso kept" in text
    section = text[text.index("## Fleets against VROOM") :]
    row = next(line for line in section.splitlines() if line.startswith("| 6 | 1 |"))
    assert row.endswith("| yes |")  # both answers feasible by the verifier
    assert "load average (1 min)" in section  # a shared machine says so beside its figures
    run = next(line for line in section.splitlines() if line.startswith("| 6 | 1 | ("))
    assert float(run.split("|")[5]) > 0  # the cost ratio
    assert main(["fleet", "--sizes", "6", "--seeds", "1", "--limit", "0.5", "--out", str(out)]) == 0
    assert out.read_text().count("## Fleets against VROOM") == 1  # rewritten in place
