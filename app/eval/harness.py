"""Answering natural-language cases, one answer line each (`python -m app eval`, app/eval/cli.py).

Each input line is {"id", "text"} or {"id", "turns": [...]} (other fields are ignored; only the final
turn is answered). Each output line is {"id", "outcome": "solved"|"error"|"clarify", "routes", "total_cost",
"pathway", "template"}. Every case gets an answer whatever happens inside, so the exit code is 0 once the
file is written; a crash in one case is that case's "error", never the run's. With a model configured
(ROUTEWRIGHT_LLM_BASE_URL), every case goes through app.pipeline.execute, the worker's own path, so the
figures are the configured interpreter's; each line then also names the "interpreter" that answered.
"""

from __future__ import annotations

import json
import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from app.eval.cases import read_cases, turns_of
from app.interpret.builtin import interpret
from app.interpret.types import Interpretation
from app.problem.spec import ProblemSpec
from app.result import RunOutcome, RunStatus

log = logging.getLogger("app.eval")
Solver = Callable[[ProblemSpec, float], RunOutcome]


def _default_solver(spec: ProblemSpec, time_limit_s: float) -> RunOutcome:
    from app.pipeline import solve_problem

    return solve_problem(spec, time_limit_s)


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
