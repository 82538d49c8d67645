"""The TSP engine's search run by its compiled inner loop (app/solve/_tourc.c), in slices.

Each slice is one call that releases the GIL, so the API's threads stay responsive and a cancelled run
stops within a slice. The C loop uses Lin-Kernighan moves three flips deep (breadth 5, 3, 1) where the
Python moves stop at two, plus Or-opt, and makes about fifty times as many kicks: measured on pr1002 (5 s,
3 seeds) a median of 0.28 % above optimal, against 0.5-0.6 % for the Python loop. None when the
extension was not built (no C compiler at install time): the caller falls back to Python.
"""

from __future__ import annotations

from collections.abc import Iterator
from types import ModuleType

import numpy as np

from app.solve.types import Budget

try:
    from app.solve import _tourc as native
except ImportError:  # built optionally (setup.py); the Python moves are the fallback
    native = None

SLICE_S = 0.25  # one call's share of the budget: progress and cancellation come between slices
NEIGHBOURS = 8
SECOND_BREADTH = 5  # the 3-opt's second join (depth 0 only)
LK_DEPTH = 3  # measured on pr1002: 3 flips beat 2, 4, 6 and 12 (deeper moves cost more kicks than they win)
KICK_SEGMENT = 300


def available() -> ModuleType | None:
    return native


def neighbour_array(neigh: list[list[int]], size: int, members: set[int], k: int = NEIGHBOURS) -> np.ndarray:
    """Each node's k nearest tour nodes as an int32 array, -1 where a row is short."""
    out = np.full((size, k), -1, dtype=np.int32)
    for v, row in enumerate(neigh):
        kept = [w for w in row if w in members][:k]
        out[v, : len(kept)] = kept
    return out


def search(
    matrix: np.ndarray, tour: list[int], neigh: list[list[int]], budget: Budget, seed: int
) -> Iterator[tuple[int, list[int], float]]:
    """Yield (kicks so far, tour, length) for the first local optimum and each better tour until the budget
    ends. `matrix` is the engine's (size x size, float64, fixed edges already at -BIG)."""
    assert native is not None
    size = matrix.shape[0]
    flat = np.ascontiguousarray(matrix, dtype=np.float64)
    k = min(NEIGHBOURS, max(1, len(tour) - 1))
    neighbours = neighbour_array(neigh, size, set(tour), k)
    current = np.asarray(tour, dtype=np.int32)
    best_slice = current.copy()
    pos = np.zeros(size, dtype=np.int32)
    best = float("inf")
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
            yield kicks, best_slice.tolist(), best
        first = False
