"""The first level of the exact DP: the best single route through every subset of stops.

Held-Karp over (subset, last stop), vectorised with numpy one layer of subsets at a time; with time
windows, Pareto labels of (length, service start) per state instead, in plain Python. Order rules
inside a route prune the transitions: a stop may not be added once a stop that must follow it is in.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from app.solve.rules import Rules, exceeds
from app.verify import Compiled

INF = np.inf


def popcounts(size: int) -> np.ndarray:
    masks = np.arange(size, dtype=np.int64)
    counts = np.zeros(size, dtype=np.int64)
    while masks.any():
        counts += masks & 1
        masks >>= 1
    return counts


@dataclass
class RouteTable:
    """Best single route through every subset for one pair of ends: cost per mask, and its order."""

    cost: np.ndarray  # (2^n,) route objective: length, or longest leg for the bottleneck objective
    length: np.ndarray  # (2^n,) route length (equal to cost unless bottleneck)
    order: Callable[[int], list[int]]  # mask -> stop bit indices in visiting order


class Stops:
    """The DP's stops and their numbers, indexed by bit."""

    def __init__(self, problem: Compiled, rules: Rules):
        self.problem = problem
        self.labels = list(problem.stops)
        self.n = len(self.labels)
        self.loc = np.array([problem.index_of[s] for s in self.labels], dtype=np.int64)
        self.bit = {s: b for b, s in enumerate(self.labels)}
        self.size = 1 << self.n
        self.popcount = popcounts(self.size)
        members = (np.arange(self.size)[:, None] >> np.arange(self.n)[None, :]) & 1 if self.n else None
        self.members = members  # (2^n, n) 0/1
        demand = problem.demand[self.loc] if self.n else np.zeros(0)
        self.load = members @ demand if self.n else np.zeros(1)
        # succ[j]: stops that must come after j whenever both share a route
        self.succ = np.zeros(max(self.n, 1), dtype=np.int64)
        for p in rules.precedences:
            if p.before in self.bit and p.after in self.bit and p.before != p.after:
                self.succ[self.bit[p.before]] |= 1 << self.bit[p.after]
        self.layers = [np.flatnonzero(self.popcount == k) for k in range(self.n + 1)]

    def mask_of(self, labels: Sequence[str]) -> int:
        out = 0
        for s in labels:
            if s in self.bit:
                out |= 1 << self.bit[s]
        return out


def held_karp(st: Stops, start: int, bottleneck: bool) -> np.ndarray:
    """dp[mask, j]: the best path from `start` through exactly the stops of `mask`, ending at stop j."""
    m = st.problem.matrix
    n = st.n
    dp = np.full((st.size, n), INF)
    dstops = m[np.ix_(st.loc, st.loc)]
    first = m[start, st.loc]
    for j in range(n):
        dp[1 << j, j] = first[j]
    for k in range(2, n + 1):
        layer = st.layers[k]
        for j in range(n):
            sel = layer[(layer >> j) & 1 == 1]
            prev = sel ^ (1 << j)
            if st.succ[j]:
                ok = (prev & st.succ[j]) == 0
                sel, prev = sel[ok], prev[ok]
            if not len(sel):
                continue
            if bottleneck:
                dp[sel, j] = np.maximum(dp[prev], dstops[:, j][None, :]).min(axis=1)
            else:
                dp[sel, j] = (dp[prev] + dstops[:, j][None, :]).min(axis=1)
    return dp


def route_table(st: Stops, start: int, end: int | None, dp: np.ndarray, bottleneck: bool, empty: float) -> RouteTable:
    """Close the paths of `dp` at `end` (None: the route ends at its last stop); `empty` is what the
    verifier charges a route without stops."""
    m = st.problem.matrix
    n = st.n
    if n == 0:
        closed = np.zeros((st.size, 0))
    elif end is None:
        closed = dp
    elif bottleneck:
        closed = np.maximum(dp, m[st.loc, end][None, :])
    else:
        closed = dp + m[st.loc, end][None, :]
    cost = closed.min(axis=1) if n else np.full(1, INF)
    cost[0] = empty

    dstops = m[np.ix_(st.loc, st.loc)]

    def order(mask: int) -> list[int]:
        if mask == 0:
            return []
        j = int(np.argmin(closed[mask]))
        out = [j]
        while mask != (1 << j):
            target = dp[mask, j]
            mask ^= 1 << j
            if bottleneck:
                values = np.maximum(dp[mask], dstops[:, j])
            else:
                values = dp[mask] + dstops[:, j]
            i = int(np.argmin(np.abs(values - target)))
            out.append(i)
            j = i
        return out[::-1]

    length = cost if not bottleneck else np.full(st.size, np.nan)
    return RouteTable(cost=cost, length=length, order=order)


def window_table(
    st: Stops, rules: Rules, start: int, end: int | None, empty: float, stop_flag: Callable[[], bool]
) -> RouteTable | None:
    """Pareto labels (length, service start) per (subset, last stop): exact shortest routes with windows."""
    tw = rules.tw
    assert tw is not None
    prob = st.problem
    m = prob.matrix
    n = st.n
    early = [(-INF if prob.windows[i] is None else prob.windows[i][0]) for i in st.loc]  # type: ignore[index]
    late = [(INF if prob.windows[i] is None else prob.windows[i][1]) for i in st.loc]  # type: ignore[index]
    service = [float(prob.service_time[i]) for i in st.loc]
    d = m[np.ix_(st.loc, st.loc)].tolist()
    speed = tw.speed
    labels: dict[tuple[int, int], list[tuple[float, float, int]]] = {}
    for j in range(n):
        arrival = tw.start_time + float(m[start, st.loc[j]]) / speed
        begin = max(arrival, early[j])
        if not exceeds(begin, late[j]):
            labels[(1 << j, j)] = [(float(m[start, st.loc[j]]), begin, -1)]
    succ = [int(x) for x in st.succ[:n]]
    for k in range(1, n):
        if stop_flag():
            return None
        for mask in st.layers[k].tolist():
            for i in range(n):
                here = labels.get((mask, i))
                if not here:
                    continue
                for j in range(n):
                    if mask >> j & 1 or mask & succ[j]:
                        continue
                    key = (mask | 1 << j, j)
                    bucket = labels.setdefault(key, [])
                    leg = d[i][j]
                    for index, (cost, clock, _) in enumerate(here):
                        begin = max(clock + service[i] + leg / speed, early[j])
                        if exceeds(begin, late[j]):
                            continue
                        _add_label(bucket, (cost + leg, begin, i * 1_000_000 + index))
    cost = np.full(st.size, INF)
    best: dict[int, tuple[int, int]] = {}
    cost[0] = empty  # the verifier keeps no schedule for an empty route
    for (mask, j), bucket in labels.items():
        back = float(m[st.loc[j], end]) if end is not None else 0.0
        for index, (c, clock, _) in enumerate(bucket):
            if end is not None and tw.end_by is not None:
                if exceeds(clock + service[j] + back / speed, tw.end_by):
                    continue
            if c + back < cost[mask]:
                cost[mask] = c + back
                best[mask] = (j, index)

    def order(mask: int) -> list[int]:
        if mask == 0:
            return []
        j, index = best[mask]
        out = []
        while True:
            out.append(j)
            parent = labels[(mask, j)][index][2]
            if parent < 0:
                break
            mask ^= 1 << j
            j, index = divmod(parent, 1_000_000)
        return out[::-1]

    return RouteTable(cost=cost, length=cost, order=order)


def _add_label(bucket: list[tuple[float, float, int]], label: tuple[float, float, int]) -> None:
    """Keep only labels not dominated in (length, time)."""
    cost, clock, _ = label
    for c, t, _ in bucket:
        if c <= cost + 1e-12 and t <= clock + 1e-12:
            return
    bucket[:] = [b for b in bucket if not (cost <= b[0] and clock <= b[1])]
    bucket.append(label)
