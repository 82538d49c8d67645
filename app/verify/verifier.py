"""The one verifier: from (spec, routes) to a Verdict. It alone decides feasibility and cost.

Routes are lists of stop labels per route, in route (day) order, depots left out: the spec says where
each route starts and ends. Structural rules (known labels, each stop once, depots only at the ends, the
number of routes, empty routes) are checked here; side constraints check themselves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from app.problem.constraints import OnePerGroup, TimeWindows, VisitExactly
from app.problem.fleet_rules import FleetRule, fleet_rules
from app.problem.metrics import distance_matrix, is_symmetric
from app.problem.spec import Objective, ProblemSpec
from app.problem.timeline import FleetData, Timeline, fleet_data
from app.problem.view import RouteView, SolutionView, Violation


@dataclass(frozen=True)
class Verdict:
    """Feasible or not, the objective value, each route's length and every violation in words."""

    feasible: bool
    cost: float
    route_costs: list[float]
    violations: list[Violation]
    unassigned: list[str] = field(default_factory=list)
    # fleet problems that may leave stops out: (priority of the unassigned stops, how many), ranked before cost
    penalty: tuple[float, float] | None = None

    def messages(self) -> list[str]:
        return [v.message for v in self.violations]

    @property
    def rank(self) -> tuple[float, ...]:
        """What 'better' means, smallest first: for a fleet problem VROOM's order (the most priority served,
        then the most stops, then the least cost); else the cost alone."""
        return (*self.penalty, self.cost) if self.penalty is not None else (self.cost,)

    def better_than(self, other: Verdict) -> bool:
        """Strictly better in rank, the cost compared with a relative tolerance of 1e-9."""
        mine, theirs = self.rank, other.rank
        if mine[:-1] != theirs[:-1]:
            return mine[:-1] < theirs[:-1]
        return mine[-1] < theirs[-1] - 1e-9 * max(1.0, abs(mine[-1]))


@dataclass(frozen=True)
class Indexed:
    """What a spec says about its locations, indexed: everything verification needs except distances.
    The prover (app/verify/prover.py) reads a spec this way before anyone computes a matrix."""

    spec: ProblemSpec
    index_of: dict[str, int]
    depots: frozenset[str]
    stops: list[str]
    optional: frozenset[str]
    demand: np.ndarray
    service_time: np.ndarray
    windows: list[tuple[float, float] | None]


@dataclass(frozen=True)
class Compiled(Indexed):
    """What verification needs from a spec, computed once and reused for every candidate."""

    matrix: np.ndarray
    symmetric: bool = True  # d(a, b) == d(b, a) for every pair: always so for coordinates
    fleet: FleetData | None = None  # fleet problems (routes.vehicles): the vehicles' numbers
    fleet_rules: tuple[FleetRule, ...] = ()  # the rules the vehicles' and stops' data imply
    durations: np.ndarray | None = None  # the spec's travel times (metric 'road': the engine's seconds)


def travel_times(problem: Compiled, tw: TimeWindows) -> np.ndarray:
    """Every pair's travel time under one time-window rule, as the verifier times it: every engine that
    models the rule asks here."""
    return tw.travel(problem.matrix, problem.durations)


def index_spec(spec: ProblemSpec) -> Indexed:
    """The spec's locations indexed, stops and optional stops named; no distances."""
    stops = spec.stop_labels()
    optional = {loc.label for loc in spec.locations if loc.prize is not None}
    if spec.routes.unassigned_allowed:
        optional.update(stops)
    for constraint in spec.constraints:
        if isinstance(constraint, VisitExactly):
            optional.update(stops)
        elif isinstance(constraint, OnePerGroup):
            optional.update(constraint.labels())
    return Indexed(
        spec=spec,
        index_of={loc.label: i for i, loc in enumerate(spec.locations)},
        depots=frozenset(spec.depot_labels()),
        stops=stops,
        optional=frozenset(optional) - set(spec.depot_labels()),
        demand=np.array([loc.demand for loc in spec.locations], dtype=float),
        service_time=np.array([loc.service_time for loc in spec.locations], dtype=float),
        windows=[loc.window for loc in spec.locations],
    )


def compile_spec(spec: ProblemSpec, matrix: np.ndarray | None = None) -> Compiled:
    """Index the spec; pass `matrix` when the caller already has the distance matrix."""
    indexed = index_spec(spec)
    given = matrix is not None
    matrix = distance_matrix(spec) if matrix is None else matrix
    fleet = fleet_data(spec, matrix)
    durations = None
    if spec.durations is not None:
        durations = fleet.durations if fleet is not None else np.asarray(spec.durations, dtype=float)
    return Compiled(
        spec=spec,
        index_of=indexed.index_of,
        depots=indexed.depots,
        stops=indexed.stops,
        optional=indexed.optional,
        demand=indexed.demand,
        service_time=indexed.service_time,
        windows=indexed.windows,
        matrix=matrix,
        symmetric=is_symmetric(matrix) if given or spec.metric.tabled else True,
        fleet=fleet,
        fleet_rules=tuple(fleet_rules(spec)),
        durations=durations,
    )


def verify(spec: ProblemSpec | Compiled, routes: Sequence[Sequence[str]]) -> Verdict:
    """Judge one candidate: every violation named, and the objective computed from the matrix."""
    problem = spec if isinstance(spec, Compiled) else compile_spec(spec)
    violations: list[Violation] = []
    views = _route_views(problem, routes, violations)
    position = _positions(views, violations)
    violations += _coverage(problem, position)
    violations += _route_count(problem, views)
    timelines = _timelines(problem, views)
    view = SolutionView(
        routes=views,
        matrix=problem.matrix,
        index_of=problem.index_of,
        demand=problem.demand,
        service_time=problem.service_time,
        windows=problem.windows,
        position=position,
        fleet=problem.fleet,
        timelines=timelines,
        durations=problem.durations,
    )
    for constraint in problem.spec.constraints:
        violations += constraint.check(view)
    for rule in problem.fleet_rules:
        violations += rule.check(view)
    unassigned = [s for s in problem.stops if s not in position]
    if problem.fleet is not None:
        route_costs = [t.cost for t in timelines]
        cost = float(sum(route_costs))
    else:
        route_costs = [r.length for r in views]
        cost = objective_value(problem, views, unassigned)
    return Verdict(
        feasible=not violations,
        cost=cost,
        route_costs=route_costs,
        violations=violations,
        unassigned=unassigned,
        penalty=_penalty(problem, unassigned),
    )


def _timelines(problem: Compiled, views: list[RouteView]) -> list[Timeline]:
    """Fleet problems: each route laid over its vehicle's timeline (route i is vehicle i)."""
    fleet = problem.fleet
    if fleet is None:
        return []
    return [fleet.timeline(r.number - 1, r.stops) for r in views]


def _penalty(problem: Compiled, unassigned: list[str]) -> tuple[float, float] | None:
    """Fleet problems that may leave stops out: the unassigned stops' priority and count."""
    if problem.fleet is None or not problem.spec.routes.unassigned_allowed:
        return None
    priority = sum((float(problem.fleet.priority[problem.index_of[s]]) for s in unassigned), 0.0)
    return (priority, float(len(unassigned)))


def objective_value(problem: Compiled, views: list[RouteView], unassigned: list[str]) -> float:
    """The spec's objective for these routes; skipped optional stops add their prize to total distance."""
    objective = problem.spec.objective
    if objective is Objective.longest_route:
        return max((r.length for r in views), default=0.0)
    if objective is Objective.longest_leg:
        return max((float(r.legs.max()) for r in views if r.legs.size), default=0.0)
    prizes = sum(problem.spec.locations[problem.index_of[s]].prize or 0.0 for s in unassigned)
    return float(sum(r.length for r in views) + prizes)


def _route_views(problem: Compiled, routes: Sequence[Sequence[str]], out: list[Violation]) -> list[RouteView]:
    """Lay each route over the matrix; unknown labels and depots inside a route are reported and dropped."""
    spec = problem.spec
    upper = spec.routes.upper_count
    views = []
    for i, stops in enumerate(routes):
        number = i + 1
        if upper is not None and i >= upper:
            out.append(
                Violation(
                    "route_count",
                    f"Route {number} is one too many: at most {upper} routes are allowed.",
                    route=number,
                )
            )
            continue
        ends = spec.routes.ends(min(i, spec.route_slots() - 1))
        kept = []
        for label in stops:
            if label not in problem.index_of:
                out.append(
                    Violation(
                        "unknown_stop",
                        f"Route {number} visits {label!r}, which is not a location.",
                        route=number,
                        stop=label,
                    )
                )
            elif label in problem.depots:
                out.append(
                    Violation(
                        "depot_inside_route",
                        f"Route {number} passes through depot {label} "
                        "between its ends; depots belong only at a route's start and end.",
                        route=number,
                        stop=label,
                    )
                )
            else:
                kept.append(label)
        nodes = [problem.index_of[ends.start]] + [problem.index_of[s] for s in kept]
        if ends.end is not None and kept:  # an empty route is unused: it travels nothing
            nodes.append(problem.index_of[ends.end])
        legs = problem.matrix[nodes[:-1], nodes[1:]] if len(nodes) > 1 else np.zeros(0)
        views.append(RouteView(number=number, start=ends.start, end=ends.end, stops=kept, nodes=nodes, legs=legs))
    return views


def _positions(views: list[RouteView], out: list[Violation]) -> dict[str, tuple[int, int]]:
    """Where each stop is first visited; a second visit is a violation."""
    position: dict[str, tuple[int, int]] = {}
    for r in views:
        for index, label in enumerate(r.stops):
            if label in position:
                first = position[label][0]
                out.append(
                    Violation(
                        "visit_once",
                        f"{label} is visited twice (routes {first} and {r.number}); each stop is visited exactly once.",
                        route=r.number,
                        stop=label,
                    )
                )
            else:
                position[label] = (r.number, index)
    return position


def _coverage(problem: Compiled, position: dict[str, tuple[int, int]]) -> list[Violation]:
    """Every stop that is not optional must be visited."""
    return [
        Violation("visit_once", f"{label} is never visited; every stop must be visited once.", stop=label)
        for label in problem.stops
        if label not in position and label not in problem.optional
    ]


def _route_count(problem: Compiled, views: list[RouteView]) -> list[Violation]:
    """Fixed counts need every route (non-empty unless allowed); free counts need min_count non-empty."""
    routes = problem.spec.routes
    found = []
    used = sum(1 for r in views if not r.is_empty)
    if routes.count is not None:
        if not routes.empty_allowed:
            for r in views:
                if r.is_empty:
                    found.append(
                        Violation(
                            "empty_route",
                            f"Route {r.number} visits no stop, but every one of "
                            f"the {routes.count} routes must visit at least one.",
                            route=r.number,
                        )
                    )
            missing = routes.count - len(views)
            if missing > 0:
                found.append(
                    Violation(
                        "route_count",
                        f"{len(views)} routes are given, but exactly {routes.count} are required.",
                        amount=float(missing),
                    )
                )
    elif used < routes.min_count:
        found.append(
            Violation(
                "route_count",
                f"{used} routes visit stops, but at least {routes.min_count} must.",
                amount=float(routes.min_count - used),
            )
        )
    return found
