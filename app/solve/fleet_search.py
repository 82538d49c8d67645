"""Our own search for fleet problems: cheapest insertion that respects every rule, then ruin and recreate.

OR-Tools' local search on a fleet model crawls (on 60 generated VROOM tasks it explored 4 million neighbours
in 5 s and accepted 32, ending 25 % above VROOM), yet from a good answer it holds its ground. So answers are
built here the way VROOM builds them: tasks (a job, or a shipment's two ends together) inserted where they
cost least, higher priority first, each insertion checked in O(1) per position against what the route
already knows (the departure from every step, the latest arrival at every step that keeps the rest of the
route on time, the highest load before and after every step), then improved by ruin and recreate (remove
a cluster or a string of nearby tasks, insert them back, keep the result when VROOM's order allows). The
routes' rules are the verifier's (app/problem/timeline.py): the same windows, shifts, loads with a route's
deliveries aboard at its start, limits and skills; the portfolio still judges every answer.

That search, in Python, made about 130 ruin-and-recreate steps in 2 s on 200 tasks with breaks (its
construction took the first 2.8 s of 5). Where the compiled loop is built (app/solve/_fleetc.c, by setup.py),
`improving` runs it instead (`improving_native`, `NativeSearch`): the same rules, tens of thousands of steps
a second, SISR's ruin (strings of nearby stops from several routes) and recreate under simulated annealing,
each new best polished by VROOM's moves (relocating chains, swap, 2-opt*, cross-exchange, SWAP*, Or-opt,
2-opt). The Python search stays as the fallback without a C compiler.
"""

from __future__ import annotations

import importlib
import math
import random
import time
from collections.abc import Callable, Iterator, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

import numpy as np

from app.problem.timeline import BreakData, FleetData, place_breaks
from app.problem.vehicles import Vehicle
from app.solve.types import YIELD_GAP_S
from app.verify import Compiled

native: ModuleType | None
try:
    native = importlib.import_module("app.solve._fleetc")
except ImportError:  # built optionally (setup.py); the Python search below is the fallback
    native = None

INF = math.inf
TEMPERATURE = 1.0  # simulated annealing's start, as a share of the cost per task; it falls to 0 at the deadline
MOST_REMOVED = 30  # tasks one ruin removes at most (and a third of them at most, but FEWEST_REMOVED)
FEWEST_REMOVED = 6
ROUTE_RUIN = 0.05  # the chance a ruin empties one route
BLINK = 0.01  # the chance a recreate skips a place, so equal searches drift apart


TOL = 1e-7  # a little stricter than the verifier's relative 1e-9 on the magnitudes of a plan


def _ok(value: float, limit: float) -> bool:
    """Within `limit` (with TOL, so what passes here passes the verifier)."""
    return value <= limit + TOL


@dataclass(frozen=True)
class Task:
    """What is inserted as one: a job, or a shipment (pickup node first, then its delivery)."""

    nodes: tuple[int, ...]
    priority: float
    delivery: tuple[float, ...]  # a job's delivery, aboard from the start
    pickup: tuple[float, ...]  # a job's pickup, or a shipment's amount
    vehicles: tuple[int, ...]  # the vehicles with every skill it needs

    @property
    def delivers(self) -> bool:
        return any(self.delivery)

    @property
    def picks(self) -> bool:
        return any(self.pickup)


@dataclass
class Instance:
    """The fleet's numbers as plain lists (indexing numpy element by element is slow in a Python loop)."""

    fleet: FleetData
    n: int
    dims: int
    starts: list[int]
    ends: list[int]  # the end node, or `n` for an open end (a virtual node: every leg to it is 0)
    travel: list[list[list[float]]]  # per vehicle, (n + 1) x (n + 1)
    cost: list[list[list[float]]]
    distance: list[list[float]]
    service: list[float]
    windows: list[list[tuple[float, float]]]
    shift: list[tuple[float, float]]
    capacity: list[tuple[float, ...] | None]
    max_tasks: list[int]
    max_travel: list[float]
    max_distance: list[float]
    fixed: list[float]
    tasks: list[Task]
    task_of: dict[int, int]  # node -> task index
    near: list[list[int]]  # task -> other tasks by distance, nearest first
    kind: list[int]  # vehicles alike in every field share a kind
    breaks: list[list[BreakData]]  # per vehicle: its breaks, checked exactly on every route that changes


def _square(matrix: np.ndarray, n: int) -> list[list[float]]:
    out = np.zeros((n + 1, n + 1))
    out[:n, :n] = matrix
    return [[float(x) for x in row] for row in out]


def instance(problem: Compiled) -> Instance:
    fleet = problem.fleet
    assert fleet is not None
    n = len(fleet.labels)
    vehicles = fleet.vehicles
    travel_by: dict[float, list[list[float]]] = {}
    cost_by: dict[bytes, list[list[float]]] = {}
    travel, cost = [], []
    for v, vehicle in enumerate(vehicles):
        if vehicle.speed_factor not in travel_by:
            travel_by[vehicle.speed_factor] = _square(fleet.durations / vehicle.speed_factor, n)
        travel.append(travel_by[vehicle.speed_factor])
        legs = _leg_matrix(fleet, v)
        key = legs.tobytes()
        if key not in cost_by:
            cost_by[key] = _square(legs, n)
        cost.append(cost_by[key])
    tasks: list[Task] = []
    task_of: dict[int, int] = {}
    dims = fleet.dims
    for label in problem.stops:
        node = problem.index_of[label]
        if node in task_of:
            continue
        needs = fleet.skills[node]
        allowed = tuple(v for v, vehicle in enumerate(vehicles) if needs <= vehicle.skill_set)
        if label in fleet.partner:
            sign, amount = fleet.shipment[label]
            pickup, delivery = (label, fleet.partner[label]) if sign > 0 else (fleet.partner[label], label)
            p, d = problem.index_of[pickup], problem.index_of[delivery]
            needs_d = fleet.skills[d]
            allowed = tuple(v for v in allowed if needs_d <= vehicles[v].skill_set)
            extra = tuple(float(fleet.pickup[p, k] - fleet.delivery[p, k]) for k in range(dims))
            if any(extra) or fleet.delivery[d].any() or fleet.pickup[d].any():
                raise ValueError("a shipment end with a job's own amounts is not searched here")
            task = Task((p, d), float(fleet.priority[p] + fleet.priority[d]), (0.0,) * dims, amount, allowed)
            task_of[p] = task_of[d] = len(tasks)
        else:
            task = Task(
                (node,),
                float(fleet.priority[node]),
                tuple(float(x) for x in fleet.delivery[node]),
                tuple(float(x) for x in fleet.pickup[node]),
                allowed,
            )
            task_of[node] = len(tasks)
        tasks.append(task)
    first = np.array([t.nodes[0] for t in tasks], dtype=int)
    dist = fleet.distance[np.ix_(first, first)] if len(tasks) else np.zeros((0, 0))
    near = [[int(j) for j in np.argsort(row, kind="stable") if j != i] for i, row in enumerate(dist)]
    return Instance(
        fleet=fleet,
        n=n,
        dims=dims,
        starts=[problem.index_of[v.start] for v in vehicles],
        ends=[problem.index_of[v.end] if v.end is not None else n for v in vehicles],
        travel=travel,
        cost=cost,
        distance=_square(fleet.distance, n),
        service=[float(x) for x in fleet.service] + [0.0],
        windows=[list(w) for w in fleet.windows] + [[]],
        shift=[(float(v.shift[0]), float(v.shift[1])) if v.shift is not None else (0.0, INF) for v in vehicles],
        capacity=[tuple(float(c) for c in v.capacity) if v.capacity is not None else None for v in vehicles],
        max_tasks=[v.max_tasks if v.max_tasks is not None else 1 << 30 for v in vehicles],
        max_travel=[float(v.max_travel_time) if v.max_travel_time is not None else INF for v in vehicles],
        max_distance=[float(v.max_distance) if v.max_distance is not None else INF for v in vehicles],
        fixed=[float(v.fixed_cost) for v in vehicles],
        tasks=tasks,
        task_of=task_of,
        near=near,
        kind=_kinds(vehicles, travel, cost),
        breaks=[fleet.breaks_of(v) for v in range(len(vehicles))],
    )


def _kinds(vehicles: Sequence[Vehicle], travel: list[list[list[float]]], cost: list[list[list[float]]]) -> list[int]:
    seen: dict[tuple[object, ...], int] = {}
    out = []
    for v, vehicle in enumerate(vehicles):
        fields = vehicle.model_dump(exclude={"name"})
        key = (repr(sorted(fields.items())), id(travel[v]), id(cost[v]))
        out.append(seen.setdefault(key, len(seen)))
    return out


def _leg_matrix(fleet: FleetData, v: int) -> np.ndarray:
    if fleet.costs is not None:
        return fleet.costs
    vehicle = fleet.vehicles[v]
    out = np.zeros_like(fleet.distance)
    if vehicle.cost_per_time:
        out = out + vehicle.cost_per_time * (fleet.durations / vehicle.speed_factor)
    if vehicle.cost_per_distance:
        out = out + vehicle.cost_per_distance * fleet.distance
    return out


def begin_at(windows: list[tuple[float, float]], arrival: float) -> float:
    """When service begins for a vehicle arriving at `arrival`: in the first window still open (INF: none)."""
    for a, b in windows:
        if arrival <= b + TOL:
            return arrival if arrival > a else a
    return INF if windows else arrival


@dataclass
class Route:
    """One vehicle's stops with what insertions are checked against (see the module docstring)."""

    v: int
    stops: list[int] = field(default_factory=list)
    dep: list[float] = field(default_factory=list)  # departure from step k (0: the start)
    latest: list[float] = field(default_factory=list)  # latest arrival at step k (1..len+1) keeping the rest
    load: list[tuple[float, ...]] = field(default_factory=list)  # after step k (0: leaving the start)
    fmax: list[tuple[float, ...]] = field(default_factory=list)  # highest load at steps 0..k
    bmax: list[tuple[float, ...]] = field(default_factory=list)  # highest load at steps k..len
    travel: float = 0.0
    distance: float = 0.0
    cost: float = 0.0
    feasible: bool = True


def evaluate(inst: Instance, route: Route) -> None:
    """Lay the route over its vehicle's timeline and fill its checks (route.feasible: every rule holds)."""
    v, stops = route.v, route.stops
    tt, cc, dd = inst.travel[v], inst.cost[v], inst.distance
    start, end = inst.starts[v], inst.ends[v]
    shift0, shift1 = inst.shift[v]
    path = [start, *stops, end]
    dims = inst.dims
    load = [0.0] * dims
    for node in stops:
        task = inst.tasks[inst.task_of[node]]
        if len(task.nodes) == 1:
            for k in range(dims):
                load[k] += task.delivery[k]
    loads = [tuple(load)]
    dep = [shift0]
    clock = shift0
    ok = True
    travel = distance = 0.0
    cost = inst.fixed[v] if stops else 0.0
    prev = start
    for node in stops:
        leg = tt[prev][node]
        travel += leg
        distance += dd[prev][node]
        cost += cc[prev][node]
        begin = begin_at(inst.windows[node], clock + leg)
        if begin == INF:
            ok = False
            begin = clock + leg
        clock = begin + inst.service[node]
        dep.append(clock)
        task = inst.tasks[inst.task_of[node]]
        if len(task.nodes) == 1:
            load = [load[k] - task.delivery[k] + task.pickup[k] for k in range(dims)]
        else:
            sign = 1.0 if node == task.nodes[0] else -1.0
            load = [load[k] + sign * task.pickup[k] for k in range(dims)]
        loads.append(tuple(load))
        prev = node
    if stops:
        travel += tt[prev][end]
        distance += dd[prev][end]
        cost += cc[prev][end]
        ok = ok and _ok(clock + tt[prev][end], shift1)
    latest = [INF] * (len(path))
    latest[-1] = shift1
    for k in range(len(path) - 2, 0, -1):
        node = path[k]
        limit = latest[k + 1] - tt[node][path[k + 1]] - inst.service[node]
        best = -INF
        wins = inst.windows[node]
        if not wins:
            best = limit
        else:
            for a, b in wins:
                if _ok(a, limit):
                    best = max(best, min(b, limit))
        latest[k] = best
    route.dep, route.latest, route.load = dep, latest, loads
    cap = inst.capacity[v]
    if dims:
        fmax, running = [], loads[0]
        for x in loads:
            running = tuple(max(a, b) for a, b in zip(running, x, strict=True))
            fmax.append(running)
        bmax, running = [loads[-1]] * len(loads), loads[-1]
        for k in range(len(loads) - 1, -1, -1):
            running = tuple(max(a, b) for a, b in zip(running, loads[k], strict=True))
            bmax[k] = running
        route.fmax, route.bmax = fmax, bmax
        if cap is not None and any(m > c + TOL for m, c in zip(fmax[-1], cap, strict=True)):
            ok = False
    route.travel, route.distance, route.cost = travel, distance, cost
    if ok and stops and inst.breaks[v]:  # the checks above without breaks; with them, the timeline's placement
        legs = [tt[a][b] for a, b in zip(path, path[1:], strict=False)]
        inner = path[1:-1]
        where = place_breaks(
            shift0, legs, [inst.windows[x] for x in inner], [inst.service[x] for x in inner], inst.breaks[v], shift1
        )
        ok = where is not None
    ok = ok and len(stops) <= inst.max_tasks[v] and _ok(travel, inst.max_travel[v])
    ok = ok and _ok(distance, inst.max_distance[v])
    route.feasible = ok


@dataclass(frozen=True)
class Insertion:
    delta: float
    route: int
    at: tuple[int, ...]  # positions in the route's stops the task's nodes go to (in the new route)


def _fits_load(cap: tuple[float, ...] | None, a: tuple[float, ...], extra: tuple[float, ...]) -> bool:
    if cap is None:
        return True
    for i in range(len(cap)):
        if a[i] + extra[i] > cap[i] + TOL:
            return False
    return True


def best_insertion(
    inst: Instance,
    route: Route,
    r: int,
    task: Task,
    rng: random.Random | None = None,
    blink: float = 0.0,
    banned: AbstractSet[tuple[int, ...]] = frozenset(),
) -> Insertion | None:
    """The cheapest feasible place for `task` on `route` (None: nowhere), every rule checked in O(1) per
    position (a shipment: per pair of positions, scanning forward from the pickup)."""
    v = route.v
    if v not in task.vehicles or len(route.stops) + len(task.nodes) > inst.max_tasks[v]:
        return None
    tt, cc, dd = inst.travel[v], inst.cost[v], inst.distance
    path = [inst.starts[v], *route.stops, inst.ends[v]]
    cap = inst.capacity[v]
    fixed = inst.fixed[v] if not route.stops else 0.0
    room_t = inst.max_travel[v] - route.travel
    room_d = inst.max_distance[v] - route.distance
    if inst.breaks[v]:
        return _with_breaks(inst, route, task, rng, blink)
    best: Insertion | None = None
    if len(task.nodes) == 1:
        j = task.nodes[0]
        wins, svc = inst.windows[j], inst.service[j]
        for k in range(len(path) - 1):
            a, b = path[k], path[k + 1]
            delta = cc[a][j] + cc[j][b] - cc[a][b] + fixed
            if best is not None and delta >= best.delta:
                continue
            if blink and rng is not None and rng.random() < blink:
                continue
            begin = begin_at(wins, route.dep[k] + tt[a][j])
            if begin == INF or begin + svc + tt[j][b] > route.latest[k + 1] + TOL:
                continue
            if tt[a][j] + tt[j][b] - tt[a][b] > room_t + TOL or dd[a][j] + dd[j][b] - dd[a][b] > room_d + TOL:
                continue
            if cap is not None:
                if task.delivers and not _fits_load(cap, route.fmax[k], task.delivery):
                    continue
                if task.picks and not _fits_load(cap, route.load[k], task.pickup):
                    continue
                if task.picks and k + 1 < len(route.load) and not _fits_load(cap, route.bmax[k + 1], task.pickup):
                    continue
            if (k,) not in banned:
                best = Insertion(delta, 0, (k,))
        return best
    p, d = task.nodes
    amount = task.pickup
    last = len(path) - 1
    for k in range(last):
        a, b = path[k], path[k + 1]
        dp_cost = cc[a][p] + cc[p][b] - cc[a][b] + fixed
        if best is not None and dp_cost >= best.delta:
            continue
        begin_p = begin_at(inst.windows[p], route.dep[k] + tt[a][p])
        if begin_p == INF:
            continue
        dep_p = begin_p + inst.service[p]
        if inst.dims and cap is not None and not _fits_load(cap, route.load[k], amount):
            continue
        # the delivery right after the pickup
        begin_d = begin_at(inst.windows[d], dep_p + tt[p][d])
        if begin_d != INF and _ok(begin_d + inst.service[d] + tt[d][b], route.latest[k + 1]):
            delta = cc[a][p] + cc[p][d] + cc[d][b] - cc[a][b] + fixed
            if (best is None or delta < best.delta) and _ok(tt[a][p] + tt[p][d] + tt[d][b] - tt[a][b], room_t):
                if _ok(dd[a][p] + dd[p][d] + dd[d][b] - dd[a][b], room_d):
                    if (k, k) not in banned:
                        best = Insertion(delta, 0, (k, k))
        # the delivery later: walk the route with the pickup's delay
        t_p = tt[a][p] + tt[p][b] - tt[a][b]
        d_p = dd[a][p] + dd[p][b] - dd[a][b]
        clock = dep_p
        prev = p
        for m in range(k + 1, last):
            node = path[m]
            arrival = clock + tt[prev][node]
            if arrival > route.latest[m] + TOL:
                break
            begin = begin_at(inst.windows[node], arrival)
            if begin == INF:
                break
            clock = begin + inst.service[node]
            if inst.dims and cap is not None and not _fits_load(cap, route.load[m], amount):
                break
            prev = node
            nxt = path[m + 1]
            delta = dp_cost + cc[node][d] + cc[d][nxt] - cc[node][nxt]
            if best is not None and delta >= best.delta:
                continue
            begin_d = begin_at(inst.windows[d], clock + tt[node][d])
            if begin_d == INF or begin_d + inst.service[d] + tt[d][nxt] > route.latest[m + 1] + TOL:
                continue
            if t_p + tt[node][d] + tt[d][nxt] - tt[node][nxt] > room_t + TOL:
                continue
            if d_p + dd[node][d] + dd[d][nxt] - dd[node][nxt] > room_d + TOL:
                continue
            if (k, m) not in banned:
                best = Insertion(delta, 0, (k, m))
    return best


BREAK_TRIES = 4  # places checked with the breaks, cheapest first, before a route with breaks is given up


def _with_breaks(inst: Instance, route: Route, task: Task, rng: random.Random | None, blink: float) -> Insertion | None:
    """A vehicle with breaks: the cheapest places by the O(1) checks (which leave breaks out, so they only
    ever pass too much), each then laid out with its breaks until one holds."""
    saved = inst.breaks[route.v]
    inst.breaks[route.v] = []
    try:
        places = _all_places(inst, route, task, rng, blink)
    finally:
        inst.breaks[route.v] = saved
    for delta, at in sorted(places)[:BREAK_TRIES]:
        trial = Route(route.v, list(route.stops))
        insert(inst, trial, task, at)
        if trial.feasible:
            return Insertion(delta, 0, at)
    return None


def _all_places(
    inst: Instance, route: Route, task: Task, rng: random.Random | None, blink: float
) -> list[tuple[float, tuple[int, ...]]]:
    """Every place that passes the O(1) checks, with its cost (at most a handful per route, cheapest kept)."""
    found: list[tuple[float, tuple[int, ...]]] = []
    banned: set[tuple[int, ...]] = set()
    for _ in range(BREAK_TRIES):
        best = _best_not(inst, route, task, rng, blink, banned)
        if best is None:
            break
        found.append((best.delta, best.at))
        banned.add(best.at)
    return found


def _best_not(
    inst: Instance, route: Route, task: Task, rng: random.Random | None, blink: float, banned: set[tuple[int, ...]]
) -> Insertion | None:
    return best_insertion(inst, route, 0, task, rng, blink, banned)


def insert(inst: Instance, route: Route, task: Task, at: tuple[int, ...]) -> None:
    """Put the task's nodes at `at` (positions in the route before the insertion; a shipment's delivery after
    its pickup) and re-read the route."""
    stops = route.stops
    if len(at) == 1:
        stops.insert(at[0], task.nodes[0])
    else:
        k, m = at
        stops.insert(m, task.nodes[1])
        stops.insert(k, task.nodes[0])
    evaluate(inst, route)


@dataclass
class Solution:
    routes: list[Route]
    unassigned: set[int]  # task indices

    def rank(self, inst: Instance) -> tuple[float, float, float]:
        return (
            sum(inst.tasks[t].priority for t in self.unassigned),
            float(sum(len(inst.tasks[t].nodes) for t in self.unassigned)),
            sum(r.cost for r in self.routes),
        )

    def copy(self) -> Solution:
        routes = []
        for r in self.routes:
            c = Route(r.v, list(r.stops), r.dep, r.latest, r.load, r.fmax, r.bmax, r.travel, r.distance, r.cost)
            routes.append(c)
        return Solution(routes, set(self.unassigned))

    def labels(self, inst: Instance) -> list[list[str]]:
        out = [[inst.fleet.labels[s] for s in r.stops] for r in self.routes]
        while out and not out[-1]:
            out.pop()
        return out


def _order(inst: Instance, pool: Sequence[int], rng: random.Random, how: int) -> list[int]:
    """Which tasks go in first: priority first always; then at random, the farthest, or the most demanding."""
    tasks = inst.tasks
    if how == 0:
        key: Callable[[int], float] = lambda t: rng.random()  # noqa: E731
    elif how == 1:
        key = lambda t: -max(inst.distance[s][tasks[t].nodes[0]] for s in set(inst.starts))  # noqa: E731
    else:
        key = lambda t: -sum(tasks[t].delivery) - sum(tasks[t].pickup)  # noqa: E731
    return sorted(pool, key=lambda t: (-tasks[t].priority, -len(tasks[t].nodes), key(t)))


NEAR_ROUTES = 12  # a task goes to a route serving one of its this many nearest tasks (or an empty one)


def recreate(
    inst: Instance, sol: Solution, pool: Sequence[int], rng: random.Random, how: int, blink: float = 0.0
) -> None:
    """Insert the tasks of `pool` one by one where each costs least (what fits nowhere stays unassigned); with
    many vehicles only the routes near the task are tried, and one empty vehicle of each kind."""
    where: dict[int, int] = {}
    for r, route in enumerate(sol.routes):
        for s in route.stops:
            where[inst.task_of[s]] = r
    every = len(sol.routes) <= 6
    for t in _order(inst, pool, rng, how):
        task = inst.tasks[t]
        best: Insertion | None = None
        tried: set[int] = set()
        if every:
            candidates: Sequence[int] = range(len(sol.routes))
        else:
            near = {where[u] for u in inst.near[t][:NEAR_ROUTES] if u in where}
            candidates = sorted(near | {r for r, route in enumerate(sol.routes) if not route.stops})
        for r in candidates:
            route = sol.routes[r]
            if not route.stops:  # of empty vehicles alike in every field, one is enough to try
                if inst.kind[route.v] in tried:
                    continue
                tried.add(inst.kind[route.v])
            found = best_insertion(inst, route, r, task, rng, blink)
            if found is not None and (best is None or found.delta < best.delta):
                best = Insertion(found.delta, r, found.at)
        if best is None and not every:  # nothing near: every route
            for r, route in enumerate(sol.routes):
                if r not in candidates:
                    found = best_insertion(inst, route, r, task, rng, blink)
                    if found is not None and (best is None or found.delta < best.delta):
                        best = Insertion(found.delta, r, found.at)
        if best is None:
            sol.unassigned.add(t)
        else:
            insert(inst, sol.routes[best.route], task, best.at)
            sol.unassigned.discard(t)
            where[t] = best.route


def regret_construction(inst: Instance, sol: Solution, pool: Sequence[int]) -> None:
    """VROOM-like regret insertion: of the tasks of the highest priority left, the one whose second-best
    vehicle costs most more than its best goes in first, at its best place; a route that changed is re-read
    for every task."""
    left = set(pool)
    table: dict[int, list[Insertion | None]] = {
        t: [best_insertion(inst, route, r, inst.tasks[t]) for r, route in enumerate(sol.routes)] for t in left
    }
    while left:
        top = max(inst.tasks[t].priority for t in left)
        choice: tuple[int, int] | None = None
        choice_key = -INF
        for t in left:
            if inst.tasks[t].priority < top:
                continue
            found = sorted((i.delta, r) for r, i in enumerate(table[t]) if i is not None)
            if not found:
                continue
            second = found[1][0] if len(found) > 1 else found[0][0] * 3 + 1e6
            key = second - found[0][0]
            if choice is None or key > choice_key:
                choice, choice_key = (t, found[0][1]), key
        if choice is None:  # no task of this priority fits anywhere: they stay out
            left -= {t for t in left if inst.tasks[t].priority >= top}
            continue
        t, r = choice
        found_at = table[t][r]
        assert found_at is not None
        insert(inst, sol.routes[r], inst.tasks[t], found_at.at)
        left.discard(t)
        sol.unassigned.discard(t)
        for u in left:
            table[u][r] = best_insertion(inst, sol.routes[r], r, inst.tasks[u])


def ruin(inst: Instance, sol: Solution, rng: random.Random, most: int) -> list[int]:
    """Remove a cluster of nearby served tasks (or strings of them from the routes they are on)."""
    served = [t for t in range(len(inst.tasks)) if t not in sol.unassigned]
    if not served:
        return []
    size = rng.randint(1, max(1, most))
    seed = rng.choice(served)
    removed: list[int] = []
    where = {}
    for r, route in enumerate(sol.routes):
        for s in route.stops:
            where[inst.task_of[s]] = r
    used = [r for r, route in enumerate(sol.routes) if route.stops]
    if rng.random() < ROUTE_RUIN and len(used) > 1:  # a whole route: its vehicle may stay home
        r = rng.choice(used)
        removed = list(dict.fromkeys(inst.task_of[s] for s in sol.routes[r].stops))
    elif rng.random() < 0.5:  # the seed's nearest served neighbours
        removed = [seed]
        for t in inst.near[seed]:
            if len(removed) >= size:
                break
            if t in where:
                removed.append(t)
    else:  # strings: a run of consecutive tasks on the routes of the seed's neighbours
        routes_done: set[int] = set()
        for t in [seed, *inst.near[seed]]:
            if len(removed) >= size or len(routes_done) >= 3:
                break
            on = where.get(t)
            if on is None or on in routes_done:
                continue
            routes_done.add(on)
            stops = sol.routes[on].stops
            tasks_on = list(dict.fromkeys(inst.task_of[s] for s in stops))
            at = tasks_on.index(t)
            length = rng.randint(1, max(1, min(len(tasks_on), size - len(removed), 10)))
            begin = max(0, min(at - rng.randint(0, length - 1), len(tasks_on) - length))
            removed += tasks_on[begin : begin + length]
    gone = {n for t in removed for n in inst.tasks[t].nodes}
    touched = {where[t] for t in removed}
    for r in touched:
        route = sol.routes[r]
        route.stops = [s for s in route.stops if s not in gone]
        evaluate(inst, route)
    return removed


def searchable(problem: Compiled) -> bool:
    """Everything this search models: fleet problems whose shipment ends carry no job amounts of their own."""
    fleet = problem.fleet
    if fleet is None or not problem.spec.routes.unassigned_allowed:
        return False
    ends = [problem.index_of[s] for s in fleet.partner]
    return not (fleet.delivery[ends].any() or fleet.pickup[ends].any())


def improving(
    problem: Compiled,
    deadline: float,
    seed: int = 0,
    should_stop: Callable[[], bool] = lambda: False,
    start: Sequence[Sequence[str]] | None = None,
) -> Iterator[list[list[str]]]:
    """Better and better routes until `deadline` (time.monotonic()): the construction's, then ruin and recreate's
    improvements at most one per YIELD_GAP_S (each is verified and stored), and the best at the end. With the
    compiled search built, that one (`improving_native`, which also starts from `start`, an earlier answer,
    where that is better than its own construction)."""
    if native is not None:
        yield from improving_native(problem, deadline, seed, should_stop, start)
        return
    inst = instance(problem)
    rng = random.Random(seed)
    vehicles = len(inst.fleet.vehicles)
    allowed = [t for t, task in enumerate(inst.tasks) if task.vehicles]

    def empty() -> Solution:
        routes = [Route(v) for v in range(vehicles)]
        for r in routes:
            evaluate(inst, r)
        return Solution(routes, set(range(len(inst.tasks))))

    best = empty()
    regret_construction(inst, best, allowed)
    for how in (0, 1, 2):
        trial = empty()
        recreate(inst, trial, allowed, rng, how)
        if trial.rank(inst) < best.rank(inst):
            best = trial
    yield best.labels(inst)
    shown, last = best.rank(inst), time.monotonic()
    current = best.copy()
    total = max(1, len(allowed))
    most = max(FEWEST_REMOVED, min(MOST_REMOVED, total // 3))
    temperature = TEMPERATURE * current.rank(inst)[2] / total
    begun = time.monotonic()
    span = max(1e-3, deadline - begun)
    while (now := time.monotonic()) < deadline and not should_stop():
        trial = current.copy()
        removed = ruin(inst, trial, rng, most)
        pool = sorted(set(removed) | (trial.unassigned & set(allowed)))
        recreate(inst, trial, pool, rng, rng.randint(0, 2), blink=BLINK)
        mine, theirs = trial.rank(inst), current.rank(inst)
        heat = temperature * max(0.0, 1.0 - (now - begun) / span)
        if mine[:2] < theirs[:2] or (
            mine[:2] == theirs[:2] and mine[2] < theirs[2] - heat * math.log(max(1e-12, rng.random()))
        ):
            current = trial
            if mine < best.rank(inst):
                best = current.copy()
                if now - last >= YIELD_GAP_S:
                    shown, last = best.rank(inst), now
                    yield best.labels(inst)
    if best.rank(inst) != shown:
        yield best.labels(inst)


# ---------------------------------------------------------------- the compiled search (app/solve/_fleetc.c)

NEIGHBOURS = 100  # each task's nearest tasks the ruin walks (and the first ten the moves between routes try)
SLICE_S = 0.1  # one call of the compiled loop: progress, cancellation and yields come between calls
# The annealing's temperature, as a share of the construction's cost per task: from START to END, falling
# geometrically over the time.
TEMPERATURE_START = 2.0
TEMPERATURE_END = 0.02

I32 = np.int32
F64 = np.float64


def native_arrays(inst: Instance) -> tuple[Any, ...]:
    """The instance as the flat arrays the compiled search reads (their order: _fleetc.c, py_new)."""
    fleet, n = inst.fleet, inst.n
    size = n + 1
    vehicles = len(fleet.vehicles)
    dims = inst.dims
    travel_kinds: dict[int, int] = {}
    cost_kinds: dict[int, int] = {}
    travel_rows: list[np.ndarray] = []
    cost_rows: list[np.ndarray] = []
    tkind: list[int] = []
    ckind: list[int] = []
    for v in range(vehicles):
        for matrix, kinds, rows, out in (
            (inst.travel[v], travel_kinds, travel_rows, tkind),
            (inst.cost[v], cost_kinds, cost_rows, ckind),
        ):
            if id(matrix) not in kinds:
                kinds[id(matrix)] = len(rows)
                rows.append(np.asarray(matrix, dtype=F64))
            out.append(kinds[id(matrix)])
    brk_first: list[int] = []
    brk_count: list[int] = []
    brk_wfirst: list[int] = []
    brk_wcount: list[int] = []
    brk_dur: list[float] = []
    brk_wa: list[float] = []
    brk_wb: list[float] = []
    for v in range(vehicles):
        brk_first.append(len(brk_dur))
        brk_count.append(len(inst.breaks[v]))
        for windows, duration in inst.breaks[v]:
            brk_dur.append(duration)
            brk_wfirst.append(len(brk_wa))
            brk_wcount.append(len(windows))
            brk_wa += [a for a, _ in windows]
            brk_wb += [b for _, b in windows]
    win_first: list[int] = []
    win_count: list[int] = []
    win_a: list[float] = []
    win_b: list[float] = []
    for x in range(size):
        windows = inst.windows[x]
        win_first.append(len(win_a))
        win_count.append(len(windows))
        win_a += [a for a, _ in windows]
        win_b += [b for _, b in windows]
    change = np.zeros((size, dims))
    init = np.zeros((size, dims))
    kind = np.zeros(size, dtype=I32)
    partner = np.full(size, -1, dtype=I32)
    task_of = np.full(size, -1, dtype=I32)
    tasks = len(inst.tasks)
    tnode = np.full((tasks, 2), -1, dtype=I32)
    allowed = np.zeros((tasks, vehicles), dtype=np.uint8)
    starts = sorted(set(inst.starts))
    far = np.zeros(tasks)
    demand = np.zeros(tasks)
    for t, task in enumerate(inst.tasks):
        allowed[t, list(task.vehicles)] = 1
        far[t] = max(inst.distance[s][task.nodes[0]] for s in starts)
        demand[t] = sum(task.delivery) + sum(task.pickup)
        if len(task.nodes) == 1:
            (j,) = task.nodes
            kind[j] = 1
            init[j] = task.delivery
            change[j] = np.asarray(task.pickup) - np.asarray(task.delivery)
            tnode[t, 0] = j
        else:
            p, d = task.nodes
            kind[p], kind[d] = 2, 3
            partner[p], partner[d] = d, p
            change[p], change[d] = task.pickup, -np.asarray(task.pickup)
            tnode[t] = (p, d)
        for x in task.nodes:
            task_of[x] = t
    k = min(NEIGHBOURS, max(0, tasks - 1))
    near = np.full((tasks, k), -1, dtype=I32)
    for t in range(tasks):
        row = inst.near[t][:k]
        near[t, : len(row)] = row
    cap = np.array([c if c is not None else (INF,) * dims for c in inst.capacity], dtype=F64).reshape(vehicles, dims)

    def f(values: Any) -> bytes:
        return np.ascontiguousarray(values, dtype=F64).tobytes()

    def i(values: Any) -> bytes:
        return np.ascontiguousarray(values, dtype=I32).tobytes()

    return (
        n,
        vehicles,
        dims,
        tasks,
        k,
        len(travel_rows),
        len(cost_rows),
        f(np.stack(travel_rows)),
        f(np.stack(cost_rows)),
        f(inst.distance),
        i(tkind),
        i(ckind),
        i(inst.starts),
        i(inst.ends),
        i([min(m, 1 << 30) for m in inst.max_tasks]),
        i(inst.kind),
        f([s[0] for s in inst.shift]),
        f([s[1] for s in inst.shift]),
        f(cap),
        f(inst.max_travel),
        f(inst.max_distance),
        f(inst.fixed),
        i(brk_first),
        i(brk_count),
        f(brk_dur),
        i(brk_wfirst),
        i(brk_wcount),
        f(brk_wa),
        f(brk_wb),
        f(inst.service),
        i(win_first),
        i(win_count),
        f(win_a),
        f(win_b),
        f(change),
        f(init),
        i(kind),
        i(partner),
        i(task_of),
        i(tnode),
        f([task.priority for task in inst.tasks]),
        f(far),
        f(demand),
        allowed.tobytes(),
        i(near),
    )


class NativeSearch:
    """The compiled search's state over one problem: routes in and out as node indices per vehicle."""

    def __init__(self, inst: Instance, seed: int = 0) -> None:
        assert native is not None
        self.inst = inst
        self.state = native.new(native_arrays(inst), seed & 0xFFFFFFFFFFFFFFFF)

    def construct(self) -> None:
        assert native is not None
        native.construct(self.state)

    def load(self, routes: Sequence[Sequence[int]]) -> bool:
        """Make `routes` (node indices, one list per vehicle, fewer lists: the rest empty) the current
        solution; False when one breaks a rule."""
        assert native is not None
        vehicles = len(self.inst.fleet.vehicles)
        rows = [list(r) for r in routes] + [[] for _ in range(vehicles - len(routes))]
        lens = np.array([len(r) for r in rows], dtype=I32)
        stops = np.array([x for r in rows for x in r], dtype=I32)
        return bool(native.load(self.state, lens.tobytes(), stops.tobytes()))

    def routes(self, best: bool = True) -> list[list[int]]:
        assert native is not None
        lens_b, stops_b = native.routes(self.state, best)
        lens = np.frombuffer(lens_b, dtype=I32)
        stops = np.frombuffer(stops_b, dtype=I32)
        out, at = [], 0
        for count in lens:
            out.append([int(x) for x in stops[at : at + count]])
            at += int(count)
        return out

    def rank(self, best: bool = True) -> tuple[float, float, float]:
        assert native is not None
        found: tuple[float, float, float] = native.rank(self.state, best)
        return found

    def run(self, seconds: float, t0: float, t1: float, steps: int = 0) -> tuple[bool, int]:
        """Anneal for `seconds` from temperature t0 down to t1 (or for `steps` steps: a seed repeats exactly);
        (whether the best improved, steps made)."""
        assert native is not None
        improved, iterations = native.run(self.state, seconds, t0, t1, steps)
        return bool(improved), int(iterations)

    def descend(self, moves: int) -> float:
        """The local search alone with the moves of `moves` (the MOVE_* bits) to a local optimum: the cost
        it saved."""
        assert native is not None
        return float(native.descend(self.state, moves))

    def labels(self, best: bool = True) -> list[list[str]]:
        out = [[self.inst.fleet.labels[x] for x in r] for r in self.routes(best)]
        while out and not out[-1]:
            out.pop()
        return out


def improving_native(
    problem: Compiled,
    deadline: float,
    seed: int = 0,
    should_stop: Callable[[], bool] = lambda: False,
    start: Sequence[Sequence[str]] | None = None,
) -> Iterator[list[list[str]]]:
    """`improving` with the compiled search: its construction (or `start`, routes per vehicle by label, where
    those hold and rank better), then annealing over ruin and recreate in slices of SLICE_S until `deadline`,
    an improvement yielded at most once per YIELD_GAP_S."""
    inst = instance(problem)
    search = NativeSearch(inst, seed)
    search.construct()
    if start is not None and all(s in problem.index_of for r in start for s in r):
        built, rank = search.routes(best=False), search.rank(best=False)
        given = [[problem.index_of[s] for s in r] for r in start]
        if search.load(given) and search.rank(best=False) >= rank:
            search.load(built)  # the construction is at least as good: the annealing goes on from it
    yield search.labels()
    shown, last = search.rank(), time.monotonic()
    begun = time.monotonic()
    span = max(1e-3, deadline - begun)
    served = max(1, sum(len(r) for r in search.routes()))
    per_task = max(1e-9, search.rank()[2] / served)
    t_start, t_end = TEMPERATURE_START * per_task, TEMPERATURE_END * per_task
    while (now := time.monotonic()) < deadline and not should_stop():
        seconds = min(SLICE_S, deadline - now)
        a, b = (now - begun) / span, (now + seconds - begun) / span
        ratio = t_end / t_start
        search.run(seconds, t_start * ratio**a, t_start * ratio**b)
        rank = search.rank()
        if rank != shown and time.monotonic() - last >= YIELD_GAP_S:
            shown, last = rank, time.monotonic()
            yield search.labels()
    if search.rank() != shown:
        yield search.labels()
