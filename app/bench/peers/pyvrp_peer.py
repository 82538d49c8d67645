"""PyVRP (hybrid genetic search / iterated local search) on the integer matrices, one run per seed.

TSP is one vehicle without capacity; VRPTW gets the scaled travel times as durations, windows on the
clients and the depot, and a distance-only objective (unit distance cost 1, duration cost 0). Default
solver parameters; only a callback is added, to time the first iteration whose best is feasible (the
statistics' clock starts after the initial local search, so it would flatter PyVRP).
"""

from __future__ import annotations

import time

import numpy as np
import pyvrp
from pyvrp.stop import MaxRuntime

from app.bench.peers.base import Answer
from app.bench.problem import BenchProblem, bench_problem
from app.problem.spec import ProblemSpec


def run(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    started = time.perf_counter()
    problem = bench_problem(spec)
    data = _data(problem)
    clock = _FirstFeasible(started)
    params = pyvrp.SolveParams(ils=pyvrp.IteratedLocalSearchParams(callbacks=clock))
    result = pyvrp.solve(data, stop=MaxRuntime(limit), seed=seed, collect_stats=False, params=params)
    routes = [[problem.clients[a.idx] for a in route.schedule() if a.is_client()] for route in result.best.routes()]
    return Answer(
        routes=problem.to_labels(routes),
        first_feasible_s=clock.at,
        notes={
            "stop": f"MaxRuntime({limit:g})",
            "seed": seed,
            "iterations": result.num_iterations,
            "claimed_feasible": result.is_feasible(),
        },
    )


def _data(p: BenchProblem) -> pyvrp.ProblemData:
    tw = p.windows
    locations = [pyvrp.Location(x=float(x), y=float(y)) for x, y in p.xy]
    clients = [
        pyvrp.Client(
            location=i,
            delivery=[int(p.demand[i])] if p.capacity is not None else [],
            service_duration=int(p.service[i]),
            tw_early=tw[i][0] if tw else 0,
            tw_late=tw[i][1] if tw else np.iinfo(np.int64).max,
        )
        for i in p.clients
    ]
    depot_late = p.horizon if tw else np.iinfo(np.int64).max
    depots = [pyvrp.Depot(location=p.depot, tw_early=0, tw_late=depot_late)]
    vehicles = [
        pyvrp.VehicleType(
            num_available=1 if p.kind == "tsp" else p.max_vehicles,
            capacity=[p.capacity] if p.capacity is not None else [],
            tw_early=0,
            tw_late=depot_late,
        )
    ]
    durations = p.duration if tw else np.zeros_like(p.int_matrix)
    return pyvrp.ProblemData(
        locations=locations,
        clients=clients,
        depots=depots,
        vehicle_types=vehicles,
        distance_matrices=[p.int_matrix],  # type: ignore[list-item]  # pyvrp's stub spells the shape `int`
        duration_matrices=[durations],  # type: ignore[list-item]
    )


class _FirstFeasible(pyvrp.IteratedLocalSearchCallbacks):
    """Seconds from the runner's start to the end of the first iteration with a feasible best."""

    def __init__(self, started: float) -> None:
        self.started = started
        self.at: float | None = None

    def on_iteration(
        self, current: pyvrp.Solution, candidate: pyvrp.Solution, best: pyvrp.Solution, cost_evaluator: object
    ) -> None:
        if self.at is None and best.is_feasible():
            self.at = time.perf_counter() - self.started
