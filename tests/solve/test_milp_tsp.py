"""MilpTSPGenerator: its proofs agree with the DP on random small tours and with TSPLIB's optima; out of time it
never claims a proof and its lower bound stays below the optimum; it declines everything but one closed plain
tour. The subtour separation finds the true minimum cut."""

from __future__ import annotations

import itertools
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.problem.instances import parse_instance_file
from app.problem.spec import ProblemSpec
from app.solve.exact import solve_exact
from app.solve.milp_tsp import MilpTSPGenerator, separate, stoer_wagner_cuts
from app.solve.tsp.engine import TSPGenerator
from app.solve.types import Budget, Candidate, Proposal
from app.verify import Compiled, compile_spec, verify
from tests.solve.problems import asymmetric_spec, with_prize

DATA = Path(__file__).resolve().parents[1] / "data"
SHARED = Path(__file__).resolve().parents[3] / "shared" / "benchmarks" / "tsplib"
SMALL = MilpTSPGenerator(min_stops=3)


def points(n: int, seed: int, metric: str = "euc_2d", **extra: Any) -> ProblemSpec:
    """A depot D and stops S1..Sn at seeded points in a 1000 x 1000 square (integer points, TSPLIB rounding
    for euc_2d; real points and real distances for euclidean)."""
    rng = np.random.default_rng(seed)
    xy = rng.integers(0, 1000, size=(n + 1, 2)) if metric == "euc_2d" else rng.uniform(0, 1000, size=(n + 1, 2))
    labels = ["D"] + [f"S{i}" for i in range(1, n + 1)]
    data: dict[str, Any] = {
        "locations": [{"label": lab, "x": float(x), "y": float(y)} for lab, (x, y) in zip(labels, xy, strict=True)],
        "metric": metric,
        "routes": {"count": 1, "start": "D"},
    }
    data.update(extra)
    return ProblemSpec.model_validate(data)


def proposals(
    gen: MilpTSPGenerator, problem: Compiled, seconds: float, incumbents: list[Candidate] | None = None
) -> list[Proposal]:
    assert gen.supports(problem)
    return list(gen.generate(problem, Budget(time_limit_s=seconds), incumbents or []))


def proven_cost(gen: MilpTSPGenerator, problem: Compiled, seconds: float = 10.0, **kw: Any) -> float:
    """The cost of the one proposal, which must be a verified proof with lower_bound equal to its cost."""
    (proposal,) = proposals(gen, problem, seconds, **kw)
    verdict = verify(problem, proposal.routes)
    assert verdict.feasible, verdict.messages()
    assert proposal.proven_optimal and proposal.generator == "milp"
    assert proposal.lower_bound == pytest.approx(verdict.cost, rel=1e-9)
    return verdict.cost


def engine_incumbent(problem: Compiled, seconds: float = 0.3) -> Candidate:
    """The TSP engine's best tour, as the portfolio would pass it on."""
    *_, last = TSPGenerator(seed=1).generate(problem, Budget(time_limit_s=seconds), [])
    verdict = verify(problem, last.routes)
    return Candidate(routes=last.routes, generator="tsp", iteration=0, elapsed_s=0.0, verdict=verdict)


@pytest.mark.parametrize("metric", ["euc_2d", "euclidean"])
@pytest.mark.parametrize("seed", range(6))
def test_proof_matches_the_dp_on_random_tours(seed: int, metric: str) -> None:
    spec = points(10 + seed % 5, seed=seed, metric=metric)
    problem = compile_spec(spec)
    exact = solve_exact(problem)
    assert exact is not None and exact[2]
    assert proven_cost(SMALL, problem) == pytest.approx(exact[1], rel=1e-9)


def test_proof_from_an_incumbent_matches_the_dp() -> None:
    problem = compile_spec(points(14, seed=11, metric="euclidean"))
    exact = solve_exact(problem)
    assert exact is not None
    incumbent = engine_incumbent(problem, 0.05)
    assert proven_cost(SMALL, problem, incumbents=[incumbent]) == pytest.approx(exact[1], rel=1e-9)


@pytest.mark.parametrize(("name", "optimum"), [("eil51", 426), ("berlin52", 7542)])
def test_tsplib_proven_at_the_optimum(name: str, optimum: int) -> None:
    problem = compile_spec(parse_instance_file(DATA / f"{name}.tsp"))
    gen = MilpTSPGenerator()
    assert proven_cost(gen, problem) == optimum  # alone: it finds the tour itself
    assert proven_cost(gen, problem, incumbents=[engine_incumbent(problem)]) == optimum


@pytest.mark.parametrize("seconds", [0.0, 0.002, 0.01, 0.03, 0.08])
def test_no_false_proof_when_time_runs_out(seconds: float) -> None:
    problem = compile_spec(parse_instance_file(DATA / "eil51.tsp"))
    incumbent = engine_incumbent(problem, 0.02)
    for proposal in proposals(MilpTSPGenerator(), problem, seconds, [incumbent]):
        verdict = verify(problem, proposal.routes)
        assert verdict.feasible
        assert verdict.cost <= incumbent.verdict.cost + 1e-9
        if proposal.proven_optimal:
            assert verdict.cost == 426
        assert proposal.lower_bound is None or proposal.lower_bound <= 426 + 1e-9


def test_a_cancelled_run_claims_nothing() -> None:
    problem = compile_spec(parse_instance_file(DATA / "berlin52.tsp"))
    incumbent = engine_incumbent(problem, 0.02)
    budget = Budget(time_limit_s=10.0, should_stop=lambda: True)
    for proposal in MilpTSPGenerator().generate(problem, budget, [incumbent]):
        assert not proposal.proven_optimal
        assert proposal.routes == incumbent.routes


def test_unfinished_proof_reports_a_valid_bound() -> None:
    """Large enough that the proof does not finish at once: the bound is below the optimum and above 0."""
    problem = compile_spec(points(120, seed=5))
    incumbent = engine_incumbent(problem, 0.3)
    found = proposals(MilpTSPGenerator(), problem, 30.0, [incumbent])
    assert found and found[-1].proven_optimal
    optimum = verify(problem, found[-1].routes).cost
    for seconds in (0.02, 0.1):
        (proposal,) = proposals(MilpTSPGenerator(), problem, seconds, [incumbent])
        assert proposal.proven_optimal or (proposal.lower_bound or 0.0) <= optimum + 1e-9
        assert not proposal.proven_optimal or verify(problem, proposal.routes).cost == optimum


@pytest.mark.parametrize(
    "changes",
    [
        {"constraints": [{"kind": "max_route_length", "limit": 10_000}]},
        {"routes": {"count": 2, "start": "D"}},
        {"routes": {"count": None, "min_count": 2, "start": "D"}},
        {"routes": {"count": 1, "start": "D", "end": "S1"}},
        {"routes": {"count": 1, "start": "D", "open_end": True}},
        {"objective": "longest_route"},
        {"prize": True},
        {"few": True},
        {"many": True},
        {"asymmetric": True},
    ],
)
def test_declines_anything_but_one_closed_plain_tour(changes: dict[str, Any]) -> None:
    gen = MilpTSPGenerator()
    if changes.pop("few", False):
        spec = points(17, seed=1)
    elif changes.pop("many", False):
        spec = points(401, seed=1)
    elif changes.pop("asymmetric", False):
        spec = asymmetric_spec(30)
    elif changes.pop("prize", False):
        spec = with_prize(points(20, seed=1), "S1", 5.0)
    else:
        spec = points(20, seed=1, **changes)
    assert not gen.supports(compile_spec(spec))


def test_supports_plain_tours_in_its_size_range() -> None:
    gen = MilpTSPGenerator()
    assert gen.supports(compile_spec(points(18, seed=1)))
    assert gen.supports(compile_spec(points(400, seed=1)))


def test_stoer_wagner_finds_the_minimum_cut() -> None:
    rng = np.random.default_rng(4)
    for _ in range(20):
        m = 7
        w = np.triu(rng.uniform(0, 1, size=(m, m)) * (rng.uniform(size=(m, m)) < 0.6), 1)
        w = w + w.T
        best = min(
            w[np.ix_(side, [v for v in range(m) if v not in side])].sum()
            for k in range(1, m)
            for side in map(list, itertools.combinations(range(m), k))
        )
        cuts = stoer_wagner_cuts(w, np.inf)
        values = [w[np.ix_(c, [v for v in range(m) if v not in c])].sum() for c in cuts]
        assert min(values) == pytest.approx(best)


def test_separation_cuts_two_subtours() -> None:
    """Two triangles of x = 1 joined by nothing, and a connected LP point with a weak cut (x = 0.5 bridge)."""
    ei = np.array([0, 1, 0, 3, 4, 3])
    ej = np.array([1, 2, 2, 4, 5, 5])
    masks = separate(6, ei, ej, np.ones(6))
    assert sorted(sorted(np.nonzero(m)[0].tolist()) for m in masks) == [[0, 1, 2], [3, 4, 5]]
    ei2, ej2 = np.append(ei, [0, 3]), np.append(ej, [3, 2])
    x = np.array([1, 0.5, 0.5, 1, 0.5, 0.5, 0.5, 0.5])
    masks = separate(6, ei2, ej2, x)
    sets = [sorted(np.nonzero(m)[0].tolist()) for m in masks]
    assert any(s in ([0, 1, 2], [3, 4, 5]) for s in sets)


def test_kroa100_timing_printed() -> None:
    """Timing only (the Done-when asks for proofs up to 100 stops within 5 s); nothing asserted about time."""
    path = SHARED / "kroA100.tsp"
    if not path.exists():
        pytest.skip("../shared/benchmarks/tsplib is absent")
    problem = compile_spec(parse_instance_file(path))
    incumbent = engine_incumbent(problem, 1.0)
    started = time.monotonic()
    cost = proven_cost(MilpTSPGenerator(), problem, 30.0, incumbents=[incumbent])
    print(f"kroA100: proven {cost:.0f} in {time.monotonic() - started:.2f} s (incumbent {incumbent.verdict.cost:.0f})")
    assert cost == 21282
