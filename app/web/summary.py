"""A ProblemSpec in words: what the chat shows under "how I read it" and the run page under "the problem"."""

from __future__ import annotations

from typing import Any

import numpy as np

from app.problem.constraints import Capacity, TimeWindows
from app.problem.fleet_rules import fleet_rules
from app.problem.spec import Metric, Objective, ProblemSpec
from app.problem.vehicles import Vehicle
from app.web.geometry import coords_of
from app.web.timelines import names_of

METRICS = {
    Metric.euclidean: "straight-line (euclidean) distance",
    Metric.euc_2d: "euclidean distance rounded to the nearest integer (TSPLIB EUC_2D)",
    Metric.euclidean_trunc1: "euclidean distance truncated to one decimal (Solomon/DIMACS)",
    Metric.haversine_km: "great-circle distance in kilometres",
    Metric.matrix: "the given distance matrix",
    Metric.road: "road distance in kilometres, from the road engine",
    Metric.tsplib_att: "TSPLIB's pseudo-Euclidean distance (ATT)",
    Metric.tsplib_geo: "TSPLIB's great-circle distance on its idealised Earth (GEO)",
    Metric.tsplib_ceil_2d: "euclidean distance rounded up (TSPLIB CEIL_2D)",
    Metric.tsplib_man_2d: "Manhattan distance rounded to the nearest integer (TSPLIB MAN_2D)",
    Metric.tsplib_max_2d: "the larger of the rounded x and y differences (TSPLIB MAX_2D)",
}
OBJECTIVES = {
    Objective.total_distance: "as little total distance as possible",
    Objective.longest_route: "the longest route as short as possible (balanced routes)",
    Objective.longest_leg: "the longest single leg as short as possible",
}
LOCATION_ROWS = 500  # the readable table stops here; the JSON has every location
VEHICLE_LINES = 30  # a fleet's vehicles in words up to here; the JSON has them all
FLEET_GOAL = (
    "as much priority served as possible, then as many stops, then the least cost "
    "(each used vehicle's fixed cost and its time and distance costs)"
)


def _span(window: tuple[float, float] | list[float]) -> str:
    return f"{window[0]:g}-{window[1]:g}"


def vehicle_in_words(name: str, vehicle: Vehicle) -> str:
    """One vehicle as a sentence: its name, its ends, what it carries, when it works, its breaks and skills."""
    if vehicle.end is None:
        where = f"from {vehicle.start}, ending at its last stop"
    elif vehicle.end == vehicle.start:
        where = f"from {vehicle.start} back to {vehicle.end}"
    else:
        where = f"from {vehicle.start} to {vehicle.end}"
    bits = [f"{name}: {where}"]
    if vehicle.capacity is not None:
        bits.append("carries " + ", ".join(f"{c:g}" for c in vehicle.capacity))
    if vehicle.shift is not None:
        bits.append("works " + _span(vehicle.shift))
    for i, pause in enumerate(vehicle.breaks or []):
        windows = " or ".join(_span(w) for w in pause.all_windows())
        bits.append(f"{pause.label(i)} {pause.duration:g}" + (f" starting {windows}" if windows else ""))
    if vehicle.skills:
        bits.append("skills " + ", ".join(vehicle.skills))
    return "; ".join(bits) + "."


def routes_in_words(spec: ProblemSpec) -> list[str]:
    """How many routes and where each begins and ends, one sentence each; a fleet's, vehicle by vehicle."""
    routes = spec.routes
    if routes.vehicles is not None:
        fleet = len(routes.vehicles)
        lines = [f"{fleet} vehicle" + ("s" if fleet != 1 else "") + ", each used or not as the answer needs."]
        named = zip(names_of(spec), routes.vehicles, strict=True)
        lines += [vehicle_in_words(name, v) for name, v in list(named)[:VEHICLE_LINES]]
        if fleet > VEHICLE_LINES:
            lines.append(f"... and {fleet - VEHICLE_LINES} more vehicles (see the JSON).")
        return lines
    if routes.each is not None:
        return [
            f"Route {n}: from {e.start} " + (f"to {e.end}." if e.end is not None else "ending at its last stop.")
            for n, e in enumerate(routes.each, start=1)
        ]
    if routes.count is not None:
        count = f"{routes.count} route" + ("s" if routes.count != 1 else "")
    else:
        upper = f"{routes.max_count}" if routes.max_count is not None else "any number of"
        count = f"from {routes.min_count} to {upper} routes"
    ends = spec.routes.ends(0)
    where = f"from {ends.start} " + (f"back to {ends.end}" if ends.end == ends.start else f"to {ends.end}")
    if ends.end is None:
        where = f"from {ends.start}, each ending at its last stop"
    empty = "; a route may stay empty" if routes.empty_allowed else ""
    return [f"{count.capitalize()}, {where}{empty}."]


def summarise(spec: ProblemSpec) -> dict[str, Any]:
    """The readable parts of a spec; constraints keep their kind so the answer can tick each one."""
    depots = spec.depot_labels()
    optional = [loc.label for loc in spec.locations if loc.prize is not None]
    rules = ["Every stop is visited exactly once." if not optional else "Every required stop is visited once."]
    if spec.routes.unassigned_allowed:
        rules = ["Every stop is visited at most once; a stop the vehicles cannot serve is left out, with its reason."]
    if optional:
        rules.append(f"{len(optional)} optional stops may be left out, each at its prize.")
    fleet = [{"kind": r.kind, "sentence": r.sentence()} for r in fleet_rules(spec)]
    return {
        "name": spec.name,
        "locations": len(spec.locations),
        "stops": len(spec.stop_labels()),
        "depots": depots,
        "coords": coords_of(spec),
        "metric": METRICS[spec.metric],
        "objective": FLEET_GOAL if spec.routes.vehicles is not None else OBJECTIVES[spec.objective],
        "routes": routes_in_words(spec),
        "rules": rules,
        "constraints": [{"kind": c.kind, "sentence": c.sentence()} for c in spec.constraints] + fleet,
    }


def problem_type(spec: ProblemSpec) -> str:
    """The benchmark family a spec is, as instance files name it: VRPTW, CVRP, TSP, ATSP, else VRP."""
    if any(isinstance(c, TimeWindows) for c in spec.constraints):
        return "VRPTW"
    if any(isinstance(c, Capacity) for c in spec.constraints):
        return "CVRP"
    if spec.routes.count == 1 and spec.routes.each is None:
        if spec.metric is Metric.matrix and spec.matrix is not None:
            matrix = np.asarray(spec.matrix, dtype=float)
            return "TSP" if np.array_equal(matrix, matrix.T) else "ATSP"
        return "TSP"
    return "VRP"


def instance_title(spec: ProblemSpec) -> str:
    """How a run of an instance file is titled: its name, type and size ("X-n101-k25 · CVRP · 100 stops")."""
    stops = len(spec.stop_labels())
    size = f"{stops} stop" + ("" if stops == 1 else "s")
    return " · ".join((spec.name or "Unnamed instance", problem_type(spec), size))


def location_rows(spec: ProblemSpec, limit: int = LOCATION_ROWS) -> list[dict[str, Any]]:
    """The first `limit` locations as table rows, with only the columns that say something."""
    depots = set(spec.depot_labels())
    rows = []
    for loc in spec.locations[:limit]:
        rows.append(
            {
                "label": loc.label,
                "role": "depot" if loc.label in depots else ("optional" if loc.prize is not None else "stop"),
                "where": _where(loc.x, loc.y, loc.lat, loc.lon),
                "demand": loc.demand or None,
                "amounts": _amounts(loc.delivery, loc.pickup),  # a fleet stop's, per dimension
                "service_time": loc.service_time or None,
                "window": loc.window,
                "windows": loc.all_windows(),
                "prize": loc.prize,
            }
        )
    return rows


def _amounts(delivery: list[float] | None, pickup: list[float] | None) -> str | None:
    """'delivers 2, 1; picks up 1' for a fleet stop with amounts; None without."""
    bits = []
    if delivery and any(delivery):
        bits.append("delivers " + ", ".join(f"{a:g}" for a in delivery))
    if pickup and any(pickup):
        bits.append("picks up " + ", ".join(f"{a:g}" for a in pickup))
    return "; ".join(bits) or None


def _where(x: float | None, y: float | None, lat: float | None, lon: float | None) -> str:
    if lat is not None and lon is not None:
        return f"{lat:.5g}, {lon:.5g} (lat, lon)"
    if x is not None and y is not None:
        return f"({x:g}, {y:g})"
    return ""
