"""Provable infeasibility, found before any search: the error names the constraints that clash.

Each check is a bound no answer can beat: a stop heavier than a vehicle, more demand than the fleet
carries, a stop whose round trip alone breaks the length limit, a window that closes before anyone can
arrive, more fixed routes than stops, a stop assigned to a day that does not exist, precedence in a circle.
"""

from __future__ import annotations

from app.problem.constraints import Assignment, Capacity, MaxRouteLength, Precedence, TimeWindows, VisitExactly
from app.problem.metrics import distance_matrix
from app.problem.spec import ProblemSpec


def _fmt(value: float) -> str:
    return f"{value:.3f}".rstrip("0").rstrip(".")


def _ends(spec: ProblemSpec) -> list[tuple[int, int | None]]:
    index = {loc.label: i for i, loc in enumerate(spec.locations)}
    out = []
    for r in range(spec.route_slots()):
        ends = spec.routes.ends(r)
        out.append((index[ends.start], index[ends.end] if ends.end is not None else None))
    return out


def find_conflict(spec: ProblemSpec) -> str | None:
    """A sentence naming the clash, or None when no simple bound proves the problem infeasible."""
    stops = spec.stop_labels()
    index = {loc.label: i for i, loc in enumerate(spec.locations)}
    routes = spec.routes
    for check in (_capacity, _length, _windows):
        message = check(spec, stops, index)
        if message:
            return message
    if (
        routes.count is not None
        and not routes.empty_allowed
        and routes.count > len(stops)
        and not any(isinstance(c, VisitExactly) for c in spec.constraints)
    ):
        return (
            f"{routes.count} routes must each visit at least one stop, but there are only {len(stops)} stops. "
            "Allow empty routes or use fewer routes."
        )
    upper = routes.upper_count
    for c in spec.constraints:
        if isinstance(c, Assignment) and upper is not None and c.route > upper:
            return f"{c.stop} is assigned to route (day) {c.route}, but there are only {upper}."
        if isinstance(c, VisitExactly) and c.k > len(stops):
            return f"Exactly {c.k} stops must be visited, but there are only {len(stops)}."
    return _precedence_cycle(spec)


def _capacity(spec: ProblemSpec, stops: list[str], index: dict[str, int]) -> str | None:
    caps = [c for c in spec.constraints if isinstance(c, Capacity)]
    if not caps:
        return None
    capacity = caps[0].capacity
    demand = {s: spec.locations[index[s]].demand for s in stops}
    for stop, amount in demand.items():
        if amount > capacity + 1e-9:
            return (
                f"{stop} needs {_fmt(amount)}, more than one vehicle carries ({_fmt(capacity)}), and an order "
                "is never split: the capacity constraint cannot be met."
            )
    upper = spec.routes.upper_count
    total = sum(demand.values())
    if upper is not None and total > upper * capacity + 1e-9:
        return (
            f"The stops need {_fmt(total)} in total, but {upper} vehicles of capacity {_fmt(capacity)} carry at "
            f"most {_fmt(upper * capacity)}: the capacity and the number of vehicles conflict."
        )
    return None


def _length(spec: ProblemSpec, stops: list[str], index: dict[str, int]) -> str | None:
    limits = [c for c in spec.constraints if isinstance(c, MaxRouteLength)]
    if not limits:
        return None
    limit = min(c.limit for c in limits)
    matrix = distance_matrix(spec)
    ends = _ends(spec)
    for stop in stops:
        s = index[stop]
        best = min(matrix[a, s] + (matrix[s, b] if b is not None else 0.0) for a, b in ends)
        if best > limit + 1e-9:
            return (
                f"{stop} is too far away: just going there and back is {_fmt(best)}, more than the route length "
                f"limit of {_fmt(limit)}. No route can include it."
            )
    return None


def _windows(spec: ProblemSpec, stops: list[str], index: dict[str, int]) -> str | None:
    timed = [c for c in spec.constraints if isinstance(c, TimeWindows)]
    if not timed:
        return None
    tw = timed[0]
    matrix = distance_matrix(spec)
    ends = _ends(spec)
    for stop in stops:
        loc = spec.locations[index[stop]]
        s = index[stop]
        arrival = min(tw.start_time + matrix[a, s] / tw.speed for a, _ in ends)
        if loc.window is not None and arrival > loc.window[1] + 1e-9:
            return (
                f"{stop}'s time window closes at {_fmt(loc.window[1])}, but the earliest possible arrival is "
                f"{_fmt(arrival)}: the time window cannot be met."
            )
        if tw.end_by is not None:
            begin = max(arrival, loc.window[0]) if loc.window is not None else arrival
            back = min(begin + loc.service_time + (matrix[s, b] / tw.speed if b is not None else 0.0) for _, b in ends)
            if back > tw.end_by + 1e-9:
                return (
                    f"Serving {stop} and returning takes until {_fmt(back)} at the earliest, after the return "
                    f"deadline {_fmt(tw.end_by)}: the time windows cannot be met."
                )
    return None


def _precedence_cycle(spec: ProblemSpec) -> str | None:
    edges: dict[str, set[str]] = {}
    for c in spec.constraints:
        if isinstance(c, Precedence):
            edges.setdefault(c.before, set()).add(c.after)
    assigned = {c.stop: c.route for c in spec.constraints if isinstance(c, Assignment)}
    for c in spec.constraints:
        if (
            isinstance(c, Precedence)
            and c.before in assigned
            and c.after in assigned
            and assigned[c.before] > assigned[c.after]
        ):
            return (
                f"{c.before} must come before {c.after}, but {c.before} is assigned to day {assigned[c.before]} "
                f"and {c.after} to day {assigned[c.after]}."
            )
    cycle = _cycle(edges)
    if cycle:
        return "The precedence rules form a circle (" + " before ".join(cycle) + "), so none can be met."
    return None


def _cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """A path from a start into a circle of `edges` (ending where the circle closes), or None. Depth-first
    with its own stack, so a chain of thousands of rules ("S1 before S2 before ...") cannot overflow."""
    state: dict[str, int] = {}  # 1 while on the stack, 2 when done
    for root in list(edges):
        if state.get(root) is not None:
            continue
        state[root] = 1
        stack = [(root, iter(edges.get(root, ())))]
        while stack:
            node, children = stack[-1]
            for nxt in children:
                if state.get(nxt) == 1:
                    return [n for n, _ in stack] + [nxt]
                if state.get(nxt) is None:
                    state[nxt] = 1
                    stack.append((nxt, iter(edges.get(nxt, ()))))
                    break
            else:
                state[node] = 2
                stack.pop()
    return None
