"""First solutions: a nearest-neighbour tour for plain single routes, else seeded cheapest insertion.

Insertion is priced by the same penalised cost as the search, so it honours every rule as far as the
weights say; routes that must not be empty get a seed stop first; optional stops go in only while that
pays (a prize saved, a count or group still short).
"""

from __future__ import annotations

import random

import numpy as np

from app.solve.local_search.insertion import best_insertion
from app.solve.local_search.state import Solution
from app.verify import Compiled


def first_answer(problem: Compiled, seed: int = 0) -> list[list[str]]:
    """The construction's answer on its own, before any descent or repair (the ablation's "without
    verification" arm for the classical portfolio): the same steps the local search takes first."""
    from app.solve.local_search.model import SearchModel

    model = SearchModel(problem)
    solution = Solution(model, model.initial_weights().scaled(1.0))
    build_initial(solution, random.Random(seed))
    return solution.labels()


def build_initial(sol: Solution, rng: random.Random) -> None:
    """Fill an empty Solution with a first answer."""
    md = sol.md
    fleet = md.fleet
    needed = fleet.count if fleet.fixed else max([fleet.count] + [p + 1 for p in md.pin if p >= 0])
    if fleet.hi is not None and not fleet.fixed:
        needed = min(needed, fleet.hi)
    for _ in range(max(needed, 1)):
        sol.add_route()
    if _plain_tour(sol):
        sol.load_routes([nearest_neighbour_tour(sol)])
    else:
        _seed(sol, rng)
        pinned = [x for x in md.required if md.pin[x] >= 0 and sol.route_of[x] < 0]
        insert_all(sol, pinned, rng, keep_order=True)
        insert_all(sol, [x for x in md.required if sol.route_of[x] < 0], rng)
        insert_optional(sol, [x for x in range(md.m) if md.optional[x] and sol.route_of[x] < 0])
    add_spare(sol)


def _plain_tour(sol: Solution) -> bool:
    md = sol.md
    return (
        len(sol.routes) == 1
        and (md.fleet.fixed or md.fleet.hi == 1)
        and md.m > 8
        and not md.tw
        and not md.orders
        and not any(md.optional)
        and md.max_length is None
        and md.capacity is None
        and md.max_stops is None
    )


def nearest_neighbour_tour(sol: Solution) -> list[int]:
    """Stops in nearest-next order from the first route's start (numpy, O(m^2))."""
    md = sol.md
    m = md.m
    dist = md.dist[:m, :m].copy()
    current_row = md.dist[md.start_of(0), :m].copy()
    left = np.ones(m, dtype=bool)
    tour = []
    for _ in range(m):
        x = int(np.argmin(np.where(left, current_row, np.inf)))
        tour.append(x)
        left[x] = False
        current_row = dist[x]
    return tour


def add_spare(sol: Solution) -> None:
    """Free route counts keep one empty route at the end to open new routes into."""
    fleet = sol.md.fleet
    if fleet.fixed or (fleet.hi is not None and len(sol.routes) >= fleet.hi):
        return
    if not any(n == 0 for n in sol.nst):
        sol.add_route()


def _seed(sol: Solution, rng: random.Random) -> None:
    """Give every route that must not be empty one stop: its assigned stop, else a far-apart one."""
    md = sol.md
    fleet = md.fleet
    if fleet.fixed and not fleet.empty_allowed:
        must = list(range(len(sol.routes)))
    elif not fleet.fixed and fleet.lo > 0:
        must = list(range(min(fleet.lo, len(sol.routes))))
    else:
        return
    pool = md.required if md.required else list(range(md.m))
    chosen: list[int] = []
    for r in must:
        if sol.nst[r]:
            continue
        own = [x for x in pool if md.pin[x] == r and sol.route_of[x] < 0]
        candidates = own or [x for x in pool if md.pin[x] == -1 and sol.route_of[x] < 0]
        if not candidates:
            candidates = [x for x in range(md.m) if md.allowed(x, r) and sol.route_of[x] < 0]
        if not candidates:
            continue
        start, end = md.start_of(r), md.end_of(r)
        if fleet.shared_ends and chosen and not own:
            x = max(candidates, key=lambda c: min(md.D[c][s] for s in chosen))
        elif fleet.shared_ends and not own:
            x = max(candidates, key=lambda c: md.D[start][c])
        else:
            x = min(candidates, key=lambda c: md.D[start][c] + md.D[c][end])
        chosen.append(x)
        route = sol.routes[r]
        sol.apply([(r, [(r, 0, 0), (-1, x, x), (r, 1, len(route) - 1)])], inserted=(x,))


def insert_all(sol: Solution, nodes: list[int], rng: random.Random, keep_order: bool = False) -> None:
    """Insert each stop at its cheapest place, farthest (or tightest window) first."""
    md = sol.md
    if not keep_order:
        if md.tw:
            nodes = sorted(nodes, key=lambda x: (md.node_seg[x][3], rng.random()))
        else:
            start = md.start_of(0)
            nodes = sorted(nodes, key=lambda x: -(md.D[start][x] + md.D[x][start]) * (0.9 + 0.2 * rng.random()))
    for x in nodes:
        if sol.route_of[x] >= 0:
            continue
        best = best_insertion(sol, x)
        if best is None:
            continue
        sol.apply(best[1], inserted=(x,))
        add_spare(sol)


def insert_optional(sol: Solution, nodes: list[int], passes: int = 3) -> None:
    """Insert optional stops while inserting lowers the penalised cost, cheapest first."""
    for _ in range(passes):
        priced = []
        for x in nodes:
            if sol.route_of[x] >= 0:
                continue
            best = best_insertion(sol, x)
            if best is not None and best[0] < 0:
                priced.append((best[0], x))
        if not priced:
            return
        priced.sort()
        for _, x in priced:
            best = best_insertion(sol, x)
            if best is not None and best[0] < 0:
                sol.apply(best[1], inserted=(x,))
                add_spare(sol)
