"""Local search moves over neighbour lists: relocate, or-opt, swap, 2-opt, 2-opt*, and for optional stops
insert, remove and replace. First improvement, driven by a queue of nodes whose surroundings changed.

Every move is described as pieces of the current routes and priced by `Solution.delta`, so one set of
moves serves every constraint kind; a cheap length-only test skips moves that cannot help when the
routes involved break no rule.
"""

from __future__ import annotations

import random
from collections import deque
from collections.abc import Callable

from app.solve.local_search.insertion import best_insertion
from app.solve.local_search.state import Change, Piece, Solution

EPS = 1e-9


class Descent:
    """Improve a solution until no move in the neighbourhood of any queued node helps."""

    def __init__(self, sol: Solution, rng: random.Random, expired: Callable[[], bool]):
        self.sol = sol
        self.rng = rng
        self.expired = expired
        self.moves = 0
        md = sol.md
        self.summed = md.objective == 0
        self.free = self.summed and not (
            md.tw or md.orders or md.capacity is not None or md.max_length is not None or md.max_stops is not None
        )

    # --- driver --------------------------------------------------------------------------------------

    def run(self, nodes: list[int] | None = None) -> None:
        sol = self.sol
        m = sol.md.m
        order = list(range(m)) if nodes is None else [x for x in dict.fromkeys(nodes) if 0 <= x < m]
        if nodes is None:
            self.rng.shuffle(order)
        queue = deque(order)
        queued = [False] * m
        for x in order:
            queued[x] = True
        steps = 0
        while queue:
            while queue:
                steps += 1
                if steps % 64 == 0 and self.expired():
                    return
                u = queue.popleft()
                queued[u] = False
                touched = self.improve(u)
                if touched:
                    self.moves += 1
                    self.ensure_spare()
                    for x in touched:
                        if 0 <= x < m and not queued[x]:
                            queued[x] = True
                            queue.append(x)
            for x in self._exchange_routes():
                if not queued[x]:
                    queued[x] = True
                    queue.append(x)

    def ensure_spare(self) -> None:
        """Free route counts keep one empty route to open a new route into."""
        sol = self.sol
        fleet = sol.md.fleet
        if fleet.fixed:
            return
        if fleet.hi is not None and len(sol.routes) >= fleet.hi:
            return
        if any(n == 0 for n in sol.nst):
            return
        sol.add_route()

    def improve(self, u: int) -> list[int] | None:
        """Apply the first improving move around u; return the nodes to look at again."""
        sol = self.sol
        if sol.route_of[u] < 0:
            return self._improve_unrouted(u)
        return self._improve_routed(u)

    # --- helpers -------------------------------------------------------------------------------------

    def _gate(self, dd: float, *routes: int) -> int:
        """Given a move's change in length: 0 it cannot help, 1 it helps by exactly that, 2 price it.

        With total distance as objective a move's penalised change is at least its change in length
        less the penalties it could remove (those of its routes, and any broken order rule)."""
        sol = self.sol
        if self.free:
            return 1 if dd < -EPS else 0
        if self.summed:
            slack = sol.w.order * sol.order_bad
            for r in routes:
                slack += sol.pen[r]
            if dd - slack >= -EPS:
                return 0
        return 2

    def _commit(
        self, gate: int, changes: list[Change], inserted: tuple[int, ...] = (), removed: tuple[int, ...] = ()
    ) -> bool:
        """Apply the move if it improves (priced fully unless the gate already knows)."""
        sol = self.sol
        if gate == 1 and not self._emptiness_changes(changes):
            pass  # the length change is the whole change
        else:
            d = sol.delta(changes, inserted, removed)
            if d is None or d >= -EPS * max(1.0, abs(sol.length[changes[0][0]])):
                return False
        sol.apply(changes, inserted, removed)
        return True

    def _emptiness_changes(self, changes: list[Change]) -> bool:
        """Whether the move empties a route or fills an empty one (priced fully: structure may forbid it,
        and an empty route's length is the verifier's, not its legs)."""
        nst = self.sol.nst
        for r, pieces in changes:
            count = sum((abs(j - i) + 1) if pr >= 0 else 1 for pr, i, j in pieces) - 2
            if (count == 0) != (nst[r] == 0):
                return True
        return False

    def _try(self, changes: list[Change], inserted: tuple[int, ...] = (), removed: tuple[int, ...] = ()) -> bool:
        """Price a move fully (no length shortcut) and apply it if it improves."""
        return self._commit(2, changes, inserted, removed)

    def _rev(self, r: int, i: int, j: int) -> float:
        """Extra length of running positions i..j of route r backwards (0 on symmetric matrices)."""
        sol = self.sol
        if sol.md.symmetric:
            return 0.0
        return (sol.rcum[r][j] - sol.rcum[r][i]) - (sol.cum[r][j] - sol.cum[r][i])

    def _length(self, pieces: list[Piece]) -> float:
        sol = self.sol
        D = sol.md.D
        routes = sol.routes
        dist = 0.0
        prev = -1
        for r, i, j in pieces:
            if r < 0:
                first = last = i
            else:
                nodes = routes[r]
                first, last = nodes[i], nodes[j]
                if i <= j:
                    c = sol.cum[r]
                    dist += c[j] - c[i]
                elif sol.md.symmetric:
                    c = sol.cum[r]
                    dist += c[i] - c[j]
                else:
                    c = sol.rcum[r]
                    dist += c[i] - c[j]
            if prev >= 0:
                dist += D[prev][first]
            prev = last
        return dist

    def _around(self, *nodes: int) -> list[int]:
        """Nodes whose neighbourhood changed: the given ones and their route neighbours now."""
        sol = self.sol
        out = []
        for x in nodes:
            out.append(x)
            r = sol.route_of[x]
            if r >= 0:
                route = sol.routes[r]
                p = sol.pos_of[x]
                out.append(route[p - 1])
                out.append(route[p + 1])
        return out

    def _route_nodes(self, *routes: int) -> list[int]:
        """With time windows a change ripples along the route: look at all of its (short) route again."""
        if not self.sol.md.tw:
            return []
        out = []
        for r in set(routes):
            nodes = self.sol.routes[r]
            if len(nodes) <= 32:
                out.extend(nodes[1:-1])
        return out

    def _pinned_ok(self, r_from: int, i: int, j: int, r_to: int) -> bool:
        """Whether stops at positions i..j of route r_from may all move to route r_to."""
        sol = self.sol
        if not sol.npin[r_from] or i > j:
            return True
        allowed = sol.md.allowed
        nodes = sol.routes[r_from]
        return all(allowed(nodes[t], r_to) for t in range(i, j + 1))

    # --- routed node ---------------------------------------------------------------------------------

    def _improve_routed(self, u: int) -> list[int] | None:
        sol = self.sol
        md = sol.md
        ru = sol.route_of[u]
        for v in md.neigh[u]:
            rv = sol.route_of[v]
            if rv < 0:
                if md.optional[u] and md.optional[v] and md.allowed(v, ru):
                    touched = self._replace(u, v)
                    if touched:
                        return touched
                continue
            touched = (
                self._relocate(u, v, ru, rv)
                or self._swap(u, v, ru, rv)
                or (self._two_opt(u, v, ru) if ru == rv else self._two_opt_star(u, v, ru, rv))
                or self._or_opt(u, v, ru, rv)
            )
            if touched:
                return touched
        for re, n in enumerate(sol.nst):
            if n == 0 and re != ru and md.allowed(u, re):
                touched = self._relocate_to_empty(u, ru, re) or self._tail_to_empty(u, ru, re)
                if touched:
                    return touched
        if md.optional[u]:
            return self._remove(u)
        return None

    def _relocate(self, u: int, v: int, ru: int, rv: int) -> list[int] | None:
        sol = self.sol
        if not sol.md.allowed(u, rv):
            return None
        D = sol.md.D
        pu, pv = sol.pos_of[u], sol.pos_of[v]
        Nu, Nv = sol.routes[ru], sol.routes[rv]
        Lu, Lv = len(Nu), len(Nv)
        p, n = Nu[pu - 1], Nu[pu + 1]
        out = D[p][n] - D[p][u] - D[u][n]
        for q in (pv, pv - 1):  # after v, before v
            if ru == rv and (q == pu or q == pu - 1):
                continue
            a, b = Nv[q], Nv[q + 1]
            gate = self._gate(out + D[a][u] + D[u][b] - D[a][b], ru, rv)
            if not gate:
                continue
            if ru == rv:
                if q < pu:
                    pieces: list[Piece] = [(ru, 0, q), (-1, u, u), (ru, q + 1, pu - 1), (ru, pu + 1, Lu - 1)]
                else:
                    pieces = [(ru, 0, pu - 1), (ru, pu + 1, q), (-1, u, u), (ru, q + 1, Lu - 1)]
                changes = [(ru, pieces)]
            else:
                changes = [
                    (ru, [(ru, 0, pu - 1), (ru, pu + 1, Lu - 1)]),
                    (rv, [(rv, 0, q), (-1, u, u), (rv, q + 1, Lv - 1)]),
                ]
            if self._commit(gate, changes):
                return self._around(u, v, p, n) + self._route_nodes(ru, rv)
        return None

    def _relocate_to_empty(self, u: int, ru: int, re: int) -> list[int] | None:
        sol = self.sol
        pu, Lu = sol.pos_of[u], len(sol.routes[ru])
        Nu = sol.routes[ru]
        p, n = Nu[pu - 1], Nu[pu + 1]
        changes = [(ru, [(ru, 0, pu - 1), (ru, pu + 1, Lu - 1)]), (re, [(re, 0, 0), (-1, u, u), (re, 1, 1)])]
        if self._try(changes):
            return self._around(u, p, n) + self._route_nodes(ru)
        return None

    def _tail_to_empty(self, u: int, ru: int, re: int) -> list[int] | None:
        """Hand the stops from u (or after u) on to an empty route: 2-opt* with an empty route."""
        sol = self.sol
        pu = sol.pos_of[u]
        Lu = len(sol.routes[ru])
        for a in (pu - 1, pu):
            if a + 1 > Lu - 2 or not self._pinned_ok(ru, a + 1, Lu - 2, re):
                continue
            changes = [(ru, self._tail(ru, a, re, 0)), (re, self._tail(re, 0, ru, a))]
            if self._try(changes):
                return sol.routes[re][1:-1] + sol.routes[ru][1:-1]
        return None

    def _exchange_routes(self) -> list[int]:
        """Where routes differ in their ends, try giving two routes each other's stops (either way round)."""
        sol = self.sol
        md = sol.md
        if md.fleet.shared_ends or self.expired():
            return []
        touched: list[int] = []
        R = len(sol.routes)
        for r1 in range(R):
            for r2 in range(r1 + 1, R):
                if not (sol.nst[r1] or sol.nst[r2]):
                    continue
                if not (
                    self._pinned_ok(r1, 1, len(sol.routes[r1]) - 2, r2)
                    and self._pinned_ok(r2, 1, len(sol.routes[r2]) - 2, r1)
                ):
                    continue
                for flip1, flip2 in ((False, False), (True, False), (False, True), (True, True)):
                    changes = [(r1, self._whole(r1, r2, flip2)), (r2, self._whole(r2, r1, flip1))]
                    if self._try(changes):
                        touched += sol.routes[r1][1:-1] + sol.routes[r2][1:-1]
                        break
        return touched

    def _whole(self, r: int, other: int, flip: bool) -> list[Piece]:
        """Route r's ends around all stops of route `other` (reversed if `flip`)."""
        sol = self.sol
        start, end = sol.routes[r][0], sol.routes[r][-1]
        L = len(sol.routes[other])
        pieces: list[Piece] = [(-1, start, start)]
        if L > 2:
            pieces.append((other, L - 2, 1) if flip else (other, 1, L - 2))
        pieces.append((-1, end, end))
        return pieces

    def _swap(self, u: int, v: int, ru: int, rv: int) -> list[int] | None:
        sol = self.sol
        md = sol.md
        if not (md.allowed(u, rv) and md.allowed(v, ru)):
            return None
        D = md.D
        pu, pv = sol.pos_of[u], sol.pos_of[v]
        Nu, Nv = sol.routes[ru], sol.routes[rv]
        Lu, Lv = len(Nu), len(Nv)
        if ru != rv or abs(pu - pv) > 1:
            a, b, c, d = Nu[pu - 1], Nu[pu + 1], Nv[pv - 1], Nv[pv + 1]
            dd = D[a][v] + D[v][b] - D[a][u] - D[u][b] + D[c][u] + D[u][d] - D[c][v] - D[v][d]
        else:
            i = min(pu, pv)
            x, y = Nu[i], Nu[i + 1]
            a, b = Nu[i - 1], Nu[i + 2]
            dd = D[a][y] + D[y][x] + D[x][b] - D[a][x] - D[x][y] - D[y][b]
        gate = self._gate(dd, ru, rv)
        if not gate:
            return None
        if ru != rv:
            changes = [
                (ru, [(ru, 0, pu - 1), (-1, v, v), (ru, pu + 1, Lu - 1)]),
                (rv, [(rv, 0, pv - 1), (-1, u, u), (rv, pv + 1, Lv - 1)]),
            ]
        else:
            i, j = (pu, pv) if pu < pv else (pv, pu)
            x, y = Nu[i], Nu[j]
            if j == i + 1:
                pieces: list[Piece] = [(ru, 0, i - 1), (-1, y, y), (-1, x, x), (ru, j + 1, Lu - 1)]
            else:
                pieces = [(ru, 0, i - 1), (-1, y, y), (ru, i + 1, j - 1), (-1, x, x), (ru, j + 1, Lu - 1)]
            changes = [(ru, pieces)]
        if self._commit(gate, changes):
            return self._around(u, v) + [a, b, c if ru != rv else a, d if ru != rv else b] + self._route_nodes(ru, rv)
        return None

    def _two_opt(self, u: int, v: int, r: int) -> list[int] | None:
        sol = self.sol
        D = sol.md.D
        pu, pv = sol.pos_of[u], sol.pos_of[v]
        i, j = (pu, pv) if pu < pv else (pv, pu)
        N = sol.routes[r]
        L = len(N)
        if j >= i + 2:  # new edges (i, j), (i+1, j+1): reverse i+1..j
            a, b, c, d = N[i], N[i + 1], N[j], N[j + 1]
            gate = self._gate(D[a][c] + D[b][d] - D[a][b] - D[c][d] + self._rev(r, i + 1, j), r)
            if gate and self._commit(gate, [(r, [(r, 0, i), (r, j, i + 1), (r, j + 1, L - 1)])]):
                return [a, b, c, d] + self._route_nodes(r)
        if j - 1 >= i + 1:  # new edges (i-1, j-1), (i, j): reverse i..j-1
            a, b, c, d = N[i - 1], N[i], N[j - 1], N[j]
            gate = self._gate(D[a][c] + D[b][d] - D[a][b] - D[c][d] + self._rev(r, i, j - 1), r)
            if gate and self._commit(gate, [(r, [(r, 0, i - 1), (r, j - 1, i), (r, j, L - 1)])]):
                return [a, b, c, d] + self._route_nodes(r)
        return None

    def _two_opt_star(self, u: int, v: int, ru: int, rv: int) -> list[int] | None:
        sol = self.sol
        D = sol.md.D
        pu, pv = sol.pos_of[u], sol.pos_of[v]
        Nu, Nv = sol.routes[ru], sol.routes[rv]
        same_end = Nu[-1] == Nv[-1]
        for a, b in ((pu, pv - 1), (pu - 1, pv)):  # new edge u -> v, or v -> u
            if not (self._pinned_ok(ru, a + 1, len(Nu) - 2, rv) and self._pinned_ok(rv, b + 1, len(Nv) - 2, ru)):
                continue
            x1, y1, x2, y2 = Nu[a], Nu[a + 1], Nv[b], Nv[b + 1]
            if same_end:
                dd = D[x1][y2] + D[x2][y1] - D[x1][y1] - D[x2][y2]
                changes = [(ru, [(ru, 0, a), (rv, b + 1, len(Nv) - 1)]), (rv, [(rv, 0, b), (ru, a + 1, len(Nu) - 1)])]
            else:
                changes = [(ru, self._tail(ru, a, rv, b)), (rv, self._tail(rv, b, ru, a))]
                dd = self._length(changes[0][1]) + self._length(changes[1][1]) - sol.length[ru] - sol.length[rv]
            gate = self._gate(dd, ru, rv)
            if gate and self._commit(gate, changes):
                return [x1, y1, x2, y2] + self._route_nodes(ru, rv)
        return None

    def _tail(self, r: int, a: int, other: int, b: int) -> list[Piece]:
        """Route r up to position a, then the stops of `other` after position b, then r's own end."""
        sol = self.sol
        Lo = len(sol.routes[other])
        end_r = sol.routes[r][-1]
        pieces: list[Piece] = [(r, 0, a)]
        if b + 1 <= Lo - 2:
            pieces.append((other, b + 1, Lo - 2))
        pieces.append((-1, end_r, end_r))
        return pieces

    def _or_opt(self, u: int, v: int, ru: int, rv: int) -> list[int] | None:
        sol = self.sol
        D = sol.md.D
        pu, pv = sol.pos_of[u], sol.pos_of[v]
        Nu, Nv = sol.routes[ru], sol.routes[rv]
        Lu, Lv = len(Nu), len(Nv)
        p = Nu[pu - 1]
        for k in (2, 3):
            last = pu + k - 1
            if last > Lu - 2:
                break
            if not self._pinned_ok(ru, pu, last, rv):
                continue
            f, lst, n = u, Nu[last], Nu[last + 1]
            out = D[p][n] - D[p][f] - D[lst][n]
            rev = self._rev(ru, pu, last)
            for q in (pv,):  # after v only: half the work, and little lost
                if ru == rv and pu - 1 <= q <= last:
                    continue
                a, b = Nv[q], Nv[q + 1]
                for seg, dd in (
                    ((ru, pu, last), out + D[a][f] + D[lst][b] - D[a][b]),
                    ((ru, last, pu), out + D[a][lst] + D[f][b] - D[a][b] + rev),
                ):
                    gate = self._gate(dd, ru, rv)
                    if not gate:
                        continue
                    if ru == rv:
                        if q < pu:
                            pieces: list[Piece] = [(ru, 0, q), seg, (ru, q + 1, pu - 1), (ru, last + 1, Lu - 1)]
                        else:
                            pieces = [(ru, 0, pu - 1), (ru, last + 1, q), seg, (ru, q + 1, Lu - 1)]
                        changes = [(ru, pieces)]
                    else:
                        changes = [
                            (ru, [(ru, 0, pu - 1), (ru, last + 1, Lu - 1)]),
                            (rv, [(rv, 0, q), seg, (rv, q + 1, Lv - 1)]),
                        ]
                    if self._commit(gate, changes):
                        return [f, lst, p, n, a, b] + self._route_nodes(ru, rv)
        return None

    # --- optional stops ------------------------------------------------------------------------------

    def _remove(self, u: int) -> list[int] | None:
        sol = self.sol
        ru, pu = sol.route_of[u], sol.pos_of[u]
        route = sol.routes[ru]
        around = [route[pu - 1], route[pu + 1]]
        changes = [(ru, [(ru, 0, pu - 1), (ru, pu + 1, len(route) - 1)])]
        if self._try(changes, removed=(u,)):
            return [u, *around] + self._route_nodes(ru)
        return None

    def _replace(self, u: int, w: int) -> list[int] | None:
        """Visit w where u is now, and leave u out."""
        sol = self.sol
        ru, pu = sol.route_of[u], sol.pos_of[u]
        L = len(sol.routes[ru])
        changes = [(ru, [(ru, 0, pu - 1), (-1, w, w), (ru, pu + 1, L - 1)])]
        if self._try(changes, inserted=(w,), removed=(u,)):
            return self._around(w) + [u] + self._route_nodes(ru)
        return None

    def _improve_unrouted(self, w: int) -> list[int] | None:
        sol = self.sol
        md = sol.md
        best = best_insertion(sol, w)
        if best is not None and (best[0] < -EPS or not md.optional[w]):  # a required stop goes in anyway
            sol.apply(best[1], inserted=(w,))
            return self._around(w)
        if md.optional[w]:
            for v in md.neigh[w]:
                if sol.route_of[v] >= 0 and md.optional[v] and md.allowed(w, sol.route_of[v]):
                    touched = self._replace(v, w)
                    if touched:
                        return touched
        return None
