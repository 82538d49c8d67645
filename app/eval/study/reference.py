"""The study set's best known answers, and the file that keeps them (`set.jsonl`, one line per request).

Proven where a proof finishes: the portfolio's own (the exact DP up to 17 stops on one route, the MILP for
plain tours); for several days from one depot the same MILP on the classic transformation (the depot
copied once per day, copy-to-copy edges priced out of any tour: a tour of that graph is exactly a set of
non-empty days); for a depot each day a MILP of its own (app/eval/study/depots_milp.py). Elsewhere the best
of long portfolio runs (and of earlier reference runs of the same request), stated as such, with a lower
bound from the MILP or app/solve/bounds.py where one has it. The routes are kept, so anyone can verify each
best known cost.

    python -m app eval --study-set [--seconds S]   # S: seconds for a 100-stop request (others pro rata)

Reference runs are CPU heavy: run them under `nice -n 10`, one at a time.
"""

from __future__ import annotations

import json
import logging
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from app.eval.study.depots_milp import prove_depot_each_day
from app.eval.study.problems import SIZES, Problem, digest, every_problem, make
from app.solve import bounds
from app.solve.milp_tsp import prove_tour
from app.solve.portfolio import solve
from app.solve.types import Budget, SolveCallbacks
from app.verify import Compiled, compile_spec, verify

log = logging.getLogger("app.eval.study")
SET_FILE = Path(__file__).parent / "set.jsonl"
SECONDS_AT_100 = 30.0  # per 100-stop request, all runs together; smaller ones get less (seconds_for)


@dataclass
class Reference:
    """One request's best known answer: its cost and routes, and whether (and how) it is proven."""

    id: str
    kind: str
    stops: int
    seed: int
    digest: str
    best_cost: float
    routes: list[list[str]]
    proven: bool
    how: str
    lower_bound: float | None = None
    seconds: float = 0.0


def seconds_for(stops: int, at_100: float = SECONDS_AT_100) -> float:
    """Reference time for a request: a floor of a fifth of the 100-stop time, growing with the stops."""
    return round(at_100 * max(0.2, stops / 100.0), 1)


PROVEN_BY_MILP = ("one_depot", "depot_each_day")  # the kinds with a MILP of their own here


def best_known(problem: Problem, seconds: float, known: Reference | None = None) -> Reference:
    """The best answer two portfolio runs (seeds 0 and 1) find, or `known`'s routes (an earlier reference of
    the same request) when they are better, then a proof if one finishes in what is left: the transformation
    MILP for several days from one depot, the depot-each-day MILP (app/eval/study/depots_milp.py)."""
    started = time.monotonic()
    compiled = compile_spec(problem.spec)
    best_cost, best_routes, proven, how, lower = float("inf"), [], False, "", None
    runs = 2
    # the kinds with a MILP keep half the time for its proof
    each = seconds / runs / (2 if problem.kind in PROVEN_BY_MILP else 1)
    for seed in range(runs):
        result = solve(compiled, each, SolveCallbacks(), lambda: False, None, seed, twins=False)
        if result.best is None or not result.best.verdict.feasible:
            continue
        if result.lower_bound is not None:
            lower = max(lower or 0.0, result.lower_bound)
        if result.best.verdict.cost < best_cost - 1e-9 or result.optimal:
            best_cost, best_routes = result.best.verdict.cost, [list(r) for r in result.best.routes]
        if result.optimal:
            prover = "exact DP" if result.best.generator == "exact" else "MILP"
            proven, how = True, f"optimal, proven by the portfolio's {prover}"
            break
    earlier = False
    if known is not None and known.digest == digest(problem.spec) and known.best_cost < best_cost - 1e-9:
        verdict = verify(compiled, known.routes)
        if verdict.feasible and not proven:
            best_cost, best_routes, earlier = verdict.cost, [list(r) for r in known.routes], True
    if not best_routes:
        raise RuntimeError(f"{problem.id}: no feasible answer in {seconds} s")
    left = max(1.0, seconds - (time.monotonic() - started))
    if not proven and problem.kind == "depot_each_day":
        outcome = prove_depot_each_day(compiled, best_routes, Budget(time_limit_s=left))
        if outcome.routes is not None and outcome.cost < best_cost - 1e-9:
            best_cost, best_routes = outcome.cost, outcome.routes
        if math.isfinite(outcome.lower_bound):
            lower = max(lower or 0.0, min(outcome.lower_bound, best_cost))
        if outcome.proven:
            proven, how = True, "optimal, proven by the depot-each-day MILP"
    if not proven and problem.kind == "one_depot":
        proof = prove_one_depot(compiled, best_routes, left)
        if proof is not None:
            cost, routes, is_proven, bound = proof
            if cost < best_cost - 1e-9:
                best_cost, best_routes = cost, routes
            lower = max(lower or 0.0, min(bound, best_cost))
            if is_proven:
                proven, how = True, "optimal, proven by the MILP on the depot copied once per day"
    if not proven:
        how = f"best of {runs} portfolio runs (seeds 0 and 1, {each:.1f} s each)"
        how += " and an earlier reference run, not proven" if earlier else ", not proven"
        if problem.kind in PROVEN_BY_MILP and lower is not None:
            how += "; the lower bound is the MILP's"
        if lower is None and bounds.applies(compiled):
            lower = bounds.lower_bound(compiled, min(2.0, left))
    if proven:
        lower = best_cost
    return Reference(
        id=problem.id,
        kind=problem.kind,
        stops=problem.stops,
        seed=problem.seed,
        digest=digest(problem.spec),
        best_cost=round(best_cost, 6),
        routes=best_routes,
        proven=proven,
        how=how,
        lower_bound=round(lower, 6) if lower is not None else None,
        seconds=round(time.monotonic() - started, 1),
    )


def prove_one_depot(
    problem: Compiled, routes: list[list[str]], seconds: float
) -> tuple[float, list[list[str]], bool, float] | None:
    """Several non-empty closed days from one depot, total distance: the TSP over the stops and one copy of
    the depot per day, with copy-to-copy edges dearer than any tour. Returns (cost, routes, proven, lower
    bound) of the MILP (app/solve/milp_tsp.py), the routes verified, or None when it found no tour."""
    spec = problem.spec
    days = len(routes)
    depot = spec.routes.ends(0).start
    nodes = [problem.index_of[depot]] * days + [problem.index_of[s] for s in problem.stops]
    cost = np.ascontiguousarray(problem.matrix[np.ix_(nodes, nodes)], dtype=float)
    big = float(cost.max()) * len(nodes) + 1.0
    cost[:days, :days] = big
    np.fill_diagonal(cost, 0.0)
    node_of = {s: days + i for i, s in enumerate(problem.stops)}
    start = [v for d, route in enumerate(routes) for v in (d, *(node_of[s] for s in route))]
    outcome = prove_tour(cost, Budget(time_limit_s=seconds), start)
    if outcome.tour is None:
        return None
    split: list[list[str]] = []
    for v in outcome.tour:  # from node 0, a copy of the depot
        if v < days:
            split.append([])
        else:
            split[-1].append(problem.stops[v - days])
    verdict = verify(problem, split)
    if not verdict.feasible:
        return None
    return verdict.cost, split, outcome.proven, outcome.lower_bound


def write_set(
    path: Path = SET_FILE,
    at_100: float = SECONDS_AT_100,
    ids: set[str] | None = None,
    sizes: tuple[int, ...] = SIZES,
) -> list[Reference]:
    """Compute every request's best known answer and write the set file, one JSON line each (as each is
    found, so a stopped run keeps what it had), an earlier line's routes the incumbent to beat; with `ids`,
    only those are recomputed and the other lines are kept as they are."""
    kept = {r.id: r for r in read_set(path)} if path.exists() else {}
    found = []
    for problem in every_problem(sizes):
        if ids is not None and problem.id not in ids and problem.id in kept:
            found.append(kept[problem.id])
            continue
        reference = best_known(problem, seconds_for(problem.stops, at_100), kept.get(problem.id))
        log.info("%s: %.2f (%s, %.1f s)", reference.id, reference.best_cost, reference.how, reference.seconds)
        found.append(reference)
        path.write_text("".join(json.dumps(asdict(r)) + "\n" for r in found), encoding="utf-8")
    path.write_text("".join(json.dumps(asdict(r)) + "\n" for r in found), encoding="utf-8")
    return found


def read_set(path: Path = SET_FILE) -> list[Reference]:
    """The set file's references, in file order."""
    lines = path.read_text(encoding="utf-8").splitlines() if path.exists() else []
    return [Reference(**json.loads(line)) for line in lines if line.strip()]


def problem_of(reference: Reference) -> Problem:
    """The request a reference was computed for, made again from its seed and checked against its digest and
    its routes (the verifier must find them feasible at the stated cost)."""
    problem = make(reference.kind, reference.stops, reference.seed)
    if digest(problem.spec) != reference.digest:
        raise ValueError(f"{reference.id}: the seed no longer makes the request the set file was computed for")
    verdict = verify(compile_spec(problem.spec), reference.routes)
    if not verdict.feasible or abs(verdict.cost - reference.best_cost) > 1e-6 * max(1.0, reference.best_cost):
        raise ValueError(f"{reference.id}: the kept routes do not verify at the best known cost")
    return problem
