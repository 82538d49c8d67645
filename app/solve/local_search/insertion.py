"""Where an unrouted stop can go, and the cheapest of those places by penalised cost.

Candidates are the places next to the stop's routed neighbours (both sides); every place when the
problem is small or few neighbours are routed (only the routes' ends on big problems); places along its
assigned route; and empty routes (one per kind of ends).
"""

from __future__ import annotations

import random

from app.solve.local_search.state import Change, Solution


def insertion_changes(sol: Solution, w: int) -> list[list[Change]]:
    """Candidate places for unrouted stop w, each as the move that puts it there."""
    md = sol.md
    out: list[list[Change]] = []
    seen: set[tuple[int, int]] = set()

    def at(r: int, q: int) -> None:
        if (r, q) in seen or not md.allowed(w, r):
            return
        seen.add((r, q))
        L = len(sol.routes[r])
        out.append([(r, [(r, 0, q), (-1, w, w), (r, q + 1, L - 1)])])

    for v in md.neigh[w]:
        rv = sol.route_of[v]
        if rv >= 0:
            pv = sol.pos_of[v]
            at(rv, pv)
            at(rv, pv - 1)
    total = sum(len(route) for route in sol.routes)
    if len(out) < 4 or total <= 60:
        for r, route in enumerate(sol.routes):
            if total <= 400:
                for q in range(len(route) - 1):
                    at(r, q)
            else:
                at(r, 0)
                at(r, len(route) - 2)
    pin = md.pin[w]
    if pin >= 0 and pin < len(sol.routes):
        route = sol.routes[pin]
        for q in range(0, len(route) - 1, max(1, (len(route) - 1) // 16)):
            at(pin, q)
    shared = md.fleet.shared_ends
    for r, n in enumerate(sol.nst):
        if n == 0:
            at(r, 0)
            if shared:
                break  # empty routes with the same ends are all alike
    return out


def best_insertion(
    sol: Solution, w: int, rng: random.Random | None = None, blink: float = 0.0
) -> tuple[float, list[Change]] | None:
    """The cheapest place for unrouted stop w, by penalised cost; `blink` skips places at random
    (SISR's blinks), for variety when rebuilding."""
    best: tuple[float, list[Change]] | None = None
    for changes in insertion_changes(sol, w):
        if blink and rng is not None and best is not None and rng.random() < blink:
            continue
        d = sol.delta(changes, inserted=(w,))
        if d is not None and (best is None or d < best[0]):
            best = (d, changes)
    return best
