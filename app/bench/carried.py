"""Runs read back from an earlier report's 'Every run' table, so `bench solvers --keep-others` can re-measure one
system (Routewright, after a change) without re-running every peer, on a machine too busy for the whole table.

What is read is what the table shows: status, the verifier's cost (6 significant digits), the gap, the times and
the details text; of the details only `lower_bound=` is parsed back (the bound-gap column needs it). Each carried
run keeps the date it was measured, which the report prints beside it, so mixed tables say what is from when.
"""

from __future__ import annotations

import re
from pathlib import Path

from app.bench.harness import RunRecord

RUNS_HEADING = "## Every run"
_BOUND = re.compile(r"lower_bound=([-+0-9.eE]+|None)")
_SETUP_DATE = re.compile(r"^- Date: (.+?); repository at (\S+)", re.MULTILINE)


def earlier_date(text: str) -> str:
    """The earlier report's measuring date and commit, from its Setup ('2026-12-18 04:42 UTC at 2502354')."""
    found = _SETUP_DATE.search(text)
    return f"{found.group(1)} at {found.group(2)}" if found else "an earlier run"


def read_runs(path: Path) -> list[RunRecord]:
    """Every run in the report at `path` (none if it has no 'Every run' table)."""
    if not path.is_file():
        return []
    text = path.read_text(encoding="utf-8")
    start = text.find(RUNS_HEADING + "\n")
    if start < 0:
        return []
    default_when = earlier_date(text)
    rows = []
    for line in text[start:].splitlines()[1:]:
        if line.startswith("## "):
            break
        if line.startswith("| "):
            rows.append([cell.strip() for cell in line.strip().strip("|").split("|")])
    if not rows:
        return []
    header, body = rows[0], [r for r in rows[1:] if not set("".join(r)) <= set("-")]
    records = []
    for row in body:
        cell = dict(zip(header, row, strict=False))
        details = cell.get("details", "")
        bound = _BOUND.search(details)
        notes: dict[str, object] = {}
        if bound and bound.group(1) != "None":
            notes["lower_bound"] = float(bound.group(1))
        records.append(
            RunRecord(
                instance=cell["instance"],
                system=cell["system"],
                limit=float(cell["limit s"]),
                seed=int(cell["seed"]),
                status=cell["status"],
                cost=_float(cell.get("cost (verifier)")),
                gap=_float(cell.get("gap %")),
                first_feasible_s=_float(cell.get("first feasible s")),
                wall_s=_float(cell.get("solve s")),
                process_s=_float(cell.get("process s")),
                load=_float(cell.get("load before")),
                message=details,  # shown as it was
                notes=notes,
                measured=cell.get("measured") or default_when,
            )
        )
    return records


def _float(text: str | None) -> float | None:
    return float(text) if text else None
