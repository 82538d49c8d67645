"""TSPGenerator: tours, fixed-end and open paths come out optimal on small instances (checked by brute force)
and at the optimum on eil51/berlin52; the move code keeps the tour a permutation with its length tracked
exactly and its fixed edge in place; everything that is not one plain tour is declined."""

from __future__ import annotations

import random
from itertools import permutations
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.problem.instances import parse_instance_file
from app.problem.spec import ProblemSpec
from app.solve.tsp import tour_native
from app.solve.tsp.engine import TourModel, TourSearch, TSPGenerator, greedy_tour, why_not
from app.solve.types import Budget, Candidate
from app.verify import Verdict, compile_spec, verify
from tests.solve.problems import asymmetric_spec, with_prize

DATA = Path(__file__).resolve().parents[1] / "data"


@pytest.fixture(autouse=True, params=["native", "python"])
def engine(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Every test runs with the compiled inner loop and with the pure-Python fallback."""
    if request.param == "python":
        monkeypatch.setattr(tour_native, "native", None)
    else:
        assert tour_native.available() is not None, "the C extension app.solve._tourc was not built"
    return request.param


def points(n: int, seed: int = 3, depots: tuple[str, ...] = ("D",), **extra: Any) -> ProblemSpec:
    """Depots and stops S1..Sn at seeded integer points in a 1000 x 1000 square, TSPLIB rounding."""
    rng = np.random.default_rng(seed)
    xy = rng.integers(0, 1000, size=(len(depots) + n, 2))
    labels = list(depots) + [f"S{i}" for i in range(1, n + 1)]
    data: dict[str, Any] = {
        "locations": [{"label": lab, "x": float(x), "y": float(y)} for lab, (x, y) in zip(labels, xy, strict=True)],
        "metric": "euc_2d",
        "routes": {"count": 1, "start": depots[0]},
    }
    data.update(extra)
    return ProblemSpec.model_validate(data)


def run(spec: ProblemSpec, seconds: float = 0.3, incumbents: list[Candidate] | None = None) -> tuple[Verdict, list]:
    problem = compile_spec(spec)
    gen = TSPGenerator(seed=2)
    assert gen.supports(problem), why_not(problem)
    best = None
    bound = None
    for proposal in gen.generate(problem, Budget(time_limit_s=seconds), incumbents or []):
        verdict = verify(problem, proposal.routes)
        assert verdict.feasible, verdict.messages()
        # every proposal improves, or repeats the best once with the bound that came after it
        new_bound = proposal.lower_bound is not None and proposal.lower_bound != bound
        assert best is None or verdict.cost < best[0].cost or (verdict.cost == best[0].cost and new_bound)
        bound = proposal.lower_bound
        best = (verdict, proposal.routes)
    assert best is not None
    return best


def brute_force(spec: ProblemSpec) -> float:
    """The shortest route over every order of the stops (the spec's ends, open or closed)."""
    problem = compile_spec(spec)
    m, idx = problem.matrix, problem.index_of
    ends = spec.routes.ends(0)
    best = np.inf
    for order in permutations(problem.stops):
        nodes = [idx[ends.start], *(idx[s] for s in order)] + ([idx[ends.end]] if ends.end is not None else [])
        best = min(best, float(m[nodes[:-1], nodes[1:]].sum()))
    return best


@pytest.mark.parametrize(
    "routes",
    [
        {"count": 1, "start": "D"},
        {"count": 1, "start": "D", "open_end": True},
        {"count": 1, "start": "D", "end": "E"},
        {"count": None, "start": "D"},
        {"each": [{"start": "E", "end": None}]},
    ],
)
def test_small_tours_and_paths_are_optimal(routes: dict[str, Any]) -> None:
    depots = ("E",) if "each" in routes else ("D", "E") if routes.get("end") == "E" else ("D",)
    spec = points(8, depots=depots, routes=routes)
    verdict, answer = run(spec, 0.3)
    assert len(answer) == 1 and len(answer[0]) == 8
    assert verdict.cost == pytest.approx(brute_force(spec))


@pytest.mark.parametrize(("name", "optimum"), [("eil51.tsp", 426), ("berlin52.tsp", 7542)])
def test_tsplib_optimum_within_a_second(name: str, optimum: float, engine: str) -> None:
    """The C loop reaches the optimum; the Python fallback (no compiler at install) comes within 1 %: on a
    loaded machine its second is sometimes one kick short (eil51: 427 for 426)."""
    verdict, _ = run(parse_instance_file(DATA / name), 1.0)
    if engine == "native":
        assert verdict.cost == pytest.approx(optimum)
    else:
        assert optimum <= verdict.cost <= 1.01 * optimum


def test_first_answer_is_fast_on_two_thousand_stops() -> None:
    spec = points(2000, seed=5)
    problem = compile_spec(spec)
    budget = Budget(time_limit_s=2.0)
    first = next(iter(TSPGenerator().generate(problem, budget, [])))
    assert budget.elapsed() < 1.0
    assert verify(problem, first.routes).feasible


@pytest.mark.parametrize(
    "routes",
    [{"count": 1, "start": "D"}, {"count": 1, "start": "D", "open_end": True}, {"count": 1, "start": "D", "end": "E"}],
)
def test_moves_keep_the_tour_whole_and_its_length_exact(routes: dict[str, Any]) -> None:
    spec = points(150, seed=7, depots=("D", "E"), routes=routes)
    model = TourModel(compile_spec(spec))
    ts = TourSearch(model, greedy_tour(model), random.Random(0))
    ts._push(*ts.tour)
    ts.descend()
    for _ in range(150):
        if ts.kick():
            ts.descend()
        assert sorted(ts.tour) == sorted(model.nodes)
        assert all(ts.pos[v] == i for i, v in enumerate(ts.tour))
        assert ts.length == pytest.approx(model.length(ts.tour), abs=1e-6)
        if model.fixed is not None:
            a, b = model.fixed
            assert abs(ts.pos[a] - ts.pos[b]) in (1, len(ts.tour) - 1)


def test_warm_start_from_an_incumbent() -> None:
    spec = points(300, seed=9)
    first, routes = run(spec, 0.5)
    incumbent = Candidate(routes=routes, generator="x", iteration=0, elapsed_s=0.0, verdict=first)
    problem = compile_spec(spec)
    proposal = next(iter(TSPGenerator().generate(problem, Budget(time_limit_s=0.2), [incumbent])))
    assert verify(problem, proposal.routes).cost <= first.cost + 1e-9


@pytest.mark.parametrize(
    "changes",
    [
        {"constraints": [{"kind": "max_route_length", "limit": 10_000}]},
        {"routes": {"count": 2, "start": "D"}},
        {"routes": {"count": None, "min_count": 2, "start": "D"}},
        {"objective": "longest_leg"},
        {"locations_prize": True},
        {"few": True},
        {"asymmetric": True},
    ],
)
def test_declines_anything_but_one_plain_tour(changes: dict[str, Any]) -> None:
    changes = dict(changes)  # the parameter is shared between the engine's two runs
    if changes.pop("few", False):
        spec = points(4)
    elif changes.pop("asymmetric", False):
        spec = asymmetric_spec(10)
    elif changes.pop("locations_prize", False):
        spec = with_prize(points(10), "S1", 5.0)
    else:
        spec = points(10, **changes)
    problem = compile_spec(spec)
    assert not TSPGenerator().supports(problem)
    assert why_not(problem)


@pytest.mark.parametrize(
    "routes",
    [{"count": 1, "start": "D"}, {"count": 1, "start": "D", "end": "E"}, {"count": 1, "start": "D", "open_end": True}],
)
def test_the_compiled_engine_bounds_its_tours_by_held_karp(engine: str, routes: dict) -> None:
    problem = compile_spec(points(300, seed=6, depots=("D", "E"), routes=routes))
    proposals = list(TSPGenerator(seed=1).generate(problem, Budget(time_limit_s=1.5), []))
    best = min(verify(problem, p.routes).cost for p in proposals)
    bounds = [p.lower_bound for p in proposals if p.lower_bound is not None]
    if engine == "python":
        assert bounds == []  # the fallback finds no penalties, so it claims no bound
        return
    assert bounds, "no proposal carried the bound"
    # Held-Karp is within a few per cent below a good tour, never above it (a path's fixed -BIG edge is
    # taken out of the cycle's bound: left in, the bound would be hugely negative)
    assert 0.97 * best < bounds[-1] <= best + 1e-6
