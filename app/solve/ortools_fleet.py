"""OR-Tools routing for fleet problems (`routes.vehicles`): every vehicle with its own ends, capacity
dimensions, shift, skills, limits, speed and costs; stops with several windows, amounts, skills and
priorities; pickup-and-delivery pairs; stops left out at a price that keeps VROOM's order.

The model, vehicle by vehicle: an arc cost per vehicle (its time and distance costs, or the spec's costs
matrix) and its fixed cost; a time dimension (service plus the vehicle's own travel times, waiting allowed)
with the shift on each vehicle's start and end and each stop's windows (the gaps between them removed); a
travel-time, a distance and a count dimension with per-vehicle caps (max_travel_time, max_distance,
max_tasks; the count also orders each shipment's pickup before its delivery); one load dimension per
capacity dimension; skills as the vehicles allowed at each stop; shipments as pickup-and-delivery pairs
on one vehicle, active together. Every stop is optional: leaving it out costs M + priority x M', with M
above any answer's whole cost and M' above M times the number of stops, so the search ranks answers as
VROOM does (priority served, then stops served, then cost).

Loads follow VROOM's convention (a route's deliveries are aboard at its start): where a dimension has both
single deliveries and anything picked up, the load's start is tied to the route's total delivery through a
second dimension that counts it, so the load after every step is the verifier's. Every number is scaled to
integers as in pyvrp_engine (costs and times up, limits down); the verifier judges what comes out.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from ortools.constraint_solver import pywrapcp, routing_enums_pb2
from ortools.util.optional_boolean_pb2 import BOOL_TRUE

from app.problem.timeline import FleetData
from app.problem.vehicles import Vehicle
from app.solve import fleet_search
from app.solve.ortools_engine import search_in_rounds, search_parameters
from app.solve.pyvrp_engine import SAFE_INT, down, power_scale, up
from app.solve.types import Budget, Candidate, Proposal, Traits
from app.verify import Compiled

MAX_LOCATIONS = 2000
FirstSolution = routing_enums_pb2.FirstSolutionStrategy


def why_not(problem: Compiled) -> str | None:
    """What this engine cannot model, or None when it can: it takes fleet problems, and only those."""
    if problem.fleet is None:
        return "not a fleet problem (no routes.vehicles)"
    if len(problem.spec.locations) > MAX_LOCATIONS:
        return f"more than {MAX_LOCATIONS} locations"
    return None


@dataclass(frozen=True)
class Nodes:
    """The model's nodes: the spec's locations (0..n-1), the open routes' dummy end, and one loading node per
    job whose delivery rides from the start (VROOM's convention) where some dimension also picks up: the
    job's delivery is loaded there, at the start of whichever vehicle serves it, and unloaded at the job,
    so every load dimension counts forward from 0 with OR-Tools' own filters (tying a dimension's start to
    the route's total delivery with a constraint made each move go through the CP solver: 440 branches in
    5 s on 60 tasks against 300,000 without it)."""

    n: int
    dummy: int | None
    loading: dict[int, int]  # loading node -> the job's node

    @property
    def size(self) -> int:
        return self.n + (1 if self.dummy is not None else 0) + len(self.loading)

    def places(self, start: int) -> np.ndarray:
        """The location each node stands for on a vehicle starting at `start` (the dummy stands anywhere:
        its legs are zeroed)."""
        out = np.arange(self.size)
        if self.dummy is not None:
            out[self.dummy] = start
        for node in self.loading:
            out[node] = start
        return out


@dataclass
class FleetModel:
    """A closed routing model and how to read answers off it."""

    manager: pywrapcp.RoutingIndexManager
    routing: pywrapcp.RoutingModel
    labels: list[str]  # spec node -> label
    stop_node: dict[str, int]
    nodes: Nodes

    def routes(self, solution: pywrapcp.Assignment) -> list[list[str]]:
        """Stop labels per vehicle, in vehicle order, trailing unused vehicles dropped."""
        out = []
        for v in range(self.routing.vehicles()):
            index = solution.Value(self.routing.NextVar(self.routing.Start(v)))
            route = []
            while not self.routing.IsEnd(index):
                node = self.manager.IndexToNode(index)
                if node < self.nodes.n:
                    route.append(self.labels[node])
                index = solution.Value(self.routing.NextVar(index))
            out.append(route)
        while out and not out[-1]:
            out.pop()
        return out

    def assignment(self, routes: Sequence[Sequence[str]]) -> pywrapcp.Assignment | None:
        """An incumbent as an assignment (loading nodes first on each route), or None when it does not fit."""
        vehicles = self.routing.vehicles()
        if len(routes) > vehicles or any(s not in self.stop_node for r in routes for s in r):
            return None
        load_of = {job: node for node, job in self.nodes.loading.items()}
        rows = []
        for r in routes:
            jobs = [self.stop_node[s] for s in r]
            row = [load_of[j] for j in jobs if j in load_of] + jobs
            rows.append([self.manager.NodeToIndex(x) for x in row])
        rows += [[] for _ in range(vehicles - len(rows))]
        return self.routing.ReadAssignmentFromRoutes(rows, True)


@dataclass(frozen=True)
class _Scales:
    time: int
    distance: int
    cost: int


def _travel(fleet: FleetData, v: int) -> np.ndarray:
    travel: np.ndarray = fleet.durations / fleet.vehicles[v].speed_factor
    return travel


def _leg_costs(fleet: FleetData, v: int) -> np.ndarray:
    if fleet.costs is not None:
        return fleet.costs
    vehicle = fleet.vehicles[v]
    out = np.zeros_like(fleet.distance)
    if vehicle.cost_per_time:
        out = out + vehicle.cost_per_time * _travel(fleet, v)
    if vehicle.cost_per_distance:
        out = out + vehicle.cost_per_distance * fleet.distance
    return out


def _clocks(fleet: FleetData) -> list[float]:
    found = [c for w in fleet.windows for pair in w for c in pair]
    found += [c for v in fleet.vehicles if v.shift is not None for c in v.shift]
    found += [c for v in fleet.vehicles for b in v.breaks or [] for w in b.all_windows() for c in w]
    return found


def _scales(fleet: FleetData) -> _Scales:
    vehicles = range(len(fleet.vehicles))
    limits = [v.max_travel_time for v in fleet.vehicles if v.max_travel_time is not None]
    pauses = [float(b.duration) for v in fleet.vehicles for b in v.breaks or []]
    time = power_scale(
        *(_travel(fleet, v) for v in vehicles), fleet.service, np.array(_clocks(fleet) + limits + pauses)
    )
    dist_limits = [v.max_distance for v in fleet.vehicles if v.max_distance is not None]
    distance = power_scale(fleet.distance, np.array(dist_limits))
    cost = power_scale(*(_leg_costs(fleet, v) for v in vehicles), np.array([v.fixed_cost for v in fleet.vehicles]))
    return _Scales(time, distance, cost)


class _Callbacks:
    """Per-vehicle transit matrices over the model's nodes, registered once per distinct matrix."""

    def __init__(self, routing: pywrapcp.RoutingModel, nodes: Nodes, starts: list[int]) -> None:
        self.routing, self.nodes, self.starts = routing, nodes, starts
        self.seen: dict[bytes, int] = {}
        self._places = [nodes.places(s) for s in starts]

    def expand(self, matrix: np.ndarray, v: int) -> np.ndarray:
        """An n x n matrix over locations as size x size over nodes for vehicle v; the dummy's legs 0."""
        at = self._places[v]
        out: np.ndarray = np.asarray(matrix, dtype=np.int64)[np.ix_(at, at)]
        if self.nodes.dummy is not None:
            out[self.nodes.dummy, :] = 0
            out[:, self.nodes.dummy] = 0
        np.fill_diagonal(out, 0)
        return out

    def register(self, matrix: np.ndarray) -> int:
        key = matrix.tobytes()
        if key not in self.seen:
            self.seen[key] = self.routing.RegisterTransitMatrix([[int(x) for x in row] for row in matrix])
        return self.seen[key]


def _nodes(problem: Compiled, fleet: FleetData) -> Nodes:
    n = len(fleet.labels)
    dummy = n if any(v.end is None for v in fleet.vehicles) else None
    first = n + (1 if dummy is not None else 0)
    mixed = [d for d in range(fleet.dims) if _picks(problem, fleet, d) and fleet.delivery[:, d].any()]
    loading: dict[int, int] = {}
    if mixed and any(v.capacity is not None for v in fleet.vehicles):
        for s in problem.stops:
            node = problem.index_of[s]
            if fleet.delivery[node, mixed].any() and s not in fleet.partner:
                loading[first + len(loading)] = node
    return Nodes(n, dummy, loading)


def _picks(problem: Compiled, fleet: FleetData, d: int) -> bool:
    """Something is loaded on the way in dimension d: a pickup, or a shipment."""
    return bool(fleet.pickup[:, d].any()) or any(sign > 0 and amount[d] > 0 for sign, amount in fleet.shipment.values())


def build_model(problem: Compiled) -> FleetModel:
    fleet = problem.fleet
    assert fleet is not None
    spec = problem.spec
    nodes = _nodes(problem, fleet)
    n = nodes.n
    vehicles = fleet.vehicles
    count = len(vehicles)
    starts = [problem.index_of[v.start] for v in vehicles]
    ends = [problem.index_of[v.end] if v.end is not None else n for v in vehicles]
    manager = pywrapcp.RoutingIndexManager(nodes.size, count, starts, ends)
    routing = pywrapcp.RoutingModel(manager)
    scales = _scales(fleet)
    labels = [loc.label for loc in spec.locations]
    stop_node = {s: problem.index_of[s] for s in problem.stops}
    stop_index = {s: manager.NodeToIndex(node) for s, node in stop_node.items()}
    cbs = _Callbacks(routing, nodes, starts)

    # arc costs per vehicle (vehicles alike in cost share one callback) and fixed costs
    largest_arc = 0
    for v in range(count):
        matrix = cbs.expand(up(_leg_costs(fleet, v), scales.cost), v)
        largest_arc = max(largest_arc, int(matrix.max(initial=0)))
        routing.SetArcCostEvaluatorOfVehicle(cbs.register(matrix), v)
        routing.SetFixedCostOfVehicle(int(up(vehicles[v].fixed_cost, scales.cost)), v)

    travel = [up(_travel(fleet, v), scales.time) for v in range(count)]
    _time_dimension(problem, fleet, routing, manager, travel, scales, stop_index, cbs)
    _limit_dimensions(fleet, routing, travel, scales, cbs, is_stop=_is_stop(stop_node, nodes.size))
    _load_dimensions(problem, fleet, routing, nodes)
    _skills(problem, fleet, routing, stop_index)
    _shipments(fleet, routing, stop_index)
    counted = routing.GetDimensionOrDie("Count")
    for node, job in nodes.loading.items():  # a job's loading node goes with it, on its vehicle, before any stop
        index = manager.NodeToIndex(node)
        routing.AddPickupAndDelivery(index, manager.NodeToIndex(job))
        routing.AddDisjunction([index], 0)
        counted.CumulVar(index).SetMax(0)
    fixed = sum(int(up(v.fixed_cost, scales.cost)) for v in vehicles)
    _penalties(problem, fleet, routing, stop_index, largest_arc * (2 * len(stop_index) + count) + fixed + 1)
    return FleetModel(manager, routing, labels, stop_node, nodes)


def _is_stop(stop_node: dict[str, int], size: int) -> list[int]:
    out = [0] * size
    for node in stop_node.values():
        out[node] = 1
    return out


def _time_dimension(
    problem: Compiled,
    fleet: FleetData,
    routing: pywrapcp.RoutingModel,
    manager: pywrapcp.RoutingIndexManager,
    travel: list[np.ndarray],
    scales: _Scales,
    stop_index: dict[str, int],
    cbs: _Callbacks,
) -> None:
    """Service start times: the vehicle's travel plus the service at the origin, waiting allowed; shifts on
    the vehicles' starts and ends, windows on the stops. Clocks are shifted so the earliest is 0."""
    vehicles = fleet.vehicles
    if not any(fleet.windows) and all(v.shift is None and not v.breaks for v in vehicles):
        return
    n = len(fleet.labels)
    offset = min([0.0, *_clocks(fleet)])
    service = up(fleet.service, scales.time)
    service[[problem.index_of[d] for d in problem.depots]] = 0
    clocks = [up(c - offset, scales.time) for c in _clocks(fleet)]
    horizon = int(max([0, *map(int, clocks)])) + int(service.sum()) + (n + 1) * int(max(t.max() for t in travel)) + 1
    callbacks: list[int] = []
    for v, t in enumerate(travel):
        transit = cbs.expand(t + service[:, None], v)
        transit[n:, :] -= service[cbs._places[v][n:], None]  # the dummy and loading nodes serve nothing
        np.maximum(transit, 0, out=transit)
        if cbs.nodes.dummy is not None:
            transit[:n, cbs.nodes.dummy] = service
        np.fill_diagonal(transit, 0)
        callbacks.append(cbs.register(transit))
    routing.AddDimensionWithVehicleTransits(callbacks, horizon, horizon, False, "Time")
    dim = routing.GetDimensionOrDie("Time")
    zero = int(up(-offset, scales.time))
    for v, vehicle in enumerate(vehicles):
        if vehicle.shift is not None:
            early = int(up(vehicle.shift[0] - offset, scales.time))
            late = down(vehicle.shift[1] - offset, scales.time)
            dim.CumulVar(routing.Start(v)).SetRange(early, max(early, late))
            dim.CumulVar(routing.End(v)).SetMax(max(early, late))
        else:
            dim.CumulVar(routing.Start(v)).SetRange(zero, zero)
    _breaks(fleet, routing, dim, scales, offset, service, horizon, cbs.nodes)
    for index in stop_index.values():
        wins = fleet.windows[manager.IndexToNode(index)]
        if not wins:
            continue
        scaled = [(int(up(a - offset, scales.time)), down(b - offset, scales.time)) for a, b in wins]
        scaled = [(a, b) for a, b in scaled if a <= b]
        if not scaled:
            routing.ActiveVar(index).SetValue(0)  # no whole time unit inside any window: left out
            continue
        cumul = dim.CumulVar(index)
        cumul.SetRange(scaled[0][0], max(b for _, b in scaled))
        for (_, b1), (a2, _) in zip(scaled, scaled[1:], strict=False):
            if a2 - 1 >= b1 + 1:
                cumul.RemoveInterval(b1 + 1, a2 - 1)


def _breaks(
    fleet: FleetData,
    routing: pywrapcp.RoutingModel,
    dim: pywrapcp.RoutingDimension,
    scales: _Scales,
    offset: float,
    service: np.ndarray,
    horizon: int,
    nodes: Nodes,
) -> None:
    """Each vehicle's breaks as OR-Tools' break intervals (never during a service; during travel or waiting),
    each starting between its earliest window's start and its latest window's end: the gaps between a
    break's windows, and where the verifier places it, are left to the verifier."""
    solver = routing.solver()
    visits = [int(x) for x in service] + [0] * (nodes.size - nodes.n)
    for v, vehicle in enumerate(fleet.vehicles):
        if not vehicle.breaks:
            continue
        intervals = []
        for k, pause in enumerate(vehicle.breaks):
            wins = pause.all_windows()
            early = int(up(wins[0][0] - offset, scales.time)) if wins else 0
            late = down(max(b for _, b in wins) - offset, scales.time) if wins else horizon
            duration = int(up(pause.duration, scales.time))
            intervals.append(solver.FixedDurationIntervalVar(early, max(early, late), duration, False, f"b{v}.{k}"))
        dim.SetBreakIntervalsOfVehicle(intervals, v, visits)


def _limit_dimensions(
    fleet: FleetData,
    routing: pywrapcp.RoutingModel,
    travel: list[np.ndarray],
    scales: _Scales,
    cbs: _Callbacks,
    is_stop: list[int],
) -> None:
    """Travel time, distance and stop count, each capped per vehicle where a limit is set."""
    vehicles = fleet.vehicles
    big = int(SAFE_INT // 4)
    size = cbs.nodes.size
    if any(v.max_travel_time is not None for v in vehicles):
        callbacks = [cbs.register(cbs.expand(t, v)) for v, t in enumerate(travel)]
        caps = [down(v.max_travel_time, scales.time) if v.max_travel_time is not None else big for v in vehicles]
        routing.AddDimensionWithVehicleTransitAndCapacity(callbacks, 0, caps, True, "Travel")
    if any(v.max_distance is not None for v in vehicles):
        scaled = up(fleet.distance, scales.distance)
        callbacks = [cbs.register(cbs.expand(scaled, v)) for v in range(len(vehicles))]
        caps = [down(v.max_distance, scales.distance) if v.max_distance is not None else big for v in vehicles]
        routing.AddDimensionWithVehicleTransitAndCapacity(callbacks, 0, caps, True, "Distance")
    cb = routing.RegisterUnaryTransitVector(is_stop)
    caps = [v.max_tasks if v.max_tasks is not None else size + 1 for v in vehicles]
    routing.AddDimensionWithVehicleCapacity(cb, 0, caps, True, "Count")


def _load_dimensions(problem: Compiled, fleet: FleetData, routing: pywrapcp.RoutingModel, nodes: Nodes) -> None:
    """One load dimension per capacity dimension, the load after every step as the verifier counts it,
    counted forward from 0: where loads only fall, the deliveries themselves (what leaves the start is the
    route's total, the peak); else a job's delivery is loaded at its loading node (see `Nodes`)."""
    vehicles = fleet.vehicles
    if not fleet.dims or all(v.capacity is None for v in vehicles):
        return
    n = nodes.n
    shipped = np.zeros((n, fleet.dims))
    for label, (sign, amount) in fleet.shipment.items():
        shipped[problem.index_of[label]] = sign * np.asarray(amount)
    for d in range(fleet.dims):
        caps_f = [v.capacity[d] if v.capacity is not None else np.inf for v in vehicles]
        finite = [c for c in caps_f if np.isfinite(c)]
        scale = power_scale(fleet.delivery[:, d], fleet.pickup[:, d], np.abs(shipped[:, d]), np.array(finite))
        delivery = up(fleet.delivery[:, d], scale)
        ship = np.sign(shipped[:, d]) * up(np.abs(shipped[:, d]), scale)
        picks = bool((up(fleet.pickup[:, d], scale) > 0).any() or (ship > 0).any())
        vector = np.zeros(nodes.size, dtype=np.int64)
        loaded = np.zeros(n, dtype=np.int64)  # what loading nodes carry
        for node, job in nodes.loading.items():
            vector[node] = loaded[job] = delivery[job]
        if picks and delivery.any() and (delivery != loaded).any():
            _tied_start(
                routing, vehicles, nodes, d, up(fleet.pickup[:, d], scale) - delivery + ship, delivery, caps_f, scale
            )
            continue
        if picks and delivery.any():
            vector[:n] = up(fleet.pickup[:, d], scale) - delivery + ship
        elif delivery.any():  # the load only falls: what leaves the start is the route's total
            vector[:n] = delivery
        else:
            vector[:n] = up(fleet.pickup[:, d], scale) + ship
        total = int(np.abs(vector).sum()) + 1
        caps = [down(c, scale) if np.isfinite(c) else total for c in caps_f]
        cb = routing.RegisterUnaryTransitVector([int(x) for x in vector])
        routing.AddDimensionWithVehicleCapacity(cb, 0, caps, True, f"L{d}")


def _tied_start(
    routing: pywrapcp.RoutingModel,
    vehicles: Sequence[Vehicle],
    nodes: Nodes,
    d: int,
    change: np.ndarray,
    delivery: np.ndarray,
    caps_f: list[float],
    scale: int,
) -> None:
    """Dimension d where a shipment's end delivers a job's amount too (no loading node: OR-Tools takes a node
    in one pair only): the load's start tied to the route's total delivery by a constraint, which is exact
    but slow (every move goes through the CP solver)."""
    pad = [0] * (nodes.size - nodes.n)
    total = int(np.abs(change).sum() + delivery.sum()) + 1
    caps = [down(c, scale) if np.isfinite(c) else total for c in caps_f]
    cb = routing.RegisterUnaryTransitVector([int(x) for x in change] + pad)
    routing.AddDimensionWithVehicleCapacity(cb, 0, caps, False, f"L{d}")
    routing.AddDimension(routing.RegisterUnaryTransitVector([int(x) for x in delivery] + pad), 0, total, True, f"D{d}")
    load, sent = routing.GetDimensionOrDie(f"L{d}"), routing.GetDimensionOrDie(f"D{d}")
    for v in range(len(vehicles)):  # aboard at the start: every delivery of the route
        routing.solver().Add(load.CumulVar(routing.Start(v)) == sent.CumulVar(routing.End(v)))


def _skills(problem: Compiled, fleet: FleetData, routing: pywrapcp.RoutingModel, stop_index: dict[str, int]) -> None:
    """A stop goes only on a vehicle with every skill it needs (else it stays out)."""
    for label, index in stop_index.items():
        needs = fleet.skills[problem.index_of[label]]
        if not needs:
            continue
        allowed = [v for v, vehicle in enumerate(fleet.vehicles) if needs <= vehicle.skill_set]
        if len(allowed) < len(fleet.vehicles):
            routing.VehicleVar(index).SetValues([*allowed, -1])


def _shipments(fleet: FleetData, routing: pywrapcp.RoutingModel, stop_index: dict[str, int]) -> None:
    """Each shipment on one vehicle, pickup first (OR-Tools' pickup-and-delivery pair), both served or neither
    (the pair alone lets a pickup be served without its delivery)."""
    solver = routing.solver()
    for label, (sign, _) in fleet.shipment.items():
        if sign > 0:
            p, d = stop_index[label], stop_index[fleet.partner[label]]
            routing.AddPickupAndDelivery(p, d)
            solver.Add(routing.ActiveVar(p) == routing.ActiveVar(d))


def _penalties(
    problem: Compiled, fleet: FleetData, routing: pywrapcp.RoutingModel, stop_index: dict[str, int], per_stop: int
) -> None:
    """Every stop optional (where the spec allows it): M per stop left out plus M' per priority point."""
    if not problem.spec.routes.unassigned_allowed:
        return
    per_priority = per_stop * (len(stop_index) + 1)
    top = per_stop + 100 * per_priority
    if top * (len(stop_index) + 1) > SAFE_INT:
        raise ValueError("costs too large to rank priorities exactly in int64")
    for label, index in stop_index.items():
        priority = int(fleet.priority[problem.index_of[label]])
        routing.AddDisjunction([index], per_stop + priority * per_priority)


def _params(seconds: float, strategy: int | None = None, first_only: bool = False) -> Any:
    """The single-vehicle engine's search, with the moves that bring left-out stops back in."""
    params = search_parameters(seconds, strategy, first_only)
    operators = params.local_search_operators
    for name in EXTRA_OPERATORS:
        setattr(operators, f"use_{name}", BOOL_TRUE)
    return params


# Moves that bring left-out stops back in (off by default): with every stop optional they decide how many
# are served, the first thing VROOM's order ranks.
EXTRA_OPERATORS = (
    "extended_swap_active",
    "relocate_and_make_active",
    "exchange_and_make_active",
    "node_pair_swap_active",
    "inactive_lns",
    "cross_exchange",
    "relocate_neighbors",
    "global_cheapest_insertion_close_nodes_lns",
    "local_cheapest_insertion_close_nodes_lns",
    "global_cheapest_insertion_expensive_chain_lns",
    "local_cheapest_insertion_expensive_chain_lns",
)


STRATEGIES = (
    FirstSolution.PARALLEL_CHEAPEST_INSERTION,
    FirstSolution.LOCAL_CHEAPEST_INSERTION,
    FirstSolution.PATH_CHEAPEST_ARC,
)


def best_of(incumbents: Sequence[Candidate]) -> Candidate | None:
    """The best feasible incumbent in VROOM's order, if any."""
    best: Candidate | None = None
    for c in incumbents:
        if c.verdict.feasible and (best is None or c.verdict.better_than(best.verdict)):
            best = c
    return best


# The only engine for fleet problems, so it is the last generator and takes the whole limit; a twin on the
# other core (another seed of the annealing) gives the better of two searches.
TRAITS = Traits(share=1.0, twin=True)
SEARCH_SHARE = 0.85  # of the limit for our own search (app/solve/fleet_search.py); OR-Tools polishes after
# The compiled search (app/solve/_fleetc.c) takes it all: from its answers OR-Tools' guided local search
# improved nothing on 8 generated VROOM inputs of 20-200 tasks, and building its model takes time.
NATIVE_SEARCH_SHARE = 1.0


class ORToolsFleetGenerator:
    """Our insertion and ruin-and-recreate search (app/solve/fleet_search.py), then OR-Tools' guided local search
    from its best (the compiled search takes the whole limit: the polish is for the Python search and for what
    neither search models)."""

    name = "ortools_fleet"
    traits = TRAITS

    def __init__(self, seed: int = 0) -> None:
        self.seed = seed

    def supports(self, problem: Compiled) -> bool:
        return why_not(problem) is None

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        if problem.spec.routes.unassigned_allowed:
            yield Proposal(routes=[], generator=self.name)  # nothing served: feasible, the floor to beat
        found: list[list[list[str]]] = []
        if fleet_search.searchable(problem):
            share = SEARCH_SHARE if fleet_search.native is None else NATIVE_SEARCH_SHARE
            deadline = time.monotonic() + budget.remaining() * share
            start = best_of(incumbents)  # an earlier engine's answer seeds the search where it is better
            seeded = start.routes if start is not None else None
            for routes in fleet_search.improving(problem, deadline, self.seed, budget.should_stop, seeded):
                found.append(routes)
                yield Proposal(routes=routes, generator=self.name, iteration=len(found))
        yield from self._polish(problem, budget, [*incumbents], found[-1] if found else None, len(found))

    def _polish(
        self, problem: Compiled, budget: Budget, incumbents: list[Candidate], ours: list[list[str]] | None, done: int
    ) -> Iterator[Proposal]:
        """OR-Tools' guided local search from the best answer so far (or from its own first solution)."""
        if budget.expired():
            return
        model = build_model(problem)
        solver = model.routing.solver()
        model.routing.AddAtSolutionCallback(lambda: budget.should_stop() and solver.FinishCurrentSearch())
        best = model.assignment(ours) if ours is not None else None
        start = best_of(incumbents)
        if best is None and start is not None:
            best = model.assignment(start.routes)
        for i, strategy in enumerate(STRATEGIES):
            if best is not None or budget.expired():
                break
            share = budget.remaining() / (len(STRATEGIES) - i)
            best = model.routing.SolveWithParameters(_params(share, strategy, first_only=True))
        if best is None:
            return
        if ours is None:
            yield Proposal(routes=model.routes(best), generator=self.name, iteration=done)
        yield from search_in_rounds(model, best, _params, budget, self.name, done)
