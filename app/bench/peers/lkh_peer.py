"""LKH-3 through elkai, TSP only. elkai has no time limit, only `runs`, so the runs are scaled to the
limit: one run measures how long a run takes here, then the rest of the limit is spent on one more call
with as many runs as fit. LKH's seed is fixed inside elkai, so seeds do not change its answer.

`run_timed` is LKH as its own parameter file runs it, for the large random tour: one run with
`TIME_LIMIT = limit` on the EUC_2D coordinates (no matrix, which at 5,000 stops would be 25 million
entries), seeded. LKH's clock is its own CPU time and leaves out reading the problem, so under load and
with the ascent its wall time is longer than the limit (solve s in the report says by how much).
"""

from __future__ import annotations

import time

import elkai
import numpy as np
from elkai import _elkai

from app.bench.peers.base import Answer
from app.bench.problem import Unsupported, bench_problem
from app.problem.spec import Metric, ProblemSpec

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


def run_timed(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    """One LKH run with TIME_LIMIT = limit and SEED = seed on the spec's EUC_2D coordinates."""
    started = time.perf_counter()
    if spec.metric is not Metric.euc_2d or spec.constraints or spec.routes.count != 1:
        raise Unsupported("timed LKH runs one EUC_2D tour from coordinates")
    xy = [(loc.x, loc.y) for loc in spec.locations]
    if any(x is None or y is None for x, y in xy):
        raise Unsupported("timed LKH needs coordinates for every location")
    depot = [loc.label for loc in spec.locations].index(spec.depot_labels()[0])
    problem = f"TYPE : TSP\nDIMENSION : {len(xy)}\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n" + "".join(
        f"{i} {x:.17g} {y:.17g}\n" for i, (x, y) in enumerate(xy, 1)
    )
    params = f"RUNS = 1\nTIME_LIMIT = {limit:g}\nSEED = {seed}\nPROBLEM_FILE = :stdin:\n"
    tour = [v - 1 for v in _elkai.solve_problem(params, problem)]
    at = tour.index(depot)
    labels = [loc.label for loc in spec.locations]
    stops = tour[at + 1 :] + tour[:at]
    return Answer(
        routes=[[labels[i] for i in stops]],
        first_feasible_s=time.perf_counter() - started,  # LKH hands over one tour, at the end
        notes={"runs": 1, "TIME_LIMIT": f"{limit:g}", "SEED": seed},
    )
