"""`python -m app eval CASES.jsonl --out ANSWERS.jsonl [--time-limit S]`: answer natural-language cases.

`python -m app eval CASES.jsonl --ablation [--doc docs/evaluation.md] [--out RECORDS.jsonl]` runs the
paper's ablation instead (app/eval/ablation.py) and writes its section of the doc (app/eval/report.py).

`python -m app eval --study [--time-limit S] [--doc docs/evaluation.md] [--out RECORDS.jsonl]` runs the
study of issue 17 (app/eval/study/) on its set file and writes its section of the doc;
`python -m app eval --study-set [--seconds S]` computes that set's best known answers anew (CPU heavy:
run it under `nice -n 10`).

The one entry point of the command (app/cli.py hands it the arguments). Data flows one way: cases
(app/eval/cases.py) -> answers (harness) or records (ablation, study) -> the doc (report) -> here.
Each output line is {"id", "outcome": "solved"|"error"|"clarify", "routes", "total_cost", "pathway",
"template"}; the exit code is 0 once every case has an answer (see app/eval/harness.py).
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from app.eval.harness import run_cases
from app.eval.report import write_ablation, write_study
from app.eval.study.problems import SIZES
from app.eval.study.reference import SECONDS_AT_100, SET_FILE, write_set


def main(argv: list[str]) -> int:
    """The `eval` command; 0 once every case has an answer."""
    parser = argparse.ArgumentParser(prog="python -m app eval", description=__doc__.splitlines()[0])
    parser.add_argument("cases", type=Path, nargs="?", default=None)
    parser.add_argument("--out", type=Path, default=None, help="answers (with --ablation/--study: records)")
    parser.add_argument("--time-limit", type=float, default=2.0, dest="time_limit", help="seconds per solve")
    parser.add_argument("--ablation", action="store_true", help="the paper's ablation: Table 1 and validity")
    parser.add_argument("--study", action="store_true", help="the study set's Table 1 and figures (issue 17)")
    parser.add_argument("--study-set", action="store_true", dest="study_set", help="compute the best known answers")
    parser.add_argument("--set", type=Path, default=SET_FILE, dest="set_file", help="the study's set file")
    parser.add_argument("--seconds", type=float, default=SECONDS_AT_100, help="--study-set: seconds at 100 stops")
    parser.add_argument(
        "--sizes", type=str, default=",".join(map(str, SIZES)), help="--study-set: stops, comma-separated"
    )
    parser.add_argument("--ids", type=str, default=None, help="--study-set: only these requests, comma-separated")
    parser.add_argument("--doc", type=Path, default=Path("docs/evaluation.md"), help="where --ablation writes")
    args = parser.parse_args(argv)
    if args.study_set:
        logging.basicConfig(level=logging.INFO, format="%(message)s")
        sizes = tuple(int(s) for s in args.sizes.split(",") if s.strip())
        ids = {i.strip() for i in args.ids.split(",") if i.strip()} if args.ids else None
        found = write_set(args.set_file, args.seconds, ids=ids, sizes=sizes)
        proven = sum(1 for r in found if r.proven)
        print(f"wrote {len(found)} best known answers ({proven} proven) into {args.set_file}", file=sys.stderr)
        return 0
    if args.study:
        write_study(args.set_file, args.doc, args.time_limit, args.out)
        return 0
    if args.cases is None:
        parser.error("give CASES.jsonl (or --study / --study-set)")
    if not args.cases.exists():
        print(f"error: {args.cases} does not exist", file=sys.stderr)
        return 2
    if args.ablation:
        write_ablation(args.cases, args.doc, args.time_limit, args.out)
        return 0
    if args.out is None:
        parser.error("--out is required (or give --ablation)")
    count = run_cases(args.cases, args.out, args.time_limit)
    print(f"answered {count} cases into {args.out}", file=sys.stderr)
    return 0
