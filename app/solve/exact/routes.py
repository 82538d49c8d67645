"""The first level of the exact DP: the best single route through every subset of stops.

Held-Karp over (subset, last stop), vectorised with numpy one layer of subsets at a time. When a route has
resources besides its cost (the clocks of time-window rules, or its length under the longest-leg objective
with a length limit), every state keeps a Pareto front of labels instead, still one numpy pass per layer.
Order rules inside a route prune the transitions: a stop may not be added once a stop that must follow it
is in.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from app.problem.constraints import EPS, TimeWindows
from app.verify import Compiled, travel_times
from app.verify.rules import Rules

INF = np.inf
LABEL_FLOATS = 4_000_000  # labels kept (32 MB of float64): beyond, the DP gives up and proves nothing
CANDIDATE_FLOATS = 12_000_000  # one layer's extensions before the Pareto filter (about 100 MB at once)
PARETO_CELLS = 4_000_000  # pairwise dominance tests per chunk when labels have three or more dimensions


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
    length: np.ndarray | None  # (2^n,) route length, for a length limit; None: the limit is already applied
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
        self.load = members @ demand if members is not None else np.zeros(1)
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

    return RouteTable(cost=cost, length=None if bottleneck else cost, order=order)


# --- routes with resources: Pareto labels -------------------------------------------------------------


def needs_labels(rules: Rules, bottleneck: bool) -> bool:
    """Whether a route's best order depends on more than its cost: clocks, or a length beside a longest leg."""
    return bool(rules.windows) or (bottleneck and rules.max_length is not None)


def essential_clocks(windows: Sequence[TimeWindows]) -> list[TimeWindows]:
    """The time-window rules that are not implied by another one.

    Rule B implies rule A when B leaves no earlier and drives no faster (so B's clock is never behind A's
    at any stop, waiting included) and B's return deadline is no later: every schedule B accepts, A accepts.
    Rules that time travel differently (distance / speed, road seconds) are not compared.
    """

    def slower(b: TimeWindows, a: TimeWindows) -> bool:
        if a.time_unit_s is None and b.time_unit_s is None:
            return b.speed <= a.speed
        return a.time_unit_s is not None and b.time_unit_s is not None and b.time_unit_s <= a.time_unit_s

    def implies(b: TimeWindows, a: TimeWindows) -> bool:
        deadline = a.end_by is None or (b.end_by is not None and b.end_by <= a.end_by)
        return slower(b, a) and b.start_time >= a.start_time and deadline

    kept: list[TimeWindows] = []
    for i, a in enumerate(windows):
        covered = any(implies(b, a) and (not implies(a, b) or j < i) for j, b in enumerate(windows) if j != i)
        if not covered:
            kept.append(a)
    return kept


def _tolerant(limit: np.ndarray | float) -> np.ndarray:
    """The verifier's tolerance: a value passes up to limit + EPS * max(1, |limit|) (inf stays inf)."""
    limit = np.asarray(limit, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(limit), limit + EPS * np.maximum(1.0, np.abs(limit)), limit)


@dataclass(frozen=True)
class _LabelSpec:
    """What one label tracks: dimension 0 is the cost; then the length (if limited apart from the cost),
    then one clock (service start at the last stop) per essential time-window rule."""

    bottleneck: bool
    length_limit: float | None  # tracked as its own dimension (bottleneck objective)
    cost_limit: float | None  # the cost is the length and must stay within it
    clocks: tuple[TimeWindows, ...]
    times: tuple[np.ndarray, ...] = ()  # per clock, every pair's travel time as the verifier times it

    @property
    def dims(self) -> int:
        return 1 + (self.length_limit is not None) + len(self.clocks)


@dataclass(frozen=True)
class _Labels:
    """The labels of one layer of subsets, flat: label t is at state (mask[t], last[t])."""

    mask: np.ndarray  # (N,) subset visited
    last: np.ndarray  # (N,) bit of the last stop
    vals: np.ndarray  # (N, D) cost, then the resources
    parent: np.ndarray  # (N,) label in the previous layer, -1 for a first stop


def label_table(
    st: Stops,
    rules: Rules,
    start: int,
    end: int | None,
    empty: float,
    bottleneck: bool,
    stop_flag: Callable[[], bool],
) -> RouteTable | None:
    """Exact best routes per subset under time windows (and/or a length limit beside a longest-leg cost).

    Labels (cost, resources...) per (subset, last stop) are kept only when no other label of the state is
    at most as large in every dimension: a later clock never helps (waiting is free and windows only close)
    and a longer length never helps, so a dominated label has no completion its dominator lacks. None when
    stopped or when the fronts outgrow the storage cap (then nothing is proven)."""
    clocks = tuple(essential_clocks(rules.windows))
    spec = _LabelSpec(
        bottleneck=bottleneck,
        length_limit=rules.max_length if bottleneck else None,
        cost_limit=None if bottleneck else rules.max_length,
        clocks=clocks,
        times=tuple(travel_times(st.problem, tw) for tw in clocks),
    )
    prob = st.problem
    m = prob.matrix
    n = st.n
    if n == 0:
        return RouteTable(cost=np.array([empty]), length=np.array([empty]), order=lambda mask: [])
    windows = [prob.windows[i] for i in st.loc]
    early = np.array([-INF if w is None else w[0] for w in windows])
    late = _tolerant(np.array([INF if w is None else w[1] for w in windows]))
    service = prob.service_time[st.loc].astype(float)
    dstops = m[np.ix_(st.loc, st.loc)]
    js = np.arange(n)
    origin = np.broadcast_to(_origin(spec), (n, spec.dims))
    tstops = [t[np.ix_(st.loc, st.loc)] for t in spec.times]
    first = [t[start, st.loc] for t in spec.times]
    vals, ok = _extend(spec, origin, m[start, st.loc], first, np.zeros(n), early, late)
    layers = [_Labels(mask=(1 << js)[ok], last=js[ok], vals=vals[ok], parent=np.full(int(ok.sum()), -1))]
    stored = len(layers[0].mask) * (spec.dims + 3)
    for _ in range(2, n + 1):
        if stop_flag() or len(layers[-1].mask) * n * (spec.dims + 4) > CANDIDATE_FLOATS:
            return None
        layer = _grow(spec, layers[-1], st, dstops, tstops, service, early, late)
        stored += len(layer.mask) * (spec.dims + 3)
        if stored > LABEL_FLOATS:
            return None
        layers.append(layer)
    return _close(st, spec, layers, end, empty, service)


def _grow(
    spec: _LabelSpec,
    layer: _Labels,
    st: Stops,
    dstops: np.ndarray,
    tstops: list[np.ndarray],
    service: np.ndarray,
    early: np.ndarray,
    late: np.ndarray,
) -> _Labels:
    """Every label of one layer extended by every stop it may take next, then the Pareto fronts."""
    n = st.n
    count = len(layer.mask)
    src = np.repeat(np.arange(count), n)
    js = np.tile(np.arange(n), count)
    mask = layer.mask[src]
    free = ((mask >> js) & 1 == 0) & ((mask & st.succ[js]) == 0)
    src, js, mask = src[free], js[free], mask[free]
    i = layer.last[src]
    times = [t[i, js] for t in tstops]
    vals, ok = _extend(spec, layer.vals[src], dstops[i, js], times, service[i], early[js], late[js])
    src, js, mask, vals = src[ok], js[ok], mask[ok] | (1 << js[ok]), vals[ok]
    keep = _pareto(mask * n + js, vals)
    return _Labels(mask=mask[keep], last=js[keep], vals=vals[keep], parent=src[keep])


def _origin(spec: _LabelSpec) -> np.ndarray:
    """The label at the start depot: no cost, no length, each clock at its rule's departure time."""
    base = [0.0] + ([0.0] if spec.length_limit is not None else [])
    return np.array(base + [tw.start_time for tw in spec.clocks])


def _extend(
    spec: _LabelSpec,
    labels: np.ndarray,
    legs: np.ndarray,
    times: list[np.ndarray],
    service: np.ndarray,
    early: np.ndarray,
    late: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Labels (N, D) moved along legs (N,) to their next stops, and which of them stay feasible.
    `times` are the legs' travel times per clock; `service` is the service time where each label is (0 at
    the depot); early/late the next stop's window."""
    out = np.empty(labels.shape)
    cost = labels[:, 0]
    out[:, 0] = np.maximum(cost, legs) if spec.bottleneck else cost + legs
    ok = np.ones(len(legs), dtype=bool)
    d = 1
    if spec.length_limit is not None:
        out[:, d] = labels[:, d] + legs
        ok &= out[:, d] <= _tolerant(spec.length_limit)
        d += 1
    if spec.cost_limit is not None:
        ok &= out[:, 0] <= _tolerant(spec.cost_limit)
    for travel in times:
        out[:, d] = np.maximum(labels[:, d] + service + travel, early)
        ok &= out[:, d] <= late
        d += 1
    return out, ok


def _pareto(group: np.ndarray, vals: np.ndarray) -> np.ndarray:
    """Indices of the labels no other label of the same group dominates (at most as large everywhere;
    of equal labels the first is kept)."""
    count, dims = vals.shape
    if count == 0:
        return np.zeros(0, dtype=np.int64)
    keys = [vals[:, d] for d in range(dims - 1, -1, -1)] + [group]  # lexsort: the last key is the primary one
    order = np.lexsort(keys)
    g = group[order]
    start = np.r_[True, g[1:] != g[:-1]]
    if dims == 1:
        return order[start]
    if dims == 2:
        # within a group sorted by cost, a label survives iff its resource beats every earlier one's: a
        # running minimum per group, on integer ranks offset so that each group starts below all before it
        rank = np.unique(vals[order, 1], return_inverse=True)[1].astype(np.int64)
        key = rank - (np.cumsum(start) - 1) * (count + 1)
        run = np.minimum.accumulate(key)
        before = np.r_[np.iinfo(np.int64).max, run[:-1]]
        before[start] = np.iinfo(np.int64).max
        kept: np.ndarray = order[key < before]
        return kept
    res = vals[order, 1:]
    gid = np.cumsum(start) - 1
    out = _dominated_by_probes(res, gid, start)
    live = np.flatnonzero(~out)
    out[live] = _dominated_in_groups(res[live], np.r_[True, gid[live][1:] != gid[live][:-1]])
    survivors: np.ndarray = order[~out]
    return survivors


def _dominated_by_probes(res: np.ndarray, gid: np.ndarray, start: np.ndarray) -> np.ndarray:
    """A cheap first pass: labels dominated by their group's first label or by the earliest label with the
    least of one resource. Dropping them first is safe: whatever they dominate, their dominator does too."""
    count, dims = res.shape
    index = np.arange(count)
    firsts = np.flatnonzero(start)
    out = np.zeros(count, dtype=bool)
    probes = [firsts[gid]]
    for d in range(dims):
        least = np.lexsort((index, res[:, d], gid))  # per group: the least of resource d, earliest first
        heads = least[np.r_[True, gid[least][1:] != gid[least][:-1]]]
        probes.append(heads[gid])
    for probe in probes:
        out |= (probe < index) & (res[probe] <= res).all(axis=1)
    return out


def _dominated_in_groups(res: np.ndarray, start: np.ndarray) -> np.ndarray:
    """For labels sorted by group and cost: dominated by an earlier label of the group in every resource.
    Pairwise within groups, padded per band of group sizes (powers of two) so a few large fronts do not
    blow up the small ones, and in chunks."""
    count, dims = res.shape
    gid = np.cumsum(start) - 1
    firsts = np.flatnonzero(start)
    sizes = np.diff(np.r_[firsts, count])
    pos = np.arange(count) - firsts[gid]
    band = np.ceil(np.log2(np.maximum(sizes, 1))).astype(np.int64)
    out = np.zeros(count, dtype=bool)
    for b in np.unique(band[sizes > 1]):
        chosen = np.flatnonzero(band == b)
        width = int(sizes[chosen].max())
        row = np.full(len(firsts), -1, dtype=np.int64)
        row[chosen] = np.arange(len(chosen))
        members = np.flatnonzero(row[gid] >= 0)
        pad = np.full((len(chosen), width, dims), INF)
        pad[row[gid[members]], pos[members]] = res[members]
        earlier = np.tri(width, width, -1, dtype=bool)  # earlier[a, b]: b comes before a
        dom = np.zeros((len(chosen), width), dtype=bool)
        step = max(1, PARETO_CELLS // (width * width * dims))
        for lo in range(0, len(chosen), step):
            part = pad[lo : lo + step]
            le = (part[:, None, :, :] <= part[:, :, None, :]).all(axis=3)  # le[g, a, b]: b <= a everywhere
            dom[lo : lo + step] = (le & earlier[None]).any(axis=2)
        out[members] = dom[row[gid[members]], pos[members]]
    return out


def _close(
    st: Stops,
    spec: _LabelSpec,
    layers: list[_Labels],
    end: int | None,
    empty: float,
    service: np.ndarray,
) -> RouteTable:
    """End every label at the end depot (or at its last stop), keep those that meet the return rules, and
    take the cheapest per subset."""
    m = st.problem.matrix
    n = st.n
    back_of = m[st.loc, end] if end is not None else np.zeros(n)
    mask = np.concatenate([layer.mask for layer in layers])
    last = np.concatenate([layer.last for layer in layers])
    vals = np.concatenate([layer.vals for layer in layers])
    index = np.concatenate([np.arange(len(layer.mask)) for layer in layers])
    back = back_of[last]
    final = np.maximum(vals[:, 0], back) if spec.bottleneck else vals[:, 0] + back
    ok = np.ones(len(mask), dtype=bool)
    d = 1
    if spec.length_limit is not None:
        ok &= vals[:, d] + back <= _tolerant(spec.length_limit)
        d += 1
    if spec.cost_limit is not None:
        ok &= final <= _tolerant(spec.cost_limit)
    for tw, times in zip(spec.clocks, spec.times, strict=True):
        if end is not None and tw.end_by is not None:
            ok &= vals[:, d] + service[last] + times[st.loc, end][last] <= _tolerant(tw.end_by)
        d += 1
    mask, last, final, index = mask[ok], last[ok], final[ok], index[ok]
    order = np.lexsort((final, mask))
    firsts = order[np.r_[True, mask[order][1:] != mask[order][:-1]]] if len(order) else order
    table = np.full(st.size, INF)
    table[mask[firsts]] = final[firsts]
    table[0] = empty
    best = np.full(st.size, -1, dtype=np.int64)
    best[mask[firsts]] = index[firsts]

    def order_of(subset: int) -> list[int]:
        if subset == 0:
            return []
        t = int(best[subset])
        out = []
        for layer in reversed(layers[: int(st.popcount[subset])]):
            out.append(int(layer.last[t]))
            t = int(layer.parent[t])
        return out[::-1]

    length = None if spec.bottleneck else table
    return RouteTable(cost=table, length=length, order=order_of)
