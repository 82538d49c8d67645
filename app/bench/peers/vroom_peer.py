"""VROOM through pyvroom: a custom integer matrix, vehicles with capacity, jobs with windows and service.

VROOM has no time limit as such: the exploration level fixes how much it searches. It runs at its
highest level (5, the CLI's -x 5) with `timeout` = the limit, which cuts its local search short; that
is not a hard limit (its construction phase runs to the end, and the single-vehicle TSP path ignores
it), so its own solve time is recorded and the report marks answers that came late. It returns one
answer, so time to first feasible is its solve time. It minimises the cost matrix (= distances);
durations carry the travel times for the windows.
"""

from __future__ import annotations

import os
import time
from datetime import timedelta

import vroom

from app.bench.peers.base import Answer
from app.bench.problem import bench_problem
from app.problem.spec import ProblemSpec

EXPLORATION_LEVEL = 5


def run(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    started = time.perf_counter()
    p = bench_problem(spec)
    threads = min(2, os.cpu_count() or 1)
    problem = vroom.Input()
    problem.set_durations_matrix("car", p.duration if p.windows is not None else p.int_matrix)
    problem.set_costs_matrix("car", p.int_matrix)
    vehicles = 1 if p.kind == "tsp" else p.max_vehicles
    window = vroom.TimeWindow(0, p.horizon) if p.windows is not None else None
    capacity = [p.capacity] if p.capacity is not None else ()
    problem.add_vehicle(
        [vroom.Vehicle(v, start=p.depot, end=p.depot, capacity=capacity, time_window=window) for v in range(vehicles)]
    )
    problem.add_job(
        [
            vroom.Job(
                i,
                location=i,
                default_service=int(p.service[i]),
                delivery=[int(p.demand[i])] if p.capacity is not None else vroom.Amount([]),
                time_windows=[vroom.TimeWindow(*p.windows[i])] if p.windows is not None else (),
            )
            for i in p.clients
        ]
    )
    solution = problem.solve(exploration_level=EXPLORATION_LEVEL, nb_threads=threads, timeout=timedelta(seconds=limit))
    document = solution.to_dict()
    routes = [[int(s["location_index"]) for s in r["steps"] if s["type"] == "job"] for r in document["routes"]]
    summary = document.get("summary", {})
    return Answer(
        routes=p.to_labels(routes),
        first_feasible_s=time.perf_counter() - started,
        notes={
            "exploration_level": EXPLORATION_LEVEL,
            "threads": threads,
            "timeout_s": limit,
            "computing_ms": summary.get("computing_times"),
            "claimed_cost": summary.get("cost", 0) / p.scale,
            "claimed_unassigned": summary.get("unassigned"),
        },
    )
