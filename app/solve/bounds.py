"""Lower bounds on the optimal cost, for answers whose proof does not finish: every answer states its worst gap.

Only bounds that are cheap and provably valid for the spec at hand, else None:

- Held-Karp (the 1-tree bound, Lagrangian degree penalties raised by subgradient steps) on the tour through
  the depot and every stop. One closed route is such a tour. Several closed routes from one depot are too,
  once the depot visits between them are shortcut; that needs the triangle inequality through the depot,
  which one Floyd step through the depot (d'(a, b) = min(d(a, b), d(a, D) + d(D, b))) makes true without
  raising any route's cost. One open route is a Hamiltonian path, bounded through a zero-cost dummy node.
- Several open routes from one depot form a spanning tree: the minimum spanning tree bounds them.
- Capacity (the radial bound): a route is at least as long as the round trip to its farthest stop, which is
  at least the demand-weighted mean round trip over its stops, so the total is at least
  sum_i q_i (d(D, i) + d(i, D)) / Q, with shortest-path distances so no triangle inequality is assumed.
- Capacity and time windows (the route bound, app/solve/bound_columns.py): column generation over routes, priced
  as q-routes or ng-routes, with rounded capacity cuts on closed routes. The tree and radial bounds fall 20% and
  56% short on X-n101-k25 and R101, whose routes are four to eight stops long; this one comes within 1%. It runs
  first, where it applies (route_bound_applies), and the tree bound gets what time it leaves unless it finished.

Asymmetric matrices are bounded through min(d(a, b), d(b, a)), which no route beats. The bounds stop being
valid where stops may be skipped (prizes, exactly k, one per group), with several depots or routes that
differ in their ends, and for the longest-route and longest-leg objectives: there the answer is None.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from app.problem.spec import Metric, Objective
from app.solve.bound_columns import ColumnBound, Windows, route_bound
from app.verify import Compiled, travel_times
from app.verify.rules import fleet_of, rules_of

MAX_NODES = 1500  # the tree bounds copy the matrix a few times (18 MB each here) and take O(n^2) a step
INF = np.inf
# The route bound where it converges within a second or so (measured, docs/benchmarks.md): up to 150 stops, and
# without windows up to 8 stops a route at the fewest routes (X-n157-k13's 12 stops a route took 7 s: q-routes
# cycle on long routes and the master degenerates; X-n200-k36's table of 402 loads, 9 s)
ROUTE_BOUND_MAX_STOPS = 150
ROUTE_BOUND_MAX_PER_ROUTE = 8.0
ROUTE_BOUND_PART = 0.95  # of lower_bound's time for the route bound; the tree bound has the rest unless it finished


def applies(problem: Compiled) -> bool:
    """Whether lower_bound can say anything for this spec (cheap: no bound is computed)."""
    return _shape(problem) is not None


def lower_bound(
    problem: Compiled,
    time_limit_s: float,
    routes: Sequence[Sequence[str]] = (),
    should_stop: Callable[[], bool] = lambda: False,
    route_s: float | None = None,
) -> float | None:
    """A valid lower bound on the optimal cost, or None where none is cheap and provably valid.

    `time_limit_s` caps the route bound's column generation and the subgradient loop, `route_s` of it (by
    default ROUTE_BOUND_PART) for the route bound where it applies; `routes` (an answer's, stop labels) start
    the route bound's master; `should_stop` ends the route bound early. Given the time to converge, the result
    is the same every call."""
    deadline = time.monotonic() + max(0.0, time_limit_s)
    shape = _shape(problem)
    if shape is None:
        return None
    depot, closed = shape
    nodes = np.array([problem.index_of[depot], *(problem.index_of[s] for s in problem.stops)], dtype=np.int64)
    if len(nodes) == 1:
        return 0.0
    counts = route_counts(problem)
    if counts is None:
        return None  # no number of routes can serve the stops: nothing to bound
    lo, hi = counts
    found: list[float] = []
    tree_deadline = deadline
    if route_bound_applies(problem) and (route_s is None or route_s > 0.0):
        seconds = ROUTE_BOUND_PART * max(0.0, time_limit_s) if route_s is None else min(route_s, time_limit_s)
        columns = route_lower_bound(problem, seconds, routes, should_stop)
        if columns is not None and math.isfinite(columns.bound):
            found.append(columns.bound)
            if columns.finished:  # the trees are weaker here: one relaxation, not the rest of the time
                tree_deadline = time.monotonic()
    if len(nodes) <= MAX_NODES:
        found.append(_tree_bound(problem.matrix[np.ix_(nodes, nodes)], closed, lo, hi, tree_deadline))
    capacity = rules_of(problem).capacity
    if capacity is not None:  # every location is the depot or a stop: shortest paths over the whole matrix
        demand = problem.demand.copy()
        demand[nodes[0]] = 0.0
        found.append(radial_bound(problem.matrix, demand, capacity, closed, depot=int(nodes[0])))
    if not found:
        return None
    return rounded_up(problem, max(found))


def rounded_up(problem: Compiled, bound: float) -> float:
    """A bound on integer legs rounded up to a whole number, as every answer's cost is one."""
    if _integral(problem):
        return float(math.ceil(bound - 1e-7 * max(1.0, abs(bound))))  # the margin covers float rounding in sums
    return float(bound)


def route_bound_applies(problem: Compiled) -> bool:
    """Whether lower_bound runs the route bound (cheap: nothing is priced): a spec the bounds cover, with time
    windows or a capacity, within ROUTE_BOUND_MAX_STOPS stops, and without windows within
    ROUTE_BOUND_MAX_PER_ROUTE stops a route at the fewest routes."""
    if _shape(problem) is None:
        return False
    n = len(problem.stops)
    counts = route_counts(problem)
    if n < 2 or n > ROUTE_BOUND_MAX_STOPS or counts is None:
        return False
    rules = rules_of(problem)
    if rules.tw is not None:
        return True
    return rules.capacity is not None and n / counts[0] <= ROUTE_BOUND_MAX_PER_ROUTE


def route_lower_bound(
    problem: Compiled,
    time_limit_s: float,
    routes: Sequence[Sequence[str]] = (),
    should_stop: Callable[[], bool] = lambda: False,
) -> ColumnBound | None:
    """The route bound alone (app/solve/bound_columns.py) and how it got there, None where the bounds' shape or
    the pricing does not apply (it does not check route_bound_applies' size limits). It models the spec's
    capacity and first time-window rule (a relaxation where there are several: every answer keeps the first);
    windows live on the stops (the verifier reads none at the depot), and the clock starts at the depot with no
    service there. `routes` (stop labels) start the master."""
    deadline = time.monotonic() + max(0.0, time_limit_s)
    shape, counts = _shape(problem), route_counts(problem)
    if shape is None or counts is None or not problem.stops:
        return None
    depot, closed = shape
    lo, hi = counts
    nodes = np.array([problem.index_of[depot], *(problem.index_of[s] for s in problem.stops)], dtype=np.int64)
    rules = rules_of(problem)
    windows = None
    tw = rules.tw
    if tw is not None:
        spans = [problem.windows[int(v)] for v in nodes]
        ready = np.array([w[0] if w is not None else -INF for w in spans])
        due = np.array([w[1] if w is not None else INF for w in spans])
        ready[0], due[0] = -INF, INF
        service = problem.service_time[nodes].astype(float)
        service[0] = 0.0
        travel = travel_times(problem, tw)[np.ix_(nodes, nodes)]
        windows = Windows(ready=ready, due=due, service=service, travel=travel, start=tw.start_time, end_by=tw.end_by)
    position = {label: k for k, label in enumerate([depot, *problem.stops])}
    start = [[position[s] for s in r] for r in routes if r and all(position.get(s, 0) > 0 for s in r)]
    cost = problem.matrix[np.ix_(nodes, nodes)]
    demand = problem.demand[nodes]
    return route_bound(cost, closed, demand, rules.capacity, windows, lo, hi, deadline, start, should_stop)


def _tree_bound(directed: np.ndarray, closed: bool, lo: int, hi: int, deadline: float) -> float:
    """The tour, K-routes or forest bound that fits the routes' shape (node 0 is the depot)."""
    sym = np.minimum(directed, directed.T)
    np.fill_diagonal(sym, 0.0)
    if closed and hi == 1:
        return held_karp_bound(sym, deadline)
    if closed and lo >= 2:
        return k_tree_bound(sym, lo, hi, deadline)
    if closed:  # any number of routes: shortcut the depot visits between them
        return held_karp_bound(np.minimum(sym, sym[:, :1] + sym[:1, :]), deadline)
    if hi == 1:
        return held_karp_bound(_with_dummy(sym), deadline)
    return forest_bound(sym, lo, hi)


def _integral(problem: Compiled) -> bool:
    """Whether every leg is a whole number (TSPLIB's nint, or an explicit matrix of integers), row block by
    row block so no second dense matrix is made."""
    if problem.spec.metric.integral:
        return True
    if problem.spec.metric is not Metric.matrix:
        return False
    m = problem.matrix
    return all(np.array_equal(m[i : i + 256], np.round(m[i : i + 256])) for i in range(0, len(m), 256))


def _shape(problem: Compiled) -> tuple[str, bool] | None:
    """(depot, closed) when every route starts at one depot and all return to it or all end open; None for
    specs the bounds do not cover."""
    spec = problem.spec
    if spec.objective is not Objective.total_distance or problem.optional or problem.fleet is not None:
        return None
    fleet = fleet_of(problem)
    starts, ends = set(fleet.starts), set(fleet.ends)
    if len(starts) != 1 or len(ends) != 1:
        return None
    (depot,), (end,) = starts, ends
    if end is not None and end != depot:
        return None
    return depot, end is not None


def route_counts(problem: Compiled) -> tuple[int, int] | None:
    """The fewest and most non-empty routes any answer can have (every stop required), None when none fits:
    the route count rules, one route per stop at most, and what capacity and stop limits force."""
    n = len(problem.stops)
    fleet, rules = fleet_of(problem), rules_of(problem)
    lo, hi = max(fleet.lo, 1), n if fleet.upper is None else min(fleet.upper, n)
    if rules.capacity is not None:
        total = float(problem.demand[[problem.index_of[s] for s in problem.stops]].sum())
        lo = max(lo, math.ceil(total / rules.capacity - 1e-9))
    if rules.max_stops is not None:
        lo = max(lo, math.ceil(n / rules.max_stops))
    return (lo, hi) if lo <= hi else None


def _with_dummy(sym: np.ndarray) -> np.ndarray:
    """A node at distance 0 from every other: tours through it are Hamiltonian paths (with any ends)."""
    n = len(sym)
    out = np.zeros((n + 1, n + 1))
    out[:n, :n] = sym
    return out


def spanning_tree(cost: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Prim's algorithm on a dense symmetric matrix, one vectorised step per node: the n - 1 edges (a, b)
    and their weights."""
    n = len(cost)
    a = np.zeros(max(n - 1, 0), dtype=np.int64)
    b = np.zeros(max(n - 1, 0), dtype=np.int64)
    w = np.zeros(max(n - 1, 0))
    if n <= 1:
        return a, b, w
    in_tree = np.zeros(n, dtype=bool)
    in_tree[0] = True
    key = cost[0].copy()
    parent = np.zeros(n, dtype=np.int64)
    key[0] = INF
    for e in range(n - 1):
        j = int(np.argmin(key))
        a[e], b[e], w[e] = j, parent[j], key[j]
        in_tree[j] = True
        key[j] = INF
        row = cost[j]
        better = (row < key) & ~in_tree
        key[better] = row[better]
        parent[better] = j
    return a, b, w


def minimum_spanning_tree(cost: np.ndarray) -> tuple[float, np.ndarray]:
    """(weight, degrees) of a minimum spanning tree."""
    a, b, w = spanning_tree(cost)
    degree = np.bincount(np.r_[a, b], minlength=len(cost))
    return float(w.sum()), degree


def one_tree(cost: np.ndarray) -> tuple[float, np.ndarray]:
    """The minimum 1-tree: a spanning tree of nodes 1.. plus node 0's two cheapest edges (weight, degrees).
    Every tour is a 1-tree, so its weight bounds every tour's length."""
    weight, rest = minimum_spanning_tree(cost[1:, 1:])
    degree = np.zeros(len(cost), dtype=np.int64)
    degree[1:] = rest
    two = np.argpartition(cost[0, 1:], 1)[:2] + 1
    degree[0] = 2
    degree[two] += 1
    return weight + float(cost[0, two].sum()), degree


def k_tree(cost: np.ndarray, lo: int, hi: int) -> tuple[float, np.ndarray]:
    """The cheapest 'K routes' relaxation over K in [lo, hi], node 0 the depot: a spanning forest of the stops
    with K trees (a minimum spanning tree less its K - 1 heaviest edges) plus the 2K cheapest depot edges,
    each stop's edge at most twice. K routes from the depot are such a structure: without the depot they are
    K paths, and each leaves and enters the depot once (a one-stop route by the same edge twice)."""
    n = len(cost) - 1
    a, b, w = spanning_tree(cost[1:, 1:])
    heavy = np.argsort(-w, kind="stable")
    cut = np.r_[0.0, np.cumsum(w[heavy])]
    depot = cost[0, 1:]
    twice = np.argsort(np.r_[depot, depot], kind="stable")
    spent = np.r_[0.0, np.cumsum(np.r_[depot, depot][twice])]
    ks = np.arange(lo, hi + 1)
    values = w.sum() - cut[ks - 1] + spent[2 * ks]
    if lo == 1 and n >= 2:  # one route through two or more stops leaves and enters by different edges
        values[0] = w.sum() + float(np.sort(depot)[:2].sum())
    best = int(np.argmin(values))
    k = int(ks[best])
    kept = heavy[k - 1 :]
    degree = np.zeros(n + 1, dtype=np.int64)
    degree[1:] = np.bincount(np.r_[a[kept], b[kept]], minlength=n)
    if k == 1 and n >= 2:
        degree[np.argpartition(depot, 1)[:2] + 1] += 1
    else:
        degree[1:] += np.bincount(twice[: 2 * k] % n, minlength=n)
    degree[0] = 2  # the depot's degree is 2K by construction: no penalty on it
    return float(values[best]), degree


def forest_bound(sym: np.ndarray, lo: int, hi: int) -> float:
    """Open routes from the depot: K paths, a forest of K trees plus one depot edge per route (to distinct
    stops), at least; the least over K in [lo, hi], without penalties (stops of an open route need not have
    degree 2)."""
    n = len(sym) - 1
    _, _, w = spanning_tree(sym[1:, 1:])
    cut = np.r_[0.0, np.cumsum(np.sort(w)[::-1])]
    spent = np.r_[0.0, np.cumsum(np.sort(sym[0, 1:]))]
    ks = np.arange(lo, min(hi, n) + 1)
    return float((w.sum() - cut[ks - 1] + spent[ks]).min())


def held_karp_bound(cost: np.ndarray, deadline: float) -> float:
    """The Held-Karp bound of the tour problem on a symmetric matrix (node 0 any node)."""
    n = len(cost)
    if n <= 2:
        return float(2 * cost[0, 1:].sum()) if n == 2 else 0.0
    if n == 3:
        return float(cost[0, 1] + cost[1, 2] + cost[2, 0])
    return subgradient(cost, one_tree, deadline, _nearest_neighbour(cost))


def k_tree_bound(sym: np.ndarray, lo: int, hi: int, deadline: float) -> float:
    """The K-routes bound with Lagrangian degree penalties on the stops (each stop has degree 2 in any
    answer's routes)."""
    return subgradient(sym, lambda c: k_tree(c, lo, hi), deadline, None)


def subgradient(
    cost: np.ndarray,
    relax: Callable[[np.ndarray], tuple[float, np.ndarray]],
    deadline: float,
    upper: float | None,
    iterations: int = 10_000,
) -> float:
    """Raise Lagrangian degree penalties pi (node 0 has none) by subgradient steps. Every pi gives a valid
    bound relax(c + pi_i + pi_j) - 2 sum(pi), as every answer gives each stop degree 2; the best seen is
    returned whenever the time runs out. `upper` (a known answer's cost) sizes the steps; without one, the
    target is a little above the best bound so far."""
    n = len(cost)
    pi = np.zeros(n)
    best = -INF
    # measured on TSPLIB: a first step scale of 2 overshoots, and waiting longer than 20 non-improving steps
    # before halving stalls large tours (pr1002: 12.8% below the optimum after 5 s, against 0.9%)
    step_scale, patience, stale = 1.0, min(20, max(10, n // 4)), 0
    previous = np.zeros(n)
    for _ in range(iterations):
        weight, degree = relax(cost + pi[:, None] + pi[None, :])
        value = weight - 2.0 * float(pi.sum())
        if not math.isfinite(best) or value > best + 1e-12 * max(1.0, abs(best)):
            best, stale = value, 0
        else:
            stale += 1
            if stale >= patience:
                step_scale, stale = step_scale / 2, 0
        g = (degree - 2).astype(float)
        g[0] = 0.0
        if not g.any():
            return value  # every degree is 2: the relaxation's answer is a tour, the bound its length
        if step_scale < 1e-5 or time.monotonic() >= deadline:
            break
        direction = 0.7 * g + 0.3 * previous
        previous = direction
        norm = float(direction @ direction)
        if norm == 0.0:
            break
        target = upper if upper is not None else best + 0.05 * max(abs(best), 1e-9)
        pi = pi + step_scale * max(target - value, 1e-9 * max(1.0, abs(target))) / norm * direction
    return best


def _nearest_neighbour(cost: np.ndarray) -> float:
    """A quick tour's length: it sizes the subgradient steps, not the bound."""
    n = len(cost)
    seen = np.zeros(n, dtype=bool)
    here, total = 0, 0.0
    seen[0] = True
    for _ in range(n - 1):
        row = np.where(seen, INF, cost[here])
        nxt = int(np.argmin(row))
        total += float(row[nxt])
        seen[nxt] = True
        here = nxt
    return total + float(cost[here, 0])


def radial_bound(matrix: np.ndarray, demand: np.ndarray, capacity: float, closed: bool, depot: int = 0) -> float:
    """sum_i q_i (d(D, i) + d(i, D)) / Q over shortest paths (the depot's own demand must be 0); open routes
    need no return."""
    out = _shortest_from(matrix, depot)
    trips = out + _shortest_from(matrix.T, depot) if closed else out
    return float(demand @ trips) / capacity


def _shortest_from(matrix: np.ndarray, source: int) -> np.ndarray:
    """Dijkstra on a dense matrix, one vectorised step per node."""
    n = len(matrix)
    dist = np.full(n, INF)
    dist[source] = 0.0
    done = np.zeros(n, dtype=bool)
    for _ in range(n):
        open_dist = np.where(done, INF, dist)
        u = int(np.argmin(open_dist))
        if not np.isfinite(open_dist[u]):
            break
        done[u] = True
        np.minimum(dist, dist[u] + matrix[u], out=dist)
    return dist
