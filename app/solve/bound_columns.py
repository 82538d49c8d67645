"""The route bound: column generation over a set-partitioning master, for capacity and time-window problems where
edge relaxations stay far below the optimum (X-n101-k25's routes of four stops, R101's windows).

The master: min sum_r c_r l_r over routes r, each stop covered once (sum_r a_ir l_r = 1), between lo and hi
routes, and rounded capacity cuts sum_r (edges of r across S) l_r >= 2 r(S) (closed routes with a capacity).
Pricing finds the route of least reduced cost c_r - sum_i a_ir pi_i - sum_S y_S cross_S(r) over a superset of
every route an answer may drive:

- q-routes (capacity alone, integer loads): a dynamic programme over (load, last stop) that forbids only
  i -> j -> i, so a route may come back to a stop after three or more others (Christofides, Mingozzi, Toth).
- ng-routes (time windows): labels (cost, time, load, memory) from the depot, a stop forbidden while it is in
  the memory, the memory kept to the next stop's eight nearest (Baldacci, Mingozzi, Roberti); a label is
  dropped when another at the same stop is no worse in cost, time, load and memory. Times, waits and the
  tolerance on lateness follow the verifier (app/problem/constraints.py), with a looser tolerance so no route
  it accepts is lost.

Why every stated bound is valid: it is never the master's objective but the Lagrangian value of its duals,
sum_i pi_i + sum_S 2 r(S) y_S + min(lo rc*, hi rc*), where rc* is the exact least reduced cost over the
superset (cut duals clipped to >= 0). Any duals give a valid bound that way, so artificial columns, the master's
tolerances and a time limit cannot break it; a pricing round that is cut short gives no bound, and the best
finished one is kept. Rules the pricing does not model (length and stop limits, order, pins) only remove routes,
so leaving them out keeps the superset.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import highspy
import numpy as np

from app.solve.bound_cuts import separate
from app.solve.milp_tsp import new_highs

TOL = 1e-6  # a reduced cost counts as negative below -TOL
COLUMNS_PER_ROUND = 150  # most new routes added per pricing round
MAX_Q = 2000  # q-route loads above this are scaled down (which only relaxes the capacity)
NG_SIZE = 8  # the memory of an ng-route: each stop's nearest
MAX_LABELS = 400_000  # a pricing round that makes more labels gives up (no bound from it)
FINAL_EXACT = 0.3  # an exact round (a bound) once what is left is this part of the time spent so far
HEURISTIC_ARCS = 6  # arcs into (q-routes) or out of (labels) each stop that the heuristic pricing keeps
MAX_BIG = 1e6  # the artificial columns' cost rises to at most this many times the first
TIME_EPS = 1e-6  # looser than the verifier's 1e-9: no route it accepts is lost to rounding


@dataclass(frozen=True)
class Windows:
    """The time-window rule over the nodes (node 0 the depot): ready and due times (-inf/inf without a
    window), service times, travel times between the nodes as the verifier takes them (app.verify.travel_times),
    leaving at `start`, back by `end_by` (None: any time)."""

    ready: np.ndarray
    due: np.ndarray
    service: np.ndarray
    travel: np.ndarray
    start: float
    end_by: float | None


@dataclass
class ColumnBound:
    """What the column generation reached: the best valid bound and how it got there."""

    bound: float = -math.inf
    rounds: int = 0  # pricing rounds
    exact_rounds: int = 0  # of them, the ones that finished (each gives a bound)
    columns: int = 0
    cuts: int = 0
    master: float = -math.inf  # the last master objective (not itself a proof)
    finished: bool = False  # no negative route and no violated cut: the bound is the relaxation's value
    history: list[tuple[float, float]] = field(default_factory=list)  # (seconds in, best bound) per exact round


@dataclass
class Priced:
    """A pricing round: the least reduced cost over the superset (None when the round was cut short) and
    routes of negative reduced cost (stop sequences, node numbers)."""

    least: float | None
    routes: list[tuple[float, list[int]]]


def route_bound(
    cost: np.ndarray,
    closed: bool,
    demand: np.ndarray,
    capacity: float | None,
    windows: Windows | None,
    lo: int,
    hi: int,
    deadline: float,
    start: Sequence[Sequence[int]] = (),
    should_stop: Callable[[], bool] = lambda: False,
) -> ColumnBound | None:
    """The column-generation bound on routes from node 0 over `cost` (directed; node 0 the depot, its demand
    ignored), closed or open, with between `lo` and `hi` non-empty routes, until `deadline` (time.monotonic())
    or `should_stop`. `start` holds routes (stop sequences) to begin the master with, such as the best
    answer's. None when no pricing applies: without windows, no capacity or loads the q-route table cannot take
    (see _integer_loads); with windows, travel or service times below 0."""
    demand = np.asarray(demand, dtype=float).copy()
    demand[0] = 0.0
    pricer: _QRoutes | _Labels
    if windows is not None:
        if np.any(windows.travel < 0.0) or np.any(windows.service < 0.0):
            return None
        pricer = _Labels(cost, closed, demand, capacity, windows)
    else:
        loads = _integer_loads(demand, capacity) if capacity is not None else None
        if loads is None:
            return None
        pricer = _QRoutes(cost, closed, *loads)
    with_cuts = closed and capacity is not None  # an open route need not leave a set it enters
    master = _Master(cost, closed, demand, capacity, lo, hi, pricer, deadline, with_cuts, should_stop)
    return master.run(start)


def _integer_loads(demand: np.ndarray, capacity: float) -> tuple[np.ndarray, int] | None:
    """Loads as whole numbers for the q-route table and the capacity they fit in. Whole loads stay as they are
    and the vehicle takes floor(Q (1 + 1e-9)), the most a route the verifier accepts can carry; other loads (or
    a capacity over MAX_Q) are scaled by s = MAX_Q / Q and rounded down, the capacity up, so every route that
    fits still fits. None when a stop's load would be 0 (zero loads let the table cycle)."""
    limit = capacity + 1e-9 * max(1.0, capacity)
    stops = demand[1:]
    if bool(np.all(stops == np.round(stops))) and limit <= MAX_Q:
        loads = np.round(demand).astype(np.int64)
        most = math.floor(limit)
    else:
        scale = MAX_Q / limit
        loads = np.floor(demand * scale * (1.0 - 1e-12)).astype(np.int64)
        most = math.floor(limit * scale * (1.0 + 1e-12))
    loads[0] = 0
    if np.any(loads[1:] < 1) or most < 1:
        return None
    return loads, most


@dataclass
class _Column:
    stops: list[int]
    cost: float


@dataclass
class _Master:
    cost: np.ndarray
    closed: bool
    demand: np.ndarray
    capacity: float | None
    lo: int
    hi: int
    pricer: _QRoutes | _Labels
    deadline: float
    with_cuts: bool
    should_stop: Callable[[], bool]
    h: highspy.Highs = field(init=False)
    columns: list[_Column] = field(init=False, default_factory=list)
    keys: set[tuple[int, ...]] = field(init=False, default_factory=set)
    cuts: list[np.ndarray] = field(init=False, default_factory=list)
    rhs: list[float] = field(init=False, default_factory=list)
    cut_keys: set[bytes] = field(init=False, default_factory=set)
    result: ColumnBound = field(init=False, default_factory=ColumnBound)
    artificials: int = field(init=False)  # the first columns, one a stop
    big: float = field(init=False)  # their cost now
    first_big: float = field(init=False)

    def __post_init__(self) -> None:
        n = len(self.cost) - 1
        h = new_highs()
        h.setOptionValue("random_seed", 0)
        h.setOptionValue("simplex_strategy", 4)
        lower = np.r_[np.ones(n), float(self.lo)]
        upper = np.r_[np.ones(n), float(self.hi)]
        h.addRows(n + 1, lower, upper, 0, np.zeros(0, np.int32), np.zeros(0, np.int32), np.zeros(0))
        # artificial columns keep the master feasible from the start; they leave as routes come in. Their cost
        # caps the stops' duals, so one still in use once pricing finds nothing is made ten times dearer
        # (_raise_artificials); starting at the dearest round trip keeps the first duals near their scale
        self.big = float(np.max(self.cost[0, 1:] + (self.cost[1:, 0] if self.closed else 0.0))) + 1.0
        h.addCols(
            n, np.full(n, self.big), np.zeros(n), np.full(n, np.inf),
            n, np.arange(n, dtype=np.int32), np.arange(n, dtype=np.int32), np.ones(n),
        )  # fmt: skip
        self.h = h
        self.artificials = n
        self.first_big = self.big

    @property
    def n(self) -> int:
        return len(self.cost) - 1

    def run(self, start: Sequence[Sequence[int]]) -> ColumnBound:
        """Price heuristically (few arcs per stop) while that finds routes, exactly when it finds none or when
        no bound came for a while; add cuts once the exact pricing finds no route."""
        self._add_columns([list(r) for r in start if r] + [[i] for i in range(1, self.n + 1)])
        result = self.result
        began = time.monotonic()
        exact = False
        while time.monotonic() < self.deadline and not self.should_stop():
            if not self._solve():
                break
            pi, sigma, y = self._duals()
            arc = self._arc_costs(y)
            prize = np.r_[0.0, pi]
            while True:
                # an exact round where the heuristic runs dry, and one before the time runs out (the duals of
                # the first rounds give no bound worth the time, so none is forced sooner)
                exact = exact or self.deadline - time.monotonic() < FINAL_EXACT * (time.monotonic() - began)
                priced = self.pricer.price(arc, prize, self.deadline, exact, sigma - TOL)
                result.rounds += 1
                fresh = [r for rc, r in priced.routes if rc - sigma < -TOL and tuple(r) not in self.keys]
                if not exact and not fresh:
                    exact = True  # the heuristic found nothing: the same duals, priced exactly
                    continue
                break
            if exact:
                if priced.least is None:
                    break  # out of time inside the pricing
                result.exact_rounds += 1
                least = priced.least
                bound = float(pi.sum()) + float(y @ np.array(self.rhs)) + min(self.lo * least, self.hi * least)
                result.bound = max(result.bound, bound - 1e-9 * max(1.0, abs(bound)))
                result.history.append((time.monotonic() - began, result.bound))
            exact = False
            if fresh and self._add_columns(fresh):
                continue
            if self._raise_artificials():
                continue
            if not self.with_cuts or not self._add_cuts():
                result.finished = True
                break
        result.columns, result.cuts = len(self.columns), len(self.cuts)
        return result

    def _raise_artificials(self) -> bool:
        """Whether an artificial column is still in the master's answer, its cost then made ten times higher
        (up to MAX_BIG times the first): the duals it capped may rise, and the master is not done. Past that,
        a stop no route can serve (the answer is infeasible: any bound holds) keeps it."""
        value = np.asarray(self.h.getSolution().col_value, dtype=float)[: self.artificials]
        if not np.any(value > 1e-9) or self.big * 10.0 > MAX_BIG * self.first_big:
            return False
        self.big *= 10.0
        n = self.artificials
        self.h.changeColsCost(n, np.arange(n, dtype=np.int32), np.full(n, self.big))
        return True

    def _route_cost(self, stops: list[int]) -> float:
        nodes = [0, *stops, 0] if self.closed else [0, *stops]
        return float(self.cost[nodes[:-1], nodes[1:]].sum())

    def _crossings(self, stops: list[int], masks: np.ndarray) -> np.ndarray:
        """How often the route crosses each cut's boundary (rows of `masks`)."""
        nodes = np.array([0, *stops, 0] if self.closed else [0, *stops])
        counts: np.ndarray = (masks[:, nodes[:-1]] != masks[:, nodes[1:]]).sum(axis=1)
        return counts

    def _add_columns(self, routes: list[list[int]]) -> int:
        fresh = []
        for stops in routes:
            key = tuple(stops)
            if key not in self.keys:
                self.keys.add(key)
                fresh.append(stops)
        if not fresh:
            return 0
        masks = np.array(self.cuts) if self.cuts else np.zeros((0, self.n + 1), dtype=bool)
        starts: list[int] = []
        index: list[int] = []
        value: list[float] = []
        for stops in fresh:
            starts.append(len(index))
            visits = np.bincount(np.array(stops) - 1, minlength=self.n)
            rows = np.nonzero(visits)[0]
            crossing = self._crossings(stops, masks) if len(masks) else np.zeros(0, dtype=np.int64)
            cut_rows = np.nonzero(crossing)[0]
            index += [*rows.tolist(), self.n, *(self.n + 1 + cut_rows).tolist()]
            value += [*visits[rows].tolist(), 1.0, *crossing[cut_rows].tolist()]
            self.columns.append(_Column(stops, self._route_cost(stops)))
        k = len(fresh)
        self.h.addCols(
            k, np.array([c.cost for c in self.columns[-k:]]), np.zeros(k), np.full(k, np.inf),
            len(index), np.array(starts, np.int32), np.array(index, np.int32), np.array(value, dtype=float),
        )  # fmt: skip
        return k

    def _solve(self) -> bool:
        remaining = self.deadline - time.monotonic()
        if remaining <= 0.0:
            return False
        # HiGHS counts its time limit over every run of the instance, not per run
        self.h.setOptionValue("time_limit", float(self.h.getRunTime()) + remaining)
        self.h.run()
        status = self.h.getModelStatus()
        if status == highspy.HighsModelStatus.kOptimal:
            self.result.master = float(self.h.getInfo().objective_function_value)
            return True
        return False

    def _duals(self) -> tuple[np.ndarray, float, np.ndarray]:
        dual = np.asarray(self.h.getSolution().row_dual, dtype=float)
        n = self.n
        return dual[:n], float(dual[n]), np.maximum(dual[n + 1 :], 0.0)

    def _arc_costs(self, y: np.ndarray) -> np.ndarray:
        """The cost of each arc less the duals of the cuts it crosses."""
        arc = self.cost.copy()
        keep = y > 0.0
        if keep.any():
            masks = np.array(self.cuts, dtype=float)[keep]
            a = masks.T @ y[keep]
            arc -= a[:, None] + a[None, :] - 2.0 * (masks.T * y[keep]) @ masks
        return arc

    def _add_cuts(self) -> int:
        """Rounded capacity cuts violated by the master's point, as rows over the columns that cross them."""
        m = self.n + 1
        value = np.asarray(self.h.getSolution().col_value, dtype=float)[self.artificials :]
        xm = np.zeros((m, m))
        for column, lam in zip(self.columns, value, strict=True):
            if lam > 1e-9:
                nodes = np.array([0, *column.stops, 0])
                np.add.at(xm, (nodes[:-1], nodes[1:]), lam)
        xm = xm + xm.T
        assert self.capacity is not None
        found = separate(xm, self.demand, self.capacity, self.cut_keys)
        if not found:
            return 0
        masks = np.array([mask for mask, _ in found])
        starts: list[int] = []
        index: list[int] = []
        value_out: list[float] = []
        for mask, need in found:
            self.cut_keys.add(np.packbits(mask).tobytes())
            self.cuts.append(mask)
            self.rhs.append(need)
        counts = np.array([self._crossings(c.stops, masks) for c in self.columns])  # columns x cuts
        for r in range(len(found)):
            starts.append(len(index))
            cols = np.nonzero(counts[:, r])[0]
            index += (cols + self.artificials).tolist()
            value_out += counts[cols, r].tolist()
        k = len(found)
        lower = np.array([need for _, need in found])
        self.h.addRows(
            k, lower, np.full(k, np.inf), len(index), np.array(starts, np.int32), np.array(index, np.int32),
            np.array(value_out, dtype=float),
        )  # fmt: skip
        return k


@dataclass
class _QRoutes:
    """Least reduced-cost q-routes without 2-cycles by a table over (load, last stop), numpy over the stops."""

    cost: np.ndarray
    closed: bool
    load: np.ndarray  # whole loads per node, >= 1 for the stops
    most: int

    def price(
        self, arc: np.ndarray, prize: np.ndarray, deadline: float, exact: bool = True, below: float = -TOL
    ) -> Priced:
        """The least reduced-cost q-route and up to COLUMNS_PER_ROUND with reduced cost below `below`;
        `exact=False` keeps only the cheapest arcs into each stop (no least then)."""
        m = len(arc)
        q_max = self.most
        a = arc.copy()
        np.fill_diagonal(a, np.inf)
        a[:, 0] = np.inf  # the depot is no stop on the way; closing is added at the end
        at = np.ascontiguousarray(a.T)  # at[j, i]: the arc i -> j
        few = np.zeros((m, 0), dtype=np.int64)
        if not exact:  # the depot (every stop may start a route) and the cheapest arcs from other stops
            k = min(HEURISTIC_ARCS, m - 2)
            near = np.argpartition(at[:, 1:], k - 1, axis=1)[:, :k] + 1 if k >= 1 else np.zeros((m, 0), np.int64)
            few = np.c_[np.zeros(m, dtype=np.int64), near]
        best = np.full((q_max + 1, m), np.inf)
        second = np.full((q_max + 1, m), np.inf)
        pred = np.full((q_max + 1, m), -1, dtype=np.int64)
        pred2 = np.full((q_max + 1, m), -1, dtype=np.int64)
        best[0, 0] = 0.0
        load = self.load
        stops = np.arange(1, m)
        for q in range(1, q_max + 1):
            js = stops[load[1:] <= q]
            if len(js) == 0:
                continue
            prev = q - load[js]
            if exact:
                h1, h2, p1 = best[prev], second[prev], pred[prev]  # (js, i)
                value = np.where(p1 == js[:, None], h2, h1)
                value += at[js]
                rows = np.arange(len(js))
                first_i = value.argmin(axis=1)
                first = value[rows, first_i]
                value[rows, first_i] = np.inf
                second_i = value.argmin(axis=1)
                second_v = value[rows, second_i]
            else:
                cols = few[js]  # (js, k): the candidate predecessors
                rows_k = prev[:, None]
                value = np.where(pred[rows_k, cols] == js[:, None], second[rows_k, cols], best[rows_k, cols])
                value += np.take_along_axis(at[js], cols, axis=1)
                rows = np.arange(len(js))
                k1 = value.argmin(axis=1)
                first = value[rows, k1]
                value[rows, k1] = np.inf
                k2 = value.argmin(axis=1)
                second_v = value[rows, k2]
                first_i, second_i = cols[rows, k1], cols[rows, k2]
            best[q, js] = first - prize[js]
            second[q, js] = second_v - prize[js]
            pred[q, js] = first_i
            pred2[q, js] = second_i
            if q % 32 == 0 and time.monotonic() >= deadline:
                return Priced(None, [])
        closing = arc[:, 0] if self.closed else np.zeros(m)
        total = best + closing[None, :]
        total[:, 0] = np.inf
        least = float(total.min())
        routes: list[tuple[float, list[int]]] = []
        flat = total.ravel()
        count = min(COLUMNS_PER_ROUND, flat.size)
        picked = np.argpartition(flat, count - 1)[:count]
        picked = picked[np.argsort(flat[picked])]
        seen: set[tuple[int, ...]] = set()
        for cell in picked.tolist():
            q, j = divmod(cell, m)
            rc = float(total[q, j])
            if not rc < below:
                break
            traced = self._trace(q, j, best, second, pred, pred2)
            if traced is not None and tuple(traced) not in seen:
                seen.add(tuple(traced))
                routes.append((rc, traced))
        return Priced(least if exact else None, routes)

    def _trace(
        self, q: int, j: int, best: np.ndarray, second: np.ndarray, pred: np.ndarray, pred2: np.ndarray
    ) -> list[int] | None:
        """The stops of the best q-route ending at j with load q, back through the table."""
        stops = [j]
        which = 1
        for _ in range(q + 1):
            i = int(pred[q, j] if which == 1 else pred2[q, j])
            if i == 0:
                return stops[::-1]
            if i < 0:
                return None
            q -= int(self.load[j])
            which = 2 if int(pred[q, i]) == j else 1
            j = i
            stops.append(j)
        return None


@dataclass
class _Labels:
    """Least reduced-cost ng-routes under time windows (and the capacity), by labels from the depot."""

    cost: np.ndarray
    closed: bool
    demand: np.ndarray
    capacity: float | None
    windows: Windows
    succ: list[list[int]] = field(init=False)  # the stops each node may go on to, latest-first (see latest)
    latest: list[list[float]] = field(init=False)  # the latest service start at the node for each of succ
    ng: list[int] = field(init=False)  # each node's ng-neighbourhood, a bit set
    bit: list[int] = field(init=False)
    ready: list[float] = field(init=False)
    due: list[float] = field(init=False)  # with the looser tolerance
    service: list[float] = field(init=False)
    back: list[float] = field(init=False)  # service there and the quickest way back: no route returns sooner
    end_by: float = field(init=False)  # inf for open routes or no end time
    travel_rows: list[list[float]] = field(init=False)

    def __post_init__(self) -> None:
        m = len(self.cost)
        w = self.windows
        travel = w.travel
        due = w.due + TIME_EPS * np.maximum(1.0, np.abs(w.due))
        end_by = math.inf
        if self.closed and w.end_by is not None:
            end_by = w.end_by + TIME_EPS * max(1.0, abs(w.end_by))
        back = w.service + _shortest_to(travel, 0) if math.isfinite(end_by) else np.zeros(m)
        earliest = np.maximum(w.ready, w.start)  # no service begins before its window opens or the routes leave
        # the latest arrival each stop allows: its window's end, and the end time less the quickest way back
        arrive_by = np.minimum(due, end_by - back)
        self.succ, self.latest = [], []
        for i in range(m):
            begin = np.maximum(earliest[i] + w.service[i] + travel[i], w.ready)
            reach = (begin <= due) & (begin + back <= end_by)
            reach[0] = False
            reach[i] = False
            nexts = np.nonzero(reach)[0]
            latest = arrive_by[nexts] - w.service[i] - travel[i, nexts]  # the latest service start at i for each
            order = np.argsort(-latest, kind="stable")
            self.succ.append(nexts[order].tolist())
            # a little later than computed: the loop stops at the first one it cannot reach in time, and the
            # rounding of this difference must not stop it before one the exact check would take
            self.latest.append((latest[order] + TIME_EPS * np.maximum(1.0, np.abs(latest[order]))).tolist())
        near = np.argsort(self.cost + self.cost.T, axis=1)
        self.ng = []
        for j in range(m):
            members = [int(v) for v in near[j] if v != 0][:NG_SIZE]
            bits = 1 << j
            for v in members:
                bits |= 1 << v
            self.ng.append(bits)
        self.bit = [1 << j for j in range(m)]
        self.ready, self.due, self.service = w.ready.tolist(), due.tolist(), w.service.tolist()
        self.back, self.end_by = back.tolist(), end_by
        self.travel_rows = travel.tolist()

    def price(
        self, arc: np.ndarray, prize: np.ndarray, deadline: float, exact: bool = True, below: float = -TOL
    ) -> Priced:
        """The least reduced-cost ng-route and up to COLUMNS_PER_ROUND with reduced cost below `below`;
        `exact=False` extends each label along the few cheapest arcs out of its stop only (no least then)."""
        m = len(arc)
        w = self.windows
        reduced = arc - prize[None, :]
        succ, latest = (self.succ, self.latest) if exact else self._cheapest(reduced)
        ready, due, service, back = self.ready, self.due, self.service, self.back
        demand = self.demand.tolist()
        limit = math.inf if self.capacity is None else self.capacity + 1e-9 * max(1.0, self.capacity)
        limit += 1e-9 * max(1.0, limit)
        travel_rows = self.travel_rows
        red_rows = reduced.tolist()
        ng, bit = self.ng, self.bit
        # labels as parallel lists (cost, time, load, memory, node, parent); per node the indices, for dominance
        costs, times, loads, memories, nodes, parents = [0.0], [w.start], [0.0], [0], [0], [-1]
        alive: list[bool] = [True]
        at: list[list[int]] = [[] for _ in range(m)]
        heap: list[tuple[float, int]] = [(w.start, 0)]
        made = 0
        while heap:
            _, index = heapq.heappop(heap)
            if not alive[index]:
                continue
            c, t, load, memory, i = costs[index], times[index], loads[index], memories[index], nodes[index]
            leave = t + service[i]
            row_travel, row_red, row_latest = travel_rows[i], red_rows[i], latest[i]
            for position, j in enumerate(succ[i]):
                if t > row_latest[position]:
                    break  # this stop and every one after it is out of reach from here
                if memory >> j & 1:
                    continue
                new_load = load + demand[j]
                if new_load > limit:
                    continue
                begin = leave + row_travel[j]
                if begin < ready[j]:
                    begin = ready[j]
                if begin > due[j] or begin + back[j] > self.end_by:
                    continue
                new_cost = c + row_red[j]
                new_memory = (memory & ng[j]) | bit[j]
                here = at[j]
                beaten = False
                for k in here:  # dominance at j: no worse in cost, time, load and memory
                    if not alive[k]:
                        continue
                    ck, tk, lk, mk = costs[k], times[k], loads[k], memories[k]
                    if ck <= new_cost and tk <= begin and lk <= new_load and mk & ~new_memory == 0:
                        beaten = True
                        break
                    if new_cost <= ck and begin <= tk and new_load <= lk and new_memory & ~mk == 0:
                        alive[k] = False
                if beaten:
                    continue
                label = len(costs)
                costs.append(new_cost)
                times.append(begin)
                loads.append(new_load)
                memories.append(new_memory)
                nodes.append(j)
                parents.append(index)
                alive.append(True)
                here.append(label)
                heapq.heappush(heap, (begin, label))
                made += 1
            if made > MAX_LABELS or time.monotonic() >= deadline:
                return Priced(None, [])
        found = self._close(costs, times, nodes, parents, alive, at, arc.tolist(), below)
        return found if exact else Priced(None, found.routes)

    def _cheapest(self, reduced: np.ndarray) -> tuple[list[list[int]], list[list[float]]]:
        """The HEURISTIC_ARCS successors of each node by reduced arc cost among the reachable ones, in their
        latest-first order."""
        succ, latest = [], []
        for nexts, last, row in zip(self.succ, self.latest, reduced, strict=True):
            if len(nexts) <= HEURISTIC_ARCS:
                succ.append(nexts)
                latest.append(last)
                continue
            keep = np.sort(np.argpartition(row[nexts], HEURISTIC_ARCS - 1)[:HEURISTIC_ARCS]).tolist()
            succ.append([nexts[k] for k in keep])
            latest.append([last[k] for k in keep])
        return succ, latest

    def _close(
        self,
        costs: list[float],
        times: list[float],
        nodes: list[int],
        parents: list[int],
        alive: list[bool],
        at: list[list[int]],
        arc_rows: list[list[float]],
        below: float,
    ) -> Priced:
        """Each label's route back to the depot (within the end time): the least reduced cost and the best
        routes."""
        least = math.inf
        ends: list[tuple[float, int]] = []
        for j in range(1, len(at)):
            home = self.travel_rows[j][0] + self.service[j]
            for k in at[j]:
                if not alive[k]:
                    continue  # a dominated label's routes are no better than its dominator's
                c = costs[k]
                if self.closed:
                    if times[k] + home > self.end_by:
                        continue
                    c += arc_rows[j][0]
                least = min(least, c)
                if c < below:
                    ends.append((c, k))
        ends.sort()
        routes: list[tuple[float, list[int]]] = []
        seen: set[tuple[int, ...]] = set()
        for c, k in ends:
            stops = []
            while k > 0:
                stops.append(nodes[k])
                k = parents[k]
            key = tuple(stops[::-1])
            if key not in seen:
                seen.add(key)
                routes.append((c, list(key)))
            if len(routes) >= COLUMNS_PER_ROUND:
                break
        return Priced(least if math.isfinite(least) else 0.0, routes)


def _shortest_to(travel: np.ndarray, target: int) -> np.ndarray:
    """The quickest travel from every node to `target` (Dijkstra on a dense matrix, one vectorised step a
    node): no triangle inequality is assumed, so a detour through other stops counts."""
    m = len(travel)
    dist = np.full(m, np.inf)
    dist[target] = 0.0
    done = np.zeros(m, dtype=bool)
    for _ in range(m):
        open_dist = np.where(done, np.inf, dist)
        u = int(np.argmin(open_dist))
        if not np.isfinite(open_dist[u]):
            break
        done[u] = True
        np.minimum(dist, travel[:, u] + dist[u], out=dist)
    return dist
