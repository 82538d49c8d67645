"""Proofs of optimality for plain tours: the symmetric 2-index MILP with lazily added subtour cuts (HiGHS).

Why this shape: the TSP engine finds the optimum of a 100-stop tour in milliseconds but cannot prove it; the
DP proves only up to 17 stops. The 2-index model (x_e binary per edge, degree 2 at every node) with subtour
elimination cuts added as they are violated proves TSPLIB tours of 100+ stops in seconds, where MTZ takes
minutes at 30. Three steps:

1. LP cutting planes on a sparse edge set (nearest neighbours plus the incumbent's edges): separate fractional
   subtour cuts (components of the support graph, else Stoer-Wagner minimum cuts), then price every other edge
   from the LP duals and add those with negative reduced cost, until the LP is optimal over all edges.
2. Reduced-cost fixing: with duals (u, y >= 0) every tour costs at least LB + rc_e when it uses edge e, so only
   edges with LB + rc_e <= upper bound can be in a better tour; the MILP keeps just those.
3. MILP rounds on that edge set: solve, add a subtour cut for each component of the integer solution, solve
   again, until the solution is one tour; it is then optimal over every edge.

Every bound reported is valid for the full graph: the Lagrangian bound of any duals, or min(upper bound, MILP
dual bound) once the edge set was fixed by reduced costs.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

import highspy
import numpy as np

from app.solve.tsp.engine import why_not
from app.solve.types import Budget, Candidate, Proposal, Traits
from app.verify import Compiled

MIN_STOPS = 18  # below this the DP proves faster
MAX_STOPS = 400  # the dense reduced-cost matrix and Stoer-Wagner stay cheap up to here
NEIGHBOURS = 10  # nearest neighbours per node in the first, sparse edge set
EPS = 1e-6  # tolerance on LP values and cut violations
PRICE_PER_ROUND = 4  # most negative reduced-cost edges added per node and pricing round
MAX_CUTS_PER_ROUND = 200

_banner_hidden = False


def new_highs() -> highspy.Highs:
    """A silent HiGHS instance. The first construction in a process prints a banner to fd 1 whatever the
    options say, so that one is sent to /dev/null."""
    global _banner_hidden
    if _banner_hidden:
        h = highspy.Highs()  # type: ignore[no-untyped-call]  # highspy is untyped here
    else:
        sys.stdout.flush()
        saved = os.dup(1)
        devnull = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, 1)
            h = highspy.Highs()  # type: ignore[no-untyped-call]  # highspy is untyped here
        finally:
            os.dup2(saved, 1)
            os.close(saved)
            os.close(devnull)
        _banner_hidden = True
    h.setOptionValue("output_flag", False)
    return h


@dataclass(frozen=True)
class Outcome:
    """What one proof attempt reached: the best tour it knows (node order from node 0), its cost, whether it
    is proven optimal, and a lower bound valid for every tour."""

    tour: list[int] | None
    cost: float
    proven: bool
    lower_bound: float


class MilpTSPGenerator:
    """Proves plain closed tours optimal with HiGHS; reports the bound it reached when time runs out."""

    name = "milp"
    traits = Traits(share=1.0, proves=True, brings_bound=True)  # all it is given: the proof needs it

    def __init__(self, min_stops: int = MIN_STOPS, max_stops: int = MAX_STOPS, neighbours: int = NEIGHBOURS):
        self.min_stops = min_stops
        self.max_stops = max_stops
        self.neighbours = neighbours

    def supports(self, problem: Compiled) -> bool:
        if why_not(problem) is not None:
            return False
        ends = problem.spec.routes.ends(0)
        return ends.end == ends.start and self.min_stops <= len(problem.stops) <= self.max_stops

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        labels = [problem.spec.routes.ends(0).start, *problem.stops]
        nodes = [problem.index_of[label] for label in labels]
        cost = np.ascontiguousarray(problem.matrix[np.ix_(nodes, nodes)], dtype=float)
        start = _incumbent_tour(incumbents, {label: i for i, label in enumerate(labels)})
        outcome = prove_tour(cost, budget, start, self.neighbours)
        tour = outcome.tour
        if tour is None:
            return
        yield Proposal(
            routes=[[labels[v] for v in tour[1:]]],
            generator=self.name,
            proven_optimal=outcome.proven,
            lower_bound=outcome.cost if outcome.proven else _finite(outcome.lower_bound),
        )


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _incumbent_tour(incumbents: Sequence[Candidate], node_of: dict[str, int]) -> list[int] | None:
    """The best feasible incumbent as a node order from the depot (node 0), or None."""
    feasible = [c for c in incumbents if c.verdict.feasible and len(c.routes) == 1]
    if not feasible:
        return None
    best = min(feasible, key=lambda c: c.verdict.cost)
    order = [0, *(node_of[s] for s in best.routes[0])]
    return order if sorted(order) == list(range(len(node_of))) else None


def prove_tour(
    cost: np.ndarray, budget: Budget, start: list[int] | None = None, neighbours: int = NEIGHBOURS
) -> Outcome:
    """The optimal tour over a symmetric cost matrix with a proof, or the best tour and bound within the budget."""
    n = len(cost)
    if n < 3:
        tour = list(range(n))
        length = float(cost[tour, np.roll(tour, -1)].sum()) if n > 1 else 0.0
        return Outcome(tour, length, True, length)
    weak = start is None
    if start is None:
        start = nearest_neighbour_tour(cost)
    model = TourModel(cost, budget)
    model.add_edges(_sparse_edges(cost, neighbours, start))
    return model.prove(start, tour_cost(cost, start), sparse_first=weak)


def nearest_neighbour_tour(cost: np.ndarray) -> list[int]:
    """A first tour when there is no incumbent: it keeps the sparse model feasible and gives an upper bound."""
    n = len(cost)
    seen = np.zeros(n, dtype=bool)
    tour = [0]
    seen[0] = True
    for _ in range(n - 1):
        row = np.where(seen, np.inf, cost[tour[-1]])
        nxt = int(np.argmin(row))
        tour.append(nxt)
        seen[nxt] = True
    return tour


def tour_cost(cost: np.ndarray, tour: Sequence[int]) -> float:
    t = np.asarray(tour)
    return float(cost[t, np.roll(t, -1)].sum())


def _sparse_edges(cost: np.ndarray, k: int, tour: list[int] | None) -> np.ndarray:
    """Edges (i < j) to each node's k nearest neighbours, plus the tour's edges so it stays feasible."""
    n = len(cost)
    k = min(k, n - 1)
    masked = cost + np.diag(np.full(n, np.inf))
    near = np.argpartition(masked, k - 1, axis=1)[:, :k]
    rows = np.repeat(np.arange(n), k)
    pairs = [np.stack([rows, near.ravel()], axis=1)]
    if tour is not None:
        t = np.asarray(tour)
        pairs.append(np.stack([t, np.roll(t, -1)], axis=1))
    both = np.concatenate(pairs)
    both = np.sort(both, axis=1)
    return np.unique(both[both[:, 0] != both[:, 1]], axis=0)


@dataclass
class TourModel:
    """The 2-index model in one HiGHS instance: degree rows 0..n-1, then one row per subtour cut."""

    cost: np.ndarray
    budget: Budget
    h: highspy.Highs = field(init=False)
    col_of: np.ndarray = field(init=False)  # column of edge (i, j), -1 when not in the model
    ei: np.ndarray = field(init=False)
    ej: np.ndarray = field(init=False)
    cuts: list[np.ndarray] = field(init=False, default_factory=list)  # node masks S, depot outside
    cut_keys: set[bytes] = field(init=False, default_factory=set)
    pending: list[np.ndarray] = field(init=False, default_factory=list)  # subtours seen inside the MILP
    lower_bound: float = field(init=False, default=-math.inf)
    integral: bool = field(init=False)

    def __post_init__(self) -> None:
        n = len(self.cost)
        self.integral = bool(np.all(np.abs(self.cost - np.round(self.cost)) < 1e-9))
        self.col_of = np.full((n, n), -1, dtype=np.int64)
        self.ei = np.zeros(0, dtype=np.int64)
        self.ej = np.zeros(0, dtype=np.int64)
        h = new_highs()
        h.setOptionValue("mip_rel_gap", 0.0)
        h.setOptionValue("random_seed", 0)
        h.addRows(n, np.full(n, 2.0), np.full(n, 2.0), 0, np.zeros(0, np.int32), np.zeros(0, np.int32), np.zeros(0))
        h.cbMipInterrupt.subscribe(self._interrupt)
        h.cbSimplexInterrupt.subscribe(self._interrupt)
        h.cbMipImprovingSolution.subscribe(self._collect)
        self.h = h

    @property
    def n(self) -> int:
        return len(self.cost)

    def _interrupt(self, event: object) -> None:
        if self.budget.should_stop():
            event.interrupt()  # type: ignore[attr-defined]

    def _collect(self, event: object) -> None:
        """Keep the subtours of every integer solution HiGHS finds on the way: each is a cut for the next
        round, so one round removes many subtours instead of only the final solution's."""
        x = np.asarray(event.data_out.mip_solution)[: len(self.ei)]  # type: ignore[attr-defined]
        on = x > 0.5
        comps = components(self.n, self.ei[on], self.ej[on])
        if len(comps) > 1:
            self.pending.extend(_mask(self.n, c) for c in comps)

    # --- building the model ---

    def add_edges(self, pairs: np.ndarray) -> None:
        """Add edge columns (i < j), with their entries in the degree rows and every cut row they cross."""
        pairs = pairs[self.col_of[pairs[:, 0], pairs[:, 1]] < 0]
        if len(pairs) == 0:
            return
        i, j = pairs[:, 0], pairs[:, 1]
        first = len(self.ei)
        rows: list[np.ndarray] = [i, j]
        cols: list[np.ndarray] = [np.arange(len(i)), np.arange(len(i))]
        if self.cuts:
            masks = np.array(self.cuts)  # cuts x n
            crossing = masks[:, i] != masks[:, j]  # cuts x new edges
            r, c = np.nonzero(crossing)
            rows.append(r + self.n)
            cols.append(c)
        row, col = np.concatenate(rows), np.concatenate(cols)
        order = np.lexsort((row, col))
        row, col = row[order], col[order]
        starts = np.searchsorted(col, np.arange(len(i))).astype(np.int32)
        self.h.addCols(
            len(i), self.cost[i, j], np.zeros(len(i)), np.ones(len(i)),
            len(row), starts, row.astype(np.int32), np.ones(len(row)),
        )  # fmt: skip
        self.col_of[i, j] = np.arange(first, first + len(i))
        self.col_of[j, i] = self.col_of[i, j]
        self.ei = np.concatenate([self.ei, i])
        self.ej = np.concatenate([self.ej, j])

    def add_cuts(self, masks: list[np.ndarray]) -> int:
        """Add subtour cuts x(delta(S)) >= 2 for new sets S; the number added."""
        fresh = []
        for mask in masks:
            m = mask if not mask[0] else ~mask
            key = np.packbits(m).tobytes()
            if key in self.cut_keys or m.sum() < 2 or m.sum() > self.n - 2:
                continue
            self.cut_keys.add(key)
            fresh.append(m)
        if not fresh:
            return 0
        starts: list[int] = []
        index: list[np.ndarray] = []
        for m in fresh:
            starts.append(sum(len(x) for x in index))
            index.append(np.nonzero(m[self.ei] != m[self.ej])[0])
        idx = np.concatenate(index).astype(np.int32)
        k = len(fresh)
        self.h.addRows(
            k, np.full(k, 2.0), np.full(k, np.inf), len(idx), np.array(starts, np.int32), idx, np.ones(len(idx))
        )
        self.cuts.extend(fresh)
        return k

    def _solve(self, integer: bool, start: list[int] | None = None) -> bool:
        """Run HiGHS within the budget (from `start` as a MIP start); True when it finished optimal."""
        remaining = self.budget.remaining()
        if remaining <= 0.0 or self.budget.should_stop():
            return False
        cols = np.arange(len(self.ei), dtype=np.int32)
        kind = np.full(len(cols), 1 if integer else 0, dtype=np.uint8)
        self.h.changeColsIntegrality(len(cols), cols, kind)
        if integer and start is not None:
            self._start_from(start)
        self.h.setOptionValue("time_limit", remaining)
        self.h.run()
        return self.h.getModelStatus() == highspy.HighsModelStatus.kOptimal

    def values(self) -> np.ndarray:
        return np.asarray(self.h.getSolution().col_value)

    # --- the three steps ---

    def prove(self, tour: list[int], upper: float, sparse_first: bool = False) -> Outcome:
        """Cutting planes and pricing, reduced-cost fixing, then MILP rounds until one tour is left.
        `sparse_first` (a weak upper bound) solves the MILP on the sparse edges first: its optimum is a
        far better bound to fix by."""
        # integral costs: a gap below 1 proves; else a relative 1e-9, which HiGHS closes without stalling
        self.h.setOptionValue("mip_abs_gap", 1.0 - 1e-6 if self.integral else max(1e-9 * upper, 1e-9))
        root = self._root()
        if root is None:
            return self._unproven(tour, upper, None)
        rc, root_bound = root
        if sparse_first:
            found, _ = self._milp_rounds(tour)
            if found is None:
                return self._unproven(tour, upper, None)
            tour, upper = self._better(tour, upper, found)
        self._fix(rc, root_bound, upper, tour)
        found, bound = self._milp_rounds(tour)
        if found is None:
            return self._unproven(tour, upper, bound)
        tour, upper = self._better(tour, upper, found)
        return Outcome(tour, upper, True, upper)

    def _better(self, tour: list[int], upper: float, found: list[int]) -> tuple[list[int], float]:
        length = tour_cost(self.cost, found)
        return (found, length) if length < upper - EPS * max(1.0, abs(upper)) else (tour, upper)

    def _unproven(self, tour: list[int], upper: float, fixed_bound: float | None) -> Outcome:
        """Out of time: the best tour and the best bound valid for every tour (a MILP bound over the fixed
        edge set counts only up to the upper bound it was fixed by)."""
        if fixed_bound is not None:
            self.lower_bound = max(self.lower_bound, min(upper, fixed_bound))
        return Outcome(tour, upper, False, self._bound(upper))

    def _bound(self, upper: float) -> float:
        bound = self.lower_bound
        if self.integral and math.isfinite(bound):
            bound = math.ceil(bound - 1e-6)
        return min(bound, upper)

    def _root(self) -> tuple[np.ndarray, float] | None:
        """LP rounds: cut, or price in edges, until neither applies. The reduced costs of all edges with the
        bound from the same duals, or None when time ran out first."""
        while True:
            if not self._solve(integer=False):
                return None
            x = self.values()
            if self.add_cuts(separate(self.n, self.ei, self.ej, x)):
                continue
            rc, bound = self._pricing()
            self.lower_bound = max(self.lower_bound, bound)
            if self._price_in(rc):
                continue
            return rc, bound

    def _tighten(self) -> None:
        """LP cut rounds over the model's edges after new integer cuts: cheap SECs for the next MILP."""
        while self._solve(integer=False) and self.add_cuts(separate(self.n, self.ei, self.ej, self.values())):
            pass

    def _pricing(self) -> tuple[np.ndarray, float]:
        """Reduced costs of every edge from the LP duals (cut duals clipped to >= 0), and the Lagrangian bound
        2 sum(u) + 2 sum(y) + sum(min(0, rc)) valid for every tour whatever the duals."""
        dual = np.asarray(self.h.getSolution().row_dual)
        u, y = dual[: self.n], np.maximum(dual[self.n :], 0.0)
        rc = self.cost - u[:, None] - u[None, :]
        if self.cuts:
            masks = np.array(self.cuts, dtype=float)
            a = masks.T @ y
            rc -= a[:, None] + a[None, :] - 2.0 * (masks.T * y) @ masks
        upper = np.triu(rc, 1)
        bound = 2.0 * u.sum() + 2.0 * y.sum() + float(np.minimum(upper, 0.0).sum())
        return rc, bound

    def _price_in(self, rc: np.ndarray) -> bool:
        """Add the most negative reduced-cost edges not yet in the model; False when none is negative."""
        masked = np.where(self.col_of < 0, rc, np.inf)
        np.fill_diagonal(masked, np.inf)
        masked = np.triu(masked, 1) + np.tril(np.full_like(masked, np.inf))
        i, j = np.nonzero(masked < -EPS)
        if len(i) == 0:
            return False
        limit = PRICE_PER_ROUND * self.n
        if len(i) > limit:
            pick = np.argsort(masked[i, j])[:limit]
            i, j = i[pick], j[pick]
        self.add_edges(np.stack([i, j], axis=1))
        return True

    def _fix(self, rc: np.ndarray, bound: float, upper: float, tour: list[int]) -> None:
        """Keep only edges that a tour better than `upper` can use: one through edge e costs at least
        bound + rc_e (both from the same duals). Adds the kept edges the model lacks; the tour's stay."""
        slack = upper - bound
        slack = slack - 1.0 + 1e-6 if self.integral else slack + EPS * max(1.0, abs(upper))
        keep = rc <= slack
        t = np.asarray(tour)
        keep[t, np.roll(t, -1)] = True
        keep[np.roll(t, -1), t] = True
        np.fill_diagonal(keep, False)
        i, j = np.nonzero(np.triu(keep, 1))
        self.add_edges(np.stack([i, j], axis=1))
        ub = keep[self.ei, self.ej].astype(float)
        cols = np.arange(len(self.ei), dtype=np.int32)
        self.h.changeColsBounds(len(cols), cols, np.zeros(len(cols)), ub)

    def _milp_rounds(self, tour: list[int] | None) -> tuple[list[int] | None, float | None]:
        """Solve the MILP, cut its subtours, repeat: the optimal tour over the model's edges, or None and the
        last dual bound when time ran out."""
        bound: float | None = None
        while True:
            if not self._solve(integer=True, start=tour):
                info = self.h.getInfo()
                if math.isfinite(info.mip_dual_bound):
                    bound = max(bound or -math.inf, info.mip_dual_bound)
                return None, bound
            x = self.values()
            comps = components(self.n, self.ei[x > 0.5], self.ej[x > 0.5])
            if len(comps) == 1:
                return _order(self.n, self.ei[x > 0.5], self.ej[x > 0.5]), None
            bound = max(bound or -math.inf, self.h.getInfo().mip_dual_bound)
            self.add_cuts([_mask(self.n, c) for c in comps] + self.pending)
            self.pending.clear()
            self._tighten()

    def _start_from(self, tour: list[int]) -> None:
        t = np.asarray(tour)
        cols = self.col_of[t, np.roll(t, -1)]
        if np.any(cols < 0):
            return
        value = np.zeros(len(self.ei))
        value[cols] = 1.0
        self.h.setSolution(len(value), np.arange(len(value), dtype=np.int32), value)


# --- graphs: components, subtour separation, tour order ---


def components(n: int, ei: np.ndarray, ej: np.ndarray) -> list[list[int]]:
    """Connected components of the graph on nodes 0..n-1 with edges (ei, ej), by union-find."""
    parent = list(range(n))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in zip(ei.tolist(), ej.tolist(), strict=True):
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
    groups: dict[int, list[int]] = {}
    for v in range(n):
        groups.setdefault(find(v), []).append(v)
    return list(groups.values())


def separate(n: int, ei: np.ndarray, ej: np.ndarray, x: np.ndarray) -> list[np.ndarray]:
    """Violated subtour cuts for an LP solution: each component of the support graph when it is not
    connected, else every Stoer-Wagner cut of the phase below 2 (after shrinking paths of x = 1 edges)."""
    support = x > EPS
    comps = components(n, ei[support], ej[support])
    if len(comps) > 1:
        return [_mask(n, c) for c in comps]
    ones = x > 1.0 - EPS
    groups = components(n, ei[ones], ej[ones])
    group_of = np.empty(n, dtype=np.int64)
    for g, members in enumerate(groups):
        group_of[members] = g
    m = len(groups)
    w = np.zeros((m, m))
    gi, gj = group_of[ei[support]], group_of[ej[support]]
    np.add.at(w, (gi, gj), x[support])
    np.add.at(w, (gj, gi), x[support])
    np.fill_diagonal(w, 0.0)
    found = [_mask(n, [v for g in sets for v in groups[g]]) for sets in stoer_wagner_cuts(w, 2.0 - EPS)]
    found.sort(key=lambda mask: min(mask.sum(), n - mask.sum()))
    return found[:MAX_CUTS_PER_ROUND]


def _mask(n: int, members: Sequence[int]) -> np.ndarray:
    m = np.zeros(n, dtype=bool)
    m[list(members)] = True
    return m


def stoer_wagner_cuts(w: np.ndarray, below: float) -> list[list[int]]:
    """Every cut of the phase of the Stoer-Wagner minimum-cut algorithm lighter than `below`, as node sets.
    Each is a genuine cut of the graph, so each is a violated subtour cut; the lightest is the minimum cut."""
    w = w.copy()
    m = len(w)
    merged: list[list[int]] = [[v] for v in range(m)]
    alive = np.ones(m, dtype=bool)
    cuts: list[list[int]] = []
    for _ in range(m - 1):
        live = np.nonzero(alive)[0]
        added = np.zeros(m, dtype=bool)
        added[~alive] = True
        first = int(live[0])
        added[first] = True
        conn = w[first].copy()
        prev, last = first, first
        for _step in range(len(live) - 1):
            score = np.where(added, -np.inf, conn)
            nxt = int(np.argmax(score))
            cut_value = float(conn[nxt])
            added[nxt] = True
            conn += w[nxt]
            prev, last = last, nxt
        if cut_value < below:
            cuts.append(list(merged[last]))
        merged[prev].extend(merged[last])
        w[prev] += w[last]
        w[:, prev] += w[:, last]
        w[prev, prev] = 0.0
        w[last] = 0.0
        w[:, last] = 0.0
        alive[last] = False
    return cuts


def _order(n: int, ei: np.ndarray, ej: np.ndarray) -> list[int]:
    """The node order of a single tour given by its n edges, from node 0."""
    adj: list[list[int]] = [[] for _ in range(n)]
    for a, b in zip(ei.tolist(), ej.tolist(), strict=True):
        adj[a].append(b)
        adj[b].append(a)
    order, prev, cur = [0], -1, 0
    for _ in range(n - 1):
        nxt = adj[cur][0] if adj[cur][0] != prev else adj[cur][1]
        order.append(nxt)
        prev, cur = cur, nxt
    return order
