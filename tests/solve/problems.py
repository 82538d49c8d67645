"""Seeded random problems for the solver's tests, and a helper that solves and checks with the verifier."""

from __future__ import annotations

import random
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from app.problem.spec import ProblemSpec
from app.solve.local_search import LocalSearchGenerator
from app.solve.portfolio import SolveResult, solve
from app.solve.types import Budget, Candidate, Generator, SolveCallbacks
from app.verify import Compiled, Verdict, compile_spec, verify


def scatter(n: int, seed: int, depots: tuple[str, ...] = ("D",), **changes: Any) -> ProblemSpec:
    """Depots near the middle of a 100 x 100 square and n stops S0.. scattered uniformly over it.

    `demand`, `prize`, `windows` (True) and `service` give every stop those fields; other keyword
    arguments replace top-level spec fields (routes defaults to one closed tour from the first depot).
    """
    rng = random.Random(seed)
    demand = changes.pop("demand", None)
    prize = changes.pop("prize", None)
    windows = changes.pop("windows", False)
    service = changes.pop("service", 0.0)
    locations: list[dict[str, Any]] = [{"label": d, "x": 50.0 + 5 * i, "y": 50.0} for i, d in enumerate(depots)]
    for i in range(n):
        loc: dict[str, Any] = {"label": f"S{i}", "x": round(rng.uniform(0, 100), 2), "y": round(rng.uniform(0, 100), 2)}
        if demand is not None:
            loc["demand"] = rng.randint(1, demand)
        if prize is not None:
            loc["prize"] = prize
        if windows:
            opens = rng.uniform(0, 300)
            loc["window"] = (round(opens, 2), round(opens + rng.uniform(80, 200), 2))
            loc["service_time"] = service
        locations.append(loc)
    data: dict[str, Any] = {"locations": locations, "routes": {"start": depots[0]}}
    data.update(changes)
    return ProblemSpec.model_validate(data)


@dataclass
class Observed:
    """Everything the callbacks heard during one solve."""

    candidates: list[Candidate] = field(default_factory=list)
    bests: list[Candidate] = field(default_factory=list)
    progress: list[tuple[int, float | None, float]] = field(default_factory=list)

    def callbacks(self) -> SolveCallbacks:
        return SolveCallbacks(
            on_candidate=self.candidates.append,
            on_best=self.bests.append,
            on_progress=lambda count, best, elapsed: self.progress.append((count, best, elapsed)),
        )


@dataclass
class Solved:
    problem: Compiled
    result: SolveResult
    seen: Observed
    elapsed: float

    @property
    def routes(self) -> list[list[str]]:
        assert self.result.best is not None
        return self.result.best.routes


def run(spec: ProblemSpec, limit: float = 1.0, local_only: bool = False, **kwargs: Any) -> Solved:
    """Solve with the portfolio (or the local search alone) and re-verify the best answer."""
    problem = compile_spec(spec)
    seen = Observed()
    generators = [LocalSearchGenerator()] if local_only else None
    started = time.monotonic()
    result = solve(problem, limit, seen.callbacks(), kwargs.pop("should_stop", lambda: False), generators=generators)
    elapsed = time.monotonic() - started
    return Solved(problem, result, seen, elapsed)


def feasible(solved: Solved) -> list[list[str]]:
    """The best answer's routes, after checking that the verifier finds them feasible."""
    best = solved.result.best
    assert best is not None, solved.result.infeasible_reason
    verdict = verify(solved.problem, best.routes)
    assert verdict.feasible, verdict.messages()
    assert verdict.cost == best.verdict.cost
    return best.routes


def length(problem: Compiled, start: str, stops: list[str], end: str | None) -> float:
    """Length of one route from the matrix, depots included."""
    idx = [problem.index_of[start], *(problem.index_of[s] for s in stops)]
    if end is not None:
        idx.append(problem.index_of[end])
    return float(sum(problem.matrix[a, b] for a, b in zip(idx, idx[1:], strict=False)))


def tour_bound(points: np.ndarray) -> float:
    """Beardwood-Halton-Hammersley estimate of an optimal random tour in a square (0.7124 sqrt(n A))."""
    span = points.max(axis=0) - points.min(axis=0)
    return 0.7124 * float(np.sqrt(len(points) * span[0] * span[1]))


KINDS = (
    "capacity",
    "max_route_length",
    "max_stops_per_route",
    "time_windows",
    "precedence",
    "assignment",
    "visit_exactly",
    "one_per_group",
)


def random_small(seed: int, most: int = 5) -> ProblemSpec:
    """A random tiny problem mixing route shapes, up to three rule kinds and an objective (for DP checks)."""
    rng = random.Random(seed)
    n = rng.randint(3, most)
    depots = ["D"] if rng.random() < 0.7 else ["D", "E"]
    locations: list[dict[str, Any]] = [{"label": d, "x": rng.uniform(0, 100), "y": rng.uniform(0, 100)} for d in depots]
    for i in range(n):
        loc: dict[str, Any] = {
            "label": f"S{i}",
            "x": rng.uniform(0, 100),
            "y": rng.uniform(0, 100),
            "demand": rng.randint(1, 5),
        }
        if rng.random() < 0.2:
            loc["prize"] = rng.uniform(10, 80)
        if rng.random() < 0.3:
            opens = rng.uniform(0, 150)
            loc["window"] = (opens, opens + rng.uniform(20, 150))
            loc["service_time"] = rng.uniform(0, 10)
        locations.append(loc)
    routes: dict[str, Any]
    if len(depots) == 2 or rng.random() < 0.4:
        each = [{"start": rng.choice(depots), "end": rng.choice([*depots, None])} for _ in range(rng.randint(1, 3))]
        routes = {"each": each, "empty_allowed": rng.random() < 0.5}
    elif rng.random() < 0.5:
        routes = {
            "start": "D",
            "count": rng.randint(1, 3),
            "empty_allowed": rng.random() < 0.5,
            "open_end": rng.random() < 0.3,
        }
    else:
        routes = {"start": "D", "count": None, "min_count": rng.randint(0, 2), "max_count": rng.choice([None, 2, 3])}
    constraints: list[dict[str, Any]] = []
    for kind in rng.sample(KINDS, rng.randint(0, 3)):
        if kind == "capacity":
            constraints.append({"kind": kind, "capacity": rng.randint(5, 15)})
        elif kind == "max_route_length":
            constraints.append({"kind": kind, "limit": rng.uniform(150, 300)})
        elif kind == "max_stops_per_route":
            constraints.append({"kind": kind, "limit": rng.randint(1, 4)})
        elif kind == "time_windows":
            constraints.append({"kind": kind, "speed": rng.choice([1.0, 2.0]), "end_by": rng.choice([None, 400.0])})
        elif kind == "precedence":
            a, b = rng.sample(range(n), 2)
            constraints.append({"kind": kind, "before": f"S{a}", "after": f"S{b}", "same_route": rng.random() < 0.5})
        elif kind == "assignment":
            constraints.append({"kind": kind, "stop": f"S{rng.randrange(n)}", "route": rng.randint(1, 2)})
        elif kind == "visit_exactly":
            constraints.append({"kind": kind, "k": rng.randint(1, n)})
        else:
            picked = [f"S{x}" for x in rng.sample(range(n), 3)]
            constraints.append({"kind": kind, "groups": [picked[:2], picked[2:]]})
    objective = rng.choice(["total_distance"] * 3 + ["longest_route", "longest_leg"])
    return ProblemSpec.model_validate(
        {"locations": locations, "routes": routes, "constraints": constraints, "objective": objective}
    )


def integer_points(n: int, seed: int = 1, depots: tuple[str, ...] = ("D",), **extra: Any) -> ProblemSpec:
    """Depots and stops S1..Sn at seeded integer points in a 100 x 100 square, plus `extra` spec fields
    (`loc_<label>` entries update that location)."""
    rng = np.random.default_rng(seed)
    xy = rng.integers(0, 100, size=(len(depots) + n, 2))
    labels = list(depots) + [f"S{i}" for i in range(1, n + 1)]
    locs = [{"label": label, "x": float(x), "y": float(y)} for label, (x, y) in zip(labels, xy, strict=True)]
    for loc in locs:
        loc.update(extra.pop("loc_" + loc["label"], {}))
    data: dict[str, Any] = {"locations": locs, "routes": {"count": 1, "start": depots[0]}}
    data.update(extra)
    return ProblemSpec.model_validate(data)


def best_verified(
    gen: Generator,
    spec: ProblemSpec,
    seconds: float,
    incumbents: list[Candidate] | None,
    why_not: Any,
) -> tuple[Verdict, list]:
    """The best verified answer `gen` yields within `seconds`; it must take the spec (else `why_not` says why)
    and every proposal must be feasible."""
    problem = compile_spec(spec)
    assert gen.supports(problem), why_not(problem)
    best: tuple[Verdict, list] | None = None
    for proposal in gen.generate(problem, Budget(time_limit_s=seconds), incumbents or []):
        verdict = verify(problem, proposal.routes)
        assert verdict.feasible, verdict.messages()
        if best is None or verdict.cost <= best[0].cost:
            best = (verdict, proposal.routes)
    assert best is not None
    return best


def asymmetric_spec(n: int) -> ProblemSpec:
    """One tour over n locations whose matrix is 1 one way and 2 the other: what tour-only engines decline."""
    matrix = [[0.0 if i == j else float(1 + (i < j)) for j in range(n)] for i in range(n)]
    return ProblemSpec.model_validate(
        {
            "locations": [{"label": f"L{i}"} for i in range(n)],
            "metric": "matrix",
            "matrix": matrix,
            "routes": {"count": 1, "start": "L0"},
        }
    )


def with_prize(spec: ProblemSpec, label: str, prize: float) -> ProblemSpec:
    """The spec with `label` made an optional stop worth `prize`."""
    locations = [loc.model_copy(update={"prize": prize}) if loc.label == label else loc for loc in spec.locations]
    return spec.model_copy(update={"locations": locations})
