"""docs/evaluation.md: pass rates per category on the NL cases (scored by their own check.py) and per
family on LLM_Routing (scored against its oracle), from one run of the harness at a given time limit.

    python -m app.eval.report --cases ../shared/nl-cases/dev.jsonl --llm-routing ../shared/peer-data/LLM_Routing \
        --out docs/evaluation.md [--time-limit 2]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from app.eval.harness import run_cases
from app.eval.llm_routing import FAMILIES, convert, score


def nl_section(cases: Path, time_limit_s: float, work: Path) -> list[str]:
    """Run the harness on the NL cases and score them with the check.py next to them."""
    answers = work / "nl_answers.jsonl"
    started = time.monotonic()
    count = run_cases(cases, answers, time_limit_s)
    elapsed = time.monotonic() - started
    checker = cases.parent / "check.py"
    title = f"## Natural-language cases ({cases.name}, {count} cases, {elapsed:.0f} s at --time-limit {time_limit_s:g})"
    lines = [title, ""]
    if not checker.exists():
        return [*lines, f"No check.py next to {cases}; answers are in {answers}.", ""]
    result = subprocess.run(
        [sys.executable, str(checker), str(cases), str(answers)], capture_output=True, text=True, check=False
    )
    lines += ["| category | passed | rate |", "|---|---|---|"]
    failures = []
    total = ""
    for row in result.stdout.splitlines():
        if match := re.match(r"^(\S+)\s+(\d+)/(\d+)\s+([\d.]+)%$", row.strip()):
            lines.append(f"| {match.group(1)} | {match.group(2)}/{match.group(3)} | {match.group(4)}% |")
        elif " FAIL " in row:
            failures.append(f"- `{row.split()[0]}`: {row.split('FAIL', 1)[1].strip()}")
        elif row.endswith("failed"):
            total = row
    lines += ["", f"**{total}**", ""]
    if failures:
        lines += ["Failures:", "", *failures, ""]
    return lines


def llm_section(root: Path, time_limit_s: float, work: Path) -> list[str]:
    """Run the harness on the 85 LLM_Routing tasks and score them against the oracle."""
    tasks, answers = work / "llm_tasks.jsonl", work / "llm_answers.jsonl"
    convert(root, tasks)
    started = time.monotonic()
    run_cases(tasks, answers, time_limit_s)
    elapsed = time.monotonic() - started
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        passed, total, per = score(root, answers)
    lines = [
        f"## LLM_Routing ({total} tasks, {elapsed:.0f} s at --time-limit {time_limit_s:g})",
        "",
        "| family | passed | rate |",
        "|---|---|---|",
    ]
    for family in FAMILIES:
        if family in per:
            p, t = per[family]
            lines.append(f"| {family} | {p}/{t} | {100.0 * p / t:.1f}% |")
    lines += ["", f"**{passed} passed, {total - passed} failed ({100.0 * passed / total:.1f}%)**", ""]
    failures = [
        f"- `{row.split()[0]}`: {row.split('FAIL', 1)[1].strip()}"
        for row in printed.getvalue().splitlines()
        if " FAIL " in row
    ]
    if failures:
        lines += ["Failures:", "", *failures, ""]
    return lines


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m app.eval.report", description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=Path, default=None)
    parser.add_argument("--llm-routing", type=Path, default=None, dest="llm_routing")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--time-limit", type=float, default=2.0, dest="time_limit")
    args = parser.parse_args(argv)
    lines = [
        "# Evaluation",
        "",
        "Produced by `python -m app.eval.report`; the built-in (offline) interpreter and the "
        "solver portfolio, in process.",
        "",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        if args.cases is not None and args.cases.exists():
            lines += nl_section(args.cases, args.time_limit, work)
        if args.llm_routing is not None and args.llm_routing.exists():
            lines += llm_section(args.llm_routing, args.time_limit, work)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines).rstrip() + "\n", encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
