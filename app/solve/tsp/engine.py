"""A fast improver for pure single-route tours (closed, to a fixed end, or open), for 1,000-5,000 stops.

Greedy-edge construction, then local search over sparse neighbour lists (8 nearest) with a queue of active
nodes (don't-look bits): the best 2-opt or sequential 3-opt move (Lin-Kernighan's first two levels, as two
flips, the second level over the 5 nearest) from each node, else Or-opt (a segment of 1-3 stops moved next
to a neighbour, either way round). Then iterated local search: a double bridge (two adjacent segments of up
to 300 stops swapped), repaired from its six endpoints and kept when not worse. On pr1002 this reaches about
1.3% above optimal in 1 s and 0.5-0.6% in 5 s on a shared 2-core machine; eil51, kroA100, ch150 reach the
optimum within 1 s.

Paths are cycles with one fixed edge of cost -BIG that no improving move can afford to remove: end -> start
for a fixed end, a dummy end node (0 from everywhere) -> start for an open end. Closed tours read the
verifier's matrix in place (a flat memoryview, no copy); paths copy it once with the extra row and column.
The tour is a Python list with a position list (scalar access is where the time goes; numpy scalars are
slower), reversals take the shorter side. The internal length is a guide only: the verifier has the last word.
"""

from __future__ import annotations

import random
from collections import deque
from collections.abc import Iterator, Sequence
from dataclasses import replace

import numpy as np

import app.solve.tsp.tour_native as tour_native
from app.problem.spec import Objective
from app.solve.types import FLEET_REASON, Budget, Candidate, Proposal, Traits, spaced
from app.verify import Compiled

NEIGHBOURS = 8
MIN_NODES = 8  # smaller tours are the exact DP's
MAX_PATH_NODES = 6000  # paths copy the matrix once
KICK_SEGMENT = 300  # longest segment a kick moves
BREADTH = 5
KICKS_PER_CHECK = 20  # kicks between looks at the clock
EPS = 1e-9
NEIGHBOUR_CHUNK = 256
SEGMENTS = ((0, 0), (0, 1), (-1, 0), (0, 2), (-2, 0))  # Or-opt: offsets of a segment's ends from `a`


def why_not(problem: Compiled) -> str | None:
    """What makes this spec more than one plain tour, or None when it is one."""
    spec = problem.spec
    if problem.fleet is not None:
        return FLEET_REASON
    if spec.objective is not Objective.total_distance:
        return f"objective {spec.objective.value}"
    if spec.constraints:
        return "constraints " + ", ".join(sorted({c.kind for c in spec.constraints}))
    if problem.optional:
        return "optional stops"
    routes = spec.routes
    if routes.count is not None and routes.count != 1:
        return "more than one route"
    if routes.count is None and routes.min_count > 1:
        return "more than one route"
    if len(problem.stops) + 2 < MIN_NODES:
        return f"fewer than {MIN_NODES - 2} stops"
    ends = routes.ends(0)
    if ends.end != ends.start and len(spec.locations) + 1 > MAX_PATH_NODES:
        return f"a path through more than {MAX_PATH_NODES - 1} locations"
    if not problem.symmetric:
        return "an asymmetric matrix"
    return None


def smallest_per_row(rows: np.ndarray, k: int) -> np.ndarray:
    """The column indices of each row's k smallest values, smallest first (ties in column order)."""
    near = np.argpartition(rows, k - 1, axis=1)[:, :k]
    order = np.argsort(np.take_along_axis(rows, near, axis=1), axis=1, kind="stable")
    return np.take_along_axis(near, order, axis=1)


class TourModel:
    """The tour's nodes (location indices, plus a dummy end), a flat distance view and neighbour lists."""

    def __init__(self, problem: Compiled, neighbours: int | None = None):
        spec = problem.spec
        ends = spec.routes.ends(0)
        self.start = problem.index_of[ends.start]
        self.end = problem.index_of[ends.end] if ends.end is not None else None
        n_loc = len(spec.locations)
        stops = [problem.index_of[s] for s in problem.stops]
        matrix = np.ascontiguousarray(problem.matrix, dtype=float)
        self.fixed: tuple[int, int] | None = None
        if self.end == self.start:
            nodes = [self.start, *stops]
            size = n_loc
        else:
            size = n_loc + (1 if self.end is None else 0)
            tail = self.end if self.end is not None else n_loc
            nodes = [self.start, tail, *stops]
            big = -(float(matrix.max(initial=0.0)) * (len(nodes) + 2) + 1.0)
            full = np.zeros((size, size))
            full[:n_loc, :n_loc] = matrix
            full[tail, self.start] = full[self.start, tail] = big
            matrix = full
            self.fixed = (tail, self.start)
        self.size = size
        self.matrix = matrix
        self.flat = matrix.reshape(-1).data
        self.nodes = nodes
        self.neigh = self._neighbours(neighbours if neighbours is not None else NEIGHBOURS)
        self.second = [row[:BREADTH] for row in self.neigh]  # the 3-opt's second join looks at fewer

    def _neighbours(self, k: int) -> list[list[int]]:
        """The k nearest other nodes of each node (the fixed partner first, at -BIG), nearest first; rows are
        taken in chunks so that no n x n index array is ever built."""
        size = self.size
        k = min(k, size - 1)
        out: list[list[int]] = []
        for lo in range(0, size, NEIGHBOUR_CHUNK):
            rows = self.matrix[lo : lo + NEIGHBOUR_CHUNK]
            for r, row in enumerate(smallest_per_row(rows, k + 1).tolist()):
                v = lo + r
                out.append([w for w in row if w != v][:k])
        return out

    def true_bound(self, bound: float | None) -> float | None:
        """A lower bound on this model's cycles as one on the route: a path's cycle includes its fixed edge
        at -BIG, which the route does not."""
        if bound is None:
            return None
        return bound - float(self.matrix[self.fixed]) if self.fixed is not None else bound

    def length(self, tour: Sequence[int]) -> float:
        t = np.asarray(tour)
        return float(self.matrix[t, np.roll(t, -1)].sum())

    def tour_of(self, routes: Sequence[Sequence[str]], index_of: dict[str, int]) -> list[int] | None:
        """A tour for an incumbent answer (one route through every stop), or None when it is not one."""
        if len(routes) != 1 or len(routes[0]) != len(self.nodes) - (1 if self.fixed is None else 2):
            return None
        if any(s not in index_of for s in routes[0]):
            return None
        inner = [index_of[s] for s in routes[0]]
        tail = [self.fixed[0]] if self.fixed is not None else []
        tour = [self.start, *inner, *tail]
        return tour if sorted(tour) == sorted(self.nodes) else None

    def route(self, tour: Sequence[int]) -> list[int]:
        """The stops in visiting order from the start, the fixed edge (if any) walked last."""
        n = len(tour)
        i = list(tour).index(self.start)
        forward = [tour[(i + k) % n] for k in range(n)]
        if self.fixed is not None and forward[1] == self.fixed[0]:
            forward = [forward[0]] + forward[1:][::-1]
        inner = forward[1:-1] if self.fixed is not None else forward[1:]
        return inner


def greedy_tour(model: TourModel) -> list[int]:
    """Greedy edge matching over the neighbour lists, fragments then chained nearest end first."""
    nodes = model.nodes
    parent = {v: v for v in nodes}

    def find(v: int) -> int:
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v

    flat, size = model.flat, model.size
    pairs = {(min(a, b), max(a, b)) for a in nodes for b in model.neigh[a]}
    edges = sorted(pairs, key=lambda e: flat[e[0] * size + e[1]])
    adj: dict[int, list[int]] = {v: [] for v in nodes}
    for a, b in edges:
        if len(adj[a]) < 2 and len(adj[b]) < 2:
            ra, rb = find(a), find(b)
            if ra != rb:
                parent[ra] = rb
                adj[a].append(b)
                adj[b].append(a)
    return _chain(model, adj)


def _chain(model: TourModel, adj: dict[int, list[int]]) -> list[int]:
    """Walk the fragments, joining each path's far end to the nearest free end of another fragment."""
    matrix = model.matrix
    ends = [v for v, nb in adj.items() if len(nb) < 2]
    free = set(ends)
    tour: list[int] = []
    seen: set[int] = set()
    current = ends[0] if ends else model.nodes[0]
    while True:
        prev = -1
        v = current
        while True:  # walk one fragment
            tour.append(v)
            seen.add(v)
            free.discard(v)
            nxt = [w for w in adj[v] if w != prev and w not in seen]
            if not nxt:
                break
            prev, v = v, nxt[0]
        if not free:
            return tour
        pool = np.fromiter(free, dtype=np.int64)
        current = int(pool[np.argmin(matrix[v, pool])])


class TourSearch:
    """2-opt + Or-opt local search with an active-node queue, and local double-bridge kicks."""

    def __init__(self, model: TourModel, tour: list[int], rng: random.Random):
        self.md = model
        self.n = len(tour)
        self.tour = tour
        self.pos = [0] * model.size
        for i, v in enumerate(tour):
            self.pos[v] = i
        self.rng = rng
        self.active = [False] * model.size
        self.queue: deque[int] = deque()
        self.length = model.length(tour)

    # --- tour primitives -----------------------------------------------------------------------------

    def _reverse(self, i: int, j: int) -> None:
        """Reverse tour positions i..j (cyclic), or the complement when that is shorter (same cycle)."""
        n, tour, pos = self.n, self.tour, self.pos
        inner = (j - i) % n + 1
        if 2 * inner > n:
            i, j = (j + 1) % n, (i - 1) % n
            inner = n - inner
        if i <= j:
            seg = tour[i : j + 1]
            seg.reverse()
            tour[i : j + 1] = seg
            for k, v in enumerate(seg, i):
                pos[v] = k
            return
        for _ in range(inner // 2):
            a, b = tour[i], tour[j]
            tour[i] = b
            pos[b] = i
            tour[j] = a
            pos[a] = j
            i = i + 1 if i + 1 < n else 0
            j = j - 1 if j > 0 else n - 1

    def _two_opt(self, x1: int, x2: int, y1: int, y2: int) -> None:
        """Replace edges {x1,x2}, {y1,y2} (x1->x2 and y1->y2 the same way round) by {x1,y1}, {x2,y2}."""
        pos, tour = self.pos, self.tour
        if tour[(pos[x1] + 1) % self.n] == x2:
            self._reverse(pos[x2], pos[y1])
        else:
            self._reverse(pos[x1], pos[y2])

    def _push(self, *nodes: int) -> None:
        active, queue = self.active, self.queue
        for v in nodes:
            if not active[v]:
                active[v] = True
                queue.append(v)

    # --- local search --------------------------------------------------------------------------------

    def descend(self) -> None:
        """Improve until no active node has an improving 2-opt or Or-opt move."""
        queue, active = self.queue, self.active
        while queue:
            a = queue.popleft()
            active[a] = False
            if self._improve_3opt(a) or self._improve_oropt(a):
                self._push(a)

    def _improve_3opt(self, t1: int) -> bool:
        """The best 2-opt or sequential 3-opt move (two flips) that breaks an edge at t1, in LK's terms:
        break (t1,t2), join (t2,t3), break (t3,t4), then close (t4,t1) or join (t4,t5), break (t5,t6),
        close (t6,t1). Each join must be shorter than what is broken so far (the gain criterion)."""
        n, tour, pos, flat, size, neigh = self.n, self.tour, self.pos, self.md.flat, self.md.size, self.md.neigh
        second = self.md.second
        p1 = pos[t1]
        best, move = -EPS, None
        for step in (1, -1):
            t2 = tour[(p1 + step) % n]
            p2 = pos[t2]
            g0 = flat[t1 * size + t2]
            for t3 in neigh[t2]:
                g1 = g0 - flat[t2 * size + t3]
                if g1 <= EPS:
                    break
                if t3 == t1:
                    continue
                p3 = pos[t3]
                t4 = tour[(p3 - step) % n]  # t4 -> t3 along `step`: the partner that closes a tour
                if t4 == t2:
                    continue
                d34 = flat[t3 * size + t4]
                delta = flat[t4 * size + t1] - g1 - d34
                if delta < best:
                    best, move = delta, (t1, t2, t3, t4, -1, -1)
                g2 = g1 + d34
                span = ((pos[t4] - p2) * step) % n  # t2 .. t4 along `step`
                row4 = t4 * size
                for t5 in second[t4]:
                    g2b = g2 - flat[row4 + t5]
                    if g2b <= EPS:
                        break
                    if t5 == t1 or t5 == t3:
                        continue
                    p5 = pos[t5]
                    if ((p5 - p2) * step) % n <= span:  # t5 on the flipped part: its successor follows it
                        t6 = tour[(p5 + step) % n]
                        if t6 == t4:
                            continue
                    else:
                        t6 = tour[(p5 - step) % n]
                    delta = flat[t6 * size + t1] - g2b - flat[t5 * size + t6]
                    if delta < best:
                        best, move = delta, (t1, t2, t3, t4, t5, t6)
        if move is None:
            return False
        t1, t2, t3, t4, t5, t6 = move
        self._two_opt(t1, t2, t4, t3)
        if t5 >= 0:
            self._two_opt(t1, t4, t6, t5)
            self._push(t5, t6)
        self.length += best
        self._push(t1, t2, t3, t4)
        return True

    def _improve_oropt(self, a: int) -> bool:
        """Move a segment of 1-3 stops that ends at `a` next to a neighbour of one of its ends."""
        n, tour, pos, flat, size, neigh = self.n, self.tour, self.pos, self.md.flat, self.md.size, self.md.neigh
        pa = pos[a]
        best, move = -EPS, None
        for lo, hi in SEGMENTS:
            length = hi - lo + 1
            i, j = (pa + lo) % n, (pa + hi) % n
            s1, s2 = tour[i], tour[j]
            p, nx = tour[i - 1], tour[j + 1 if j + 1 < n else 0]
            gain = flat[p * size + s1] + flat[s2 * size + nx] - flat[p * size + nx]
            if gain <= EPS:
                continue
            for x, other in ((s1, s2), (s2, s1)) if length > 1 else ((s1, s1),):
                row = x * size
                for c in neigh[x]:
                    d_xc = flat[row + c]
                    if d_xc >= gain:
                        break
                    pc = pos[c]
                    if (pc - i) % n < length:
                        continue
                    c_succ = tour[pc + 1 if pc + 1 < n else 0]
                    if c != p and c != nx and c_succ != p:  # c -> x ... other -> c_succ
                        delta = d_xc + flat[other * size + c_succ] - flat[c * size + c_succ] - gain
                        if delta < best:
                            best, move = delta, (s1, s2, p, nx, c, c_succ, x)
                    c_pred = tour[pc - 1]
                    if c != nx and c != p and c_pred != nx:  # c_pred -> other ... x -> c
                        delta = d_xc + flat[other * size + c_pred] - flat[c_pred * size + c] - gain
                        if delta < best:
                            best, move = delta, (s1, s2, p, nx, c_pred, c, other)
        if move is None:
            return False
        s1, s2, p, nx, c, d, first = move
        # c -> d becomes c -> (s2..s1) -> d by two 2-opt moves, then the segment is turned if s1 must lead
        self._two_opt(p, s1, c, d)
        self._two_opt(p, c, nx, s2)
        if first == s1 and s1 != s2:
            self._two_opt(c, s2, s1, d)
        self.length += best
        self._push(s1, s2, p, nx, c, d)
        return True

    # --- iterated local search -----------------------------------------------------------------------

    def kick(self) -> bool:
        """A double bridge: swap two adjacent tour segments; False when a cut would hit the fixed edge."""
        i, j, k = self._segment_cuts()
        n, tour, pos, flat, size = self.n, self.tour, self.pos, self.md.flat, self.md.size
        after = tour[k + 1] if k + 1 < n else tour[0]
        a, b0, b1, c0, c1 = tour[i], tour[i + 1], tour[j], tour[j + 1], tour[k]
        removed = flat[a * size + b0] + flat[b1 * size + c0] + flat[c1 * size + after]
        if removed < 0:
            return False
        moved = tour[j + 1 : k + 1] + tour[i + 1 : j + 1]
        tour[i + 1 : k + 1] = moved
        for q, v in enumerate(moved, i + 1):
            pos[v] = q
        self.length += flat[a * size + c0] + flat[c1 * size + b0] + flat[b1 * size + after] - removed
        self._push(a, b0, b1, c0, c1, after)
        return True

    def _segment_cuts(self) -> tuple[int, int, int]:
        """Cut points at random, segments of up to KICK_SEGMENT stops (long ones diversify best: measured
        on pr1002, 300 beat 50-150)."""
        n, rng = self.n, self.rng
        top = max(1, min(KICK_SEGMENT, (n - 2) // 3))
        l1, l2 = rng.randint(1, top), rng.randint(1, top)
        i = rng.randrange(0, n - l1 - l2)
        return i, i + l1, i + l1 + l2

    def snapshot(self) -> tuple[list[int], list[int], float]:
        return self.tour[:], self.pos[:], self.length

    def restore(self, saved: tuple[list[int], list[int], float]) -> None:
        self.tour, self.pos, self.length = saved
        self.queue.clear()
        self.active = [False] * self.md.size


def search(
    problem: Compiled, budget: Budget, seed: int, incumbents: Sequence[Candidate] = ()
) -> Iterator[tuple[int, list[int], float | None]]:
    """Yield (kicks, stop order, lower bound or None) for the first local optimum and every better tour until
    the budget ends (the C loop's Held-Karp bound once its penalties are found); the search starts from the
    best feasible incumbent when it is shorter than the greedy tour."""
    model = TourModel(problem)
    tour = greedy_tour(model)
    good = [c for c in incumbents if c.verdict.feasible]
    if good:
        start = model.tour_of(min(good, key=lambda c: c.verdict.cost).routes, problem.index_of)
        if start is not None and model.length(start) < model.length(tour):
            tour = start
    if tour_native.available() is not None:
        for kicks, order, _, bound in tour_native.search(model.matrix, tour, model.neigh, budget, seed):
            yield kicks, model.route(order), model.true_bound(bound)
        return
    ts = TourSearch(model, tour, random.Random(seed))
    ts._push(*ts.tour)
    ts.descend()
    best = ts.length
    yield 0, model.route(ts.tour), None
    kicks = 0
    current = ts.snapshot()
    while not budget.expired():
        for _ in range(KICKS_PER_CHECK):
            kicks += 1
            if not ts.kick():
                continue
            ts.descend()
            if ts.length <= current[2] + EPS:  # better or equal: keep (sideways steps spread the search;
                current = ts.snapshot()  # accepting slightly worse ones measured no better on pr1002)
            else:
                ts.restore((current[0][:], current[1][:], current[2]))
        if current[2] < best - EPS:
            best = current[2]
            yield kicks, model.route(current[0]), None


# Measured (docs/benchmarks.md): the TSP engine beats our local search by far on what it takes, so it keeps
# most of the time, and the local search after it has nothing to add (its moves are a subset). Before a
# proof (the MILP) it finds the optimum fast and leaves the MILP the rest: the C loop reaches the optimum of
# 200 stops in well under 0.5 s, so the proof comes sooner (eil51 proven in 1.5 s at a 5 s limit when the
# TSP engine kept its whole share).
TRAITS = Traits(share=0.9, share_before_proof=(0.3, 0.5), brings_bound=True, twin=True, last_improves=False)


class TSPGenerator:
    """Our own tour improver for one plain route (no side rules), closed or a path."""

    name = "tsp"

    @property
    def traits(self) -> Traits:
        """Its C loop bounds every plain tour by the Held-Karp penalties it picks candidates by: a bound of its
        own only when that loop is built."""
        return TRAITS if tour_native.available() is not None else replace(TRAITS, brings_bound=False)

    def __init__(self, seed: int = 0):
        self.seed = seed

    def supports(self, problem: Compiled) -> bool:
        return why_not(problem) is None

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        labels = [loc.label for loc in problem.spec.locations]
        found = search(problem, budget, self.seed, incumbents)
        yield from spaced(
            Proposal(routes=[[labels[v] for v in order]], generator=self.name, iteration=n, lower_bound=bound)
            for n, order, bound in found
        )
