"""Systems that misbehave on purpose, to show the harness trusts only the verifier and its own clock."""

from __future__ import annotations

import time

from app.bench.peers.base import Answer
from app.problem.spec import ProblemSpec


def liar(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    """Every stop in file order on one route, claiming a cost of 0 and a proof of optimality."""
    return Answer(routes=[spec.stop_labels()], first_feasible_s=0.0, notes={"claimed_cost": 0, "optimal": True})


def hang(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    """Never answers."""
    while True:
        time.sleep(1)


def crash(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    raise RuntimeError("peer fell over")
