"""Hypothesis strategies: small random specs over every metric, route shape and constraint kind, and
candidate answers from plausible to garbage (repeats, missing stops, depots inside, unknown labels, too
many routes)."""

from __future__ import annotations

import itertools
from typing import Any

from hypothesis import strategies as st

from app.problem.constraints import CONSTRAINT_KINDS, FLEET_ONLY_KINDS
from app.problem.spec import Metric, Objective, ProblemSpec
from tests.verify import reference

POOL = ["A", "B", "C", "D", "E", "F", "G", "Depot", "Hotel 2", "St. Mary's"]
UNKNOWN = "Nowhere"
KINDS = [cls.model_fields["kind"].default for cls in CONSTRAINT_KINDS if cls not in FLEET_ONLY_KINDS]
# factors for a limit against what an answer reaches: well inside/outside, outside by more than rounding
# noise (1e-6), and inside rounding noise (1e-12), which must never be a violation
NEAR = st.sampled_from([0.9, 1.0 - 1e-6, 1.0 - 1e-12, 1.0, 1.0 + 1e-12, 1.0 + 1e-6, 1.1])


def _scale(spec: ProblemSpec) -> float:
    """The longest distance between two locations, so limits and windows are neither always nor never met."""
    labels = [loc.label for loc in spec.locations]
    longest = max(reference.distance(spec, a, b) for a, b in itertools.product(labels, labels))
    return max(longest, 1.0)


PLANE = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
# halves: some distances land exactly on a rounding boundary (3, 4 -> 2.5), none a hair from one
HALVES = st.integers(-100, 100).map(lambda v: v / 2)
LATITUDE = st.floats(-60, 60, allow_nan=False)
LONGITUDE = st.floats(-170, 170, allow_nan=False)
DEMAND = st.sampled_from([0, 0, 1, 2, 3, 5, 8, 2.5])
SERVICE = st.sampled_from([0, 0, 1, 2.5])
PRIZE = st.none() | st.none() | st.none() | st.sampled_from([0, 1, 10, 50, 1000])


def _location(draw: st.DrawFn, label: str, metric: Metric) -> dict[str, Any]:
    loc: dict[str, Any] = {"label": label}
    if metric is Metric.euclidean:
        loc["x"], loc["y"] = draw(PLANE), draw(PLANE)
    elif metric in (Metric.euc_2d, Metric.euclidean_trunc1):
        loc["x"], loc["y"] = draw(HALVES), draw(HALVES)
    elif metric in (Metric.haversine_km, Metric.road):  # road: as the road engine's numbers left it (app/roads)
        loc["lat"], loc["lon"] = draw(LATITUDE), draw(LONGITUDE)
    elif metric is Metric.tsplib_geo:  # DDD.MM latitude and longitude
        loc["x"], loc["y"] = draw(LATITUDE), draw(LONGITUDE)
    elif metric.tsplib_type is not None:
        loc["x"], loc["y"] = draw(HALVES), draw(HALVES)
    loc["demand"] = draw(DEMAND)
    loc["service_time"] = draw(SERVICE)
    prize = draw(PRIZE)
    if prize is not None:
        loc["prize"] = prize
    return loc


def _matrix(draw: st.DrawFn, n: int) -> list[list[float]]:
    cell = st.integers(0, 60)
    rows = [[float(draw(cell)) for _ in range(n)] for _ in range(n)]
    if draw(st.integers(0, 3)) != 0:
        for i in range(n):
            rows[i][i] = 0.0
    return rows


@st.composite
def _routes(draw: st.DrawFn, labels: list[str]) -> dict[str, Any]:
    label = st.sampled_from(labels)
    routes: dict[str, Any] = {"empty_allowed": draw(st.booleans())}
    shape = draw(st.sampled_from(["fixed", "free", "each"]))
    if shape == "each":
        k = draw(st.integers(1, 3))
        routes["each"] = [{"start": draw(label), "end": draw(st.none() | label)} for _ in range(k)]
        if draw(st.booleans()):  # `each` fixes the count; saying it again is allowed
            routes["count"] = k
        return routes
    routes["start"] = draw(label)
    routes["end"] = draw(st.none() | label)
    routes["open_end"] = draw(st.booleans()) if routes["end"] is None else False
    if shape == "fixed":
        routes["count"] = draw(st.integers(1, 3))
    else:
        routes["count"] = None
        routes["min_count"] = draw(st.integers(0, 2))
        routes["max_count"] = draw(st.none() | st.integers(max(1, routes["min_count"]), 3))
    return routes


@st.composite
def _constraint(draw: st.DrawFn, spec: ProblemSpec, scale: float) -> dict[str, Any]:
    """Any kind, with random parameters; labels are stops (constraints are about stops, not depots) and
    an assignment names a route that exists."""
    stops = reference.stops(spec)
    label = st.sampled_from(stops or ["unused"])
    fraction = st.floats(0.05, 4.0, allow_nan=False)
    kind = draw(st.sampled_from(KINDS))
    if kind in ("precedence", "assignment", "one_per_group") and not stops:
        kind = "visit_exactly"
    day = st.integers(1, reference.most_routes(spec) or 4)
    if kind == "max_route_length":
        return {"kind": kind, "limit": scale * draw(fraction)}
    if kind == "max_stops_per_route":
        return {"kind": kind, "limit": draw(st.integers(1, 4))}
    if kind == "capacity":
        return {"kind": kind, "capacity": draw(st.sampled_from([1, 3, 5, 8, 12, 20, 40]))}
    if kind == "time_windows":
        start_time = draw(st.sampled_from([0.0, 5.0]))
        end_by = draw(st.none() | fraction.map(lambda f: start_time + 3 * f * scale))
        return {
            "kind": kind,
            "speed": draw(st.sampled_from([0.5, 1.0, 2.0])),
            "start_time": start_time,
            "end_by": end_by,
        }
    if kind == "precedence":
        before, after = draw(label), draw(label)
        if before == after:  # "A before A" is refused by the spec; ask for a day instead
            return {"kind": "assignment", "stop": before, "route": draw(day)}
        return {"kind": kind, "before": before, "after": after, "same_route": draw(st.booleans())}
    if kind == "assignment":
        return {"kind": kind, "stop": draw(label), "route": draw(day)}
    if kind == "visit_exactly":
        return {"kind": kind, "k": draw(st.integers(0, len(spec.locations)))}
    groups = draw(st.lists(st.lists(label, min_size=1, max_size=3), min_size=1, max_size=2))
    return {"kind": kind, "groups": groups}


@st.composite
def specs(draw: st.DrawFn, fewest: int = 2) -> ProblemSpec:
    """A valid spec of `fewest` to 7 locations: any metric, route shape, constraints and objective."""
    n = draw(st.integers(fewest, 7))
    labels = draw(st.lists(st.sampled_from(POOL), min_size=n, max_size=n, unique=True))
    metric = draw(st.sampled_from(list(Metric)))
    data: dict[str, Any] = {
        "locations": [_location(draw, label, metric) for label in labels],
        "metric": metric.value,
        "routes": draw(_routes(labels)),
        "objective": draw(st.sampled_from(list(Objective))).value,
    }
    if metric in (Metric.matrix, Metric.road):
        data["matrix"] = _matrix(draw, n)
    bare = ProblemSpec.model_validate(data)
    scale = _scale(bare)
    for loc in data["locations"]:
        if draw(st.integers(0, 2)) == 0:
            early = scale * draw(st.floats(0, 3, allow_nan=False))
            loc["window"] = [early, early + scale * draw(st.floats(0, 3, allow_nan=False))]
    data["constraints"] = draw(st.lists(_constraint(bare, scale), max_size=3 if draw(st.booleans()) else 1))
    return ProblemSpec.model_validate(data)


@st.composite
def candidates(draw: st.DrawFn, spec: ProblemSpec) -> list[list[str]]:
    """Routes for `spec`: a random split of a random order of the stops, then up to three mistakes."""
    stops = draw(st.permutations(reference.stops(spec)))
    optional = reference.optional_stops(spec)
    stops = [s for s in stops if s not in optional or draw(st.booleans())]
    most = reference.most_routes(spec)
    fewest = spec.routes.count if spec.routes.count is not None else spec.routes.min_count
    k = draw(st.integers(0, (most if most is not None else 3) + 1) | st.just(max(fewest, 1 if stops else 0)))
    routes: list[list[str]] = [[] for _ in range(k)]
    if k and draw(st.booleans()):  # spread the stops so that no route is left empty when it can be helped
        for index, s in enumerate(stops):
            routes[index % k].append(s)
    else:
        for s in stops:
            if routes:
                routes[draw(st.integers(0, k - 1))].append(s)
    everything = [loc.label for loc in spec.locations]
    mistakes = st.lists(st.sampled_from(["repeat", "drop", "depot", "unknown", "extra"]), max_size=3)
    for mistake in draw(st.just([]) | mistakes):
        if not routes:
            routes.append([])
        r = routes[draw(st.integers(0, len(routes) - 1))]
        if mistake == "repeat" and stops:
            r.insert(draw(st.integers(0, len(r))), draw(st.sampled_from(stops)))
        elif mistake == "drop" and r:
            r.pop(draw(st.integers(0, len(r) - 1)))
        elif mistake == "depot":
            r.insert(draw(st.integers(0, len(r))), draw(st.sampled_from(sorted(reference.depots(spec)))))
        elif mistake == "unknown":
            r.insert(draw(st.integers(0, len(r))), draw(st.sampled_from([UNKNOWN, *everything])))
        elif mistake == "extra":
            routes.append(draw(st.lists(st.sampled_from(everything), max_size=2)))
    return routes


@st.composite
def clean_candidates(draw: st.DrawFn, spec: ProblemSpec) -> list[list[str]]:
    """Routes that keep every structural rule when the spec allows it, so side constraints decide."""
    stops = draw(st.permutations(reference.stops(spec)))
    optional = reference.optional_stops(spec)
    stops = [s for s in stops if s not in optional or draw(st.booleans())]
    routes_spec = spec.routes
    if routes_spec.count is not None:
        k = routes_spec.count
    else:
        most = routes_spec.max_count if routes_spec.max_count is not None else max(len(stops), 1)
        k = draw(st.integers(min(routes_spec.min_count, most), max(routes_spec.min_count, most)))
    if len(stops) < k:  # too few stops to fill every route: one each, the rest empty
        return [[s] for s in stops] + [[] for _ in range(k - len(stops))]
    inner = st.integers(1, len(stops) - 1) if len(stops) > 1 else st.nothing()
    cuts = sorted(draw(st.lists(inner, min_size=k - 1, max_size=k - 1, unique=True))) if k > 1 else []
    bounds = [0, *cuts, len(stops)]
    return [list(stops[bounds[i] : bounds[i + 1]]) for i in range(k)]


def _laid(spec: ProblemSpec, routes: list[list[str]]) -> list[reference.Laid]:
    return reference.lay_out(spec, routes)[0]


@st.composite
def tight_constraint(
    draw: st.DrawFn, spec: ProblemSpec, routes: list[list[str]], kind: str | None = None
) -> dict[str, Any]:
    """A constraint (of `kind`, or any) whose parameter sits on, just inside or just outside what `routes`
    reach, or that names the stops `routes` visit."""
    laid = _laid(spec, routes)
    stops = reference.stops(spec)
    visited = [s for r in laid for s in r.stops] or stops
    near = NEAR
    kind = kind or draw(st.sampled_from(KINDS))
    if kind in ("precedence", "assignment", "one_per_group") and not visited:
        kind = "visit_exactly"  # no stop to name
    if kind == "max_route_length":
        longest = max([reference.length(spec, r) for r in laid], default=0.0)
        return {"kind": kind, "limit": longest * draw(near) if longest > 0 else 0.5}
    if kind == "max_stops_per_route":
        most = max([len(r.stops) for r in laid], default=0)
        return {"kind": kind, "limit": max(1, most + draw(st.sampled_from([-1, -1, 0, 1])))}
    if kind == "capacity":
        by_label = {loc.label: loc for loc in spec.locations}
        load = max([sum(by_label[s].demand for s in r.stops) for r in laid], default=0.0)
        return {"kind": kind, "capacity": load * draw(near) if load > 0 else 1.0}
    if kind == "time_windows":
        speed = draw(st.sampled_from([0.5, 1.0, 2.0]))
        back = [
            sum(reference.legs(spec, r)) / speed + sum(spec.location(s).service_time for s in r.stops)
            for r in laid
            if r.stops and r.end is not None
        ]
        end_by = max(back) * draw(near) if back and max(back) > 0 else None
        return {"kind": kind, "speed": speed, "end_by": draw(st.none() | st.just(end_by))}
    if kind == "precedence" and len(visited) > 1:
        pair = draw(st.permutations(visited))[:2]
        busy = [r.stops for r in laid if r.stops]
        if len(busy) > 1 and draw(st.booleans()):  # on two routes, in order: same_route alone decides
            pair = [draw(st.sampled_from(busy[0])), draw(st.sampled_from(busy[-1]))]
        return {"kind": kind, "before": pair[0], "after": pair[1], "same_route": draw(st.booleans())}
    if kind in ("assignment", "precedence"):  # a precedence needs two visited stops; else ask for a day
        kind = "assignment"
        stop = draw(st.sampled_from(visited))
        at = reference.where(laid, stop)
        other = st.integers(1, reference.most_routes(spec) or 3)
        route = at[0] if at is not None and draw(st.booleans()) else draw(other)
        return {"kind": kind, "stop": stop, "route": route}
    if kind == "visit_exactly":
        count = sum(len(r.stops) for r in laid)
        return {"kind": kind, "k": max(0, count + draw(st.sampled_from([-1, 0, 0, 1])))}
    label = st.sampled_from(stops)
    left_out = [s for s in stops if reference.where(laid, s) is None]
    one_hit = st.tuples(st.sampled_from(visited), st.lists(st.sampled_from(left_out or visited), max_size=1))
    two_hits = st.permutations(visited).map(lambda order: order[:2])  # both visited: one too many
    group = one_hit.map(lambda pair: [pair[0], *pair[1]]) | two_hits | st.lists(label, min_size=1, max_size=2)
    return {"kind": kind, "groups": draw(st.lists(group, min_size=1, max_size=2))}


def with_constraints(spec: ProblemSpec, constraints: list[dict[str, Any]]) -> ProblemSpec:
    data = spec.model_dump(mode="json")
    data["constraints"] = constraints
    return ProblemSpec.model_validate(data)


@st.composite
def tight_windows(draw: st.DrawFn, spec: ProblemSpec, routes: list[list[str]]) -> ProblemSpec:
    """`spec` with a time_windows constraint whose windows close on, just before or just after the moment
    `routes` reach each stop, and whose end_by is on the latest or earliest return to a depot."""
    speed = draw(st.sampled_from([0.5, 1.0, 2.0]))
    start_time = draw(st.sampled_from([0.0, 3.0]))
    data = spec.model_dump(mode="json")
    by_label = {loc["label"]: loc for loc in data["locations"]}
    for loc in data["locations"]:
        loc["window"] = None
        loc["service_time"] = draw(st.sampled_from([0.0, 0.0, 2.0, 10.0]))
    spec = ProblemSpec.model_validate(data)
    returns = []
    for route in _laid(spec, routes):
        if not route.stops:
            continue
        clock, here = start_time, route.start
        for label in route.stops:
            clock += reference.distance(spec, here, label) / speed
            if draw(st.integers(0, 3)) != 0:
                latest = clock * draw(NEAR) if clock else draw(st.sampled_from([-1.0, 0.0, 1.0]))
                early = min(clock, latest) - draw(st.sampled_from([0.0, 1.0, 10.0]))
                if draw(st.integers(0, 4)) == 0:  # opens later: the vehicle waits, later stops shift
                    early = latest = clock + draw(st.sampled_from([1.0, 5.0]))
                    clock = early
                by_label[label]["window"] = [early, latest]
            clock += spec.location(label).service_time
            here = label
        if route.end is not None:
            returns.append(clock + reference.distance(spec, here, route.end) / speed)
    constraint: dict[str, Any] = {"kind": "time_windows", "speed": speed, "start_time": start_time}
    if returns and draw(st.booleans()):
        constraint["end_by"] = draw(st.sampled_from([max(returns), min(returns)])) * draw(NEAR)
    data["constraints"] = [constraint]
    return ProblemSpec.model_validate(data)
