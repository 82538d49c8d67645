"""An independent brute-force checker, written from the documented rules and not from app/verify.py.

It shares nothing with the verifier but the ProblemSpec it reads: distances are recomputed with math,
each rule is a plain loop, and nothing is cached. The property tests hold the verifier to it, so a bug has
to be made twice, in two different shapes, to go unnoticed.

Rules, as the docstrings of spec.py, constraints.py and verify.py state them:

- Routes are lists of stop labels in route (day) order, depots left out; route i starts and ends where
  `spec.routes.ends(i)` says (end None: the route ends at its last stop). With a shared start/end every
  route uses the same ends.
- A label that is not a location, or a depot inside a route, is a violation and is left out of the route.
- A route past the most allowed (the fixed count, or `max_count`) is a violation and is not laid out.
- Every stop (a location that is not a depot) is visited exactly once, unless it is optional: it has a
  prize, or a `visit_exactly` constraint makes every stop optional, or it is in a `one_per_group` group.
- A fixed count needs that many routes, each visiting a stop unless `empty_allowed`; a free count needs
  at least `min_count` routes that visit a stop.
- Side constraints: route length (depot legs included) within `max_route_length`; stops per route within
  `max_stops_per_route`; route demand within `capacity`; for `time_windows`, service starts inside each
  window (early arrivals wait), travel time is distance / speed, every route leaves at `start_time`, the
  end depot is reached by `end_by`; `precedence` puts `before` earlier (same route, or an earlier route)
  when both are visited; `assignment` puts a visited stop on the given route; `visit_exactly` counts the
  stops visited; `one_per_group` visits exactly one stop of each group.
- Objective: total distance plus the prizes of the stops left out; or the longest route; or the longest
  single leg.
- An empty route is a vehicle (day) left unused: it has no legs, length 0, and is not on the clock, so
  writing it as [] and leaving it out are the same answer (see test_known_bugs.py for why this is said).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from app.problem import constraints as kinds
from app.problem.constraints import Constraint
from app.problem.spec import ProblemSpec

EARTH_RADIUS_KM = 6371.0
TOLERANCE = 1e-9  # relative slack for "over the limit", so float noise is never a violation


@dataclass
class Laid:
    """One route as driven: where it starts, the stops kept, where it ends (None: open)."""

    start: str
    stops: list[str]
    end: str | None


def distance(spec: ProblemSpec, a: str, b: str) -> float:
    """The spec's metric between two labels, computed from scratch."""
    labels = [loc.label for loc in spec.locations]
    i, j = labels.index(a), labels.index(b)
    metric = spec.metric.value
    if metric in ("matrix", "road"):  # road: the engine's km, put in by app/roads/resolve.py
        assert spec.matrix is not None
        return float(spec.matrix[i][j])
    p, q = spec.locations[i], spec.locations[j]
    if metric == "haversine_km":
        assert p.lat is not None and p.lon is not None and q.lat is not None and q.lon is not None
        phi1, phi2 = math.radians(p.lat), math.radians(q.lat)
        dphi = phi2 - phi1
        dlam = math.radians(q.lon) - math.radians(p.lon)
        h = math.sin(dphi / 2) ** 2 + math.cos(phi1) * math.cos(phi2) * math.sin(dlam / 2) ** 2
        return 2 * EARTH_RADIUS_KM * math.asin(math.sqrt(min(1.0, max(0.0, h))))
    assert p.x is not None and p.y is not None and q.x is not None and q.y is not None
    if metric.startswith("tsplib_"):
        return 0.0 if i == j else _tsplib(metric.removeprefix("tsplib_"), p.x, p.y, q.x, q.y)
    d = math.hypot(p.x - q.x, p.y - q.y)
    if metric == "euc_2d":
        return float(math.floor(d + 0.5))
    if metric == "euclidean_trunc1":
        return math.floor(10 * d + 1e-9) / 10
    return d


def _nint(value: float) -> float:
    return float(math.floor(value + 0.5))


def _geo_radians(value: float) -> float:
    degrees = math.trunc(value)
    return 3.141592 * (degrees + 5.0 * (value - degrees) / 3.0) / 180.0


def _tsplib(kind: str, x1: float, y1: float, x2: float, y2: float) -> float:
    """Reinelt's TSPLIB 95 definitions, one pair at a time."""
    dx, dy = x1 - x2, y1 - y2
    if kind == "att":
        r = math.sqrt((dx * dx + dy * dy) / 10.0)
        return _nint(r) + 1 if _nint(r) < r else _nint(r)
    if kind == "ceil_2d":
        return float(math.ceil(math.sqrt(dx * dx + dy * dy)))
    if kind == "man_2d":
        return _nint(abs(dx) + abs(dy))
    if kind == "max_2d":
        return max(_nint(abs(dx)), _nint(abs(dy)))
    assert kind == "geo"
    lat1, lon1, lat2, lon2 = map(_geo_radians, (x1, y1, x2, y2))
    q1, q2, q3 = math.cos(lon1 - lon2), math.cos(lat1 - lat2), math.cos(lat1 + lat2)
    return float(math.trunc(6378.388 * math.acos(max(-1.0, min(1.0, 0.5 * ((1 + q1) * q2 - (1 - q1) * q3)))) + 1.0))


def over(value: float, limit: float) -> bool:
    """Over the limit by more than rounding noise."""
    return value > limit + TOLERANCE * max(1.0, abs(limit))


def slot_ends(spec: ProblemSpec, index: int) -> tuple[str, str | None]:
    """(start, end) of route `index`; with shared ends every route has the same."""
    ends = spec.routes.ends(index if spec.routes.each is not None else 0)
    return ends.start, ends.end


def depots(spec: ProblemSpec) -> set[str]:
    slots = len(spec.routes.each) if spec.routes.each is not None else 1
    found: set[str] = set()
    for i in range(slots):
        start, end = slot_ends(spec, i)
        found.add(start)
        if end is not None:
            found.add(end)
    return found


def stops(spec: ProblemSpec) -> list[str]:
    hubs = depots(spec)
    return [loc.label for loc in spec.locations if loc.label not in hubs]


def optional_stops(spec: ProblemSpec) -> set[str]:
    found = {loc.label for loc in spec.locations if loc.prize is not None}
    for c in spec.constraints:
        if isinstance(c, kinds.VisitExactly):
            found.update(stops(spec))
        elif isinstance(c, kinds.OnePerGroup):
            for group in c.groups:
                found.update(group)
    return found - depots(spec)


def most_routes(spec: ProblemSpec) -> int | None:
    return spec.routes.count if spec.routes.count is not None else spec.routes.max_count


def lay_out(spec: ProblemSpec, routes: Sequence[Sequence[str]]) -> tuple[list[Laid], bool]:
    """The routes as driven, and whether the structure was broken while laying them out."""
    known = {loc.label for loc in spec.locations}
    hubs = depots(spec)
    limit = most_routes(spec)
    broken = False
    laid: list[Laid] = []
    for i, route in enumerate(routes):
        if limit is not None and i >= limit:
            broken = True
            continue
        kept = []
        for label in route:
            if label not in known or label in hubs:
                broken = True
            else:
                kept.append(label)
        start, end = slot_ends(spec, i)
        laid.append(Laid(start, kept, end))
    return laid, broken


def legs(spec: ProblemSpec, route: Laid) -> list[float]:
    if not route.stops:
        return []  # unused: see the module docstring
    path = [route.start, *route.stops] + ([route.end] if route.end is not None else [])
    return [distance(spec, path[k], path[k + 1]) for k in range(len(path) - 1)]


def length(spec: ProblemSpec, route: Laid) -> float:
    total = 0.0
    for leg in legs(spec, route):
        total += leg
    return total


def structure_ok(spec: ProblemSpec, laid: list[Laid]) -> bool:
    """Each stop at most once, every required stop visited, the route count respected."""
    seen: dict[str, int] = {}
    for route in laid:
        for label in route.stops:
            seen[label] = seen.get(label, 0) + 1
    if any(times > 1 for times in seen.values()):
        return False
    needed = [s for s in stops(spec) if s not in optional_stops(spec)]
    if any(s not in seen for s in needed):
        return False
    used = len([r for r in laid if r.stops])
    if spec.routes.count is not None:
        if not spec.routes.empty_allowed and (len(laid) < spec.routes.count or used < len(laid)):
            return False
    elif used < spec.routes.min_count:
        return False
    return True


def where(laid: list[Laid], label: str) -> tuple[int, int] | None:
    """(route number from 1, position) of the first visit, None if never visited."""
    for number, route in enumerate(laid, start=1):
        for k, s in enumerate(route.stops):
            if s == label:
                return number, k
    return None


def time_windows_ok(spec: ProblemSpec, c: kinds.TimeWindows, laid: list[Laid]) -> bool:
    by_label = {loc.label: loc for loc in spec.locations}
    for route in laid:
        if not route.stops:
            continue  # unused: see the module docstring
        clock = c.start_time
        here = route.start
        for label in route.stops:
            clock += distance(spec, here, label) / c.speed
            window = by_label[label].window
            if window is not None:
                clock = max(clock, window[0])
                if over(clock, window[1]):
                    return False
            clock += by_label[label].service_time
            here = label
        if route.end is not None:
            clock += distance(spec, here, route.end) / c.speed
            if c.end_by is not None and over(clock, c.end_by):
                return False
    return True


def constraint_ok(spec: ProblemSpec, c: Constraint, laid: list[Laid]) -> bool:
    """One side constraint, by its kind, in plain loops."""
    by_label = {loc.label: loc for loc in spec.locations}
    if isinstance(c, kinds.MaxRouteLength):
        return not any(over(length(spec, r), c.limit) for r in laid)
    if isinstance(c, kinds.MaxStopsPerRoute):
        return all(len(r.stops) <= c.limit for r in laid)
    if isinstance(c, kinds.Capacity):
        for r in laid:
            load = 0.0
            for s in r.stops:
                load += by_label[s].demand
            if over(load, c.capacity):
                return False
        return True
    if isinstance(c, kinds.TimeWindows):
        return time_windows_ok(spec, c, laid)
    if isinstance(c, kinds.Precedence):
        first, second = where(laid, c.before), where(laid, c.after)
        if first is None or second is None:
            return True
        if c.same_route and first[0] != second[0]:
            return False
        return first < second
    if isinstance(c, kinds.Assignment):
        at = where(laid, c.stop)
        return at is None or at[0] == c.route
    if isinstance(c, kinds.VisitExactly):
        return sum(len(r.stops) for r in laid) == c.k
    if isinstance(c, kinds.OnePerGroup):
        for group in c.groups:
            if len([s for s in group if where(laid, s) is not None]) != 1:
                return False
        return True
    if isinstance(c, kinds.PickupDelivery):  # the order and the vehicle; loads are the fleet tests' business
        first, second = where(laid, c.pickup), where(laid, c.delivery)
        if first is None or second is None:
            return first is None and second is None
        return first[0] == second[0] and first < second
    raise AssertionError(f"the reference does not know constraint kind {c.kind!r}")


def cost(spec: ProblemSpec, laid: list[Laid]) -> float:
    objective = spec.objective.value
    if objective == "longest_route":
        return max([length(spec, r) for r in laid], default=0.0)
    if objective == "longest_leg":
        return max([leg for r in laid for leg in legs(spec, r)], default=0.0)
    total = sum(length(spec, r) for r in laid)
    visited = {s for r in laid for s in r.stops}
    for loc in spec.locations:
        if loc.label in stops(spec) and loc.label not in visited and loc.prize is not None:
            total += loc.prize
    return total


def reference_check(spec: ProblemSpec, routes: Sequence[Sequence[str]]) -> tuple[bool, float]:
    """(feasible, cost) of `routes` for `spec`, by the documented rules."""
    laid, broken = lay_out(spec, routes)
    feasible = not broken and structure_ok(spec, laid)
    feasible = feasible and all(constraint_ok(spec, c, laid) for c in spec.constraints)
    return feasible, cost(spec, laid)
