"""`python -m app bench fleet`: Routewright against VROOM 1.15 (pyvroom) on generated VROOM inputs, written to
a section of docs/benchmarks.md.

The inputs mix what issue 15 lists (`generated`); pyvroom runs at exploration level 5 on 2 threads, searching
to its end; we run the app's own portfolio with the time limit, on the spec read from the same input (its twin
child started ahead, as a worker has it from its second run on), and both answers are judged in VROOM's
output terms by our verifier's timelines (app/vroom/output.py): priority left out, then tasks left out, then
cost. The machine's load average goes with each run (a shared machine gives each search less of a core).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import statistics
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from app.bench import sections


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
            step: dict[str, Any] = {"id": 100 + task, "location_index": index, "service": rng.randint(0, 300)}
            drop: dict[str, Any] = {"id": 100 + task, "location_index": index + 1, "service": rng.randint(0, 300)}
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


SECTION = "## Fleets against VROOM"
TOLERANCE = 0.0005  # a cost within 0.05 % of VROOM's counts as as good (the measure)


@dataclass(frozen=True)
class Comparison:
    """One generated input solved by both: VROOM's and our (priority left out, tasks left out, cost)."""

    tasks: int
    seed: int
    vroom: tuple[int, int, int]
    vroom_s: float
    ours: tuple[int, int, int]
    ours_s: float
    feasible: bool  # ours, by the verifier
    vroom_feasible: bool  # VROOM's routes, by the verifier
    load: float = 0.0  # the machine's load average (1 min) as ours began

    @property
    def ratio(self) -> float:
        """Our cost over VROOM's (the costs alone: where one leaves more out, compare the ranks)."""
        return self.ours[2] / self.vroom[2] if self.vroom[2] else math.inf

    @property
    def as_good(self) -> bool:
        """Ours at least as good in VROOM's order, cost within TOLERANCE."""
        if self.ours[:2] != self.vroom[:2]:
            return self.ours[:2] < self.vroom[:2]
        return self.ours[2] <= self.vroom[2] * (1 + TOLERANCE)


def compare(tasks: int, seed: int, limit: float) -> Comparison:
    """Both systems on `generated(seed, tasks)`: pyvroom to its end, ours through the portfolio at `limit`."""
    from app.solve import parallel
    from app.solve.portfolio import solve
    from app.solve.types import SolveCallbacks
    from app.verify import compile_spec, verify
    from app.vroom.input import VroomInput, read_vroom
    from app.vroom.output import vroom_rank, vroom_solution

    data = generated(seed, tasks)
    began = time.monotonic()
    reference = pyvroom_solution(data)
    vroom_s = time.monotonic() - began
    problem = read_vroom(VroomInput.model_validate(data))
    at = {v.id: i for i, v in enumerate(problem.vehicles)}
    theirs: list[list[str]] = [[] for _ in problem.vehicles]
    for route in reference["routes"]:
        theirs[at[route["vehicle"]]] = [f"{s['type']} {s['id']}" for s in route["steps"] if s["type"] in TASK_TYPES]
    compiled = compile_spec(problem.spec)
    parallel.keep_warm(wait=True)
    load = os.getloadavg()[0]
    began = time.monotonic()
    result = solve(compiled, limit, SolveCallbacks(), lambda: False)
    ours_s = time.monotonic() - began
    routes = result.best.routes if result.best is not None else []
    mine = vroom_solution(problem, routes)
    return Comparison(
        tasks=tasks,
        seed=seed,
        vroom=tuple(int(x) for x in vroom_rank(reference, problem)),  # type: ignore[arg-type]
        vroom_s=vroom_s,
        ours=tuple(int(x) for x in vroom_rank(mine, problem)),  # type: ignore[arg-type]
        ours_s=ours_s,
        feasible=verify(compiled, routes).feasible,
        vroom_feasible=verify(compiled, theirs).feasible,
        load=load,
    )


TASK_TYPES = ("job", "pickup", "delivery")


def _median(values: list[float]) -> str:
    return f"{statistics.median(values):.0f}"


def render(rows: list[Comparison], limit: float, command: str, loads: tuple[float, float] | None = None) -> str:
    """The section: medians per size over the seeds, and how often ours is at least as good."""
    shared = ""
    if loads is not None:
        shared = (
            f", load average (1 min) {loads[0]:.1f} at the start and {loads[1]:.1f} at the end (the machine is "
            "shared with other agents' runs, which take part of both cores from our search and its twin)"
        )
    lines = [
        SECTION,
        "",
        f"Generated by `{command}` — do not edit by hand; rerun the command. "
        f"{datetime.now(UTC).strftime('%Y-%m-%d %H:%M UTC')}, {os.cpu_count()} cores{shared}.",
        "",
        "Inputs from `app/bench/fleet.py` (`generated`): jobs and shipments over random points, two capacity "
        "dimensions, skills, one or two windows, shifts, one or two breaks per driver, priorities, max_tasks, "
        "max_travel_time, open ends, two depots, fixed costs, a distances matrix with per_km, and two tasks no "
        "vehicle can serve; one vehicle per ten tasks. VROOM: pyvroom 1.15, exploration level 5, 2 threads, "
        f"searching to its end. Ours: the portfolio (`app.solve.portfolio.solve`) at {limit:g} s on the spec "
        "read from the same input (the fleet engine's compiled annealing, app/solve/_fleetc.c, with a twin of "
        "another seed in a second process), both answers costed in VROOM's terms from our verifier's timelines. "
        'Rank = (priority left out, tasks left out, cost), smaller is better; "as good" allows 0.05 % on cost. '
        "Cost ratio = our cost over VROOM's (below 1: ours is cheaper; where VROOM leaves priority or tasks out "
        "the ranks decide, not the ratio).",
        "",
        "| tasks | seeds | VROOM rank (median) | VROOM s | ours rank (median) | ours s | cost ratio (median) | "
        "ours as good | all feasible |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for tasks in sorted({r.tasks for r in rows}):
        group = [r for r in rows if r.tasks == tasks]

        def rank(which: str, group: list[Comparison] = group) -> str:
            values = [getattr(r, which) for r in group]
            return " / ".join(_median([float(v[i]) for v in values]) for i in range(3))

        good = sum(r.as_good for r in group)
        feasible = all(r.feasible and r.vroom_feasible for r in group)
        lines.append(
            f"| {tasks} | {len(group)} | {rank('vroom')} | {statistics.median(r.vroom_s for r in group):.1f} | "
            f"{rank('ours')} | {statistics.median(r.ours_s for r in group):.1f} | "
            f"{statistics.median(r.ratio for r in group):.3f} | {good} of {len(group)} | "
            f"{'yes' if feasible else 'no'} |"
        )
    lines += [
        "",
        "Every run:",
        "",
        "| tasks | seed | VROOM | ours | cost ratio | as good | load |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.tasks} | {r.seed} | {r.vroom} | {r.ours} | {r.ratio:.3f} | {'✓' if r.as_good else '✗'} | "
            f"{r.load:.1f} |"
        )
    lines.append("")
    lines.append(
        "Before the compiled search (2026-12-24 08:42, the same command) ours was as good on 3, 2, 1 and 1 of 3 "
        "at 20, 50, 100 and 200 tasks, 23-46 % above VROOM's cost at 200: the Python search spent 2.8 s of the "
        "5 building its first answer there and made about 130 ruin-and-recreate steps in the rest."
    )
    lines.append("")
    lines.append(
        "Neither a reload nor a proof goes beyond VROOM here yet: reloads and the exact DP for fleets are not "
        "built (issue 15)."
    )
    return "\n".join(lines) + "\n"


def read_section(path: Path) -> str | None:
    """This command's section of `path` (`bench solvers` rewrites the file and keeps it)."""
    return sections.read_section(path, SECTION)


def write_section(path: Path, section: str) -> None:
    """Replace this command's section of `path`, or append it."""
    sections.write_section(path, SECTION, section)


def main(argv: Sequence[str]) -> int:
    """`python -m app bench fleet [--sizes 20,50,100,200] [--seeds 3] [--limit 5] [--out docs/benchmarks.md]`."""
    parser = argparse.ArgumentParser(prog="python -m app bench fleet", description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="20,50,100,200", help="tasks per input, comma-separated")
    parser.add_argument("--seeds", type=int, default=3, help="inputs per size (seeds 1..N; medians over them)")
    parser.add_argument("--limit", type=float, default=5.0, help="our time limit in seconds (default 5)")
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[2] / "docs" / "benchmarks.md")
    parser.add_argument("--no-write", action="store_true", help="print the section only")
    args = parser.parse_args(list(argv))
    sizes = [int(x) for x in args.sizes.split(",") if x.strip()]
    if not sizes or any(s < 1 for s in sizes) or args.seeds < 1 or args.limit <= 0:
        parser.error("--sizes, --seeds and --limit must be positive")
    try:
        import vroom  # noqa: F401
    except ImportError:
        print("error: pyvroom is not installed (it comes with the test extra: make install-test)", file=sys.stderr)
        return 2
    command = "python -m app bench fleet " + " ".join(argv) if argv else "python -m app bench fleet"
    rows: list[Comparison] = []
    start_load = os.getloadavg()[0]
    for tasks in sizes:
        for seed in range(1, args.seeds + 1):
            row = compare(tasks, seed, args.limit)
            rows.append(row)
            print(
                f"{tasks} tasks seed {seed}: VROOM {row.vroom} {row.vroom_s:.1f}s, ours {row.ours} {row.ours_s:.1f}s"
                f" (load {row.load:.1f})",
                file=sys.stderr,
            )
            if not args.no_write:
                write_section(args.out, render(rows, args.limit, command, (start_load, os.getloadavg()[0])))
    section = render(rows, args.limit, command, (start_load, os.getloadavg()[0]))
    if args.no_write:
        print(section)
    return 0
