"""A solution under search: routes with cached prefix data so any move is priced in O(1) pieces.

A move describes each changed route as a list of pieces of the current routes: `(r, i, j)` is positions
i..j of route r (reversed when i > j), `(-1, x, x)` is the single node x. Pricing folds the pieces'
cached sums (length, load, time-window segments after Vidal et al. 2013, longest legs) and adds the
connecting legs, so a move costs the same on a 5-stop route as on a 1,000-stop one. The price is the
penalised objective: violations are weighted (`Weights`), and only the verifier decides feasibility.
"""

from __future__ import annotations

from itertools import accumulate, pairwise

import numpy as np

from app.solve.local_search.model import SECONDARY, SearchModel, Weights

Piece = tuple[int, int, int]
Change = tuple[int, list[Piece]]
Seg = tuple[float, float, float, float]  # duration, time warp, earliest start, latest start
TOL = 1e-7


def concat(a: Seg, b: Seg, travel: float) -> Seg:
    """Time-window data of segment a followed by segment b (Vidal et al. 2013)."""
    d1, w1, e1, l1 = a
    d2, w2, e2, l2 = b
    delta = d1 - w1 + travel
    wait = e2 - delta - l1
    if wait < 0.0:
        wait = 0.0
    warp = e1 + delta - l2
    if warp < 0.0:
        warp = 0.0
    e = e2 - delta
    if e1 > e:
        e = e1
    late = l2 - delta
    if l1 < late:
        late = l1
    return (d1 + d2 + travel + wait, w1 + w2 + warp, e - wait, late + warp)


class Solution:
    """Routes (start, stops..., end as node ids) with per-route caches and the penalised cost."""

    def __init__(self, model: SearchModel, weights: Weights):
        self.md = model
        self.w = weights
        self.routes: list[list[int]] = []
        self.cum: list[list[float]] = []
        self.rcum: list[list[float]] = []
        self.lcum: list[list[float]] = []
        self.fwd: list[list[Seg]] = []
        self.bwd: list[list[Seg]] = []
        self.pmax: list[list[float]] = []
        self.smax: list[list[float]] = []
        self.length: list[float] = []
        self.load: list[float] = []
        self.warp: list[float] = []
        self.nst: list[int] = []
        self.mleg: list[float] = []
        self.pen: list[float] = []
        self.nprec: list[int] = []  # stops with an order rule on each route
        self.npin: list[int] = []  # assigned stops on each route
        size = model.size
        self.route_of = [-1] * size
        self.pos_of = [0] * size
        self.visited = 0
        self.hits = [0] * len(model.groups)
        self.prize_out = sum(model.prize)
        self.order_bad = 0
        self.nonempty = 0

    # --- building and copying ------------------------------------------------------------------------

    def add_route(self) -> int:
        r = len(self.routes)
        md = self.md
        self.routes.append([md.start_of(r), md.end_of(r)])
        for cache in (self.cum, self.rcum, self.lcum, self.fwd, self.bwd, self.pmax, self.smax):
            cache.append([])
        for stat in (self.length, self.load, self.warp, self.mleg, self.pen):
            stat.append(0.0)
        self.nst.append(0)
        self.nprec.append(0)
        self.npin.append(0)
        self._refresh(r)
        return r

    def load_routes(self, routes: list[list[int]]) -> None:
        """Replace all routes by these stop lists (node ids, depots left out)."""
        md = self.md
        for x in range(md.m):
            self.route_of[x] = -1
        while len(self.routes) < len(routes):
            self.add_route()
        del self.routes[len(routes) :]
        for cache in (self.cum, self.rcum, self.lcum, self.fwd, self.bwd, self.pmax, self.smax):
            del cache[len(routes) :]
        for stat in (self.length, self.load, self.warp, self.mleg, self.pen, self.nst, self.nprec, self.npin):
            del stat[len(routes) :]
        for r, stops in enumerate(routes):
            self.routes[r] = [md.start_of(r), *stops, md.end_of(r)]
            self._refresh(r)
        self._recount()

    def copy_routes(self) -> list[list[int]]:
        return [route[1:-1] for route in self.routes]

    def _recount(self) -> None:
        md = self.md
        routed = [x for x in range(md.m) if self.route_of[x] >= 0]
        self.visited = len(routed)
        self.hits = [sum(1 for x in g if self.route_of[x] >= 0) for g in md.groups]
        self.prize_out = sum(md.prize[x] for x in range(md.m) if self.route_of[x] < 0)
        self.order_bad = self._order_count(None)
        self.nonempty = sum(1 for n in self.nst if n > 0)

    def _refresh(self, r: int, lo: int = 0) -> None:
        """Recompute route r's caches after its node list changed; positions up to `lo` are known to be
        unchanged, so prefix sums are kept that far (a long route's 2-opt touches only its tail)."""
        md = self.md
        nodes = self.routes[r]
        L = len(nodes)
        D = md.D
        old = self.cum[r]
        if lo <= 0 or lo >= L - 1 or len(old) <= lo:
            lo = 0
        base = old[lo] if lo else 0.0
        cum = old[:lo]
        if L - lo > 300:  # long tails: numpy's cumsum beats a Python loop
            tail = np.array(nodes[lo:])
            cum.append(base)
            cum.extend((np.cumsum(md.dist[tail[:-1], tail[1:]]) + base).tolist())
        else:
            cum.extend(accumulate((D[nodes[t]][nodes[t + 1]] for t in range(lo, L - 1)), initial=base))
        self.cum[r] = cum
        if not md.symmetric:
            self.rcum[r] = [0.0, *accumulate(D[b][a] for a, b in pairwise(nodes))]
        if md.capacity is not None:
            dem = md.demand
            self.lcum[r] = list(accumulate(dem[x] for x in nodes))
            self.load[r] = self.lcum[r][-1]
        else:
            self.lcum[r] = md.zeros
        route_of, pos_of = self.route_of, self.pos_of
        for p in range(max(lo, 1), L - 1):
            x = nodes[p]
            route_of[x] = r
            pos_of[x] = p
        if md.orders:
            order_of = md.order_of
            self.nprec[r] = sum(1 for x in nodes if order_of[x])
        if md.pinned:
            pin = md.pin
            self.npin[r] = sum(1 for x in nodes if pin[x] >= 0)
        if md.tw:
            seg, T = md.node_seg, md.T
            fwd = [seg[nodes[0]]]
            for a, b in pairwise(nodes):
                fwd.append(concat(fwd[-1], seg[b], T[a][b]))
            bwd = [seg[nodes[-1]]]
            for b, a in pairwise(reversed(nodes)):
                bwd.append(concat(seg[a], bwd[-1], T[a][b]))
            bwd.reverse()
            self.fwd[r], self.bwd[r] = fwd, bwd
            self.warp[r] = fwd[-1][1]
        if md.objective == 2:
            legs = [D[a][b] for a, b in pairwise(nodes)]
            self.pmax[r] = [0.0, *accumulate(legs, max)]
            self.smax[r] = [*reversed(list(accumulate(reversed(legs), max))), 0.0]
            self.mleg[r] = self.pmax[r][-1]
        self.length[r] = cum[-1]
        self.nst[r] = L - 2
        if L == 2:  # an empty route: what the verifier says it travels, and no schedule
            self.length[r] = md.empty_length(r)
            self.warp[r] = 0.0
            self.mleg[r] = self.length[r]
        self.pen[r] = self.penalty(self.length[r], self.load[r], self.nst[r], self.warp[r])

    # --- pricing -------------------------------------------------------------------------------------

    def penalty(self, length: float, load: float, nst: int, warp: float) -> float:
        md, w = self.md, self.w
        p = 0.0
        if md.capacity is not None and load > md.capacity:
            p += w.capacity * (load - md.capacity)
        if md.max_length is not None and length > md.max_length:
            p += w.length * (length - md.max_length)
        if md.max_stops is not None and nst > md.max_stops:
            p += w.stops * (nst - md.max_stops)
        if warp > 0.0:
            p += w.time * warp
        return p

    def measure(self, pieces: list[Piece]) -> tuple[float, float, int, float, float]:
        """(length, load, stops, time warp, longest leg) of the route the pieces make."""
        md = self.md
        D = md.D
        tw = md.tw
        bott = md.objective == 2
        routes = self.routes
        dist = load = warp = mleg = 0.0
        count = 0
        prev = -1
        seg: Seg | None = None
        data: Seg | None = None
        for r, i, j in pieces:
            if r < 0:
                first = last = i
                count += 1
                load += md.demand[i]
                if tw:
                    data = md.node_seg[i]
            else:
                nodes = routes[r]
                lc = self.lcum[r]
                first, last = nodes[i], nodes[j]
                if i <= j:
                    c = self.cum[r]
                    dist += c[j] - c[i]
                    load += lc[j] - (lc[i - 1] if i else 0.0)
                    count += j - i + 1
                    if tw:
                        if i == 0:
                            data = self.fwd[r][j]
                        elif j == len(nodes) - 1:
                            data = self.bwd[r][i]
                        else:
                            data = self._fold(nodes, i, j)
                    if bott and j > i:
                        if i == 0:
                            inner = self.pmax[r][j]
                        elif j == len(nodes) - 1:
                            inner = self.smax[r][i]
                        else:
                            inner = max(D[nodes[t]][nodes[t + 1]] for t in range(i, j))
                        if inner > mleg:
                            mleg = inner
                else:
                    if md.symmetric:
                        c = self.cum[r]
                        dist += c[i] - c[j]
                    else:
                        c = self.rcum[r]
                        dist += c[i] - c[j]
                    load += lc[i] - (lc[j - 1] if j else 0.0)
                    count += i - j + 1
                    if tw:
                        data = self._fold(nodes, i, j)
                    if bott:
                        inner = max(D[nodes[t + 1]][nodes[t]] for t in range(j, i))
                        if inner > mleg:
                            mleg = inner
            if prev >= 0:
                leg = D[prev][first]
                dist += leg
                if bott and leg > mleg:
                    mleg = leg
                if tw:
                    seg = concat(seg, data, md.T[prev][first])  # type: ignore[arg-type]
            elif tw:
                seg = data
            prev = last
        if tw:
            warp = seg[1]  # type: ignore[index]
        return dist, load, count - 2, warp, mleg

    def _fold(self, nodes: list[int], i: int, j: int) -> Seg:
        """Time-window data of nodes[i..j] (reversed when i > j), folded node by node."""
        seg, T = self.md.node_seg, self.md.T
        step = 1 if i <= j else -1
        data = seg[nodes[i]]
        prev = nodes[i]
        for t in range(i + step, j + step, step):
            x = nodes[t]
            data = concat(data, seg[x], T[prev][x])
            prev = x
        return data

    def cost(self) -> float:
        """The penalised objective of the whole solution."""
        return (
            self.objective()
            + sum(self.pen)
            + self.global_penalty(self.visited, self.hits, self.order_bad)
            + self.w.routes * self.short(self.nonempty)
        )

    def short(self, nonempty: int) -> int:
        """Routes missing a stop: empty ones that must not be, or too few non-empty routes."""
        fleet = self.md.fleet
        if fleet.fixed:
            return 0 if fleet.empty_allowed else len(self.routes) - nonempty
        return max(0, fleet.lo - nonempty)

    def objective(self) -> float:
        md = self.md
        if md.objective == 0:
            return sum(self.length) - self._trailing(self.nst, self.length) + self.prize_out
        values = self.length if md.objective == 1 else self.mleg
        return self._max_objective(values, self.length, self.nst)

    def _last_used(self, nst: list[int]) -> int:
        """Routes after this index are empty and left out of the answer (when the count allows)."""
        fleet = self.md.fleet
        if fleet.fixed and not fleet.empty_allowed:
            return len(nst) - 1
        last = len(nst) - 1
        while last >= 0 and nst[last] == 0:
            last -= 1
        return last

    def _trailing(self, nst: list[int], lengths: list[float]) -> float:
        """Length of the empty routes at the end, which the answer leaves out."""
        return sum(lengths[self._last_used(nst) + 1 :])

    def _max_objective(self, values: list[float], lengths: list[float], nst: list[int]) -> float:
        used = self._last_used(nst) + 1
        return max(values[:used], default=0.0) + SECONDARY * sum(lengths[:used])

    def global_penalty(self, visited: int, hits: list[int], order_bad: int) -> float:
        md, w = self.md, self.w
        p = w.order * order_bad
        if md.k is not None:
            p += w.count * abs(visited - md.k)
        if hits:
            p += w.group * sum(abs(h - 1) for h in hits)
        return p

    def delta(
        self, changes: list[Change], inserted: tuple[int, ...] = (), removed: tuple[int, ...] = ()
    ) -> float | None:
        """The change in penalised cost if the move were applied; None if it breaks a structural rule."""
        md = self.md
        d = 0.0
        newlen: list[float] = []
        newleg: list[float] = []
        newnst: list[int] = []
        gained = lost = 0
        for r, pieces in changes:
            length, load, nst, warp, mleg = self.measure(pieces)
            if nst == 0:
                length = mleg = md.empty_length(r)
                warp = 0.0
            if nst == 0 and self.nst[r] > 0:
                lost += 1
            elif nst > 0 and self.nst[r] == 0:
                gained += 1
            d += self.penalty(length, load, nst, warp) - self.pen[r]
            newlen.append(length)
            newleg.append(mleg)
            newnst.append(nst)
        if lost and not md.fleet.may_be_empty(self.nonempty - lost + gained):
            return None
        if gained:
            d += self.w.routes * (self.short(self.nonempty + gained - lost) - self.short(self.nonempty))
        if md.objective == 0:
            d += sum(newlen) - sum(self.length[r] for r, _ in changes)
            if lost or gained:
                nsts, lens = list(self.nst), list(self.length)
                for (r, _), n, length in zip(changes, newnst, newlen, strict=True):
                    nsts[r], lens[r] = n, length
                d -= self._trailing(nsts, lens) - self._trailing(self.nst, self.length)
            for x in inserted:
                d -= md.prize[x]
            for x in removed:
                d += md.prize[x]
        else:
            d += self._max_delta(changes, newlen, newleg, newnst)
        if inserted or removed:
            visited = self.visited + len(inserted) - len(removed)
            hits = self.hits
            if md.groups:
                hits = list(hits)
                for x in inserted:
                    for g in md.group_of[x]:
                        hits[g] += 1
                for x in removed:
                    for g in md.group_of[x]:
                        hits[g] -= 1
            d += self.global_penalty(visited, hits, 0) - self.global_penalty(self.visited, self.hits, 0)
        if md.orders and self._orders_touched(changes, inserted, removed):
            d += self.w.order * self._order_delta(changes, removed)
        return d

    def _max_delta(self, changes: list[Change], newlen: list[float], newleg: list[float], newnst: list[int]) -> float:
        md = self.md
        values = self.length if md.objective == 1 else self.mleg
        new = newlen if md.objective == 1 else newleg
        vals, lens, nsts = list(values), list(self.length), list(self.nst)
        for (r, _), v, length, n in zip(changes, new, newlen, newnst, strict=True):
            vals[r], lens[r], nsts[r] = v, length, n
        return self._max_objective(vals, lens, nsts) - self._max_objective(values, self.length, self.nst)

    # --- order rules (precedence) ----------------------------------------------------------------------

    def _orders_touched(self, changes: list[Change], inserted: tuple[int, ...], removed: tuple[int, ...]) -> bool:
        md = self.md
        if any(md.order_of[x] for x in inserted) or any(md.order_of[x] for x in removed):
            return True
        for r, pieces in changes:
            if self.nprec[r]:
                return True
            for pr, i, _ in pieces:
                if pr < 0 and md.order_of[i]:
                    return True
                if pr >= 0 and pr != r and self.nprec[pr]:
                    return True
        return False

    def _order_delta(self, changes: list[Change], removed: tuple[int, ...]) -> int:
        md = self.md
        where: dict[int, tuple[int, int] | None] = {x: None for x in removed}
        touched: set[int] = set()
        for r, pieces in changes:
            for p, x in enumerate(self.build(pieces)):
                if md.order_of[x]:
                    where[x] = (r, p)
                    touched.update(md.order_of[x])
            for x in self.routes[r]:
                if md.order_of[x]:
                    touched.update(md.order_of[x])
                    where.setdefault(x, None)
        for x in removed:
            touched.update(md.order_of[x])
        before = after = 0
        for c in touched:
            b, a, same = md.orders[c]
            before += self._broken(self._at(b), self._at(a), same)
            after += self._broken(
                where[b] if b in where else self._at(b), where[a] if a in where else self._at(a), same
            )
        return after - before

    def _at(self, x: int) -> tuple[int, int] | None:
        r = self.route_of[x]
        return (r, self.pos_of[x]) if r >= 0 else None

    @staticmethod
    def _broken(pb: tuple[int, int] | None, pa: tuple[int, int] | None, same: bool) -> int:
        if pb is None or pa is None:
            return 0
        if same and pb[0] != pa[0]:
            return 1
        return 0 if pb < pa else 1

    def _order_count(self, _: None) -> int:
        return sum(self._broken(self._at(b), self._at(a), same) for b, a, same in self.md.orders)

    # --- applying ------------------------------------------------------------------------------------

    def build(self, pieces: list[Piece]) -> list[int]:
        out: list[int] = []
        routes = self.routes
        for r, i, j in pieces:
            if r < 0:
                out.append(i)
            elif i <= j:
                out.extend(routes[r][i : j + 1])
            else:
                out.extend(routes[r][j : i + 1][::-1])
        return out

    def apply(self, changes: list[Change], inserted: tuple[int, ...] = (), removed: tuple[int, ...] = ()) -> None:
        md = self.md
        built = []
        for r, pieces in changes:
            head = pieces[0]
            kept = head[2] if head[0] == r and head[1] == 0 else 0  # positions 0..kept stay as they are
            built.append((r, kept, self.build(pieces)))
        for x in removed:
            self.route_of[x] = -1
        for r, kept, nodes in built:
            if len(built) > 1:  # stops may leave this route for another (one route alone keeps its stops)
                old = self.routes[r]
                for p in range(kept + 1, len(old) - 1):
                    if self.route_of[old[p]] == r:
                        self.route_of[old[p]] = -1
            self.routes[r] = nodes
        for r, kept, _ in built:
            self._refresh(r, kept)
        if inserted or removed:
            self.visited += len(inserted) - len(removed)
            for x in inserted:
                self.prize_out -= md.prize[x]
                for g in md.group_of[x]:
                    self.hits[g] += 1
            for x in removed:
                self.prize_out += md.prize[x]
                for g in md.group_of[x]:
                    self.hits[g] -= 1
        if md.orders:
            self.order_bad = self._order_count(None)
        self.nonempty = sum(1 for n in self.nst if n > 0)

    def remove_nodes(self, nodes: set[int]) -> None:
        """Take these stops out of their routes at once (the ruin step)."""
        md = self.md
        affected = {self.route_of[x] for x in nodes if self.route_of[x] >= 0}
        for x in nodes:
            if self.route_of[x] >= 0:
                self.route_of[x] = -1
                self.visited -= 1
                self.prize_out += md.prize[x]
                for g in md.group_of[x]:
                    self.hits[g] -= 1
        for r in affected:
            self.routes[r] = [x for x in self.routes[r] if x not in nodes]
            self._refresh(r)
        if md.orders:
            self.order_bad = self._order_count(None)
        self.nonempty = sum(1 for n in self.nst if n > 0)

    def reweigh(self, weights: Weights) -> None:
        self.w = weights
        for r in range(len(self.routes)):
            self.pen[r] = self.penalty(self.length[r], self.load[r], self.nst[r], self.warp[r])

    # --- reading -------------------------------------------------------------------------------------

    def violations(self) -> dict[str, float]:
        """How much of each soft rule is broken now (0 everywhere means feasible to the model)."""
        md = self.md
        out = {
            "capacity": 0.0,
            "length": 0.0,
            "time": 0.0,
            "stops": 0.0,
            "order": float(self.order_bad),
            "count": 0.0,
            "group": 0.0,
            "routes": 0.0,
        }
        for r in range(len(self.routes)):
            if md.capacity is not None and self.load[r] > md.capacity + TOL * max(1.0, md.capacity):
                out["capacity"] += self.load[r] - md.capacity
            if md.max_length is not None and self.length[r] > md.max_length + TOL * max(1.0, md.max_length):
                out["length"] += self.length[r] - md.max_length
            if md.max_stops is not None and self.nst[r] > md.max_stops:
                out["stops"] += self.nst[r] - md.max_stops
            if self.warp[r] > TOL:
                out["time"] += self.warp[r]
        if md.k is not None:
            out["count"] = float(abs(self.visited - md.k))
        out["group"] = float(sum(abs(h - 1) for h in self.hits))
        out["routes"] = float(self.short(self.nonempty))
        return out

    def feasible(self) -> bool:
        if any(v > 0 for v in self.violations().values()):
            return False
        md = self.md
        if any(self.route_of[x] < 0 for x in md.required):
            return False
        fleet = md.fleet
        if fleet.fixed and not fleet.empty_allowed and self.nonempty < len(self.routes):
            return False
        return fleet.fixed or self.nonempty >= fleet.lo

    def true_objective(self) -> float:
        """The objective as the verifier computes it (no secondary term, trailing empty routes left out)."""
        md = self.md
        if md.objective == 0:
            return sum(self.length) - self._trailing(self.nst, self.length) + self.prize_out
        used = self._last_used(self.nst) + 1
        values = self.length if md.objective == 1 else self.mleg
        return max(values[:used], default=0.0)

    def labels(self) -> list[list[str]]:
        """The routes as stop labels, trailing empty routes dropped where the count allows it."""
        md = self.md
        out = [[md.labels[x] for x in route[1:-1]] for route in self.routes]
        fleet = md.fleet
        if not fleet.fixed or fleet.empty_allowed:
            while out and not out[-1]:
                out.pop()
        return out  # type: ignore[return-value]
