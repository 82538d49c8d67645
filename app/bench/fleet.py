"""`python -m app bench fleet`: Routewright against VROOM 1.15 (pyvroom) on generated VROOM inputs, written to
a section of docs/benchmarks.md.

The inputs mix what issue 15 lists (`generated`); pyvroom runs at exploration level 5 on 2 threads, searching
to its end; we run the app's own portfolio with the time limit, on the spec read from the same input, and
both answers are judged in VROOM's output terms by our verifier's timelines (app/vroom/output.py): priority
left out, then tasks left out, then cost.
"""

from __future__ import annotations

import json
import math
import random
import tempfile
from pathlib import Path
from typing import Any


def generated(seed: int, tasks: int = 20, vehicles: int | None = None, breaks: bool = True) -> dict[str, Any]:
    """Jobs and shipments over random points (durations in seconds, distances in metres at 10 m/s): two
    capacity dimensions, skills, one or two windows, shifts, one or two breaks per driver (a break with one or
    two windows), priorities, max_tasks, max_travel_time, open ends, two depots, fixed costs, per_km, and two
    tasks no vehicle can serve (a skill nobody has, a window before anyone can arrive). Vehicles: one per ten
    tasks, at least three."""
    vehicles = vehicles if vehicles is not None else max(3, tasks // 10)
    rng = random.Random(seed)
    points = [(rng.uniform(0, 10_000), rng.uniform(0, 10_000)) for _ in range(tasks + 2)]
    n = len(points)
    distances = [[int(round(math.dist(points[i], points[j]))) for j in range(n)] for i in range(n)]
    durations = [[int(round(d / 10)) for d in row] for row in distances]
    day = 8 * 3600
    out_vehicles = []
    for v in range(vehicles):
        vehicle: dict[str, Any] = {
            "id": v + 1,
            "start_index": v % 2,
            "capacity": [rng.randint(8, 20), rng.randint(4, 10)],
            "skills": [1] if v % 2 == 0 else [2],
            "time_window": [0, day - rng.randint(0, 2) * 3600],
            "costs": {"fixed": rng.choice([0, 500, 1000]), "per_km": rng.choice([0, 100])},
        }
        if v != 1:
            vehicle["end_index"] = v % 2
        if v == 0:
            vehicle["max_tasks"] = max(3, tasks // 3)
        if v == 2:
            vehicle["max_travel_time"] = 4 * 3600
        if breaks:  # within every shift (the shortest ends at 6 h), in the order they can be taken
            lunch = [[4 * 3600, 5 * 3600]] if rng.random() < 0.5 else [[3 * 3600, 4 * 3600], [5 * 3600, 6 * 3600]]
            vehicle["breaks"] = [{"id": 10 * v + 2, "service": 1800, "time_windows": lunch}]
            if v % 3 == 0:
                vehicle["breaks"].insert(0, {"id": 10 * v + 1, "service": 600, "time_windows": [[5400, 9000]]})
        out_vehicles.append(vehicle)
    jobs: list[dict[str, Any]] = []
    shipments: list[dict[str, Any]] = []
    index = 2
    task = 0
    while task < tasks:
        windows = None
        if rng.random() < 0.5:
            a = rng.randint(0, day - 7200)
            windows = [[a, a + 3600]] if rng.random() < 0.5 else [[a, a + 1800], [min(day, a + 5400), day]]
        common: dict[str, Any] = {}
        if rng.random() < 0.3:
            common["skills"] = [rng.choice([1, 2])]
        if rng.random() < 0.3:
            common["priority"] = rng.choice([10, 50])
        if task + 2 <= tasks and rng.random() < 0.25:
            step = {"id": 100 + task, "location_index": index, "service": rng.randint(0, 300)}
            drop = {"id": 100 + task, "location_index": index + 1, "service": rng.randint(0, 300)}
            if windows:
                drop["time_windows"] = windows
            shipments.append({"pickup": step, "delivery": drop, "amount": [rng.randint(1, 3), 1], **common})
            index += 2
            task += 2
            continue
        job: dict[str, Any] = {"id": 1 + task, "location_index": index, "service": rng.randint(0, 600), **common}
        job["delivery" if rng.random() < 0.7 else "pickup"] = [rng.randint(1, 4), rng.randint(0, 2)]
        if windows:
            job["time_windows"] = windows
        jobs.append(job)
        index += 1
        task += 1
    jobs.append({"id": 900, "location_index": 2, "skills": [3]})  # no vehicle has skill 3
    jobs.append({"id": 901, "location_index": n - 1, "time_windows": [[0, 1]]})  # closes before anyone arrives
    return {
        "vehicles": out_vehicles,
        "jobs": jobs,
        "shipments": shipments,
        "matrices": {"car": {"durations": durations, "distances": distances}},
    }


def pyvroom_solution(data: dict[str, Any], exploration: int = 5, threads: int = 2) -> dict[str, Any]:
    """VROOM 1.15's own answer (pyvroom), searched to its end."""
    import vroom

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "input.json"
        path.write_text(json.dumps(data))
        problem = vroom.Input.from_json(path)
        solution: dict[str, Any] = problem.solve(exploration_level=exploration, nb_threads=threads).to_dict()
    return solution
