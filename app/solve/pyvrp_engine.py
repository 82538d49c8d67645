"""PyVRP's iterated local search behind the Generator shape, for the specs it represents faithfully.

Covered: total distance (plus the prizes of skipped optional stops); capacity, max stops per route (a second
load dimension, one unit per stop), max route length (VehicleType.max_distance), time windows (durations =
the verifier's travel times: distance / speed, or the road engine's seconds), one stop per group (mutually
exclusive ClientGroups); one depot or a depot per route, open ends (a dummy end depot every stop reaches at
distance 0); a free route count, or a fixed one when empty routes are allowed (or there is one route, which a
required stop keeps non-empty). Everything else is declined:
PyVRP cannot force routes to be non-empty, order stops across routes, pin a stop to a route or pick exactly k.

PyVRP works on integers, so distances, times and loads share one scale: the smallest power of ten that makes
them whole (1 for TSPLIB/CVRPLIB, 10 for Solomon's one-decimal convention); data that is not whole at 1000 is
rounded up (limits down) at a resolution of about 1e-6 of the longest distance, so the integer model is never
looser than the verifier. One scale for all, because PyVRP's penalty per unit of excess load or time warp is
capped (at 1e5): loads left at 1 beside distances scaled by 1e4 were overloaded rather than penalised.
The ILS loop is PyVRP's own, driven here so that every new best is yielded as it is found, the budget's stop
flag is honoured between iterations, and a feasible incumbent can seed the search.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import pyvrp
from numpy.typing import ArrayLike
from pyvrp import PenaltyManager, RandomNumberGenerator, Solution, SolveParams
from pyvrp.exceptions import PenaltyBoundWarning
from pyvrp.RingBuffer import RingBuffer
from pyvrp.search import LocalSearch, PerturbationManager, compute_neighbours

from app.problem.constraints import Capacity, MaxRouteLength, MaxStopsPerRoute, OnePerGroup, TimeWindows
from app.problem.magnitudes import MAX_COUNT
from app.problem.spec import Objective
from app.solve.types import FLEET_REASON, Budget, Candidate, Proposal, Traits, spaced
from app.verify import Compiled, travel_times
from app.verify.rules import Rules, fleet_of, rules_of

MAX_LOCATIONS = 3000  # two int64 matrices of 3000^2 are 144 MB; larger pure tours go to the TSP engine
EXACT_SCALES = (1, 10, 100, 1000)
RESOLUTION = 1e6  # inexact data: the largest value becomes about this many integer units
TOL = 1e-6
BIG = int(np.iinfo(np.int64).max)
SAFE_INT = 2.0**62  # sums of scaled values stay below this, with headroom for a penalty term
SUPPORTED_KINDS = frozenset({Capacity, MaxRouteLength, MaxStopsPerRoute, TimeWindows, OnePerGroup})


# --- integer scaling (shared with the OR-Tools engine) -------------------------------------------------


def power_scale(*arrays: ArrayLike, basis: ArrayLike | None = None) -> int:
    """The smallest power of ten (up to 1000) making every finite value whole; else about RESOLUTION units
    on the largest value of `basis` (default: of all), so rounding moves a route by a relative 1e-6 at most."""
    finite = [a[np.isfinite(a)] for a in (np.asarray(x, dtype=float).ravel() for x in arrays)]
    finite = [a for a in finite if a.size]
    if not finite:
        return 1
    largest = max(float(np.abs(a).max(initial=0.0)) for a in finite)
    for scale in EXACT_SCALES:
        if all(_whole(a, scale) for a in finite):
            return within_int64(scale, largest)
    pool = finite if basis is None else [np.asarray(basis, dtype=float).ravel()]
    top = max(float(np.abs(a[np.isfinite(a)]).max(initial=0.0)) for a in pool)
    return within_int64(int(10 ** min(9, max(3, math.ceil(math.log10(RESOLUTION / max(top, 1e-9)))))), largest)


def within_int64(scale: int, largest: float) -> int:
    """`scale`, or the largest power of ten below it at which a route of MAX_COUNT legs of `largest` each
    still sums inside int64 (PyVRP and OR-Tools add them without an overflow check: values above 9.2e18
    wrapped and one search never returned). Rounding stays conservative at any scale (costs up, limits down).
    ProblemSpec's bounds keep scale 1 always safe; past them this refuses rather than wrap."""
    room = SAFE_INT / (max(largest, 1e-300) * (MAX_COUNT + 1))
    if room < 1:
        raise ValueError(f"a value of {largest:g} is too large for exact integer arithmetic")
    while scale > room:
        scale //= 10
    return scale


def _whole(values: np.ndarray, scale: int) -> bool:
    """Every value times `scale` within TOL of an integer (np.allclose's checks cost 90 ms on 1,000 stops)."""
    scaled = values * scale
    return float(np.abs(scaled - np.rint(scaled)).max(initial=0.0)) <= TOL


def up(values: np.ndarray | float, scale: int) -> np.ndarray:
    """Scaled and rounded up (exact values stay exact): costs and times are never under-estimated."""
    scaled: np.ndarray = np.ceil(np.asarray(values, dtype=float) * scale - TOL).astype(np.int64)
    return scaled


def down(value: float, scale: int) -> int:
    """A limit scaled and rounded down: the integer model is never looser than the verifier."""
    return int(math.floor(value * scale + TOL))


@dataclass(frozen=True)
class IntTimes:
    """Time windows as integers from the common start time: travel times, service, windows, end_by."""

    scale: int
    travel: np.ndarray  # (n, n) int64
    service: np.ndarray  # (n,) int64
    early: np.ndarray  # (n,) int64, 0 without a window
    late: np.ndarray  # (n,) int64, `horizon` without a window
    end_by: int | None  # latest return to a (closed) end depot
    horizon: int  # beyond any schedule the data allows


def _time_data(problem: Compiled, tw: TimeWindows) -> tuple[np.ndarray, list[tuple[float, float] | None], float | None]:
    """Travel times, windows and end_by relative to the common start time, in the spec's units."""
    wins = [(w[0] - tw.start_time, w[1] - tw.start_time) if w is not None else None for w in problem.windows]
    end_f = tw.end_by - tw.start_time if tw.end_by is not None else None
    return travel_times(problem, tw), wins, end_f


def time_values(problem: Compiled, tw: TimeWindows) -> list[np.ndarray]:
    """Every number of a time-window rule, for choosing a scale."""
    travel_f, wins, end_f = _time_data(problem, tw)
    finite = np.array([v for w in wins if w is not None for v in w] + ([end_f] if end_f is not None else []))
    return [travel_f, problem.service_time, finite]


def int_times(problem: Compiled, tw: TimeWindows, scale: int | None = None) -> IntTimes:
    """Scale a time-window rule's data; starts are 0 = tw.start_time, windows before it are clipped."""
    travel_f, wins, end_f = _time_data(problem, tw)
    if scale is None:
        scale = power_scale(*time_values(problem, tw))
    travel = up(travel_f, scale)
    service = up(problem.service_time, scale)
    span = int(travel.max(initial=0)) * (len(travel) + 1) + int(service.sum()) + 1
    latest = max([down(w[1], scale) for w in wins if w is not None] + [0])
    horizon = max(span + latest, down(end_f, scale) if end_f is not None else 0) + 1
    early = np.zeros(len(wins), dtype=np.int64)
    late = np.full(len(wins), horizon, dtype=np.int64)
    for i, w in enumerate(wins):
        if w is not None:
            early[i] = max(0, int(up(w[0], scale)))
            late[i] = max(int(early[i]), down(w[1], scale))
    end_by = max(0, down(end_f, scale)) if end_f is not None else None
    return IntTimes(scale, travel, service, early, late, end_by, horizon)


def single_window(rules: Rules) -> TimeWindows | Literal[False] | None:
    """The one time-window rule (None without any); False when several differing rules are given."""
    if not rules.windows:
        return None
    first = rules.windows[0]
    return first if all(w == first for w in rules.windows[1:]) else False


def disjoint_groups(problem: Compiled, rules: Rules) -> bool:
    """Groups a solver can model: stops only, no label twice in or across groups."""
    seen: set[str] = set()
    for group in rules.groups:
        for label in group:
            if label in seen or label in problem.depots:
                return False
            seen.add(label)
    return True


def has_required_visit(problem: Compiled, rules: Rules) -> bool:
    """A stop or a group must be visited, so a lone route or a free count's first route cannot be empty."""
    return bool(rules.groups) or any(s not in problem.optional for s in problem.stops)


def model_size_reason(problem: Compiled, rules: Rules, max_locations: int) -> str | None:
    """What keeps either integer-model engine (PyVRP, OR-Tools) from this spec whatever its rules: too many
    locations for dense matrices, nothing to visit, several window clocks, or groups no model can hold."""
    if len(problem.spec.locations) + 1 > max_locations:
        return f"more than {max_locations - 1} locations"
    if not problem.stops:
        return "no stops"
    if single_window(rules) is False:
        return "several different time-window rules"
    if not disjoint_groups(problem, rules):
        return "overlapping groups"
    return None


def route_count_reason(problem: Compiled, rules: Rules) -> str | None:
    """Why the route count is out of reach of a solver that cannot force a route to be used, or None."""
    routes = problem.spec.routes
    required = has_required_visit(problem, rules)
    if routes.count is not None:
        if routes.empty_allowed:
            return None
        if routes.count == 1 and required:
            return None
        return "a fixed number of routes with none empty"
    if routes.min_count >= 2:
        return "at least two non-empty routes"
    if routes.min_count == 1 and not required:
        return "a non-empty route with every stop optional"
    return None


# --- the PyVRP model -----------------------------------------------------------------------------------


def why_not(problem: Compiled) -> str | None:
    """What PyVRP cannot represent in this spec, or None when it can."""
    spec = problem.spec
    if problem.fleet is not None:
        return FLEET_REASON
    if spec.objective is not Objective.total_distance:
        return f"objective {spec.objective.value}"
    other = sorted({c.kind for c in spec.constraints if type(c) not in SUPPORTED_KINDS})
    if other:
        return "constraints " + ", ".join(other)
    rules = rules_of(problem)
    return model_size_reason(problem, rules, MAX_LOCATIONS) or route_count_reason(problem, rules)


@dataclass
class PyVRPModel:
    """The ProblemData and how its clients and vehicle types map back to stop labels and route slots."""

    data: pyvrp.ProblemData
    client_labels: list[str]  # pyvrp client index -> stop label
    client_of: dict[str, int]
    type_slots: list[list[int]]  # vehicle type -> route slots it fills, in order ([] for shared ends)
    slot_type: list[int]  # route slot -> vehicle type (shared ends: one entry)
    slots: int  # route slots to list (0: list the non-empty routes only)

    def routes(self, solution: Solution) -> list[list[str]]:
        """Stop labels per route: slot order for per-route ends (trailing empties dropped), else used routes."""
        found: list[tuple[int, list[str]]] = []
        for route in solution.routes():
            labels = [self.client_labels[a.idx] for a in route.schedule() if a.is_client()]
            if labels:
                found.append((route.vehicle_type(), labels))
        if not self.slots:
            return [labels for _, labels in found]
        out: list[list[str]] = [[] for _ in range(self.slots)]
        free = [list(s) for s in self.type_slots]
        for vtype, labels in found:
            out[free[vtype].pop(0)] = labels
        while out and not out[-1]:
            out.pop()
        return out

    def solution(self, routes: Sequence[Sequence[str]]) -> Solution | None:
        """A PyVRP solution for label routes (an incumbent), or None when they do not fit the model."""
        if any(s not in self.client_of for r in routes for s in r):
            return None
        if self.slots and len(routes) > self.slots:
            return None
        made = []
        for i, stops in enumerate(routes):
            if stops:
                vtype = self.slot_type[i] if self.slots else 0
                made.append(pyvrp.Route(self.data, [self.client_of[s] for s in stops], vtype))
        try:
            return Solution(self.data, made)
        except (ValueError, IndexError, RuntimeError):
            return None


def build_model(problem: Compiled) -> PyVRPModel:
    """ProblemData for a supported spec: every spec location, plus a dummy end depot when a route is open."""
    spec, rules, fleet = problem.spec, rules_of(problem), fleet_of(problem)
    n = len(spec.locations)
    slots = spec.route_slots() if spec.routes.each is not None else 1
    ends = [(fleet.start(r), fleet.end(r)) for r in range(slots)]
    open_end = any(e is None for _, e in ends)
    size = n + 1 if open_end else n
    tw = single_window(rules)
    scale = common_scale(problem, rules, tw if isinstance(tw, TimeWindows) else None)
    dist = _pad(up(problem.matrix, scale), size)
    times = int_times(problem, tw, scale) if isinstance(tw, TimeWindows) else None
    dur = _pad(times.travel, size) if times is not None else np.zeros((size, size), dtype=np.int64)

    depot_labels = spec.depot_labels()
    depot_no = {label: i for i, label in enumerate(depot_labels)}
    depots = [pyvrp.Depot(location=problem.index_of[d]) for d in depot_labels]
    if open_end:
        depots.append(pyvrp.Depot(location=n))
    clients, labels = _clients(problem, rules, scale, times)
    groups = _groups(problem, rules, labels)
    caps = _capacities(problem, rules, scale)
    types, type_slots, slot_type = _vehicle_types(problem, ends, depot_no, len(depots) - 1, caps, rules, scale, times)
    locations = [pyvrp.Location(x=loc.x or 0.0, y=loc.y or 0.0) for loc in spec.locations]
    if open_end:
        locations.append(pyvrp.Location(x=0.0, y=0.0))
    data = pyvrp.ProblemData(
        locations=locations,
        clients=clients,
        depots=depots,
        vehicle_types=types,
        distance_matrices=[dist],  # type: ignore[list-item]  # pyvrp's stub spells the shape `int`
        duration_matrices=[dur],  # type: ignore[list-item]
        groups=groups,
    )
    return PyVRPModel(
        data=data,
        client_labels=labels,
        client_of={s: i for i, s in enumerate(labels)},
        type_slots=type_slots,
        slot_type=slot_type,
        slots=slots if spec.routes.each is not None else 0,
    )


def distance_values(problem: Compiled, rules: Rules) -> list[np.ndarray]:
    """Distances, prizes and the length limit, for choosing a scale."""
    prizes = np.array([loc.prize for loc in problem.spec.locations if loc.prize is not None])
    return [problem.matrix, prizes, np.array([rules.max_length] if rules.max_length is not None else [])]


def common_scale(problem: Compiled, rules: Rules, tw: TimeWindows | None) -> int:
    """One scale for distances, times and loads: PyVRP's penalties per unit of excess load or time warp are
    bounded (0.1 to 1e5), so every dimension must grow with the distances for the penalties to bite."""
    arrays = distance_values(problem, rules) + load_values(problem, rules)
    return power_scale(*arrays, *(time_values(problem, tw) if tw is not None else []), basis=problem.matrix)


def _pad(matrix: np.ndarray, size: int) -> np.ndarray:
    """The matrix with a dummy end location (row/column of zeros) when `size` asks for one; zero diagonal."""
    n = len(matrix)
    out = np.zeros((size, size), dtype=np.int64)
    out[:n, :n] = matrix
    np.fill_diagonal(out, 0)
    return out


def load_values(problem: Compiled, rules: Rules) -> list[np.ndarray]:
    """Demands and the capacity, for choosing a scale."""
    return [problem.demand, np.array([rules.capacity])] if rules.capacity is not None else []


def loads(problem: Compiled, rules: Rules, scale: int | None = None) -> tuple[np.ndarray | None, int | None]:
    """Integer demands per location and the integer capacity (None without a capacity rule)."""
    if rules.capacity is None:
        return None, None
    if scale is None:
        scale = power_scale(*load_values(problem, rules))
    return up(problem.demand, scale), down(rules.capacity, scale)


def _capacities(problem: Compiled, rules: Rules, scale: int) -> list[int]:
    _, cap = loads(problem, rules, scale)
    out = [cap] if cap is not None else []
    if rules.max_stops is not None:
        out.append(rules.max_stops * scale)  # each stop delivers `scale`: a unit as heavy as the distances
    return out


def _clients(
    problem: Compiled, rules: Rules, scale: int, times: IntTimes | None
) -> tuple[list[pyvrp.Client], list[str]]:
    demand, _ = loads(problem, rules, scale)
    group_of = {label: g for g, group in enumerate(rules.groups) for label in group}
    clients = []
    for label in problem.stops:
        i = problem.index_of[label]
        delivery = ([int(demand[i])] if demand is not None else []) + ([scale] if rules.max_stops is not None else [])
        prize = problem.spec.locations[i].prize
        optional = label in problem.optional
        window: dict[str, Any] = {}
        if times is not None:
            window = {
                "service_duration": int(times.service[i]),
                "tw_early": int(times.early[i]),
                "tw_late": int(times.late[i]),
            }
        clients.append(
            pyvrp.Client(
                location=i,
                delivery=delivery,
                prize=int(up(prize, scale)) if prize is not None and optional else 0,
                required=not optional,
                group=group_of.get(label),
                **window,
            )
        )
    return clients, list(problem.stops)


def _groups(problem: Compiled, rules: Rules, labels: list[str]) -> list[pyvrp.ClientGroup]:
    index = {s: i for i, s in enumerate(labels)}
    return [pyvrp.ClientGroup([index[s] for s in group], required=True) for group in rules.groups]


def _vehicle_types(
    problem: Compiled,
    ends: list[tuple[str, str | None]],
    depot_no: dict[str, int],
    dummy: int,
    caps: list[int],
    rules: Rules,
    scale: int,
    times: IntTimes | None,
) -> tuple[list[pyvrp.VehicleType], list[list[int]], list[int]]:
    """One vehicle type per distinct (start, end) of the route slots, with as many vehicles as slots."""
    routes = problem.spec.routes
    by_ends: dict[tuple[str, str | None], list[int]] = {}
    for slot, pair in enumerate(ends):
        by_ends.setdefault(pair, []).append(slot)
    if routes.each is None:
        upper = routes.upper_count
        count = upper if upper is not None else len(problem.stops)
        by_ends = {ends[0]: list(range(max(1, min(count, len(problem.stops)))))}
    types, type_slots, slot_type = [], [], [0] * len(ends)
    for t, ((start, end), slots) in enumerate(by_ends.items()):
        extra: dict[str, Any] = {}
        if rules.max_length is not None:
            extra["max_distance"] = down(rules.max_length, scale)
        if times is not None and times.end_by is not None and end is not None:
            extra["tw_late"] = times.end_by
        types.append(
            pyvrp.VehicleType(
                num_available=len(slots),
                capacity=caps,
                start_depot=depot_no[start],
                end_depot=depot_no[end] if end is not None else dummy,
                **extra,
            )
        )
        type_slots.append(slots)
        for s in slots:
            if s < len(slot_type):
                slot_type[s] = t
    return types, type_slots, slot_type


# --- the search fleet ----------------------------------------------------------------------------------


# Spare vehicles let PyVRP's search drift: with the k + 4 of a CVRPLIB X fleet it settles on k + 1 routes where
# the best known use k. One spare vehicle over the bin-packing count keeps room to repair overloads without
# that drift: measured at 5 s (3-6 seeds, one process) X-n200-k36 0.81 % against 2.20 % (36 routes, not 37),
# X-n101-k25 0.16 % against 0.70 %, X-n303-k21 1.39 % against 1.64 %, X-n502-k39 0.36 % against 0.50 %,
# X-n1001-k43 4.74 % against 5.09 %, X-n157-k13 the same; with no spare (k vehicles) X-n101-k25 fell to 13 %.
# It needs time to repair loads before it pays: at 1 s it won up to 200 stops (X-n101-k25 0.20 % against
# 1.28 %, X-n200-k36 1.83 % against 2.40 %) and lost from 300 (X-n303-k21 2.95 % against 2.53 %, X-n502-k39
# 1.78 % against 1.27 %, X-n1001-k43 10.9 % against 9.5 %), so it applies from SPARE_FLEET_S_PER_STOP of the
# budget per stop (every run above on the winning side of it). And a fleet bound by loads alone can be wrong
# where distances favour more routes (far clusters each over half a load), so it is the twin's hedge: one
# search with it, one with the whole fleet (PyVRPGenerator.spare_fleet).
SPARE_FLEET_S_PER_STOP = 0.004


def load_bound(data: pyvrp.ProblemData) -> tuple[np.ndarray, list[int]] | None:
    """(demand per client and dimension, capacities) when the model is one vehicle type from one depot whose
    only limits are loads, every client required and each fitting a vehicle; else None."""
    if data.num_vehicle_types != 1 or data.num_depots != 1 or data.num_groups:
        return None
    vt = data.vehicle_type(0)
    clients = data.clients()
    if not vt.capacity or vt.max_distance < BIG or vt.tw_late < BIG or any(not c.required for c in clients):
        return None
    if any(c.tw_early > 0 or c.tw_late < BIG for c in clients):
        return None
    caps = list(vt.capacity)
    demand = np.array([list(c.delivery) for c in clients], dtype=np.int64).reshape(len(clients), len(caps))
    if min(caps) <= 0 or (demand > np.array(caps)).any():
        return None
    return demand, caps


def packing_fleet(data: pyvrp.ProblemData) -> int | None:
    """Vehicles a load-bound search needs: one more than the load lower bound (each dimension's total over its
    capacity), or first-fit decreasing's count if that is more, so a packing of the loads always fits; None
    unless the model is one vehicle type of free count whose only limits are loads (load_bound)."""
    found = load_bound(data)
    if found is None:
        return None
    demand, caps = found
    bound = max(math.ceil(int(demand[:, d].sum()) / caps[d]) for d in range(len(caps)))
    return max(bound + 1, first_fit_decreasing(demand, caps))


def first_fit_decreasing(demand: np.ndarray, caps: Sequence[int]) -> int:
    """Bins first-fit decreasing needs (by the first dimension, every dimension checked), on plain ints: a
    numpy call per item and bin took 0.2 s for 1,000 stops (this takes 40 ms)."""
    bins: list[list[int]] = []
    for item in demand[np.argsort(-demand[:, 0], kind="stable")].tolist():
        for used in bins:
            if all(u + x <= c for u, x, c in zip(used, item, caps, strict=True)):
                for d, x in enumerate(item):
                    used[d] += x
                break
        else:
            bins.append(list(item))
    return len(bins)


def spare_fleet_pays(seconds: float, stops: int) -> bool:
    """Whether a search this long over this many stops has the time to gain from the spare-one fleet."""
    return seconds >= SPARE_FLEET_S_PER_STOP * stops


def with_spare_one(model: PyVRPModel) -> bool:
    """Limit a load-bound model's fleet to packing_fleet (when that is below it); True when it did."""
    wanted = packing_fleet(model.data) if not model.slots else None
    vt = model.data.vehicle_type(0)
    if wanted is None or wanted >= vt.num_available:
        return False
    model.data = model.data.replace(vehicle_types=[vt.replace(num_available=wanted)])
    return True


# --- the start -----------------------------------------------------------------------------------------


# PyVRP starts from a random solution put through its local search. At 1,000 stops that one descent takes
# 0.15-0.3 s of a 1 s limit and ends 12-13 % above the best known (X-n1001-k43), and from there its iterations
# are slow (55-85 in 0.75 s). Clarke and Wright's savings over each stop's nearest SAVINGS_NEIGHBOURS take
# 20 ms and end 6.6 % above it; from them the same search made 460-480 iterations in 0.75 s and ended at
# 4.9-5.5 % (seeds 1, 2) against 8.3-8.4 % from the random start. So load-bound models start from the savings.
SAVINGS_NEIGHBOURS = 40


def savings_routes(
    dist: np.ndarray, depot: int, where: np.ndarray, demand: np.ndarray, caps: Sequence[int], neighbours: int
) -> list[list[int]]:
    """Clarke and Wright's parallel savings: clients (`where`: each one's location in `dist`) merged end to end
    by the largest saving d(0, a) + d(b, 0) - d(a, b) among each client's `neighbours` nearest, while the loads
    fit; routes of client indices. On an asymmetric matrix a route is never reversed."""
    n = len(where)
    if n == 0:
        return []
    sub = dist[np.ix_(where, where)].astype(float)
    np.fill_diagonal(sub, np.inf)
    k = min(neighbours, n - 1)
    if k <= 0:
        return [[0]]
    near = np.argpartition(sub, k - 1, axis=1)[:, :k]
    a = np.repeat(np.arange(n), k)
    b = near.ravel()
    symmetric = bool(np.array_equal(sub, sub.T))
    if symmetric:
        keep = a < b
        a, b = a[keep], b[keep]
    to_depot, from_depot = dist[where, depot].astype(float), dist[depot, where].astype(float)
    saving = from_depot[a] + to_depot[b] - sub[a, b]
    order = np.argsort(-saving, kind="stable")
    order = order[saving[order] > 0]
    route_of = list(range(n))
    routes: dict[int, list[int]] = {i: [i] for i in range(n)}
    load = {i: demand[i].copy() for i in range(n)}
    cap = np.asarray(caps, dtype=np.int64)
    for x, y in zip(a[order].tolist(), b[order].tolist(), strict=True):
        rx, ry = route_of[x], route_of[y]
        if rx == ry or (load[rx] + load[ry] > cap).any():
            continue
        first, second = routes[rx], routes[ry]
        if first[-1] == x and second[0] == y:
            merged = first + second
        elif symmetric and first[0] == x and second[-1] == y:
            merged = second + first
        elif symmetric and first[-1] == x and second[-1] == y:
            merged = first + second[::-1]
        elif symmetric and first[0] == x and second[0] == y:
            merged = first[::-1] + second
        else:
            continue
        routes[rx] = merged
        load[rx] = load[rx] + load.pop(ry)
        del routes[ry]
        for z in second:
            route_of[z] = rx
    return list(routes.values())


def savings_start(data: pyvrp.ProblemData) -> Solution | None:
    """The savings routes as a PyVRP solution, for a load-bound model (load_bound) whose fleet holds them."""
    found = load_bound(data)
    if found is None:
        return None
    demand, caps = found
    vt = data.vehicle_type(0)
    clients = data.clients()
    where = np.array([c.location for c in clients], dtype=np.int64)
    dist = np.asarray(data.distance_matrix(vt.profile))
    routes = savings_routes(dist, int(data.depots()[vt.start_depot].location), where, demand, caps, SAVINGS_NEIGHBOURS)
    if not routes or len(routes) > vt.num_available:
        return None
    try:
        return Solution(data, [pyvrp.Route(data, r, 0) for r in routes])
    except (ValueError, IndexError, RuntimeError):
        return None


# --- the search ----------------------------------------------------------------------------------------


# PyVRP's late-acceptance history (300 solutions by default) suits runs of minutes. In runs of seconds a short
# one wins by far: measured at 1 s (six seeds of X-n101-k25, X-n157-k13, X-n200-k36, R101, RC101) a mean gap of
# 0.95 % with 10-30 against 1.58 % with 300; at 5 s on X-n502-k39 0.29 % with 20 against 0.86 %, on X-n1001-k43
# 3.6 % against 4.8 %. So the history grows with the iterations the budget allows, from 20 up to PyVRP's 300.
HISTORY_MIN, HISTORY_MAX = 20, 300
ITERATIONS_PER_HISTORY = 250  # 5 s of a few hundred stops is 5,000-8,000 iterations: a history of 20-30
PROBE_ITERATIONS = 20  # iterations timed before the history is sized


def history_length(expected_iterations: float) -> int:
    """The late-acceptance history for a search expected to make this many iterations."""
    return int(min(HISTORY_MAX, max(HISTORY_MIN, expected_iterations / ITERATIONS_PER_HISTORY)))


def iterated_local_search(
    data: pyvrp.ProblemData, budget: Budget, seed: int, initial: Solution | None = None
) -> Iterator[tuple[int, Solution]]:
    """PyVRP's ILS (pyvrp.solve's loop and parameters, but the history sized to the budget: see
    history_length), yielding (iteration, best) on each feasible best."""
    params = SolveParams()
    rng = RandomNumberGenerator(seed=seed)
    neighbours = compute_neighbours(data, params.neighbourhood)
    ls = LocalSearch(data, rng, neighbours, PerturbationManager(params.perturbation))
    for op in params.operators:
        if op.supports(data):
            ls.add_operator(op(data))
    pm = PenaltyManager(params.penalty.midpoint_penalties(data), params.penalty)
    ils = params.ils
    if initial is None:
        initial = savings_start(data)
    init = initial if initial is not None else ls(Solution.make_random(data, rng), pm.max_cost_evaluator(), True)
    best = curr = init
    if best.is_feasible():
        yield 0, best
    history: RingBuffer[Solution] = RingBuffer(HISTORY_MIN)
    iters = since_best = 0
    started = time.monotonic()
    while not budget.expired():
        iters += 1
        if iters == PROBE_ITERATIONS + 1:
            rate = PROBE_ITERATIONS / max(time.monotonic() - started, 1e-6)
            wanted = history_length(rate * (time.monotonic() - started + budget.remaining()))
            if wanted != history.maxlen:
                history = RingBuffer(wanted)
        if since_best == ils.num_iters_no_improvement:
            history.clear()  # type: ignore[no-untyped-call]  # pyvrp's RingBuffer is untyped
            curr, since_best = best, 0
        cost_eval = pm.cost_evaluator()
        cand = ls(curr, cost_eval, exhaustive=False)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PenaltyBoundWarning)  # infeasible specs: the verifier says so
            pm.register(cand)
        since_best += 1
        if cost_eval.cost(cand) < cost_eval.cost(best):
            best, since_best = cand, 0
            if ils.exhaustive_on_best:
                cand = ls(cand, cost_eval, exhaustive=True)
                if cand.is_feasible():
                    best = cand
            if best.is_feasible():
                yield iters, best
        cand_cost, curr_cost = cost_eval.penalised_cost(cand), cost_eval.penalised_cost(curr)
        late = history.peek()
        late_cost = cost_eval.penalised_cost(late if late is not None else init)
        if cand_cost < late_cost or cand_cost < curr_cost:
            curr, curr_cost = cand, cand_cost
        if curr_cost < late_cost or late is None:
            history.append(curr)
        else:
            history.skip()  # type: ignore[no-untyped-call]


def best_incumbent(incumbents: Sequence[Candidate]) -> Candidate | None:
    good = [c for c in incumbents if c.verdict.feasible]
    return min(good, key=lambda c: c.verdict.cost) if good else None


# PyVRP beats our local search by far on what it takes (docs/benchmarks.md). It keeps all the time once a
# feasible answer is in hand (the local search after it improved one answer in nine benchmark runs at 1 s, by
# 0.014 %, while the 10 % it took is worth more to PyVRP); with none by this share of its time it stops and
# the local search, which builds differently, gets the rest.
TRAITS = Traits(share_until_feasible=0.9, twin=True)


class PyVRPGenerator:
    """PyVRP's iterated local search (the state of the art for CVRP/VRPTW) on the specs it models faithfully.

    `spare_fleet`: search load-bound specs with one vehicle over the packing count instead of the whole fleet
    (with_spare_one) when the budget is long enough for it to pay (SPARE_FLEET_S_PER_STOP); the portfolio asks
    for it where a twin searches the whole fleet beside it."""

    name = "pyvrp"
    traits = TRAITS

    def __init__(self, seed: int = 0, spare_fleet: bool = False):
        self.seed = seed
        self.spare_fleet = spare_fleet

    def supports(self, problem: Compiled) -> bool:
        return why_not(problem) is None

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        model = build_model(problem)
        if self.spare_fleet and spare_fleet_pays(budget.time_limit_s, len(problem.stops)):
            with_spare_one(model)
        start = best_incumbent(incumbents)
        initial = model.solution(start.routes) if start is not None else None
        found = iterated_local_search(model.data, budget, self.seed, initial)
        yield from spaced(
            Proposal(routes=model.routes(best), generator=self.name, iteration=iteration) for iteration, best in found
        )
