"""What every runner returns, and the registry the harness reads.

Runners report routes only (stop labels, depots left out) and when their first feasible answer
appeared; the harness re-costs and re-checks every answer with our verifier, so nothing a peer says
about its own cost or feasibility is used.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from app.problem.spec import ProblemSpec


@dataclass
class Answer:
    """A system's best routes and how it got there."""

    routes: list[list[str]]
    first_feasible_s: float | None  # since the runner started (model building included)
    notes: dict[str, Any] = field(default_factory=dict)  # settings and the system's own claims, for the record
    solve_s: float | None = None  # the system's call, when the runner did extra work around it


Runner = Callable[[ProblemSpec, float, int], Answer]


@dataclass(frozen=True)
class System:
    """A benchmarked system: where its runner lives, what it solves, and whether seeds change anything."""

    name: str
    module: str  # where the runner is: `package.module` (its `run`) or `package.module:function`
    families: frozenset[str]
    seeded: bool  # False: the answer does not depend on the seed, so it runs once per instance and limit
    listed: bool = True  # False: run only where named (the random tour's timed LKH), not by default

    def runner(self) -> Runner:
        """The runner, imported in this process (the harness runs it in a worker process instead)."""
        return load_runner(self.module)


def load_runner(where: str) -> Runner:
    """`package.module` (its `run`) or `package.module:function`."""
    module, _, name = where.partition(":")
    runner: Runner = getattr(importlib.import_module(module), name or "run")
    return runner


ALL_FAMILIES = frozenset({"tsp", "cvrp", "vrptw"})

SYSTEMS: dict[str, System] = {
    s.name: s
    for s in (
        System("routewright", "app.bench.peers.routewright", ALL_FAMILIES, True),
        System("routewright-1p", "app.bench.peers.routewright:run_one_process", ALL_FAMILIES, True),
        System("pyvrp", "app.bench.peers.pyvrp_peer", ALL_FAMILIES, True),
        System("ortools", "app.bench.peers.ortools_peer", ALL_FAMILIES, False),
        System("vroom", "app.bench.peers.vroom_peer", ALL_FAMILIES, False),
        System("lkh", "app.bench.peers.lkh_peer", frozenset({"tsp"}), False),
        System("lkh-timed", "app.bench.peers.lkh_peer:run_timed", frozenset({"tsp"}), True, listed=False),
    )
}
