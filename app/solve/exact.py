"""Exact solutions for small problems by dynamic programming over subsets of stops.

Two levels: for each route's ends, the best single route through every subset of stops (Held-Karp,
numpy-vectorised; with time windows, Pareto labels of (length, time)); then the best split of the visited
stops into routes (a min-plus subset convolution per route slot). Side rules that live on one route
(capacity, length, stop count, windows, order inside a route) filter the subsets; rules across routes
(assignment, order across days) filter the splits; rules on the whole answer (prizes, exactly k, one per
group, required stops) pick the visited set. Proof is claimed only when every rule of the spec is covered.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from app.problem.spec import Objective
from app.solve.exact_routes import RouteTable, Stops, held_karp, route_table, window_table
from app.solve.rules import Fleet, Rules, empty_lengths, fleet_of, rules_of
from app.solve.types import Budget, Candidate, Proposal
from app.verify import Compiled

MAX_SINGLE = 17  # stops for one route: 2^17 x 17 states, about 0.4 s
MAX_MULTI = 13  # stops when splitting among routes: 3^13 (mask, subset) pairs
MAX_WINDOWS = 12  # stops for the pure-Python label DP with time windows (about 0.2 s)
INF = np.inf


@dataclass(frozen=True)
class ExactPlan:
    """Whether the DP applies, how big it is and whether its answer would be a proof."""

    slots: int
    proof: bool
    why_not: str | None = None


def plan(problem: Compiled) -> ExactPlan | None:
    """The DP's plan for this problem, or None when it does not apply (too big or a rule it cannot model)."""
    rules, fleet = rules_of(problem), fleet_of(problem)
    n = len(problem.stops)
    objective = problem.spec.objective
    if len(rules.windows) > 1 or (rules.windows and objective is Objective.longest_leg):
        return None
    if rules.max_length is not None and objective is Objective.longest_leg:
        return None
    slots = _slot_count(rules, fleet, n)
    if slots == 0:
        return None
    cap = MAX_SINGLE if slots == 1 else MAX_MULTI
    if rules.windows:
        cap = min(cap, MAX_WINDOWS)
    if n > cap:
        return None
    proof = True
    ordered = _ordered(rules, fleet)
    if not fleet.fixed and ordered and fleet.lo >= 2:
        proof = False
    return ExactPlan(slots=slots, proof=proof)


def _ordered(rules: Rules, fleet: Fleet) -> bool:
    """Route numbers matter: routes differ in their ends, or rules name routes or order across them."""
    return not fleet.shared_ends or bool(rules.pins) or any(not p.same_route for p in rules.precedences)


def _slot_count(rules: Rules, fleet: Fleet, n: int) -> int:
    if fleet.fixed:
        return fleet.count
    hi = fleet.hi if fleet.hi is not None else max(n, 1)
    need = max([n, 1] + [r + 1 for r in rules.pins.values()])
    return min(hi, need)


class ExactGenerator:
    """Subset dynamic programming: optimal, with a proof, for small problems."""

    name = "exact"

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


def _pairs(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every (mask, subset of mask), sorted by mask, with the start of each mask's group."""
    mask = np.zeros(1, dtype=np.int64)
    sub = np.zeros(1, dtype=np.int64)
    for b in range(n):
        bit = 1 << b
        mask = np.concatenate([mask, mask | bit, mask | bit])
        sub = np.concatenate([sub, sub, sub | bit])
    order = np.argsort(mask, kind="stable")
    mask, sub = mask[order], sub[order]
    starts = np.flatnonzero(np.r_[True, mask[1:] != mask[:-1]])
    return mask, sub, starts


def solve_exact(
    problem: Compiled, stop_flag: Callable[[], bool] = lambda: False
) -> tuple[list[list[str]], float, bool] | None:
    """(routes, cost, proven) of the DP's best answer, or None when it does not apply or none exists."""
    p = plan(problem)
    if p is None:
        return None
    rules, fleet = rules_of(problem), fleet_of(problem)
    st = Stops(problem, rules)
    objective = problem.spec.objective
    bottleneck = objective is Objective.longest_leg
    combine = np.add if objective is Objective.total_distance else np.maximum
    tables = _tables(st, rules, fleet, p.slots, bottleneck, stop_flag)
    if tables is None:
        return None
    slot_cost = [_slot_filter(st, rules, fleet, t, r, p.slots) for r, t in enumerate(tables)]
    ordered = _ordered(rules, fleet)
    layers = _layers(st, rules, fleet, p.slots, slot_cost, ordered, combine, stop_flag)
    if layers is None:
        return None
    cont, term, terminal_ok, zero_ok, use_empty = layers
    final_ok, prizes = _final_filter(st, rules, objective)
    best_value, best_r, best_mask = INF, -1, -1
    if zero_ok and final_ok[0]:
        best_value, best_r, best_mask = float(prizes[0]), 0, 0
    for r in range(1, p.slots + 1):
        if not terminal_ok(r):
            continue
        values = np.where(final_ok, term[r] + prizes, INF)
        mask = int(np.argmin(values))
        if values[mask] < best_value - 1e-12 * max(1.0, abs(best_value)) or (best_r < 0 and np.isfinite(values[mask])):
            best_value, best_r, best_mask = float(values[mask]), r, mask
    if best_r < 0 or not np.isfinite(best_value):
        return None
    routes = _rebuild(st, rules, tables, slot_cost, cont, term, best_r, best_mask, combine, use_empty)
    if not fleet.fixed and not ordered:
        routes = [route for route in routes if route]  # identical routes: order and empties do not matter
    return routes, best_value, p.proof


def _tables(
    st: Stops, rules: Rules, fleet: Fleet, slots: int, bottleneck: bool, stop_flag: Callable[[], bool]
) -> list[RouteTable] | None:
    """One table per route slot (shared between slots with the same ends)."""
    idx = st.problem.index_of
    empties = empty_lengths(st.problem)
    paths: dict[int, np.ndarray] = {}
    by_ends: dict[tuple[int, int | None], RouteTable] = {}
    out = []
    for r in range(slots):
        start = idx[fleet.start(r)]
        end_label = fleet.end(r)
        end = idx[end_label] if end_label is not None else None
        if (start, end) not in by_ends:
            if stop_flag():
                return None
            empty = empties[min(r, len(empties) - 1)]
            if rules.windows:
                table = window_table(st, rules, start, end, empty, stop_flag)
                if table is None:
                    return None
            else:
                if start not in paths:
                    paths[start] = held_karp(st, start, bottleneck)
                table = route_table(st, start, end, paths[start], bottleneck, empty)
            by_ends[(start, end)] = table
        out.append(by_ends[(start, end)])
    return out


def _slot_filter(st: Stops, rules: Rules, fleet: Fleet, table: RouteTable, r: int, slots: int) -> np.ndarray:
    """Route cost per subset on slot r, infinite where a one-route rule fails."""
    cost = table.cost.copy()
    bad = np.zeros(st.size, dtype=bool)
    if rules.capacity is not None:
        bad |= st.load > rules.capacity + 1e-9 * max(1.0, rules.capacity)
    if rules.max_stops is not None:
        bad |= st.popcount > rules.max_stops
    if rules.max_length is not None:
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
    return cost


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


def _layers(
    st: Stops,
    rules: Rules,
    fleet: Fleet,
    slots: int,
    slot_cost: list[np.ndarray],
    ordered: bool,
    combine: np.ufunc,
    stop_flag: Callable[[], bool],
) -> tuple[list[np.ndarray], list[np.ndarray], Callable[[int], bool], bool, bool] | None:
    """cont[r]: best first r slots (empty slots allowed where the rules allow them); term[r]: the same
    with slot r non-empty (the last listed route). Returns which r may end the answer."""
    size = st.size
    start = np.full(size, INF)
    start[0] = 0.0
    cont = [start]
    term = [np.full(size, INF)]
    shared_free = not fleet.fixed and not ordered
    empty_free = [float(c[0]) == 0.0 for c in slot_cost]
    if fleet.fixed:
        use_empty = fleet.empty_allowed

        def terminal_ok(r: int) -> bool:
            return r == slots or fleet.empty_allowed

        zero_ok = fleet.empty_allowed
    elif shared_free:
        use_empty = fleet.lo <= 1 and empty_free[0]

        def terminal_ok(r: int) -> bool:
            return r >= max(fleet.lo, 1) or use_empty

        zero_ok = fleet.lo == 0
    else:  # a free count where route numbers matter: empty routes may keep later numbers free
        use_empty = fleet.lo <= 1  # with more required routes: all non-empty, a good answer but no proof

        def terminal_ok(r: int) -> bool:
            return use_empty or r >= fleet.lo

        zero_ok = fleet.lo == 0
    if slots == 1:
        g = slot_cost[0]
        nonempty = g.copy()
        nonempty[0] = INF
        cont.append(g if use_empty else nonempty)
        term.append(nonempty)
        return cont, term, terminal_ok, zero_ok, use_empty
    mask, sub, starts = _pairs(st.n)
    ok = _cross_ok(st, rules, mask, sub)
    rest = mask ^ sub
    for r in range(slots):
        if stop_flag():
            return None
        g = slot_cost[r]
        values = np.where(ok, combine(cont[r][rest], g[sub]), INF)
        nonempty = np.where(sub != 0, values, INF)
        term.append(np.minimum.reduceat(nonempty, starts))
        cont.append(np.minimum.reduceat(values, starts) if use_empty else term[-1])
        if shared_free and use_empty and np.array_equal(cont[-1], cont[-2]):
            break  # at most r routes is as good as at most r - 1: more slots cannot help
    while len(cont) < slots + 1:
        cont.append(cont[-1])
        term.append(term[-1])
    return cont, term, terminal_ok, zero_ok, use_empty


def _final_filter(st: Stops, rules: Rules, objective: Objective) -> tuple[np.ndarray, np.ndarray]:
    """Which visited sets are allowed, and what skipping the rest costs (prizes, total distance only)."""
    problem = st.problem
    size = st.size
    ok = np.ones(size, dtype=bool)
    required = st.mask_of([s for s in st.labels if s not in problem.optional])
    ok &= (np.arange(size) & required) == required
    if rules.k is not None:
        ok &= st.popcount == rules.k
    for group in rules.groups:
        gm = st.mask_of(group)
        hits = st.popcount[np.arange(size) & gm]
        ok &= hits == 1
    prizes = np.zeros(size)
    if objective is Objective.total_distance and st.n:
        prize = np.array([problem.spec.locations[i].prize or 0.0 for i in st.loc])
        prizes = (1 - st.members) @ prize
    return ok, prizes


def _rebuild(
    st: Stops,
    rules: Rules,
    tables: list[RouteTable],
    slot_cost: list[np.ndarray],
    cont: list[np.ndarray],
    term: list[np.ndarray],
    last: int,
    mask: int,
    combine: np.ufunc,
    use_empty: bool,
) -> list[list[str]]:
    """Walk the layers back from (last slot, visited set) to the routes."""
    subsets: list[int] = []
    target = float(term[last][mask])
    nonempty = True
    for r in range(last, 0, -1):
        sub = _pick_subset(st, rules, slot_cost[r - 1], cont[r - 1], mask, target, nonempty, combine)
        subsets.append(sub)
        mask ^= sub
        target = float(cont[r - 1][mask])
        nonempty = not use_empty
    subsets.reverse()
    return [[st.labels[b] for b in tables[r].order(sub)] for r, sub in enumerate(subsets)]


def _pick_subset(
    st: Stops,
    rules: Rules,
    g: np.ndarray,
    before: np.ndarray,
    mask: int,
    target: float,
    nonempty: bool,
    combine: np.ufunc,
) -> int:
    """The subset of `mask` on this slot that attains `target`."""
    best_sub, best_gap = -1, INF
    sub = mask
    while True:
        if sub or not nonempty:
            ok = _cross_ok(st, rules, np.array([mask]), np.array([sub]))[0]
            value = float(combine(before[mask ^ sub], g[sub]))
            if ok and np.isfinite(value):
                gap = abs(value - target)
                if gap < best_gap:
                    best_sub, best_gap = sub, gap
                    if gap <= 1e-9 * max(1.0, abs(target)):
                        break
        if sub == 0:
            break
        sub = (sub - 1) & mask
    assert best_sub >= 0, "the DP's layers and its rebuild disagree"
    return best_sub
