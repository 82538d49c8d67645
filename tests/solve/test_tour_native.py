"""The compiled inner loop of the TSP engine on its own: tours stay whole, lengths stay exact, fixed edges
stay, bad buffers are refused, and the GIL is released while it searches."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from app.problem.spec import ProblemSpec
from app.solve.tsp import tour_native
from app.solve.tsp.engine import TourModel, greedy_tour
from app.verify import compile_spec

native = tour_native.available()
pytestmark = pytest.mark.skipif(native is None, reason="app.solve._tourc not built")  # test_built fails then


def test_built() -> None:
    assert native is not None, "the C extension app.solve._tourc was not built (is gcc installed?)"


def model_of(n: int, routes: dict, seed: int = 4) -> TourModel:
    rng = np.random.default_rng(seed)
    xy = rng.integers(0, 1000, size=(n + 2, 2))
    labels = ["D", "E"] + [f"S{i}" for i in range(n)]
    spec = ProblemSpec.model_validate(
        {
            "locations": [{"label": a, "x": float(x), "y": float(y)} for a, (x, y) in zip(labels, xy, strict=True)],
            "metric": "euc_2d",
            "routes": routes,
        }
    )
    return TourModel(compile_spec(spec))


def improve(model: TourModel, tour: np.ndarray, seconds: float, depth: int, seed: int = 1) -> tuple[np.ndarray, float]:
    k = 8
    neigh = tour_native.neighbour_array(model.neigh, model.size, set(tour.tolist()), k)
    best = tour.copy()
    pos = np.zeros(model.size, dtype=np.int32)
    found, _, kicks = native.improve(
        model.matrix, model.size, tour, best, pos, neigh, k, 5, 300, depth, seed, seconds, 0.0, True
    )
    assert kicks > 0 or seconds == 0.0
    return best, found


@pytest.mark.parametrize("depth", [0, 3])
@pytest.mark.parametrize(
    "routes",
    [{"count": 1, "start": "D"}, {"count": 1, "start": "D", "open_end": True}, {"count": 1, "start": "D", "end": "E"}],
)
def test_tours_stay_whole_with_exact_lengths(routes: dict, depth: int) -> None:
    model = model_of(300, routes)
    tour = np.asarray(greedy_tour(model), dtype=np.int32)
    start_length = model.length(tour.tolist())
    best, found = improve(model, tour, 0.2, depth)
    assert sorted(best.tolist()) == sorted(model.nodes)
    assert found == pytest.approx(model.length(best.tolist()), abs=1e-6)
    assert found < start_length
    if model.fixed is not None:  # the -BIG edge that makes a path of the cycle is never cut
        a, b = model.fixed
        where = {v: i for i, v in enumerate(best.tolist())}
        assert abs(where[a] - where[b]) in (1, len(best) - 1)


def test_lin_kernighan_beats_two_level_moves_on_a_descent() -> None:
    model = model_of(1000, {"count": 1, "start": "D"}, seed=8)
    greedy = np.asarray(greedy_tour(model), dtype=np.int32)
    _, shallow = improve(model, greedy.copy(), 0.0, 0)
    _, deep = improve(model, greedy.copy(), 0.0, 3)
    assert deep < shallow


def test_bad_buffers_are_refused() -> None:
    model = model_of(20, {"count": 1, "start": "D"})
    tour = np.asarray(greedy_tour(model), dtype=np.int32)
    neigh = tour_native.neighbour_array(model.neigh, model.size, set(tour.tolist()), 8)
    pos = np.zeros(model.size, dtype=np.int32)
    with pytest.raises(ValueError, match="do not match"):
        native.improve(model.matrix, model.size + 1, tour, tour.copy(), pos, neigh, 8, 5, 300, 3, 1, 0.0, 0.0, True)
    bad = tour.copy()
    bad[0] = model.size + 5
    with pytest.raises(ValueError, match="out of range"):
        native.improve(model.matrix, model.size, bad, bad.copy(), pos, neigh, 8, 5, 300, 3, 1, 0.0, 0.0, True)


def test_the_gil_is_released_while_it_searches() -> None:
    model = model_of(500, {"count": 1, "start": "D"})
    tour = np.asarray(greedy_tour(model), dtype=np.int32)
    ticks = 0
    done = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not done.is_set():
            ticks += 1

    other = threading.Thread(target=count)
    other.start()
    try:
        improve(model, tour, 0.5, 3)
    finally:
        done.set()
        other.join()
    assert ticks > 10_000  # a Python thread kept running during the half second of C


def test_the_penalties_give_a_valid_held_karp_bound_above_the_plain_one_tree() -> None:
    from app.solve import bounds
    from app.solve.milp_tsp import prove_tour
    from app.solve.types import Budget

    model = model_of(60, {"count": 1, "start": "D"}, seed=3)
    nodes = np.asarray(model.nodes, dtype=np.int32)
    sub = model.matrix[np.ix_(nodes, nodes)]
    optimum = prove_tour(sub, Budget(time_limit_s=30.0))
    assert optimum.proven
    pi = np.zeros(len(nodes))
    bound, steps = native.penalties(model.matrix, model.size, nodes, pi, optimum.cost * 1.02, 5.0)
    weight, _ = bounds.one_tree(sub + pi[:, None] + pi[None, :])
    assert bound == pytest.approx(weight - 2 * pi.sum(), rel=1e-9)  # the bound of the penalties it returned
    plain, _ = bounds.one_tree(sub)
    assert plain < bound <= optimum.cost + 1e-6
    assert steps > 1


def test_alpha_candidates_are_each_rows_smallest_alpha_by_forced_one_trees() -> None:
    """alpha(i, j) = how much the minimum 1-tree on d + pi grows when it must hold edge (i, j), recomputed here
    by forcing each edge into bounds.one_tree; the C sweep's candidates are each row's k smallest."""
    from app.solve import bounds

    model = model_of(24, {"count": 1, "start": "D"}, seed=2)
    nodes = np.asarray(model.nodes, dtype=np.int32)
    pi = np.random.default_rng(0).normal(0, 50, len(nodes))
    cost = model.matrix[np.ix_(nodes, nodes)] + pi[:, None] + pi[None, :]
    base, _ = bounds.one_tree(cost)
    big = 1e6

    def alpha(a: int, b: int) -> float:
        forced = cost.copy()
        forced[a, b] = forced[b, a] = -big
        return bounds.one_tree(forced)[0] + big + cost[a, b] - base

    k = 5
    out = np.full((model.size, k), -1, dtype=np.int32)
    native.alpha_nearest(model.matrix, model.size, nodes, pi, k, out)
    position = {int(v): a for a, v in enumerate(nodes)}
    for a, v in enumerate(nodes):
        alphas = sorted(alpha(a, b) for b in range(len(nodes)) if b != a)
        got = [alpha(a, position[int(w)]) for w in out[v]]
        assert got == pytest.approx(alphas[:k], abs=1e-6)
    others = np.setdiff1d(np.arange(model.size), nodes)
    assert (out[others] == -1).all()
    assert min(alphas) == pytest.approx(0.0, abs=1e-6)  # a node's own tree edges cost nothing


def test_bad_penalty_buffers_are_refused() -> None:
    model = model_of(20, {"count": 1, "start": "D"})
    nodes = np.asarray(model.nodes, dtype=np.int32)
    with pytest.raises(ValueError, match="do not match"):
        native.penalties(model.matrix, model.size, nodes, np.zeros(len(nodes) - 1), 1000.0, 0.1)
    bad = nodes.copy()
    bad[3] = model.size
    with pytest.raises(ValueError, match="out of range"):
        native.penalties(model.matrix, model.size, bad, np.zeros(len(nodes)), 1000.0, 0.1)
    out = np.full((model.size, 5), -1, dtype=np.int32)
    with pytest.raises(ValueError, match="do not match"):
        native.alpha_nearest(model.matrix, model.size, nodes, np.zeros(len(nodes)), 6, out)
    with pytest.raises(ValueError, match="out of range"):
        native.alpha_nearest(model.matrix, model.size, bad, np.zeros(len(nodes)), 5, out)


@pytest.mark.parametrize("fixed_s_per_pair", [0.0, 1.0])
def test_the_candidates_are_skipped_where_their_sweep_would_not_fit(
    monkeypatch: pytest.MonkeyPatch, fixed_s_per_pair: float
) -> None:
    """Where the unclocked O(n^2) part of the candidates does not fit in their share of what is left, the search
    keeps its nearest neighbours (and states no bound); where it fits, the Held-Karp bound comes with a tour."""
    from app.solve.types import Budget

    monkeypatch.setattr(tour_native, "FIXED_S_PER_PAIR", fixed_s_per_pair)
    model = model_of(60, {"count": 1, "start": "D"})
    tour = greedy_tour(model)
    found = list(tour_native.search(model.matrix, tour, model.neigh, Budget(time_limit_s=0.6), 1))
    assert found and all(sorted(t) == sorted(model.nodes) for _, t, _, _ in found)
    bounds = [b for _, _, _, b in found if b is not None]
    if fixed_s_per_pair:
        assert bounds == []
    else:
        assert bounds and max(bounds) <= min(length for _, _, length, _ in found) + 1e-6
