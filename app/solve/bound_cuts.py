"""Rounded capacity cuts for the route bound (app/solve/bound_columns.py): x(delta(S)) >= 2 r(S) for a set S of
stops, r(S) = ceil(q(S) / Q) the fewest routes that can carry S's loads. Every closed route that visits a stop of
S leaves and enters S, and S's stops need r(S) routes, so every answer satisfies every such cut.

Separation is heuristic, on the fractional support graph of a point x (edge values, node 0 the depot): its
connected components among the stops, and sets grown greedily from every group of stops joined by edges at 1 (a
shrunk node; single stops otherwise) by the stop most strongly tied to the set, each set on the way checked.
What it misses only weakens the bound: the cuts it adds are valid whatever it finds.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from app.solve.milp_tsp import components

TOL = 1e-6  # a cut counts as violated by more than this
MAX_CUTS_PER_ROUND = 150
MAX_GROWTH = 25  # stops a greedy set grows to at most: capacity cuts that pay span a few routes
LOAD_EPS = 1e-9  # the verifier's tolerance on a load (app/problem/constraints.py EPS)

Consider = Callable[[np.ndarray, float, float], None]  # a set found on the way: (mask, x(delta(S)), q(S))


def routes_needed(load: float, capacity: float) -> int:
    """r(S) for a set of stops carrying `load`: the fewest routes (at least 1) that carry it when each takes
    what the verifier accepts, the capacity and its tolerance. Rounded down where float error could round up."""
    limit = capacity + LOAD_EPS * max(1.0, capacity)
    return max(1, math.ceil(load / limit - 1e-9))


def separate(
    xm: np.ndarray, demand: np.ndarray, capacity: float, known: set[bytes], most: int = MAX_CUTS_PER_ROUND
) -> list[tuple[np.ndarray, float]]:
    """Violated rounded capacity cuts for the point `xm` (a symmetric matrix of edge values, node 0 the depot,
    `demand` by node), as (mask of S, 2 r(S)), the most violated first and at most `most`; `known` holds the
    packed masks (np.packbits) of cuts already in the model, which are not found again."""
    m = len(xm)
    found: dict[bytes, tuple[float, np.ndarray, float]] = {}

    def consider(mask: np.ndarray, crossing: float, load: float) -> None:
        need = 2.0 * routes_needed(load, capacity)
        if crossing < need - TOL:
            key = np.packbits(mask).tobytes()
            if key not in found and key not in known:
                found[key] = (need - crossing, mask.copy(), need)

    i, j = np.nonzero(np.triu(xm, 1))
    stops = i > 0
    support = stops & (xm[i, j] > TOL)
    for comp in components(m, i[support], j[support]):
        if 0 in comp:
            continue
        mask = np.zeros(m, dtype=bool)
        mask[comp] = True
        consider(mask, float(xm[mask][:, ~mask].sum()), float(demand[mask].sum()))
    ones = stops & (xm[i, j] > 1.0 - TOL)
    degree = xm.sum(axis=1)
    for seed in components(m, i[ones], j[ones]):
        if 0 not in seed:
            _grow(seed, xm, degree, demand, consider)
    ranked = sorted(found.values(), key=lambda t: -t[0])[:most]
    return [(mask, need) for _, mask, need in ranked]


def _grow(seed: list[int], xm: np.ndarray, degree: np.ndarray, demand: np.ndarray, consider: Consider) -> None:
    """Grow S from `seed` by the stop most strongly tied to it (x(S : v) largest), checking every set on the
    way, up to MAX_GROWTH stops or half of them."""
    m = len(xm)
    mask = np.zeros(m, dtype=bool)
    mask[seed] = True
    conn = xm[mask].sum(axis=0)
    crossing = float(degree[mask].sum() - conn[mask].sum())
    load = float(demand[mask].sum())
    consider(mask, crossing, load)
    score = np.where(mask, -np.inf, conn)  # x(S : v) for the stops outside S
    score[0] = -np.inf
    for _ in range(min(MAX_GROWTH, (m - 1) // 2) - len(seed)):
        v = int(np.argmax(score))
        if score[v] <= TOL:
            break
        crossing += float(degree[v]) - 2.0 * float(conn[v])
        load += float(demand[v])
        mask[v] = True
        conn += xm[v]
        score += xm[v]
        score[v] = -np.inf
        consider(mask, crossing, load)
