"""Brute force over every answer of a tiny problem, judged by the verifier: the reference for the DP."""

from __future__ import annotations

from itertools import combinations, combinations_with_replacement, permutations

from app.problem.constraints import Assignment
from app.verify import Compiled, verify


def route_counts(problem: Compiled) -> range:
    """How many routes an answer may list. A free count may need empty routes before the last assigned
    route number (so that a stop lands on its day), and one route per stop after it."""
    routes = problem.spec.routes
    n = len(problem.stops)
    if routes.count is not None:
        return range(routes.count, routes.count + 1)
    pinned = max((c.route for c in problem.spec.constraints if isinstance(c, Assignment)), default=0)
    most = max(n, 1) + pinned
    hi = routes.max_count if routes.max_count is not None else most
    return range(max(routes.min_count, 1) if n else 0, min(hi, most) + 1)


def brute_force(problem: Compiled) -> tuple[float, list[list[str]]] | None:
    """The cheapest feasible answer (cost, routes), or None if there is none."""
    required = [s for s in problem.stops if s not in problem.optional]
    optional = [s for s in problem.stops if s in problem.optional]
    best: tuple[float, list[list[str]]] | None = None
    for extra in range(len(optional) + 1):
        for chosen in combinations(optional, extra):
            visited = required + list(chosen)
            for count in route_counts(problem):
                for perm in permutations(visited):
                    for cuts in combinations_with_replacement(range(len(perm) + 1), max(count - 1, 0)):
                        bounds = [0, *cuts, len(perm)]
                        routes = [list(perm[a:b]) for a, b in zip(bounds, bounds[1:], strict=False)]
                        if count == 0:
                            routes = []
                        verdict = verify(problem, routes)
                        if verdict.feasible and (best is None or verdict.cost < best[0] - 1e-9):
                            best = (verdict.cost, routes)
    return best
