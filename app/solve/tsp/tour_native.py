"""The TSP engine's search run by its compiled inner loop (app/solve/_tourc.c), in slices.

Each slice is one call that releases the GIL, so the API's threads stay responsive and a cancelled run
stops within a slice. The C loop uses Lin-Kernighan moves three flips deep (breadth 5, 3, 1) where the
Python moves stop at two, plus Or-opt, and makes about fifty times as many kicks: measured on pr1002 (5 s,
3 seeds) a median of 0.28 % above optimal, against 0.5-0.6 % for the Python loop. After the first tour,
the candidates become each node's alpha-nearest under Held-Karp penalties (the C subgradient ascent, one call
of at most PENALTY_MAX_S; cancellation waits for it, then LKH's alpha values from the penalised 1-tree).
None when the extension was not built (no C compiler at install time): the caller falls back to Python,
with nearest-neighbour candidates.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Iterator
from types import ModuleType

import numpy as np

from app.solve.types import Budget

native: ModuleType | None
try:
    native = importlib.import_module("app.solve._tourc")
except ImportError:  # built optionally (setup.py); the Python moves are the fallback
    native = None

SLICE_S = 0.25  # one call's share of the budget: progress and cancellation come between slices
# Five candidates a node, as LKH has: measured with alpha-nearness on pr1002 (5 s, the search alone, 16 seeds)
# a mean of 0.18 % above optimal and 5 runs optimal, against 0.27 % and none with 8 candidates by d + pi; at
# 1 s pcb442 0.08 % against 0.15 %, pr1002 0.33 % against 0.36 %, a280 optimal in both (8 seeds each).
NEIGHBOURS = 5
SECOND_BREADTH = 5  # the 3-opt's second join (depth 0 only)
LK_DEPTH = 3  # measured on pr1002: 3 flips beat 2, 4, 6 and 12 (deeper moves cost more kicks than they win)
KICK_SEGMENT = 300
# Candidates by Held-Karp penalties (first as d_ij + pi_i + pi_j): measured on pr1002 with 4 s of search
# (3 seeds), 0.24 % above optimal against 0.36 % with the nearest neighbours when 1 s went to the penalties,
# 0.17 % (one run optimal) when 2 s did. The C ascent takes about 1 ms a step there.
# With alpha candidates, pr1002 at 5 s (the search alone, 8 seeds): 0.20 % mean with 0.3, 0.28 % with 0.15 and
# 0.29 % with 0.45 of the budget to the ascent.
PENALTY_SHARE = 0.3  # at most this part of the budget for the ascent, after the first tour is out
PENALTY_MAX_S = 2.0  # and at most this long: the ascent is one call, a cancellation waits for it
PENALTY_MIN_NODES = 12
# What the candidates cost beyond the ascent's own clock, per pair of nodes: the finiteness check, the first
# step and the alpha sweep are O(n^2) and unclocked (measured under a load of 15 on the 2-core machine: 0.72 s
# at 5,000 nodes, 2.9e-8 s a pair). Where that does not fit in the ascent's share of what is left, the search
# keeps the nearest neighbours: at 10,000 nodes and a 2 s limit the sweep alone ran 7 s past the limit.
FIXED_S_PER_PAIR = 3e-8
NO_BOUND = -1e299  # the C ascent's starting bound (-1e300) when not one 1-tree was finite


def available() -> ModuleType | None:
    return native


def neighbour_array(neigh: list[list[int]], size: int, members: set[int], k: int = NEIGHBOURS) -> np.ndarray:
    """Each node's k nearest tour nodes as an int32 array, -1 where a row is short."""
    out = np.full((size, k), -1, dtype=np.int32)
    for v, row in enumerate(neigh):
        kept = [w for w in row if w in members][:k]
        out[v, : len(kept)] = kept
    return out


def candidates(
    matrix: np.ndarray, tour: np.ndarray, upper: float, seconds: float, k: int
) -> tuple[np.ndarray, float | None] | None:
    """Each tour node's k alpha-nearest nodes under Held-Karp penalties found in at most `seconds` (the C
    ascent), -1 rows for locations off the tour, with the Held-Karp bound those penalties prove (every tour on
    `matrix` is at least that long); None when the tour is too small to bother."""
    assert native is not None
    if len(tour) < max(PENALTY_MIN_NODES, k + 2) or seconds <= 0:
        return None
    size = matrix.shape[0]
    # in location order, so that the ascent's and the sweep's rows are read sequentially: in tour order every
    # read missed the cache (an ascent step at 5,000 nodes: 0.8 s against 0.14 s under the same load); any
    # node may be the 1-tree's special one, so the bound holds either way
    nodes = np.ascontiguousarray(np.sort(tour), dtype=np.int32)
    pi = np.zeros(len(nodes))
    bound, _ = native.penalties(matrix, size, nodes, pi, upper, seconds)
    out = np.full((size, k), -1, dtype=np.int32)
    native.alpha_nearest(matrix, size, nodes, pi, k, out)
    # the ascent stops at its first non-finite step; with none finite it proves nothing
    return out, (float(bound) if math.isfinite(bound) and bound > NO_BOUND else None)


def search(
    matrix: np.ndarray, tour: list[int], neigh: list[list[int]], budget: Budget, seed: int
) -> Iterator[tuple[int, list[int], float, float | None]]:
    """Yield (kicks so far, tour, length, lower bound) for the first local optimum and each better tour until
    the budget ends; the bound (on `matrix`, None until the penalties are found) comes with each tour after
    it is known, and with the best tour once more at the end if no better tour came after it. `matrix` is
    the engine's (size x size, float64, fixed edges already at -BIG)."""
    assert native is not None
    size = matrix.shape[0]
    flat = np.ascontiguousarray(matrix, dtype=np.float64)
    k = min(NEIGHBOURS, max(1, len(tour) - 1))
    neighbours = neighbour_array(neigh, size, set(tour), k)
    current = np.asarray(tour, dtype=np.int32)
    best_slice = current.copy()
    pos = np.zeros(size, dtype=np.int32)
    best = float("inf")
    best_tour: list[int] = []
    bound: float | None = None
    told: float | None = None  # the bound that went out with the last tour
    kicks = 0
    first = True
    number = 0
    while first or not budget.expired():
        seconds = 0.0 if first else min(SLICE_S, budget.remaining())
        found, _, made = native.improve(
            flat,
            size,
            current,
            best_slice,
            pos,
            neighbours,
            k,
            min(SECOND_BREADTH, k),
            KICK_SEGMENT,
            LK_DEPTH,
            seed * 1_000_003 + number,
            seconds,
            0.0,
            first,
        )
        number += 1
        kicks += made
        if found < best - 1e-9 * max(1.0, abs(found)):
            best = found
            best_tour = best_slice.tolist()
            told = bound
            yield kicks, best_tour, best, bound
        if first:  # the first tour is out: now the candidates that make the kicks pay
            share = PENALTY_SHARE * budget.remaining()
            fixed = FIXED_S_PER_PAIR * len(tour) ** 2
            if fixed < share:
                better = candidates(flat, current, best, min(share, PENALTY_MAX_S) - fixed, k)
                if better is not None:
                    neighbours, bound = better
        first = False
    if bound is not None and bound != told:
        yield kicks, best_tour, best, bound
