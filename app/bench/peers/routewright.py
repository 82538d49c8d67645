"""Routewright itself, through the same entry point the app uses (app.pipeline.solve_problem).

Its routes come back with their depots; they are stripped to stop labels so the harness re-verifies
them exactly like every peer's. Time to first feasible is the first entry of its cost history (feasible
bests only, timed from the portfolio's start) plus what came before that clock: compiling the spec,
timed here by doing it once more afterwards, so the figure includes setup like the peers' do.
"""

from __future__ import annotations

import inspect
import math
import os
import time
from typing import Any

from app.bench.peers.base import Answer
from app.problem.spec import ProblemSpec
from app.verify import compile_spec


def run_one_process(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    """Routewright with one search at a time (ROUTEWRIGHT_SOLVER_PROCESSES=1, no twin on the other core),
    to show what the second core is worth and to compare like with like against single-threaded peers."""
    from app.config import get_settings
    from app.solve import parallel

    # the harness runs each run in its own worker process, whose Settings are read again from its environment
    os.environ[parallel.ENV] = "1"
    get_settings.cache_clear()
    return run(spec, limit, seed)


def run(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    from app.pipeline import solve_problem
    from app.solve import parallel

    parallel.keep_warm(wait=True)  # as a worker has it from its second run on
    started = time.perf_counter()
    kwargs: dict[str, Any] = {}
    if "seed" in inspect.signature(solve_problem).parameters:
        kwargs["seed"] = seed
    outcome = solve_problem(spec, limit, **kwargs)
    solve_s = time.perf_counter() - started
    offset = solve_s - outcome.elapsed_s  # anything before the pipeline's own clock
    setup_at = time.perf_counter()
    compile_spec(spec)  # what solve_problem does before the portfolio's clock starts
    setup = time.perf_counter() - setup_at
    best = outcome.best
    routes = [_stops(spec, number, r.stops) for number, r in enumerate(best.routes if best else [])]
    return Answer(
        routes=[r for r in routes if r],
        first_feasible_s=_first_feasible(outcome.cost_history, max(0.0, offset) + setup),
        solve_s=solve_s,
        notes={
            "status": outcome.status,
            "seed_passed": "seed" in kwargs,
            "candidates": outcome.candidates,
            "generator": best.generator if best else None,
            "optimal": best.optimal if best else None,
            "lower_bound": best.lower_bound if best else None,
            "claimed_cost": best.total_cost if best else None,
            "claimed_feasible": best.feasible if best else None,
        },
    )


def _stops(spec: ProblemSpec, index: int, full: list[str]) -> list[str]:
    """A result route [start, stops..., end] as its stops."""
    ends = spec.routes.ends(min(index, spec.route_slots() - 1))
    inner = full[1:]
    if ends.end is not None and inner:
        inner = inner[:-1]
    return list(inner)


def _first_feasible(history: list[dict[str, float]], offset: float) -> float | None:
    """The first best-so-far entry with a finite cost (entries flagged infeasible are skipped)."""
    for entry in history:
        cost = entry.get("best_cost")
        if entry.get("feasible") is False or cost is None or not math.isfinite(float(cost)):
            continue
        return offset + float(entry["t"])
    return None
