"""`python -m app solve FILE --json`: exactly one JSON document on stdout, logs on stderr, no database."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

SOLOMON = """TINY

VEHICLE
NUMBER     CAPACITY
  3         10

CUSTOMER
CUST NO.  XCOORD.   YCOORD.    DEMAND   READY TIME  DUE DATE   SERVICE   TIME

    0      0          0          0          0       1000          0
    1      10         0          4          0        100         5
    2      0          10         4          0        100         5
    3      -10        0          4          50       100         5
    4      0          -10        4          0         30         5
"""


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "ROUTEWRIGHT_DATABASE_URL": f"sqlite:///{cwd / 'must-not-exist.db'}"}
    return subprocess.run(
        [sys.executable, "-m", "app", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=120, check=False
    )


def test_solve_prints_one_result_document(tmp_path: Path) -> None:
    path = tmp_path / "tiny.txt"
    path.write_text(SOLOMON)
    result = _run(["solve", str(path), "--format", "solomon", "--time-limit", "2", "--json"], tmp_path)
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)  # exactly one document: json.loads rejects trailing text
    assert document["status"] == "succeeded"
    best = document["best"]
    assert best["feasible"] is True
    assert all(route["stops"][0] == route["stops"][-1] == "0" for route in best["routes"])
    visited = sorted(s for route in best["routes"] for s in route["stops"][1:-1])
    assert visited == ["1", "2", "3", "4"]
    assert all(sum(4 for _ in route["stops"][1:-1]) <= 10 for route in best["routes"])
    assert "solving" in result.stderr
    assert not (tmp_path / "must-not-exist.db").exists()


def test_solve_reports_an_unreadable_file(tmp_path: Path) -> None:
    path = tmp_path / "bad.tsp"
    path.write_text("NAME : x\nTYPE : TSP\nDIMENSION : 2\nNODE_COORD_SECTION\n1 0 zero\n")
    result = _run(["solve", str(path), "--json"], tmp_path)
    assert result.returncode == 2
    assert result.stdout == ""
    assert "line" in result.stderr
