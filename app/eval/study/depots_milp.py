"""A proof for "a depot each day": one non-empty closed route per day from that day's own depot, every stop
once, least total distance, as a MILP with lazily added cuts (HiGHS), for the study's best known answers.

Why its own model: the portfolio proves plain tours (app/solve/milp_tsp.py) and, through the depot copied
once per day, several days from one depot; with a different depot each day a tour over the depots can join
day 1's depot to day 2's, so the tour transformation does not hold. The 2-index model does, with two kinds
of cut added as the integer solutions break them:

- x_e in {0, 1} for each edge between stops, y_(d, i) in {0, 1} for the edge between depot d and stop i used
  once, s_(d, i) in {0, 1} for the day of depot d that visits i alone (both ways, twice the cost); every stop
  has degree 2, every depot degree 2 (its day is not empty);
- a cycle of stops alone, S: x(E(S)) <= |S| - 1;
- a path from depot a through stops i_1..i_m to another depot b: y_(a, i_1) + x(path) + y_(b, i_m) <= m.

Without the cuts the model is a relaxation, so each round's optimum, and the dual bound of a round that ran
out of time, is a lower bound valid for the problem; once an integer solution breaks no cut it is optimal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import highspy
import numpy as np

from app.solve.milp_tsp import new_highs
from app.solve.types import Budget
from app.verify import Compiled, verify


@dataclass(frozen=True)
class DepotsOutcome:
    """The best routes the rounds found (verified), whether they are proven optimal, and a lower bound."""

    routes: list[list[str]] | None
    cost: float
    proven: bool
    lower_bound: float


class _Model:
    def __init__(self, problem: Compiled) -> None:
        spec = problem.spec
        self.problem = problem
        self.days = spec.route_slots()
        self.depots = [problem.index_of[spec.routes.ends(d).start] for d in range(self.days)]
        self.stops = [problem.index_of[s] for s in problem.stops]
        n, k = len(self.stops), self.days
        self.n = n
        matrix = problem.matrix
        iu, ju = np.triu_indices(n, 1)
        self.ei, self.ej = iu, ju  # stop pairs, columns 0..len-1
        self.pairs = len(iu)
        stops = np.asarray(self.stops)
        edge_cost = matrix[stops[iu], stops[ju]]
        depot_cost = np.array([[matrix[self.depots[d], s] for s in self.stops] for d in range(k)])
        self.y0 = self.pairs  # y_(d, i) is column y0 + d * n + i
        self.s0 = self.pairs + k * n  # s_(d, i) is column s0 + d * n + i
        cost = np.concatenate([edge_cost, depot_cost.ravel(), 2.0 * depot_cost.ravel()])
        upper = np.ones(len(cost))
        self.h = h = new_highs()
        self.cols = len(cost)
        h.setOptionValue("mip_rel_gap", 0.0)
        h.setOptionValue("random_seed", 0)
        h.addCols(
            len(cost), cost, np.zeros(len(cost)), upper, 0, np.zeros(0, np.int32), np.zeros(0, np.int32), np.zeros(0)
        )
        h.changeColsIntegrality(len(cost), np.arange(len(cost), dtype=np.int32), np.ones(len(cost), dtype=np.uint8))
        for i in range(n):  # every stop: degree 2
            cols = [c for c in range(self.pairs) if iu[c] == i or ju[c] == i] + [self.y(d, i) for d in range(k)]
            singles = [self.single(d, i) for d in range(k)]
            self._row(cols + singles, [1.0] * len(cols) + [2.0] * k, 2.0, 2.0)
        for d in range(k):  # every depot: one non-empty day
            cols = [self.y(d, i) for i in range(n)] + [self.single(d, i) for i in range(n)]
            self._row(cols, [1.0] * n + [2.0] * n, 2.0, 2.0)

    def y(self, d: int, i: int) -> int:
        return self.y0 + d * self.n + i

    def single(self, d: int, i: int) -> int:
        return self.s0 + d * self.n + i

    def edge(self, i: int, j: int) -> int:
        a, b = min(i, j), max(i, j)
        return a * self.n - a * (a + 1) // 2 + (b - a - 1)  # row-major index of (a, b) in triu_indices

    def _row(self, cols: list[int], values: list[float], lower: float, upper: float) -> None:
        self.h.addRow(lower, upper, len(cols), np.asarray(cols, dtype=np.int32), np.asarray(values))

    def start(self, routes: list[list[str]]) -> None:
        """A MIP start from verified routes."""
        at = {label: i for i, label in enumerate(self.problem.stops)}
        value = np.zeros(self.cols)
        for d, route in enumerate(routes):
            nodes = [at[s] for s in route]
            if len(nodes) == 1:
                value[self.single(d, nodes[0])] = 1.0
                continue
            value[self.y(d, nodes[0])] += 1.0
            value[self.y(d, nodes[-1])] += 1.0
            for a, b in zip(nodes, nodes[1:], strict=False):
                value[self.edge(a, b)] = 1.0
        self.h.setSolution(self.cols, np.arange(self.cols, dtype=np.int32), value)

    def decode(self, x: np.ndarray) -> tuple[list[list[int]] | None, list[tuple[str, list[int], int, int]]]:
        """The days of an integer solution, or None and the cuts it breaks: ("cycle", stops, -, -) and
        ("path", stops, from depot, to depot)."""
        n, k = self.n, self.days
        adjacent: list[list[int]] = [[] for _ in range(n)]
        for c in np.nonzero(x[: self.pairs] > 0.5)[0]:
            adjacent[self.ei[c]].append(int(self.ej[c]))
            adjacent[self.ej[c]].append(int(self.ei[c]))
        ends: dict[int, list[int]] = {i: [] for i in range(n)}  # stop -> depots it meets (twice: a day alone)
        for d in range(k):
            for i in range(n):
                ends[i] += [d] * (int(round(x[self.y(d, i)])) + 2 * int(round(x[self.single(d, i)])))
        seen = np.zeros(n, dtype=bool)
        days: list[list[int] | None] = [None] * k
        broken: list[tuple[str, list[int], int, int]] = []
        for start in range(n):
            if seen[start] or not ends[start]:
                continue
            path, prev, here = [start], -1, start
            seen[start] = True
            first_depot = ends[start][0]
            while True:
                nxt = [v for v in adjacent[here] if v != prev and not seen[v]]
                if not nxt:
                    break
                prev, here = here, nxt[0]
                seen[here] = True
                path.append(here)
            last = ends[here][-1] if here != start else ends[start][-1]
            if first_depot != last:
                broken.append(("path", path, first_depot, last))
            elif days[first_depot] is None:
                days[first_depot] = path
            else:
                broken.append(("path", path, first_depot, last))
        for start in range(n):
            if not seen[start]:
                cycle, prev, here = [start], -1, start
                seen[start] = True
                while True:
                    nxt = [v for v in adjacent[here] if v != prev and not seen[v]]
                    if not nxt:
                        break
                    prev, here = here, nxt[0]
                    seen[here] = True
                    cycle.append(here)
                broken.append(("cycle", cycle, -1, -1))
        if broken or any(day is None for day in days):
            return None, broken
        return [day for day in days if day is not None], []

    def cut(self, kind: str, nodes: list[int], a: int, b: int) -> None:
        if kind == "cycle":
            cols = [self.edge(i, j) for p, i in enumerate(nodes) for j in nodes[p + 1 :]]
            self._row(cols, [1.0] * len(cols), -math.inf, len(nodes) - 1.0)
            return
        m = len(nodes)
        cols = [self.edge(i, j) for i, j in zip(nodes, nodes[1:], strict=False)]
        if m == 1:
            cols += [self.y(a, nodes[0]), self.y(b, nodes[0])]
            self._row(cols, [1.0] * len(cols), -math.inf, 1.0)
            return
        cols += [self.y(a, nodes[0]), self.y(b, nodes[-1])]
        self._row(cols, [1.0] * len(cols), -math.inf, float(m))


def prove_depot_each_day(problem: Compiled, routes: list[list[str]], budget: Budget) -> DepotsOutcome:
    """The optimal days from `routes` (a verified incumbent, the MIP start and the fallback) within `budget`,
    or the incumbent with the best lower bound the rounds reached."""
    model = _Model(problem)
    incumbent = verify(problem, routes)
    bound = -math.inf
    while not budget.expired():
        model.start(routes)
        model.h.setOptionValue("time_limit", max(0.01, budget.remaining()))
        model.h.run()
        status = model.h.getModelStatus()
        info = model.h.getInfo()
        if math.isfinite(info.mip_dual_bound):
            bound = max(bound, info.mip_dual_bound)
        if status != highspy.HighsModelStatus.kOptimal:
            break
        x = np.asarray(model.h.getSolution().col_value)
        days, broken = model.decode(x)
        if days is None:
            for cut in broken:
                model.cut(*cut)
            continue
        found = [[problem.stops[i] for i in day] for day in days]
        verdict = verify(problem, found)
        if verdict.feasible:
            best = found if verdict.cost <= incumbent.cost + 1e-9 else routes
            return DepotsOutcome(best, min(verdict.cost, incumbent.cost), True, verdict.cost)
        break
    return DepotsOutcome(routes, incumbent.cost, False, min(bound, incumbent.cost))
