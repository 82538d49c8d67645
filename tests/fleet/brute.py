"""The best answer of a tiny fleet problem by trying every assignment and order, judged by the verifier."""

from __future__ import annotations

import itertools

from app.verify import Compiled, Verdict, verify


def best_by_brute_force(problem: Compiled) -> tuple[list[list[str]], Verdict]:
    """Every stop on any vehicle or none, every order on each vehicle: the best feasible in VROOM's order."""
    fleet = problem.fleet
    assert fleet is not None
    vehicles = len(fleet.vehicles)
    best: tuple[list[list[str]], Verdict] | None = None
    for choice in itertools.product(range(-1, vehicles), repeat=len(problem.stops)):
        groups = [[s for s, c in zip(problem.stops, choice, strict=True) if c == v] for v in range(vehicles)]
        for orders in itertools.product(*(itertools.permutations(g) for g in groups)):
            routes = [list(o) for o in orders]
            verdict = verify(problem, routes)
            if verdict.feasible and (best is None or verdict.better_than(best[1])):
                best = (routes, verdict)
    assert best is not None
    return best
