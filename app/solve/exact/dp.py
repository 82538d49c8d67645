"""Exact solutions for small problems by dynamic programming over subsets of stops.

Two levels: for each route's ends, the best single route through every subset of stops (Held-Karp,
numpy-vectorised; with time windows, or a length limit beside the longest-leg objective, Pareto labels);
then the best split of the visited stops into routes (a min-plus subset convolution per route slot). Side
rules that live on one route (capacity, length, stop count, windows, order inside a route) filter the
subsets; rules across routes (assignment, order across days) filter the splits; rules on the whole answer
(prizes, exactly k, one per group, required stops) pick the visited set. Each rule is modelled exactly,
so every answer the DP returns is a proof: several time-window rules are one clock each in the labels
(rules implied by another are dropped), the longest leg under a length limit keeps the length as a label,
and a free count whose route numbers matter counts its non-empty routes and may leave routes empty before
the last assigned one. The DP gives no answer (and claims nothing) when stopped, when the problem is too
big for the caps below, or when Pareto fronts outgrow the label storage cap.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from app.problem.spec import Objective
from app.solve.exact.routes import RouteTable, Stops, held_karp, label_table, needs_labels, route_table
from app.solve.types import Budget, Candidate, Proposal, Traits
from app.verify import Compiled
from app.verify.rules import Fleet, Rules, empty_lengths, fleet_of, rules_of

MAX_SINGLE = 17  # stops for one route: 2^17 x 17 states, about 0.4 s
MAX_MULTI = 13  # stops when splitting among routes: 3^13 (mask, subset) pairs
MAX_LABELS = 12  # stops when routes keep Pareto labels (time windows; length beside the longest leg)
INF = np.inf


@dataclass(frozen=True)
class ExactPlan:
    """Whether the DP applies, how big it is and whether its answer would be a proof."""

    slots: int
    proof: bool
    why_not: str | None = None


def plan(problem: Compiled) -> ExactPlan | None:
    """The DP's plan for this problem, or None when it is too big (or a fleet problem, which it does not model)."""
    if problem.fleet is not None:
        return None
    rules, fleet = rules_of(problem), fleet_of(problem)
    n = len(problem.stops)
    slots = _slot_count(rules, fleet, n)
    cap = MAX_SINGLE if slots == 1 else MAX_MULTI
    if needs_labels(rules, problem.spec.objective is Objective.longest_leg):
        cap = min(cap, MAX_LABELS)
    if n > cap:
        return None
    return ExactPlan(slots=slots, proof=True)


def _ordered(rules: Rules, fleet: Fleet) -> bool:
    """Route numbers matter: routes differ in their ends, or rules name routes or order across them."""
    return not fleet.shared_ends or bool(rules.pins) or any(not p.same_route for p in rules.precedences)


def _last_pin(rules: Rules) -> int:
    """The highest route number (1-based) a stop is assigned to; 0 without assignments."""
    return max((r + 1 for r in rules.pins.values()), default=0)


def _slot_count(rules: Rules, fleet: Fleet, n: int) -> int:
    """Route slots the split needs. A free count where numbers matter may need empty routes before the last
    assigned one, and after it (where empty routes can be dropped) at most one route per stop."""
    if fleet.fixed:
        return fleet.count
    need = max(n, 1) + (_last_pin(rules) if _ordered(rules, fleet) else 0)
    return need if fleet.hi is None else min(fleet.hi, need)


class ExactGenerator:
    """Subset dynamic programming: optimal, with a proof, for small problems."""

    name = "exact"
    traits = Traits(brings_bound=True)  # a proof, on what it supports

    def supports(self, problem: Compiled) -> bool:
        return plan(problem) is not None

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        found = solve_exact(problem, budget.expired)
        if found is None:
            return
        routes, cost, proven = found
        yield Proposal(
            routes=routes,
            generator=self.name,
            proven_optimal=proven,
            lower_bound=cost if proven else None,
        )


# --- splitting among routes ----------------------------------------------------------------------------


@lru_cache(maxsize=2)
def _pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Every (mask, non-empty subset of mask), sorted by mask (cached: the same for every problem of n stops)."""
    mask = np.zeros(1, dtype=np.int64)
    sub = np.zeros(1, dtype=np.int64)
    for b in range(n):
        bit = 1 << b
        mask = np.concatenate([mask, mask | bit, mask | bit])
        sub = np.concatenate([sub, sub, sub | bit])
    order = np.argsort(mask, kind="stable")
    mask, sub = mask[order], sub[order]
    keep = sub != 0
    mask, sub = mask[keep], sub[keep]
    mask.flags.writeable = False
    sub.flags.writeable = False
    return mask, sub


@dataclass(frozen=True)
class _Shape:
    """How the split runs: count classes (c = min(non-empty routes so far, classes - 1), the last class is
    the one an answer must reach), which slots may stay empty, and which slots repeat the same step."""

    classes: int
    allow_empty: tuple[bool, ...]
    keys: tuple[tuple[int, int], ...]  # per slot: (route table, stops it may not take); equal keys, equal steps


def solve_exact(
    problem: Compiled, stop_flag: Callable[[], bool] = lambda: False
) -> tuple[list[list[str]], float, bool] | None:
    """(routes, cost, proven) of the DP's best answer, or None when it does not apply or none exists."""
    p = plan(problem)
    if p is None:
        return None
    rules, fleet = rules_of(problem), fleet_of(problem)
    if not fleet.fixed and fleet.lo > p.slots:
        return None  # more non-empty routes required than there are stops (or routes allowed)
    st = Stops(problem, rules)
    objective = problem.spec.objective
    bottleneck = objective is Objective.longest_leg
    combine = np.add if objective is Objective.total_distance else np.maximum
    tables = _tables(st, rules, fleet, p.slots, bottleneck, stop_flag)
    if tables is None:
        return None
    keyed = [_slot_filter(st, rules, t, r) for r, t in enumerate(tables)]
    slot_cost = [cost for cost, _ in keyed]
    shape = _shape(rules, fleet, p.slots, [(id(t), other) for t, (_, other) in zip(tables, keyed, strict=True)])
    layers = _layers(st, rules, slot_cost, shape, combine, stop_flag)
    if layers is None:
        return None
    final_ok, prizes = _final_filter(st, rules, objective)
    values = np.where(final_ok, layers[-1][-1] + prizes, INF)
    mask = int(np.argmin(values))
    best = float(values[mask])
    if not np.isfinite(best):
        return None
    routes = _rebuild(st, rules, tables, slot_cost, layers, shape, mask, combine)
    if not fleet.fixed and not _ordered(rules, fleet):
        routes = [route for route in routes if route]  # identical routes: order and empties do not matter
    elif not fleet.fixed or fleet.empty_allowed:
        while routes and not routes[-1]:
            routes.pop()  # trailing empty routes change nothing
    return routes, best, p.proof


def _shape(rules: Rules, fleet: Fleet, slots: int, keys: list[tuple[int, int]]) -> _Shape:
    if fleet.fixed:
        return _Shape(1, (fleet.empty_allowed,) * slots, tuple(keys))
    if not _ordered(rules, fleet):  # identical routes: the first lo non-empty, any more optional
        return _Shape(1, tuple(r >= fleet.lo for r in range(slots)), tuple(keys))
    # route numbers matter: an empty route may keep a later number free, so count the non-empty ones
    return _Shape(fleet.lo + 1, (True,) * slots, tuple(keys))


def _tables(
    st: Stops, rules: Rules, fleet: Fleet, slots: int, bottleneck: bool, stop_flag: Callable[[], bool]
) -> list[RouteTable] | None:
    """One table per route slot (shared between slots with the same ends)."""
    idx = st.problem.index_of
    empties = empty_lengths(st.problem)
    paths: dict[int, np.ndarray] = {}
    by_ends: dict[tuple[int, int | None], RouteTable] = {}
    labelled = needs_labels(rules, bottleneck)
    out = []
    for r in range(slots):
        start = idx[fleet.start(r)]
        end_label = fleet.end(r)
        end = idx[end_label] if end_label is not None else None
        if (start, end) not in by_ends:
            if stop_flag():
                return None
            empty = empties[min(r, len(empties) - 1)]
            if labelled:
                table = label_table(st, rules, start, end, empty, bottleneck, stop_flag)
                if table is None:
                    return None
            else:
                if start not in paths:
                    paths[start] = held_karp(st, start, bottleneck)
                table = route_table(st, start, end, paths[start], bottleneck, empty)
            by_ends[(start, end)] = table
        out.append(by_ends[(start, end)])
    return out


def _slot_filter(st: Stops, rules: Rules, table: RouteTable, r: int) -> tuple[np.ndarray, int]:
    """Route cost per subset on slot r, infinite where a one-route rule fails; and the stops slot r may not take."""
    cost = table.cost.copy()
    bad = np.zeros(st.size, dtype=bool)
    if rules.capacity is not None:
        bad |= st.load > rules.capacity + 1e-9 * max(1.0, rules.capacity)
    if rules.max_stops is not None:
        bad |= st.popcount > rules.max_stops
    if rules.max_length is not None and table.length is not None:
        bad |= table.length > rules.max_length + 1e-9 * max(1.0, rules.max_length)
    other = 0
    for stop, pin in rules.pins.items():
        if pin != r and stop in st.bit:
            other |= 1 << st.bit[stop]
    for stop in rules.pin_conflicts:
        if stop in st.bit:
            other |= 1 << st.bit[stop]
    if other:
        bad |= (np.arange(st.size) & other) != 0
    cost[bad] = INF
    return cost, other


def _cross_ok(st: Stops, rules: Rules, mask: np.ndarray, sub: np.ndarray) -> np.ndarray:
    """Pairs where the stops of `sub` on this route break no order with the earlier routes' stops."""
    prev = mask ^ sub
    ok = np.ones(len(mask), dtype=bool)
    for p in rules.precedences:
        if p.before not in st.bit or p.after not in st.bit:
            continue
        a, b = 1 << st.bit[p.before], 1 << st.bit[p.after]
        ok &= ~(((sub & a) != 0) & ((prev & b) != 0))
        if p.same_route:
            ok &= ~(((sub & b) != 0) & ((prev & a) != 0))
    return ok


@dataclass(frozen=True)
class _Step:
    """The (mask, non-empty subset) pairs one slot can use, grouped by mask: rest = mask ^ subset."""

    rest: np.ndarray
    cost: np.ndarray  # the slot's route cost of each subset
    firsts: np.ndarray  # where each mask's group starts
    heads: np.ndarray  # the mask of each group


def _step(mask: np.ndarray, sub: np.ndarray, ok: np.ndarray, g: np.ndarray) -> _Step:
    keep = ok & np.isfinite(g[sub])
    m, s = mask[keep], sub[keep]
    firsts = np.flatnonzero(np.r_[True, m[1:] != m[:-1]]) if len(m) else np.zeros(0, dtype=np.int64)
    return _Step(rest=m ^ s, cost=g[s], firsts=firsts, heads=m[firsts])


def _layers(
    st: Stops,
    rules: Rules,
    slot_cost: list[np.ndarray],
    shape: _Shape,
    combine: np.ufunc,
    stop_flag: Callable[[], bool],
) -> list[np.ndarray] | None:
    """layers[r][c, mask]: the best first r slots visiting `mask` with count class c. Stops early once a
    step that every later slot repeats changes nothing (more slots cannot help)."""
    size, classes = st.size, shape.classes
    first = np.full((classes, size), INF)
    first[0, 0] = 0.0
    layers = [first]
    slots = len(slot_cost)
    steps: dict[tuple[int, int], _Step] = {}
    for r in range(slots):
        if stop_flag():
            return None
        key, prev = shape.keys[r], layers[-1]
        new = np.full((classes, size), INF)
        if r == 0:  # only the empty set comes before the first slot: no pairs needed
            new[min(1, classes - 1), 1:] = combine(0.0, slot_cost[0][1:])
        else:
            if key not in steps:
                mask, sub = _pairs(st.n)
                steps[key] = _step(mask, sub, _cross_ok(st, rules, mask, sub), slot_cost[r])
            _advance(prev, new, steps[key], combine)
        if shape.allow_empty[r]:
            new = np.minimum(new, combine(prev, slot_cost[r][0]))
        repeats = shape.allow_empty[r] and all(k == key for k in shape.keys[r:])
        if repeats and np.array_equal(new, prev):
            break
        layers.append(new)
    return layers


def _advance(prev: np.ndarray, new: np.ndarray, step: _Step, combine: np.ufunc) -> None:
    """One more non-empty route: from class c to class c + 1 (the last class absorbs)."""
    classes = prev.shape[0]
    if not len(step.rest):
        return
    for c in np.flatnonzero(np.isfinite(prev).any(axis=1)):
        values = combine(prev[c][step.rest], step.cost)
        target = min(c + 1, classes - 1)
        new[target, step.heads] = np.minimum(new[target, step.heads], np.minimum.reduceat(values, step.firsts))


def _final_filter(st: Stops, rules: Rules, objective: Objective) -> tuple[np.ndarray, np.ndarray]:
    """Which visited sets are allowed, and what skipping the rest costs (prizes, total distance only)."""
    problem = st.problem
    size = st.size
    ok = np.ones(size, dtype=bool)
    required = st.mask_of([s for s in st.labels if s not in problem.optional])
    ok &= (np.arange(size) & required) == required
    for k in rules.visit_exactly:
        ok &= st.popcount == k
    for group in rules.groups:
        gm = st.mask_of(group)
        hits = st.popcount[np.arange(size) & gm]
        ok &= hits == 1
    prizes = np.zeros(size)
    if objective is Objective.total_distance and st.members is not None:
        prize = np.array([problem.spec.locations[i].prize or 0.0 for i in st.loc])
        prizes = (1 - st.members) @ prize
    return ok, prizes


def _rebuild(
    st: Stops,
    rules: Rules,
    tables: list[RouteTable],
    slot_cost: list[np.ndarray],
    layers: list[np.ndarray],
    shape: _Shape,
    mask: int,
    combine: np.ufunc,
) -> list[list[str]]:
    """Walk the layers back from (last slot, visited set, last class) to the routes."""
    subsets: list[int] = []
    c = shape.classes - 1
    for r in range(len(layers) - 1, 0, -1):
        sub, c = _pick_subset(
            st,
            rules,
            slot_cost[r - 1],
            layers[r - 1],
            mask,
            c,
            float(layers[r][c, mask]),
            shape.allow_empty[r - 1],
            combine,
        )
        subsets.append(sub)
        mask ^= sub
    subsets.reverse()
    return [[st.labels[b] for b in tables[r].order(sub)] for r, sub in enumerate(subsets)]


def _pick_subset(
    st: Stops,
    rules: Rules,
    g: np.ndarray,
    before: np.ndarray,
    mask: int,
    c: int,
    target: float,
    allow_empty: bool,
    combine: np.ufunc,
) -> tuple[int, int]:
    """The subset of `mask` on this slot, and the class before it, that attain `target`."""
    classes = before.shape[0]
    subs = np.flatnonzero((np.arange(st.size) & ~mask) == 0)
    subs = subs[subs != 0]
    fits = _cross_ok(st, rules, np.full(len(subs), mask), subs)
    options: list[tuple[float, int, int]] = []
    if allow_empty:
        options.append((abs(float(combine(before[c, mask], g[0])) - target), 0, c))
    for source in {c - 1, classes - 1} if c == classes - 1 else {c - 1}:
        if source < 0 or not len(subs):
            continue
        values = np.where(fits, combine(before[source][mask ^ subs], g[subs]), INF)
        i = int(np.argmin(np.abs(values - target)))
        if np.isfinite(values[i]):
            options.append((abs(float(values[i]) - target), int(subs[i]), source))
    assert options, "the DP's layers and its rebuild disagree"
    _, sub, source = min(options)
    return sub, source
