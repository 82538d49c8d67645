"""Each peer runner, in-process on tiny hand-made problems: its routes pass our verifier.

The runners' own claims are not looked at; feasibility and cost come from app.verify.
"""

from __future__ import annotations

import numpy as np
import pytest

from app.bench.peers.base import SYSTEMS
from app.bench.problem import Unsupported, bench_problem
from app.problem.spec import Objective, ProblemSpec
from app.verify import verify

PEERS = ["pyvrp", "ortools", "vroom", "lkh"]


def tsp(n: int = 12) -> ProblemSpec:
    xy = np.random.default_rng(0).integers(0, 100, (n, 2))
    return ProblemSpec(
        metric="euc_2d",
        locations=[{"label": f"p{i}", "x": float(x), "y": float(y)} for i, (x, y) in enumerate(xy)],
        routes={"count": 1, "start": "p3"},  # the depot need not be the first location
    )


def cvrp(n: int = 14) -> ProblemSpec:
    rng = np.random.default_rng(1)
    xy, demand = rng.integers(0, 100, (n, 2)), rng.integers(1, 10, n)
    return ProblemSpec(
        metric="euc_2d",
        locations=[
            {"label": str(i + 1), "x": float(x), "y": float(y), "demand": 0.0 if i == 0 else float(demand[i])}
            for i, (x, y) in enumerate(xy)
        ],
        routes={"count": None, "max_count": 6, "start": "1"},
        constraints=[{"kind": "capacity", "capacity": 20}],
    )


def vrptw(n: int = 12) -> ProblemSpec:
    rng = np.random.default_rng(2)
    locations = []
    for i, (x, y) in enumerate(rng.integers(0, 50, (n, 2))):
        ready = float(rng.integers(0, 100))
        locations.append(
            {
                "label": str(i),
                "x": float(x),
                "y": float(y),
                "demand": 0.0 if i == 0 else 4.0,
                "service_time": 0.0 if i == 0 else 5.0,
                "window": None if i == 0 else (ready, ready + 60.0),
            }
        )
    return ProblemSpec(
        metric="euclidean_trunc1",
        locations=locations,
        routes={"count": None, "max_count": 8, "start": "0"},
        constraints=[{"kind": "capacity", "capacity": 20}, {"kind": "time_windows", "end_by": 400.0}],
    )


CASES = {"tsp": tsp, "cvrp": cvrp, "vrptw": vrptw}


@pytest.mark.parametrize("family", list(CASES))
@pytest.mark.parametrize("peer", PEERS)
def test_peer_answers_verify(peer: str, family: str) -> None:
    system = SYSTEMS[peer]
    spec = CASES[family]()
    if family not in system.families:
        with pytest.raises(Unsupported):
            system.runner()(spec, 0.2, 1)
        return
    answer = system.runner()(spec, 0.2, 1)
    verdict = verify(spec, answer.routes)
    assert verdict.feasible, verdict.messages()
    assert answer.first_feasible_s is not None and answer.first_feasible_s >= 0


def test_peers_agree_on_a_small_tour() -> None:
    """On 12 points every engine finds the optimum, so the label mapping round-trips exactly."""
    spec = tsp()
    costs = {peer: verify(spec, SYSTEMS[peer].runner()(spec, 0.3, 1).routes).cost for peer in PEERS}
    assert len(set(costs.values())) == 1, costs


def test_bench_problem_scales_one_decimal_distances_by_ten() -> None:
    problem = bench_problem(vrptw())
    assert problem.scale == 10
    assert np.array_equal(problem.int_matrix, np.rint(problem.matrix * 10))
    assert problem.horizon == 4000 and problem.windows is not None
    assert problem.service[1] == 50


def test_unsupported_kinds_are_refused() -> None:
    spec = tsp().model_copy(update={"objective": Objective.longest_route})
    with pytest.raises(Unsupported):
        bench_problem(spec)
