"""`python -m app eval CASES.jsonl --out ANSWERS.jsonl [--time-limit S]`: answer natural-language cases.

`python -m app eval CASES.jsonl --ablation [--doc docs/evaluation.md] [--out RECORDS.jsonl]` runs the
paper's ablation instead (app/eval/ablation.py) and writes its section of the doc.

Each input line is {"id", "text"} or {"id", "turns": [...]} (other fields are ignored; only the final
turn is answered). Each output line is {"id", "outcome": "solved"|"error"|"clarify", "routes", "total_cost",
"pathway", "template"}. Every case gets an answer whatever happens inside, so the exit code is 0 once the
file is written; a crash in one case is that case's "error", never the run's. With a model configured
(ROUTEWRIGHT_LLM_BASE_URL), every case goes through app.pipeline.execute, the worker's own path, so the
figures are the configured interpreter's; each line then also names the "interpreter" that answered.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from app.interpret.builtin import interpret
from app.interpret.types import Interpretation
from app.problem.spec import ProblemSpec
from app.result import RunOutcome, RunStatus

log = logging.getLogger("app.eval")
Solver = Callable[[ProblemSpec, float], RunOutcome]


def _default_solver(spec: ProblemSpec, time_limit_s: float) -> RunOutcome:
    from app.pipeline import solve_problem

    return solve_problem(spec, time_limit_s)


def read_cases(path: Path) -> Iterator[dict[str, Any]]:
    """Case objects from a JSONL file; unreadable lines become cases with an empty text."""
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            case = json.loads(line)
        except ValueError:
            case = {"id": f"line-{number}", "text": ""}
        yield case if isinstance(case, dict) else {"id": f"line-{number}", "text": ""}


def turns_of(case: dict[str, Any]) -> list[str]:
    """The user's messages, oldest first."""
    turns = case.get("turns")
    if isinstance(turns, list) and turns:
        return [t if isinstance(t, str) else "" for t in turns]
    text = case.get("text")
    return [text if isinstance(text, str) else ""]


def blank_line(case: dict[str, Any]) -> dict[str, Any]:
    """A case's answer line before anything is known: an error until an answer replaces it."""
    return {
        "id": case.get("id"),
        "outcome": "error",
        "routes": [],
        "total_cost": None,
        "pathway": None,
        "template": None,
    }


def model_configured() -> bool:
    """Whether ROUTEWRIGHT_LLM_BASE_URL points at a model: then cases go through the whole pipeline, so the
    figures are the configured interpreter's, not only the built-in one's."""
    from app.config import get_settings

    return bool(get_settings().llm_base_url)


def answer_through_pipeline(case: dict[str, Any], time_limit_s: float) -> dict[str, Any]:
    """One case's answer line from app.pipeline.execute (the worker's path: the built-in reading, then the
    model's when one is configured, then the solve)."""
    from app.pipeline import RunInput, RunOptions, execute
    from app.solve.types import SolveCallbacks

    out = blank_line(case)
    turns = turns_of(case)
    try:
        run_input = RunInput(message=turns[-1], history=turns[:-1], options=RunOptions(time_limit_s=time_limit_s))
        outcome = execute(run_input, None, SolveCallbacks(), lambda: False)
    except Exception as exc:  # one bad case must not stop the run  # noqa: BLE001
        log.exception("answering %s failed", case.get("id"))
        out["message"] = f"pipeline error: {exc}"
        return out
    out["pathway"], out["template"], out["interpreter"] = outcome.pathway, outcome.template, outcome.interpreter
    if outcome.status == RunStatus.needs_input:
        out["outcome"], out["message"] = "clarify", outcome.question
    else:
        record_solve(out, outcome)
    return out


def answer(case: dict[str, Any], time_limit_s: float, solver: Solver = _default_solver) -> dict[str, Any]:
    """One case's answer line."""
    out = blank_line(case)
    try:
        reading: Interpretation = interpret(turns_of(case))
    except Exception as exc:  # one bad case must not stop the run  # noqa: BLE001
        log.exception("interpreting %s failed", case.get("id"))
        out["message"] = f"interpreter error: {exc}"
        return out
    out["pathway"], out["template"] = reading.pathway, reading.template
    if reading.error is not None:
        out["message"] = reading.error
        return out
    if reading.question is not None or reading.spec is None:
        out["outcome"] = "clarify"
        out["message"] = reading.question
        return out
    try:
        outcome = solver(reading.spec, time_limit_s)
    except Exception as exc:  # noqa: BLE001
        log.exception("solving %s failed", case.get("id"))
        out["message"] = f"solver error: {exc}"
        return out
    record_solve(out, outcome)
    return out


def record_solve(out: dict[str, Any], outcome: RunOutcome) -> None:
    """A solve's outcome into the answer line: its routes and cost when it succeeded, else its error."""
    best = outcome.best
    if outcome.status == RunStatus.succeeded and best is not None:
        out["outcome"] = "solved"
        out["routes"] = [list(route.stops) for route in best.routes]
        out["total_cost"] = best.total_cost
    else:
        out["message"] = outcome.error or "no feasible answer found"


def run_cases(path: str | Path, out: str | Path, time_limit_s: float = 2.0, solver: Solver = _default_solver) -> int:
    """Answer every case of `path` into `out` (one line each, written as they finish); returns the count."""
    count = 0
    started = time.monotonic()
    through_pipeline = solver is _default_solver and model_configured()
    with Path(out).open("w", encoding="utf-8") as sink:
        for case in read_cases(Path(path)):
            line = (
                answer_through_pipeline(case, time_limit_s) if through_pipeline else answer(case, time_limit_s, solver)
            )
            sink.write(json.dumps(line) + "\n")
            sink.flush()
            count += 1
            log.info("%s: %s (%.1f s so far)", line["id"], line["outcome"], time.monotonic() - started)
    return count


def main(argv: list[str]) -> int:
    """The `eval` command; 0 once every case has an answer."""
    parser = argparse.ArgumentParser(prog="python -m app eval", description=__doc__.splitlines()[0])
    parser.add_argument("cases", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="answers (with --ablation: one record per case)")
    parser.add_argument("--time-limit", type=float, default=2.0, dest="time_limit", help="seconds per solve")
    parser.add_argument("--ablation", action="store_true", help="the paper's ablation: Table 1 and validity")
    parser.add_argument("--doc", type=Path, default=Path("docs/evaluation.md"), help="where --ablation writes")
    args = parser.parse_args(argv)
    if not args.cases.exists():
        print(f"error: {args.cases} does not exist", file=sys.stderr)
        return 2
    if args.ablation:
        from app.eval.report import write_ablation

        write_ablation(args.cases, args.doc, args.time_limit, args.out)
        return 0
    if args.out is None:
        parser.error("--out is required (or give --ablation)")
    count = run_cases(args.cases, args.out, args.time_limit)
    print(f"answered {count} cases into {args.out}", file=sys.stderr)
    return 0
