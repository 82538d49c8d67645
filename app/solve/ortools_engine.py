"""OR-Tools routing (first-solution heuristics, then guided local search) for what PyVRP cannot model.

Covered: the total-distance and longest-route objectives (a distance dimension with a global span cost);
capacity, max stops per route and max route length (dimensions), time windows (a time dimension with waiting
slack and service times), precedence on the same route (a pickup-and-delivery pair, same vehicle, earlier
position) or across routes (route number x stops + position, ordered), assignment to a route (allowed
vehicles), exactly k stops and one per group (disjunctions with a cardinality), optional stops with prizes
(disjunction penalties); one depot, a depot per route, open ends (a dummy end node reached at no cost); free
or fixed route counts, with routes forced non-empty where the count demands it. Declined: the longest-leg
objective, several differing time-window rules, overlapping groups, rules that are plainly infeasible (a
stop pinned to two routes or beyond the fleet), and very large instances.

Every number is scaled to integers as in pyvrp_engine (exact powers of ten where possible, else rounded up
with limits rounded down); the verifier judges what comes out. OR-Tools' solve blocks, so the search runs in
rounds of growing length, each restarted from the best so far: a first answer comes after the construction
heuristic, and every better one at the end of a round (the budget's stop flag is read between rounds).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from ortools.constraint_solver import pywrapcp, routing_enums_pb2

from app.problem.spec import Objective
from app.solve.pyvrp_engine import (
    IntTimes,
    best_incumbent,
    down,
    has_required_visit,
    int_times,
    model_size_reason,
    power_scale,
    single_window,
    up,
)
from app.solve.types import FLEET_REASON, Budget, Candidate, Proposal, Traits
from app.verify import Compiled
from app.verify.rules import Rules, rules_of

MAX_LOCATIONS = 2000
SPAN_COST = 100  # longest route: span weight over the total distance (the tie-breaker that guides the search)
FIRST_ROUND_S = 1.0  # guided local search rounds: 1 s, 2 s, 4 s, ... until the budget ends
FirstSolution = routing_enums_pb2.FirstSolutionStrategy
Metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic


def why_not(problem: Compiled) -> str | None:
    """What this engine cannot (or need not) model in the spec, or None when it can (fleet problems are
    app/solve/ortools_fleet.py's)."""
    spec = problem.spec
    if problem.fleet is not None:
        return FLEET_REASON
    if spec.objective is Objective.longest_leg:
        return "objective longest_leg"
    rules = rules_of(problem)
    reason = model_size_reason(problem, rules, MAX_LOCATIONS)
    if reason is not None:
        return reason
    if len(rules.visit_exactly) > 1 or any(k > len(problem.stops) for k in rules.visit_exactly):
        return "visit_exactly that no answer meets"
    if rules.pin_conflicts:
        return "a stop pinned to two routes"
    upper = spec.routes.upper_count
    if upper is not None and any(r >= upper for r in rules.pins.values()):
        return "a stop pinned beyond the last route"
    if any(p.before == p.after for p in rules.precedences):
        return "a stop that must precede itself"
    return None


# --- the fleet -----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FleetPlan:
    """The vehicles the model has, their end nodes, which must be used, and how answers list routes."""

    starts: list[int]
    ends: list[int]
    must_use: list[int]  # vehicles whose route may not be empty
    ordered: bool  # list every vehicle in order (route numbers matter), else the used ones only
    dummy: int | None  # the node open routes end at


def plan_fleet(problem: Compiled, rules: Rules) -> FleetPlan:
    spec = problem.spec
    routes = spec.routes
    n = len(spec.locations)
    dummy = n if any(routes.ends(i).end is None for i in range(spec.route_slots())) else None
    if routes.count is not None:
        vehicles = routes.count
        must_use = [] if routes.empty_allowed else list(range(vehicles))
    else:
        vehicles = _free_vehicles(problem, rules)
        lo = routes.min_count if routes.min_count >= 2 or not has_required_visit(problem, rules) else 0
        must_use = list(range(min(lo, vehicles)))  # the vehicles are alike: which ones is immaterial
    ends = [routes.ends(min(v, spec.route_slots() - 1)) for v in range(vehicles)]
    starts = [problem.index_of[e.start] for e in ends]
    stops = [problem.index_of[e.end] if e.end is not None else dummy for e in ends]
    ordered = routes.each is not None or bool(rules.pins) or any(not p.same_route for p in rules.precedences)
    return FleetPlan(starts, [s for s in stops if s is not None], must_use, ordered, dummy)


def _free_vehicles(problem: Compiled, rules: Rules) -> int:
    """Vehicles for a free count: the upper count, else as many as the rules could need (all stops when
    windows or a length limit may force single-stop routes; else twice the packing bound, plus slack)."""
    routes = problem.spec.routes
    n = len(problem.stops)
    need = max([1, routes.min_count] + [r + 1 for r in rules.pins.values()])
    if routes.upper_count is not None:
        return max(need, min(routes.upper_count, max(n, need)))
    if rules.windows or rules.max_length is not None:
        return max(need, n)
    bound = 1
    if rules.capacity is not None:
        bound = max(bound, math.ceil(float(problem.demand.sum()) / rules.capacity))
    if rules.max_stops is not None:
        bound = max(bound, math.ceil(n / rules.max_stops))
    return max(need, min(n, 2 * bound + 3))


# --- the model -----------------------------------------------------------------------------------------


@dataclass
class ORModel:
    """A closed routing model and how to read answers off it."""

    manager: pywrapcp.RoutingIndexManager
    routing: pywrapcp.RoutingModel
    fleet: FleetPlan
    labels: list[str]  # node -> label
    stop_node: dict[str, int]
    strategies: list[int]

    def routes(self, solution: pywrapcp.Assignment) -> list[list[str]]:
        """Stop labels per vehicle: all vehicles in order when route numbers matter (trailing empties
        dropped), else only the used ones."""
        out = []
        for v in range(self.routing.vehicles()):
            index = solution.Value(self.routing.NextVar(self.routing.Start(v)))
            route = []
            while not self.routing.IsEnd(index):
                route.append(self.labels[self.manager.IndexToNode(index)])
                index = solution.Value(self.routing.NextVar(index))
            out.append(route)
        if not self.fleet.ordered:
            return [r for r in out if r]
        while out and not out[-1]:
            out.pop()
        return out

    def assignment(self, routes: Sequence[Sequence[str]]) -> pywrapcp.Assignment | None:
        """An incumbent as an assignment, or None when it does not fit this model."""
        vehicles = self.routing.vehicles()
        if len(routes) > vehicles or any(s not in self.stop_node for r in routes for s in r):
            return None
        rows = [[self.manager.NodeToIndex(self.stop_node[s]) for s in r] for r in routes]
        rows += [[] for _ in range(vehicles - len(rows))]
        return self.routing.ReadAssignmentFromRoutes(rows, True)


def build_model(problem: Compiled) -> ORModel:
    spec, rules = problem.spec, rules_of(problem)
    fleet = plan_fleet(problem, rules)
    n = len(spec.locations)
    size = n + (1 if fleet.dummy is not None else 0)
    manager = pywrapcp.RoutingIndexManager(size, len(fleet.starts), fleet.starts, fleet.ends)
    routing = pywrapcp.RoutingModel(manager)
    dscale = power_scale(problem.matrix, [loc.prize or 0.0 for loc in spec.locations], [rules.max_length or 0.0])
    dist = _padded(up(problem.matrix, dscale), size)
    dist_cb = routing.RegisterTransitMatrix(dist.tolist())
    routing.SetArcCostEvaluatorOfAllVehicles(dist_cb)
    labels = [loc.label for loc in spec.locations] + (["<end>"] if fleet.dummy is not None else [])
    stop_node = {s: problem.index_of[s] for s in problem.stops}
    stop_index = {s: manager.NodeToIndex(node) for s, node in stop_node.items()}
    is_stop = np.zeros(size, dtype=np.int64)
    is_stop[list(stop_node.values())] = 1
    big = int(dist.max(initial=1)) * (size + 2) * (SPAN_COST + 1) + 1

    _distance_dimension(problem, routing, rules, dist_cb, dscale, big)
    _load_dimensions(problem, routing, rules, is_stop, fleet)
    tw = single_window(rules)
    if tw:
        _time_dimension(routing, manager, int_times(problem, tw), fleet, stop_index, size)
    _penalties(problem, routing, rules, stop_index, dscale, big)
    _precedences(routing, rules, stop_index, size)
    for label, route in rules.pins.items():  # (SetAllowedVehiclesForIndex rejects every list in this binding)
        allowed = [route, -1] if label in problem.optional else [route]
        routing.VehicleVar(stop_index[label]).SetValues(allowed)
    return ORModel(manager, routing, fleet, labels, stop_node, _strategies(rules, fleet))


def _padded(matrix: np.ndarray, size: int) -> np.ndarray:
    """The matrix with a dummy end node (zero row and column) when `size` asks for one; zero diagonal."""
    out = np.zeros((size, size), dtype=np.int64)
    out[: len(matrix), : len(matrix)] = matrix
    np.fill_diagonal(out, 0)
    return out


def _distance_dimension(
    problem: Compiled, routing: pywrapcp.RoutingModel, rules: Rules, dist_cb: int, dscale: int, big: int
) -> None:
    """Route length: capped by max_route_length; its span is the longest-route objective."""
    longest = problem.spec.objective is Objective.longest_route
    if rules.max_length is None and not longest:
        return
    cap = down(rules.max_length, dscale) if rules.max_length is not None else big
    routing.AddDimension(dist_cb, 0, cap, True, "Distance")
    if longest:
        routing.GetDimensionOrDie("Distance").SetGlobalSpanCostCoefficient(SPAN_COST)


def _load_dimensions(
    problem: Compiled, routing: pywrapcp.RoutingModel, rules: Rules, is_stop: np.ndarray, fleet: FleetPlan
) -> None:
    """Capacity on the demands; a stop count (max stops, the positions precedence compares, non-empty routes)."""
    vehicles = len(fleet.starts)
    if rules.capacity is not None:
        scale = power_scale(problem.demand, np.array([rules.capacity]))
        demand = np.zeros(len(is_stop), dtype=np.int64)
        demand[: len(problem.demand)] = up(problem.demand, scale) * is_stop[: len(problem.demand)]
        cb = routing.RegisterUnaryTransitVector(demand.tolist())
        routing.AddDimensionWithVehicleCapacity(cb, 0, [down(rules.capacity, scale)] * vehicles, True, "Load")
    if rules.max_stops is not None or rules.precedences or fleet.must_use:
        cap = rules.max_stops if rules.max_stops is not None else len(is_stop) + 1
        cb = routing.RegisterUnaryTransitVector(is_stop.tolist())
        routing.AddDimensionWithVehicleCapacity(cb, 0, [cap] * vehicles, True, "Count")
        count = routing.GetDimensionOrDie("Count")
        for v in fleet.must_use:  # a bound on the end count: unlike a removed start->end arc, insertion copes
            count.CumulVar(routing.End(v)).SetMin(1)


def _time_dimension(
    routing: pywrapcp.RoutingModel,
    manager: pywrapcp.RoutingIndexManager,
    times: IntTimes,
    fleet: FleetPlan,
    stop_index: dict[str, int],
    size: int,
) -> None:
    """Service start times: travel plus the service at the origin, waiting allowed, routes leave at 0."""
    n = len(times.travel)
    service = times.service.copy()
    service[[d for d in set(fleet.starts) | set(fleet.ends) if d < n]] = 0  # the verifier times no depot service
    transit = np.zeros((size, size), dtype=np.int64)
    transit[:n, :n] = times.travel + service[:, None]
    np.fill_diagonal(transit, 0)
    cb = routing.RegisterTransitMatrix(transit.tolist())
    routing.AddDimension(cb, times.horizon, times.horizon, True, "Time")
    dim = routing.GetDimensionOrDie("Time")
    for index in stop_index.values():
        node = manager.IndexToNode(index)
        dim.CumulVar(index).SetRange(int(times.early[node]), int(times.late[node]))
    if times.end_by is not None:
        for v, end in enumerate(fleet.ends):
            if end != fleet.dummy:
                dim.CumulVar(routing.End(v)).SetMax(times.end_by)


def _penalties(
    problem: Compiled,
    routing: pywrapcp.RoutingModel,
    rules: Rules,
    stop_index: dict[str, int],
    dscale: int,
    big: int,
) -> None:
    """Optional stops: their prize to skip (total distance only); exactly k (at most k, and a large penalty
    per stop short of k); one per group (at most one, the same penalty for none). A stop may sit in several
    disjunctions, so prizes still count under exactly-k and groups."""
    prizes = problem.spec.objective is Objective.total_distance
    for label in problem.stops:
        prize = problem.spec.locations[problem.index_of[label]].prize
        if prize is not None:
            routing.AddDisjunction([stop_index[label]], int(up(prize, dscale)) if prizes else 0)
    for k in rules.visit_exactly:
        routing.AddDisjunction(list(stop_index.values()), big, k)
    for group in rules.groups:
        routing.AddDisjunction([stop_index[s] for s in group], big, 1)


def _precedences(routing: pywrapcp.RoutingModel, rules: Rules, stop_index: dict[str, int], size: int) -> None:
    """Same route: a pickup-and-delivery pair (same vehicle, earlier position). Across routes: the rank
    route x M + position rises, unless `after` is skipped."""
    if not rules.precedences:
        return
    solver = routing.solver()
    count = routing.GetDimensionOrDie("Count")
    paired: set[int] = set()
    rank_m = size + 2
    for p in rules.precedences:
        a, b = stop_index[p.before], stop_index[p.after]
        if p.same_route:
            if a not in paired and b not in paired:
                routing.AddPickupAndDelivery(a, b)
                paired.update((a, b))
            solver.Add(routing.VehicleVar(a) == routing.VehicleVar(b))
            solver.Add(count.CumulVar(a) <= count.CumulVar(b))
        else:
            slack = (routing.vehicles() + 1) * rank_m * (1 - routing.ActiveVar(b))
            rank_a = routing.VehicleVar(a) * rank_m + count.CumulVar(a)
            rank_b = routing.VehicleVar(b) * rank_m + count.CumulVar(b)
            solver.Add(rank_a + 1 <= rank_b + slack)


def _strategies(rules: Rules, fleet: FleetPlan) -> list[int]:
    """First-solution heuristics to try in order. Insertion suits windows and same-route pairs; chaining
    cheapest arcs suits order across routes and routes that must be used, where insertion often fails."""
    across = any(not p.same_route for p in rules.precedences)
    if across or len(fleet.must_use) > 1:
        order = [FirstSolution.PATH_CHEAPEST_ARC, FirstSolution.LOCAL_CHEAPEST_INSERTION]
    elif rules.precedences:
        order = [FirstSolution.PARALLEL_CHEAPEST_INSERTION, FirstSolution.LOCAL_CHEAPEST_INSERTION]
    elif rules.windows:
        order = [FirstSolution.LOCAL_CHEAPEST_INSERTION, FirstSolution.PARALLEL_CHEAPEST_INSERTION]
    else:
        order = [FirstSolution.PATH_CHEAPEST_ARC, FirstSolution.LOCAL_CHEAPEST_INSERTION]
    rest = [
        FirstSolution.PATH_CHEAPEST_ARC,
        FirstSolution.LOCAL_CHEAPEST_INSERTION,
        FirstSolution.PARALLEL_CHEAPEST_INSERTION,
        FirstSolution.SAVINGS,
    ]
    return order + [s for s in rest if s not in order]


# --- the search ----------------------------------------------------------------------------------------


def search_parameters(seconds: float, strategy: int | None = None, first_only: bool = False) -> Any:
    """Guided local search for `seconds`, after `strategy` when given (one solution only with `first_only`)."""
    params = pywrapcp.DefaultRoutingSearchParameters()
    if strategy is not None:
        params.first_solution_strategy = strategy
    params.local_search_metaheuristic = Metaheuristic.GUIDED_LOCAL_SEARCH
    if first_only:
        params.solution_limit = 1
    params.time_limit.FromMilliseconds(max(1, int(seconds * 1000)))
    return params


def search_in_rounds(
    model: Any, best: Any, parameters: Callable[[float], Any], budget: Budget, name: str, rounds: int
) -> Iterator[Proposal]:
    """Guided local search from `best` in rounds of 1 s, 2 s, 4 s, ... until the budget ends (the last round
    takes what is left), each better answer proposed; `model` has `routing` and `routes(assignment)`."""
    value = best.ObjectiveValue()
    length = FIRST_ROUND_S
    while not budget.expired():
        rounds += 1
        seconds = budget.remaining()
        if seconds > 2 * length:
            seconds = length
        found = model.routing.SolveFromAssignmentWithParameters(best, parameters(seconds))
        length *= 2
        if found is not None and found.ObjectiveValue() < value:
            best, value = found, found.ObjectiveValue()
            yield Proposal(routes=model.routes(best), generator=name, iteration=rounds)


def first_solution(model: ORModel, budget: Budget, start: Candidate | None) -> pywrapcp.Assignment | None:
    """The incumbent if it fits, else the first construction heuristic that finds an answer."""
    if start is not None:
        found = model.assignment(start.routes)
        if found is not None:
            return found
    strategies = model.strategies
    for i, strategy in enumerate(strategies):
        remaining = budget.remaining()
        if remaining <= 0 or budget.should_stop():
            return None
        share = remaining / (len(strategies) - i)  # a failing heuristic usually gives up well before
        found = model.routing.SolveWithParameters(search_parameters(share, strategy, first_only=True))
        if found is not None:
            return found
    return None


# OR-Tools is weaker than the local search on CVRP/VRPTW (docs/benchmarks.md), so it gets half the time and
# the local search improves on its best. Measured on 1,200 stops in 3 fixed non-empty routes: it found no
# first solution in its 0.5 s of a 1 s limit, and at 5 s it improved the local search's answer by 0.04 % while
# the local search alone went 2 % further in that time; so past 300 stops the portfolio leaves it out.
TRAITS = Traits(share=0.5, most_stops=300)


class ORToolsGenerator:
    """OR-Tools routing with guided local search: precedence, assignment, exact counts, longest route."""

    name = "ortools"
    traits = TRAITS

    def supports(self, problem: Compiled) -> bool:
        return why_not(problem) is None

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        model = build_model(problem)
        solver = model.routing.solver()
        model.routing.AddAtSolutionCallback(lambda: budget.should_stop() and solver.FinishCurrentSearch())
        best = first_solution(model, budget, best_incumbent(incumbents))
        if best is None:
            return
        yield Proposal(routes=model.routes(best), generator=self.name, iteration=0)
        yield from search_in_rounds(model, best, search_parameters, budget, self.name, 0)
