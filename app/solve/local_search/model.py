"""The problem as flat numbers for the local search.

Nodes 0..m-1 are the stops; after them come depot roles: a start node per distinct start, an end node
per distinct end, and one zero-distance sink that open routes end at. Every route is then a list
start, stops..., end, and a leg to the sink costs nothing, as an open route's missing last leg.
Roles keep a depot's time data apart: a start leaves at the start time, an end closes at `end_by`.
"""

from __future__ import annotations

from array import array
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.problem.spec import Objective
from app.verify import Compiled, travel_times
from app.verify.rules import empty_lengths, fleet_of, rules_of

BIG = 1e12  # an unbounded time window edge, finite so differences stay well defined
SECONDARY = 1e-6  # weight of total length behind a max-type objective: a tie-breaker that steers plateaus


@dataclass
class Weights:
    """Penalty per unit of each violation; adapted during the search."""

    capacity: float = 1.0
    length: float = 1.0
    time: float = 1.0
    stops: float = 1.0
    order: float = 1.0
    count: float = 1.0
    group: float = 1.0
    routes: float = 1.0  # per route that must visit a stop but is empty

    def scaled(self, factor: float) -> Weights:
        return Weights(*(getattr(self, f) * factor for f in self.__dataclass_fields__))


LIST_ROWS_UP_TO = 1500  # beyond, rows are typed arrays: 8 bytes an entry instead of a Python float's 32


def rows(matrix: np.ndarray) -> Sequence[Sequence[float]]:
    """The matrix as rows that index to Python floats fast: `rows[i][j]` in the search's inner loops."""
    if matrix.shape[0] <= LIST_ROWS_UP_TO:
        return matrix.tolist()  # type: ignore[no-any-return]
    return [array("d", row) for row in matrix]


class SearchModel:
    """Everything the search reads, precomputed once."""

    def __init__(self, problem: Compiled, neighbours: int | None = None):
        self.problem = problem
        self.rules = rules = rules_of(problem)
        self.fleet = fleet = fleet_of(problem)
        spec = problem.spec
        self.objective = {Objective.total_distance: 0, Objective.longest_route: 1, Objective.longest_leg: 2}[
            spec.objective
        ]
        self.labels: list[str | None] = list(problem.stops)
        self.m = m = len(problem.stops)
        orig = [problem.index_of[s] for s in problem.stops]
        roles: dict[tuple[str, str | None], int] = {}

        def role(kind: str, label: str | None) -> int:
            if (kind, label) not in roles:
                roles[(kind, label)] = len(orig)
                orig.append(problem.index_of[label] if label is not None else -1)
                self.labels.append(label)
            return roles[(kind, label)]

        slots = len(fleet.starts)
        self.start_nodes = [role("start", fleet.start(r)) for r in range(slots)]
        self.end_nodes = [
            role("end", fleet.end(r)) if fleet.end(r) is not None else role("sink", None) for r in range(slots)
        ]
        self.size = len(orig)
        self.empty = empty_lengths(problem)
        n = problem.matrix.shape[0]
        aug = np.zeros((n + 1, n + 1))
        aug[:n, :n] = problem.matrix
        index = np.array([o if o >= 0 else n for o in orig], dtype=np.int64)
        dist = aug[np.ix_(index, index)]
        self.dist = dist
        self.symmetric = bool(np.allclose(dist[:m, :m], dist[:m, :m].T)) and bool(
            np.allclose(dist[m:, :m], dist[:m, m:].T)
        )
        self.D = rows(dist)
        self.demand = [float(problem.demand[o]) if o >= 0 and i < m else 0.0 for i, o in enumerate(orig)]
        self.prize = [0.0] * self.size
        self.optional = [False] * self.size
        self.pin = [-1] * self.size
        for i, label in enumerate(problem.stops):
            loc = spec.locations[orig[i]]
            if label in problem.optional:
                self.optional[i] = True
                if loc.prize is not None and self.objective == 0:
                    self.prize[i] = float(loc.prize)
            if label in rules.pins:
                self.pin[i] = rules.pins[label]
            elif label in rules.pin_conflicts:
                self.pin[i] = -2  # no route may take it
        self.required = [i for i in range(m) if not self.optional[i]]
        self.pinned = any(p != -1 for p in self.pin)
        self.zeros = [0.0] * (self.size + 2)  # prefix loads when no capacity rule reads them
        self._times(problem, orig)
        self._neighbours(neighbours)
        self._orders(problem)
        self.groups = [[i for i, s in enumerate(problem.stops) if s in set(g)] for g in rules.groups]
        self.group_of: list[list[int]] = [[] for _ in range(self.size)]
        for g, members in enumerate(self.groups):
            for i in members:
                self.group_of[i].append(g)
        self.k = rules.k
        self.capacity = rules.capacity
        self.max_length = rules.max_length
        self.max_stops = rules.max_stops
        self.scale = self._scale()

    def _times(self, problem: Compiled, orig: list[int]) -> None:
        tw = self.rules.tw
        self.tw = tw is not None
        if tw is None:
            self.T = self.D
            self.node_seg: list[tuple[float, float, float, float]] = []
            self.speed = 1.0
            return
        m = self.m
        n = problem.matrix.shape[0]
        aug = np.zeros((n + 1, n + 1))
        aug[:n, :n] = travel_times(problem, tw)  # as the verifier times it: distance / speed, or road seconds
        index = np.array([o if o >= 0 else n for o in orig], dtype=np.int64)
        times = aug[np.ix_(index, index)]
        del aug  # n x n: not kept beside the times
        self.T = rows(times)
        # distance per unit of time, to weigh lateness against length: the rule's speed, or the road's mean
        spent = float(times.sum())
        self.speed = tw.speed if tw.time_unit_s is None or spent <= 0 else float(self.dist.sum()) / spent
        segs = []
        end_by = tw.end_by if tw.end_by is not None else BIG
        starts = set(self.start_nodes)
        for i, o in enumerate(orig):
            if i < m:
                w = problem.windows[o]
                early, late = w if w is not None else (-BIG, BIG)
                segs.append((float(problem.service_time[o]), 0.0, float(early), float(late)))
            elif i in starts:
                segs.append((0.0, 0.0, tw.start_time, tw.start_time))
            elif o < 0:
                segs.append((0.0, 0.0, -BIG, BIG))
            else:
                segs.append((0.0, 0.0, -BIG, end_by))
        self.node_seg = segs

    def _neighbours(self, k: int | None) -> None:
        m = self.m
        if m <= 1:
            self.neigh: list[list[int]] = [[] for _ in range(m)]
            return
        if k is None:
            k = 10 if m <= 600 else 8
        k = min(k, m - 1)
        sym = self.dist[:m, :m] + self.dist[:m, :m].T
        np.fill_diagonal(sym, np.inf)
        near = np.argpartition(sym, k - 1, axis=1)[:, :k]
        order = np.take_along_axis(sym, near, axis=1).argsort(axis=1)
        self.neigh = np.take_along_axis(near, order, axis=1).tolist()

    def _orders(self, problem: Compiled) -> None:
        bit = {s: i for i, s in enumerate(problem.stops)}
        self.orders = [
            (bit[p.before], bit[p.after], p.same_route)
            for p in self.rules.precedences
            if p.before in bit and p.after in bit and p.before != p.after
        ]
        self.order_of: list[list[int]] = [[] for _ in range(self.size)]
        for c, (b, a, _) in enumerate(self.orders):
            self.order_of[b].append(c)
            self.order_of[a].append(c)

    def _scale(self) -> float:
        """A typical leg length, to size penalties in the problem's own units."""
        m = self.m
        if m == 0:
            return 1.0
        near = [self.D[i][self.neigh[i][0]] for i in range(m) if self.neigh[i]]
        depot = [self.D[self.start_nodes[0]][i] for i in range(m)]
        typical = float(np.mean(near)) if near else float(np.mean(depot))
        return max(typical, float(np.mean(depot)) * 0.1, 1e-6)

    def initial_weights(self) -> Weights:
        s = self.scale
        demands = [self.demand[i] for i in range(self.m) if self.demand[i] > 0]
        unit_demand = float(np.mean(demands)) if demands else 1.0
        speed = self.speed
        return Weights(
            capacity=4.0 * s / unit_demand,
            length=4.0,
            time=4.0 * speed,
            stops=4.0 * s,
            order=8.0 * s,
            count=4.0 * s + 2.0 * max(self.prize, default=0.0),
            group=4.0 * s + 2.0 * max(self.prize, default=0.0),
            routes=8.0 * s,
        )

    def start_of(self, r: int) -> int:
        return self.start_nodes[min(r, len(self.start_nodes) - 1)]

    def end_of(self, r: int) -> int:
        return self.end_nodes[min(r, len(self.end_nodes) - 1)]

    def empty_length(self, r: int) -> float:
        """The length the verifier gives route r when it visits no stop."""
        return self.empty[min(r, len(self.empty) - 1)]

    def allowed(self, node: int, r: int) -> bool:
        """Whether stop `node` may be on route r (assignments)."""
        p = self.pin[node]
        return p == -1 or p == r
