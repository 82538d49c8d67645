"""A ProblemSpec as the peer solvers need it: location indices, integer matrices and scaled windows.

Peers take integer data, so every number is scaled by the smallest power of ten that makes the matrix,
windows and service times whole (1 for TSPLIB/CVRPLIB nint, 10 for the Solomon one-decimal truncation).
The matrix is the one our verifier uses (app.problem.metrics), so peers and verifier see the same
distances. Only what the benchmarks need is supported: one depot, closed routes, capacity and time
windows, total distance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.problem.constraints import Capacity, TimeWindows
from app.problem.metrics import distance_matrix
from app.problem.spec import Objective, ProblemSpec

SCALES = (1, 10, 100, 1000)


class Unsupported(ValueError):
    """The spec uses something the peer runners do not model."""


@dataclass(frozen=True)
class BenchProblem:
    """Index-based view of a single-depot TSP/CVRP/VRPTW spec. Times are in scaled units from the start."""

    labels: list[str]
    depot: int
    clients: list[int]  # location indices of the stops, in location order
    matrix: np.ndarray  # float, the verifier's
    scale: int
    int_matrix: np.ndarray  # int64, round(matrix * scale)
    duration: np.ndarray  # int64 travel times, scaled (distance / speed)
    demand: np.ndarray  # int64 per location
    capacity: int | None
    max_vehicles: int
    windows: list[tuple[int, int]] | None  # per location, scaled; None without time windows
    service: np.ndarray  # int64 per location, scaled
    horizon: int  # latest return to the depot, scaled (large when unconstrained)
    xy: np.ndarray  # coordinates where the spec has them (zeros otherwise); peers route on the matrices

    @property
    def kind(self) -> str:
        if self.windows is not None:
            return "vrptw"
        return "cvrp" if self.capacity is not None else "tsp"

    def to_labels(self, routes: list[list[int]]) -> list[list[str]]:
        """Location-index routes (depot left out) to the verifier's stop labels; empty routes dropped."""
        return [[self.labels[i] for i in route] for route in routes if route]


def bench_problem(spec: ProblemSpec) -> BenchProblem:
    """Build the index view, or raise Unsupported naming what is not modelled."""
    if spec.objective is not Objective.total_distance:
        raise Unsupported(f"objective {spec.objective.value}")
    depots = spec.depot_labels()
    if len(depots) != 1 or spec.routes.each is not None or spec.routes.open_end:
        raise Unsupported("only one depot with closed routes")
    if any(loc.prize is not None for loc in spec.locations):
        raise Unsupported("optional stops")
    capacity_c = [c for c in spec.constraints if isinstance(c, Capacity)]
    windows_c = [c for c in spec.constraints if isinstance(c, TimeWindows)]
    others = [c.kind for c in spec.constraints if not isinstance(c, Capacity | TimeWindows)]
    if others:
        raise Unsupported(f"constraints {', '.join(sorted(set(others)))}")
    routes = spec.routes
    if routes.count is not None and routes.count > 1 and not routes.empty_allowed:
        raise Unsupported("an exact number of non-empty routes")

    labels = [loc.label for loc in spec.locations]
    depot = labels.index(depots[0])
    clients = [i for i in range(len(labels)) if i != depot]
    matrix = distance_matrix(spec)
    service_f = np.array([loc.service_time for loc in spec.locations], dtype=float)
    tw = windows_c[0] if windows_c else None
    speed = tw.speed if tw else 1.0
    start = tw.start_time if tw else 0.0
    windows_f = None
    horizon_f: float | None = None
    if tw is not None:
        horizon_f = tw.end_by - start if tw.end_by is not None else None
        depot_window = spec.locations[depot].window
        if depot_window is not None:
            late = depot_window[1] - start
            horizon_f = late if horizon_f is None else min(horizon_f, late)
        windows_f = [
            (max(0.0, w[0] - start), w[1] - start) if w is not None else (0.0, np.inf)
            for w in (loc.window for loc in spec.locations)
        ]
    seconds = np.asarray(spec.durations, dtype=float) if spec.durations is not None else None
    travel_f = tw.travel(matrix, seconds) if tw is not None else matrix / speed
    finite_windows = [v for w in windows_f or [] for v in w if np.isfinite(v)]
    scale = _scale([matrix, travel_f, service_f, np.array(finite_windows + [horizon_f or 0.0])])

    demand_f = np.array([loc.demand for loc in spec.locations], dtype=float)
    if not np.allclose(demand_f, np.rint(demand_f)):
        raise Unsupported("fractional demands")
    capacity = None
    if capacity_c:
        cap = min(c.capacity for c in capacity_c)
        capacity = int(np.floor(cap + 1e-9))

    upper = routes.upper_count
    max_vehicles = upper if upper is not None else len(clients)
    total_service = float(service_f.sum())
    big = int(scale * (float(matrix.max()) * len(labels) + total_service)) + 1  # beyond any schedule
    horizon = int(round(horizon_f * scale)) if horizon_f is not None else big
    windows = None
    if windows_f is not None:
        windows = [(int(round(a * scale)), int(round(b * scale)) if np.isfinite(b) else horizon) for a, b in windows_f]
    return BenchProblem(
        labels=labels,
        depot=depot,
        clients=clients,
        matrix=matrix,
        scale=scale,
        int_matrix=np.rint(matrix * scale).astype(np.int64),
        duration=np.rint(travel_f * scale).astype(np.int64),
        demand=np.rint(demand_f).astype(np.int64),
        capacity=capacity,
        max_vehicles=max_vehicles,
        windows=windows,
        service=np.rint(service_f * scale).astype(np.int64),
        horizon=horizon,
        xy=np.array([[loc.x or 0.0, loc.y or 0.0] for loc in spec.locations], dtype=float),
    )


def _scale(arrays: list[np.ndarray]) -> int:
    """The smallest power of ten making every array whole (to 1e-6), else the largest tried."""
    for scale in SCALES:
        if all(np.allclose(a * scale, np.rint(a * scale), rtol=0, atol=1e-6) for a in arrays if a.size):
            return scale
    return SCALES[-1]
