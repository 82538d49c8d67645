"""The answer laid out stop by stop: where each stop is drawn, the leg to it, the arrival time and the load.

Downloads and the routes figure both read this, so the CSV says exactly what the figure shows. Leg lengths
follow the spec's metric (as the verifier measures them); arrival times exist only when the spec has time
windows, loads only when some location has a demand. A fleet run's arrivals and loads (one capacity
dimension) are its vehicles' timelines' (app/web/timelines.py), as the run page draws them.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Any, Literal

import numpy as np
from pydantic import ValidationError

from app.problem import tsplib_metrics
from app.problem.constraints import TimeWindows
from app.problem.metrics import EARTH_RADIUS_KM
from app.problem.spec import Location, Metric, ProblemSpec

Coords = Literal["xy", "geo", "none"]


@dataclass(frozen=True)
class StopPoint:
    """One visit on a route; `order` is 0 at the start depot and counts stops from 1."""

    route: int
    order: int
    label: str
    depot: bool
    px: float | None
    py: float | None
    leg: float | None
    arrival: float | None
    load: float | None

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def parse_spec(problem: dict[str, Any] | None) -> ProblemSpec | None:
    """The stored problem as a ProblemSpec, or None when absent or no longer valid."""
    if problem is None:
        return None
    try:
        return ProblemSpec.model_validate(problem)
    except ValidationError:
        return None


def coords_of(spec: ProblemSpec) -> Coords:
    """Geographic when the metric is, or when only lat/lon are given; planar when every place has x/y."""
    has_geo = all(loc.lat is not None for loc in spec.locations)
    has_xy = all(loc.x is not None for loc in spec.locations)
    if has_geo and (spec.metric in (Metric.haversine_km, Metric.road) or not has_xy):
        return "geo"
    return "xy" if has_xy else "none"


def position(loc: Location, coords: Coords) -> tuple[float | None, float | None]:
    """Plot position: (lon, lat) on a map, (x, y) on a plane."""
    if coords == "geo":
        return loc.lon, loc.lat
    if coords == "xy":
        return loc.x, loc.y
    return None, None


def leg_length(spec: ProblemSpec, index: dict[str, int], a: str, b: str) -> float:
    """The distance from a to b under the spec's metric."""
    if spec.metric.tabled and spec.matrix is not None:
        return float(spec.matrix[index[a]][index[b]])
    p, q = spec.locations[index[a]], spec.locations[index[b]]
    if (kind := spec.metric.tsplib_type) is not None:
        pair = np.array([[p.x, p.y], [q.x, q.y]], dtype=float)
        return float(tsplib_metrics.BY_TYPE[kind](pair[:1], pair[1:])[0, 0]) if a != b else 0.0
    if spec.metric is Metric.haversine_km:
        return _haversine(p, q)
    raw = math.hypot(float(p.x or 0) - float(q.x or 0), float(p.y or 0) - float(q.y or 0))
    if spec.metric is Metric.euc_2d:
        return float(math.floor(raw + 0.5))
    if spec.metric is Metric.euclidean_trunc1:
        return math.floor(10.0 * raw + 1e-9) / 10.0
    return raw


def leg_time(spec: ProblemSpec, windows: TimeWindows, index: dict[str, int], a: str, b: str) -> float:
    """The travel time from a to b as the verifier times it under `windows` (the road engine's seconds in
    its unit, or distance / speed)."""
    seconds = None
    if windows.time_unit_s is not None and spec.durations is not None:
        seconds = np.array(spec.durations[index[a]][index[b]])
    return float(windows.travel(np.array(leg_length(spec, index, a, b)), seconds))


def _haversine(p: Location, q: Location) -> float:
    lat1, lon1, lat2, lon2 = map(math.radians, (p.lat or 0.0, p.lon or 0.0, q.lat or 0.0, q.lon or 0.0))
    a = math.sin((lat2 - lat1) / 2) ** 2 + math.cos(lat1) * math.cos(lat2) * math.sin((lon2 - lon1) / 2) ** 2
    return 2 * EARTH_RADIUS_KM * math.asin(math.sqrt(min(1.0, max(0.0, a))))


def route_points(spec: ProblemSpec, routes: list[list[str]]) -> list[list[StopPoint]]:
    """Every route of an answer (labels from start depot to end depot) as StopPoints."""
    index = {loc.label: i for i, loc in enumerate(spec.locations)}
    depots = set(spec.depot_labels())
    coords = coords_of(spec)
    windows = next((c for c in spec.constraints if isinstance(c, TimeWindows)), None)
    with_load = any(loc.demand > 0 for loc in spec.locations)
    laid_out = []
    for number, labels in enumerate(routes, start=1):
        known = [label for label in labels if label in index]
        clock = windows.start_time if windows is not None else None
        load = 0.0 if with_load else None
        points = []
        for order, label in enumerate(known):
            loc = spec.locations[index[label]]
            leg = leg_length(spec, index, known[order - 1], label) if order > 0 else None
            arrival = None
            if windows is not None and clock is not None:
                arrival = clock + (leg_time(spec, windows, index, known[order - 1], label) if order > 0 else 0.0)
                begin = max(arrival, loc.window[0]) if loc.window is not None else arrival
                clock = begin + loc.service_time
            if load is not None and label not in depots:
                load += loc.demand
            px, py = position(loc, coords)
            is_depot = label in depots and (order == 0 or order == len(known) - 1)
            points.append(StopPoint(number, order, label, is_depot, px, py, leg, arrival, load))
        laid_out.append(points)
    if spec.routes.vehicles is not None:
        from app.web.timelines import fleet_times  # it reads this module's parse_spec

        for points, times in zip(laid_out, fleet_times(spec, routes), strict=False):
            for k, (arrival, load) in enumerate(times):
                points[k] = replace(points[k], arrival=arrival, load=load)
    return laid_out
