"""The study's requests: one ProblemSpec per (problem type, stops, seed), a pure function of the three.

The paper's four problem types, named as it names them: a TSP; several days from one depot; a depot each
day; and a self-formulated one with side constraints (no template holds it: several days from one depot
with a capacity and orders between stops). Places are uniform on a 100 x 100 square, as the paper's
Euclidean cities, drawn by `random.Random` from a string seed, which gives the same numbers on every
Python, so the set file keeps only the seeds and a digest of each spec.
"""

from __future__ import annotations

import hashlib
import json
import math
import random
from dataclasses import dataclass

from app.problem.spec import ProblemSpec

TYPES = ("tsp", "one_depot", "depot_each_day", "self_formulated")
TYPE_NAMES = {
    "tsp": "TSP",
    "one_depot": "several days from one depot",
    "depot_each_day": "a depot each day",
    "self_formulated": "self-formulated",
}
SIZES = (15, 20, 30, 50, 100)
SEEDS = (1, 2)
SIDE = 100.0


@dataclass(frozen=True)
class Problem:
    """One request of the study: its type, size and seed, and the spec they make."""

    kind: str
    stops: int
    seed: int
    spec: ProblemSpec

    @property
    def id(self) -> str:
        return case_id(self.kind, self.stops, self.seed)


def case_id(kind: str, stops: int, seed: int) -> str:
    return f"{kind}-{stops}-s{seed}"


def days_for(stops: int) -> int:
    """Days (routes) of the multi-day types: a handful, growing slowly with the stops."""
    return 3 if stops <= 20 else 4 if stops <= 30 else 5 if stops <= 50 else 8


def _point(rng: random.Random) -> tuple[float, float]:
    return round(rng.uniform(0.0, SIDE), 1), round(rng.uniform(0.0, SIDE), 1)


def make(kind: str, stops: int, seed: int) -> Problem:
    """The request of that type, size and seed."""
    if kind not in TYPES:
        raise ValueError(f"unknown problem type {kind!r}; one of {', '.join(TYPES)}")
    rng = random.Random(f"routewright-study/{kind}/{stops}/{seed}")
    days = days_for(stops)
    depots = [f"H{d + 1}" for d in range(days)] if kind == "depot_each_day" else ["D"]
    locations: list[dict[str, object]] = [
        {"label": label, "x": x, "y": y} for label in depots for x, y in [_point(rng)]
    ]
    labels = [f"S{i + 1}" for i in range(stops)]
    locations += [{"label": label, "x": x, "y": y} for label in labels for x, y in [_point(rng)]]
    routes: dict[str, object]
    constraints: list[dict[str, object]] = []
    if kind == "tsp":
        routes = {"count": 1, "start": "D"}
    elif kind == "one_depot":
        routes = {"count": days, "start": "D", "empty_allowed": False}
    elif kind == "depot_each_day":
        routes = {"count": days, "empty_allowed": False, "each": [{"start": h, "end": h} for h in depots]}
    else:
        routes = {"count": days, "start": "D", "empty_allowed": False}
        demands = [rng.randint(1, 9) for _ in labels]
        for location, demand in zip(locations[1:], demands, strict=True):
            location["demand"] = float(demand)
        constraints.append({"kind": "capacity", "capacity": float(_capacity(demands, days))})
        picked = rng.sample(labels, 4)
        constraints += [
            {"kind": "precedence", "before": picked[0], "after": picked[1]},
            {"kind": "precedence", "before": picked[2], "after": picked[3]},
        ]
    spec = ProblemSpec.model_validate(
        {
            "name": f"study {case_id(kind, stops, seed)}",
            "locations": locations,
            "metric": "euclidean",
            "routes": routes,
            "constraints": constraints,
            "objective": "total_distance",
        }
    )
    return Problem(kind, stops, seed, spec)


def _capacity(demands: list[int], days: int) -> int:
    """A capacity with some slack (a fifth over an even share) that first-fit decreasing packs into `days`
    routes, raised until it does: every request of the set is feasible by construction."""
    capacity = max(max(demands), math.ceil(1.2 * sum(demands) / days))
    while not _packs(demands, days, capacity):
        capacity += 1
    return capacity


def _packs(demands: list[int], days: int, capacity: int) -> bool:
    loads = [0] * days
    for demand in sorted(demands, reverse=True):
        fit = next((i for i, load in enumerate(loads) if load + demand <= capacity), None)
        if fit is None:
            return False
        loads[fit] += demand
    return True


def every_problem(sizes: tuple[int, ...] = SIZES, seeds: tuple[int, ...] = SEEDS) -> list[Problem]:
    """The whole set, type by type, smallest first."""
    return [make(kind, stops, seed) for kind in TYPES for stops in sizes for seed in seeds]


def digest(spec: ProblemSpec) -> str:
    """A short hash of the spec's JSON: the set file's check that a seed still makes the same request."""
    text = json.dumps(spec.model_dump(mode="json", exclude_none=True), sort_keys=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
