"""LKH-3 through elkai, TSP only. elkai has no time limit, only `runs`, so the runs are scaled to the
limit: one run measures how long a run takes here, then the rest of the limit is spent on one more call
with as many runs as fit. LKH's seed is fixed inside elkai, so seeds do not change its answer.
"""

from __future__ import annotations

import time

import elkai
import numpy as np

from app.bench.peers.base import Answer
from app.bench.problem import Unsupported, bench_problem
from app.problem.spec import ProblemSpec

MAX_RUNS = 10_000


def run(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    started = time.perf_counter()
    p = bench_problem(spec)
    if p.kind != "tsp":
        raise Unsupported("LKH via elkai solves tours only")
    if len(p.labels) < 3:
        return Answer(routes=p.to_labels([p.clients]), first_feasible_s=time.perf_counter() - started)
    matrix = elkai.DistanceMatrix(p.int_matrix.tolist())
    first_at = time.perf_counter()
    best = matrix.solve_tsp(runs=1)
    one_run = time.perf_counter() - first_at
    first_feasible = time.perf_counter() - started
    runs = 1
    remaining = limit - (time.perf_counter() - started)
    more = min(MAX_RUNS, int(remaining / max(one_run, 1e-3)))
    if more >= 2:
        tour = matrix.solve_tsp(runs=more)
        if _length(p.int_matrix, tour) < _length(p.int_matrix, best):
            best = tour
        runs += more
    return Answer(
        routes=p.to_labels([_rotate(best, p.depot)]),
        first_feasible_s=first_feasible,
        notes={"runs": runs, "calls": 1 if runs == 1 else 2, "one_run_s": round(one_run, 4)},
    )


def _length(matrix: np.ndarray, tour: list[int]) -> int:
    return int(matrix[tour[:-1], tour[1:]].sum())


def _rotate(tour: list[int], depot: int) -> list[int]:
    """elkai's closed tour (first city repeated at the end) as stops after the depot."""
    cycle = tour[:-1] if len(tour) > 1 and tour[0] == tour[-1] else tour
    at = cycle.index(depot)
    return cycle[at + 1 :] + cycle[:at]
