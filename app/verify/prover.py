"""The one prover: infeasibility shown before any search, said in words.

Each check is a cheap necessary condition: if it fails, no answer can satisfy the spec. The interpreter
asks it of a spec it has just read (the reading becomes an error naming the clash) and the portfolio of a
compiled problem (it reports the sentences instead of searching): both get the same sentences. Optional
stops that cannot be visited are not a problem by themselves; they only count when a rule needs them (a
group, `visit_exactly`, non-empty routes).

Distances are bounded by shortest paths, not by single legs: a route reaches a stop over the legs it
drives, through whatever stops lie before it, so for an explicit matrix that breaks the triangle
inequality the direct leg can be longer than any route's way there and is no bound; the shortest path
through the other locations is one. Coordinate metrics keep the inequality, so there a leg is its own
shortest path. The matrix is computed only when a length or time rule needs it.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from app.problem.constraints import _num
from app.problem.spec import Metric, ProblemSpec
from app.problem.view import Violation
from app.verify.rules import Fleet, Rules, exceeds, fleet_of, rules_of
from app.verify.verifier import Compiled, Indexed, compile_spec, index_spec, travel_times, verify

# distances no route can beat, and per time-window rule (times, divisor): its travel times are times / divisor
Reach = tuple[np.ndarray | None, list[tuple[np.ndarray, float] | None]]


def infeasibility_reasons(problem: Compiled) -> list[str]:
    """Sentences naming the constraints that cannot all hold; empty when none is provably broken."""
    return _reasons(problem, lambda: reaches(problem))


def find_conflict(spec: ProblemSpec) -> str | None:
    """The same sentences for a spec nobody has compiled yet, as one text; None when none is provably
    broken. A road spec whose engine has not answered yet has no distances: only the rules that need none
    are checked here (the portfolio checks the rest once the road numbers are in)."""
    unresolved = spec.metric is Metric.road and spec.matrix is None
    return " ".join(_reasons(index_spec(spec), lambda: None if unresolved else reaches(compile_spec(spec)))) or None


def _reasons(problem: Indexed, distances: Callable[[], Reach | None]) -> list[str]:
    rules = rules_of(problem)
    fleet = fleet_of(problem)
    reasons: list[str] = []
    reach = distances() if rules.max_length is not None or rules.windows else None
    misfits = {s: _misfit(problem, rules, fleet, s, reach) for s in problem.stops}
    visitable = [s for s in problem.stops if misfits[s] is None]
    for stop in problem.stops:
        why = misfits[stop]
        if why is not None and stop not in problem.optional:
            reasons.append(why)
    reasons += _group_reasons(problem, rules, misfits)
    reasons += _count_reasons(problem, rules, fleet, visitable)
    reasons += _load_reasons(problem, rules, fleet, visitable)
    reasons += _precedence_reasons(problem, rules)
    return reasons


def shortest_paths(problem: Compiled, most: int = 400, given: np.ndarray | None = None) -> np.ndarray | None:
    """Distances no route can beat (or times, for `given` travel times): the matrix itself for geometric
    metrics; for an explicit matrix, which may break the triangle inequality, its shortest paths (None when
    too big to compute)."""
    matrix = problem.matrix if given is None else given
    if problem.spec.metric.geometric:
        return matrix
    n = matrix.shape[0]
    if n > most:
        return None
    d = matrix.copy()
    for k in range(n):
        np.minimum(d, d[:, k : k + 1] + d[k : k + 1, :], out=d)
    return d


def reaches(problem: Compiled) -> Reach:
    """Distances no route can beat, and for each time-window rule the travel times none can: the rule's
    distance / speed, or its road seconds' own shortest paths (the engine's times need not obey the triangle
    inequality either)."""
    reach = shortest_paths(problem)
    clocks: list[tuple[np.ndarray, float] | None] = []
    for tw in rules_of(problem).windows:
        if tw.time_unit_s is None:  # divided leg by leg: no second n x n matrix for a rule of distance / speed
            clocks.append((reach, tw.speed) if reach is not None else None)
        else:
            times = shortest_paths(problem, given=travel_times(problem, tw))
            clocks.append((times, 1.0) if times is not None else None)
    return reach, clocks


def _allowed_routes(rules: Rules, fleet: Fleet, stop: str) -> list[int]:
    """The route slots worth checking for a stop (one when every route has the same ends)."""
    if stop in rules.pins:
        return [rules.pins[stop]]
    return list(range(len(fleet.starts)))


def _misfit(problem: Indexed, rules: Rules, fleet: Fleet, stop: str, reach: Reach | None) -> str | None:
    """Why a stop fits no route on its own, or None when some route could take it alone."""
    if stop in rules.pin_conflicts:
        shown = " and on route ".join(str(r) for r in rules.pin_conflicts[stop])
        return f"{stop} must be on route {shown} at once, which no answer can do."
    upper = fleet.upper
    if stop in rules.pins and upper is not None and rules.pins[stop] >= upper:
        return (
            f"{stop} must be on route {rules.pins[stop] + 1}, but there are at most {upper} "
            f"route{'s' if upper > 1 else ''}."
        )
    routes = _allowed_routes(rules, fleet, stop)
    i = problem.index_of[stop]
    demand = float(problem.demand[i])
    if rules.capacity is not None and exceeds(demand, rules.capacity):
        return f"{stop} needs {_num(demand)}, more than the capacity of {_num(rules.capacity)} a vehicle carries."
    if reach is None:
        return None
    why = [_route_misfit(problem, rules, fleet, stop, r, reach) for r in routes]
    if all(w is not None for w in why):
        if len(why) == 1:
            return why[0]
        return f"{stop} fits no route: " + " ".join(w for w in why if w)
    return None


def _route_misfit(problem: Indexed, rules: Rules, fleet: Fleet, stop: str, r: int, reach: Reach) -> str | None:
    """Why a stop cannot be on route slot r, even alone (`reach`: distances and times no route can beat)."""
    m, clocks = reach
    i = problem.index_of[stop]
    start, end = fleet.start(r), fleet.end(r)
    s = problem.index_of[start]
    e = problem.index_of[end] if end is not None else None
    which = f"route {r + 1}" if not fleet.shared_ends else "a route"
    if rules.max_length is not None and m is not None:
        trip = float(m[s, i]) + (float(m[i, e]) if e is not None else 0.0)
        if exceeds(trip, rules.max_length):
            way = f"from {start} to {stop}" + (f" and on to {end}" if e is not None else "")
            return (
                f"{stop} cannot fit on {which}: going {way} alone is {_num(trip)}, over the route length "
                f"limit of {_num(rules.max_length)}."
            )
    window = problem.windows[i]
    for tw, clock in zip(rules.windows, clocks, strict=True):
        if clock is None:
            continue
        t, divisor = clock
        arrival = tw.start_time + float(t[s, i]) / divisor
        if window is not None and exceeds(arrival, window[1]):
            if window[1] < tw.start_time:
                return (
                    f"{stop}'s time window [{_num(window[0])}, {_num(window[1])}] closes before routes leave "
                    f"{start} at {_num(tw.start_time)}."
                )
            return (
                f"{stop}'s time window [{_num(window[0])}, {_num(window[1])}] cannot be met: even driving "
                f"straight from {start}, leaving at {_num(tw.start_time)}, arrives at {_num(arrival)}."
            )
        if tw.end_by is not None and e is not None:
            begin = max(arrival, window[0]) if window is not None else arrival
            back = begin + float(problem.service_time[i]) + float(t[i, e]) / divisor
            if exceeds(back, tw.end_by):
                return (
                    f"{stop} cannot be served and {which} back at {end} by {_num(tw.end_by)}: even alone it "
                    f"returns at {_num(back)}."
                )
    return None


def _group_reasons(problem: Indexed, rules: Rules, misfits: dict[str, str | None]) -> list[str]:
    found = []
    for number, group in enumerate(rules.groups, start=1):
        if not group:
            found.append(f"Group {number} of the one-per-group rule lists no stops, so none can be visited.")
            continue
        members = [s for s in group if s in misfits]
        if members and all(misfits[s] is not None for s in members):
            detail = " ".join(misfits[s] or "" for s in members[:3])
            found.append(f"No stop of group {number} ({', '.join(group)}) can be visited: {detail}")
        elif not members:
            found.append(f"Group {number} ({', '.join(group)}) names only depots, which are never visited as stops.")
    return found


def max_visits(problem: Indexed, rules: Rules, visitable: list[str]) -> int:
    """The most stops any answer can visit."""
    grouped = {s for g in rules.groups for s in g}
    count = sum(1 for s in visitable if s not in grouped) + min(
        len(rules.groups), sum(1 for s in visitable if s in grouped)
    )
    if rules.k is not None:
        count = min(count, rules.k)
    return count


def min_visits(problem: Indexed, rules: Rules) -> int:
    """The fewest stops any answer must visit."""
    required = sum(1 for s in problem.stops if s not in problem.optional)
    if rules.k is not None:
        return max(required, rules.k)
    disjoint = len({s for g in rules.groups for s in g}) == sum(len(g) for g in rules.groups)
    return required + (len(rules.groups) if disjoint else 0)


def must_visit(problem: Indexed, rules: Rules) -> set[str]:
    """The stops every answer visits: those not optional, every stop when `visit_exactly` asks for all of
    them, and the only member of a one-stop group."""
    if rules.k is not None and rules.k >= len(problem.stops):
        return set(problem.stops)
    alone = {g[0] for g in rules.groups if len(g) == 1}
    return {s for s in problem.stops if s not in problem.optional or s in alone}


def _count_reasons(problem: Indexed, rules: Rules, fleet: Fleet, visitable: list[str]) -> list[str]:
    found = []
    if len(rules.visit_exactly) > 1:
        shown = " and ".join(str(k) for k in rules.visit_exactly)
        found.append(f"Exactly {shown} stops must be visited at once, which no answer can do.")
    n_stops = len(problem.stops)
    if rules.k is not None:
        if rules.k > n_stops:
            found.append(f"Exactly {rules.k} stops must be visited, but there are only {n_stops} stops.")
        elif rules.k > len(visitable):
            found.append(
                f"Exactly {rules.k} stops must be visited, but only {len(visitable)} of the {n_stops} stops can "
                "be visited at all."
            )
        disjoint = len({s for g in rules.groups for s in g}) == sum(len(g) for g in rules.groups)
        if rules.groups and disjoint and rules.k < len(rules.groups):
            found.append(
                f"Exactly {rules.k} stops must be visited, but one stop from each of {len(rules.groups)} groups "
                "is needed."
            )
    most = max_visits(problem, rules, visitable)
    need_routes = fleet.lo
    if need_routes > most:
        what = f"all {need_routes} routes" if fleet.fixed else f"at least {need_routes} routes"
        found.append(
            f"{what[0].upper()}{what[1:]} must visit at least one stop, but at most {most} stop"
            f"{'s' if most != 1 else ''} can be visited."
        )
    fewest = min_visits(problem, rules)
    if rules.max_stops is not None and fleet.upper is not None:
        room = rules.max_stops * fleet.upper
        if fewest > room:
            found.append(
                f"At least {fewest} stops must be visited, but {fleet.upper} route{'s' if fleet.upper > 1 else ''}"
                f" of at most {rules.max_stops} stops hold only {room}."
            )
    return found


def _load_reasons(problem: Indexed, rules: Rules, fleet: Fleet, visitable: list[str]) -> list[str]:
    if rules.capacity is None or fleet.upper is None:
        return []
    demands = [float(problem.demand[problem.index_of[s]]) for s in problem.stops if s not in problem.optional]
    total = sum(demands)
    if rules.k is not None:
        total = sum(sorted(float(problem.demand[problem.index_of[s]]) for s in visitable)[: rules.k])
    room = rules.capacity * fleet.upper
    if exceeds(total, room):
        return [
            f"The stops' demands add up to {_num(total)}, more than {fleet.upper} vehicle"
            f"{'s' if fleet.upper > 1 else ''} of capacity {_num(rules.capacity)} can carry ({_num(room)})."
        ]
    return []


def _precedence_reasons(problem: Indexed, rules: Rules) -> list[str]:
    found = []
    required = must_visit(problem, rules)
    for p in rules.precedences:
        if p.before == p.after and p.before in required:
            found.append(f"{p.before} must be visited before itself, which no answer can do.")
        rb, ra = rules.pins.get(p.before), rules.pins.get(p.after)
        if rb is None or ra is None or p.before not in required or p.after not in required:
            continue
        if p.same_route and rb != ra:
            found.append(
                f"{p.before} and {p.after} must share a route, but {p.before} is assigned to route {rb + 1} "
                f"and {p.after} to route {ra + 1}."
            )
        elif rb > ra:
            found.append(
                f"{p.before} must come before {p.after}, but {p.before} is assigned to route {rb + 1} and "
                f"{p.after} to the earlier route {ra + 1}."
            )
    cycle = _cycle([(p.before, p.after) for p in rules.precedences if p.before != p.after], required)
    if cycle:
        shown = ", ".join(f"{a} before {b}" for a, b in zip(cycle, cycle[1:] + cycle[:1], strict=True))
        found.append(
            f"The precedence rules form a cycle ({shown}): no order goes round a circle, so they cannot all hold."
        )
    return found


def _cycle(edges: list[tuple[str, str]], required: set[str]) -> list[str]:
    """A cycle among stops that must be visited in the 'before' graph, as the list of its stops, or []."""
    succ: dict[str, list[str]] = {}
    for a, b in edges:
        if a in required and b in required:
            succ.setdefault(a, []).append(b)
    state: dict[str, int] = {}
    for root in succ:
        if state.get(root):
            continue
        stack = [(root, iter(succ.get(root, [])))]
        path = [root]
        state[root] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                stack.pop()
                path.pop()
                state[node] = 2
            elif state.get(nxt) == 1:
                return path[path.index(nxt) :]
            elif not state.get(nxt):
                state[nxt] = 1
                path.append(nxt)
                stack.append((nxt, iter(succ.get(nxt, []))))
    return []


# --- fleet problems: why a stop is left unassigned --------------------------------------------------------


def vehicle_misfits(problem: Compiled, stop: str) -> list[tuple[int, list[Violation]]]:
    """For each vehicle, what breaks when it serves `stop` alone (with its shipment's other end), as the
    verifier says it; an empty list for a vehicle that could take it."""
    fleet = problem.fleet
    assert fleet is not None
    alone = [stop]
    if stop in fleet.partner:
        partner = fleet.partner[stop]
        alone = [stop, partner] if fleet.shipment[stop][0] > 0 else [partner, stop]
    out = []
    for v in range(len(fleet.vehicles)):
        routes: list[list[str]] = [[] for _ in range(v)] + [alone]
        out.append((v, verify(problem, routes).violations))
    return out


def _misfit_words(problem: Compiled, stop: str, v: int, violation: Violation) -> str:
    """One vehicle's reason for not taking a stop alone, in words that name the cause."""
    assert problem.fleet is not None
    vehicle = problem.fleet.vehicles[v]
    name = vehicle.label(v)
    kind = violation.kind
    if kind == "skills":
        missing = sorted(problem.fleet.skills[problem.index_of[stop]] - vehicle.skill_set)
        return f"{name} lacks the skill {', '.join(missing)}"
    if kind == "vehicle_capacity" and vehicle.capacity is not None:
        return f"its amount exceeds the capacity of {name} ({', '.join(_num(c) for c in vehicle.capacity)})"
    if kind == "stop_windows":
        return f"{name} cannot arrive before its last time window closes"
    if kind == "shift" and vehicle.shift is not None:
        return f"the shift of {name} ({_num(vehicle.shift[0])}-{_num(vehicle.shift[1])}) is too short to serve it"
    if kind == "max_tasks":
        return f"{name} may serve at most {vehicle.max_tasks} stops"
    if kind == "max_travel_time":
        return f"serving it takes {name} over its max_travel_time"
    if kind == "max_distance":
        return f"serving it takes {name} over its max_distance"
    if kind == "breaks":
        return f"{name} cannot take its breaks within their windows and still serve it in time"
    return violation.message.rstrip(".")


def unserved_reason(problem: Compiled, stop: str) -> str:
    """Why a fleet problem's stop is left unassigned, in words: what excludes it from every vehicle (no
    vehicle with the skill, the window closes before any vehicle can arrive, the amount exceeds every
    capacity, the shift is too short), or, when some vehicle could serve it alone, that no route of the
    answer had room for it."""
    misfits = vehicle_misfits(problem, stop)
    able = [v for v, found in misfits if not found]
    assert problem.fleet is not None
    vehicles = problem.fleet.vehicles
    if able:
        names = ", ".join(vehicles[v].label(v) for v in able[:3]) + (" and others" if len(able) > 3 else "")
        return (
            f"{stop} could be served alone by {names}, but the answer found has no room for it on any route "
            "without breaking a capacity, time window, shift or limit, or leaving out stops of higher priority."
        )
    skills = problem.fleet.skills[problem.index_of[stop]]
    nobody = sorted(skills - frozenset().union(*(v.skill_set for v in vehicles)))
    if nobody:
        return f"{stop} needs the skill {', '.join(nobody)}, which no vehicle has."
    words = dict.fromkeys(_misfit_words(problem, stop, v, found[0]) for v, found in misfits)
    return f"{stop} fits no vehicle: " + "; ".join(words) + "."
