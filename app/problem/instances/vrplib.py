"""CVRPLIB / VRPLIB .vrp files: capacitated routes from the depot(s) in DEPOT_SECTION.

The layout is TSPLIB's, so geometry (EUC_2D, EXPLICIT, ...) is read exactly as for .tsp files. Labels are
the node numbers as written; the depot is usually "1".
"""

from __future__ import annotations

import math
import re

from app.problem.constraints import Capacity, Constraint, MaxRouteLength, TimeWindows
from app.problem.instances.common import MAX_ROUTES, InstanceError, build_spec, checked, label_of
from app.problem.instances.tsplib import read_geometry
from app.problem.instances.tsplib_text import (
    TsplibText,
    dimension,
    name,
    node_list,
    node_table,
    positive,
    require,
    scan,
    whole,
    word,
)
from app.problem.spec import Location, ProblemSpec, RouteEnds, RoutesSpec

_FLEET_IN_NAME = re.compile(r"-k(\d+)")


def parse_vrplib(text: str) -> ProblemSpec:
    """A .vrp text as a capacitated VRP with a free number of routes, each from and back to its depot."""
    doc = scan(text)
    _check_type(doc)
    n = dimension(doc)
    geometry = read_geometry(doc, n)
    capacity = positive(doc, "CAPACITY")
    if capacity is None:
        raise InstanceError("CAPACITY is missing; a vrplib file must give the vehicle capacity")
    demands = _per_node(doc, "DEMAND_SECTION", n, "it gives every node's demand")
    depots = node_list(require(doc, "DEPOT_SECTION", "it names the depot node(s), ending with -1"), n)
    depot_set = set(depots)
    service = _service_times(doc, n, depot_set)
    windows = _windows(doc, n)
    locations = [
        checked(
            Location,
            label=label_of(node),
            x=geometry.xy(node - 1)[0],
            y=geometry.xy(node - 1)[1],
            demand=demands[node],
            service_time=service.get(node, 0.0),
            window=None if node in depot_set or windows is None else windows[node],
        )
        for node in range(1, n + 1)
    ]
    customers = n - len(depots)
    return build_spec(
        name=name(doc),
        locations=locations,
        metric=geometry.metric,
        matrix=geometry.matrix,
        routes=_routes(depots, fleet_size(doc, customers), customers),
        constraints=_constraints(doc, capacity, depots, service, windows),
    )


def _check_type(doc: TsplibText) -> None:
    found = word(doc, "TYPE")
    if found is not None and "VRP" not in found[0]:
        hint = "; read it as tsplib" if found[0] in ("TSP", "ATSP") else ""
        raise InstanceError(f"TYPE {found[0]} is not a vehicle routing problem{hint}", found[1])


def fleet_size(doc: TsplibText, customers: int) -> int:
    """At most this many vehicles: VEHICLES if given, else k + max(2, ceil(k/10)) for a name ending -k<k>.

    CVRPLIB's k is the minimum fleet, not a limit; the benchmarks give every solver k + max(2, ceil(0.1k))
    vehicles (see the benchmarks README). Without either, one vehicle per customer never binds.
    """
    vehicles = whole(doc, "VEHICLES", least=1)
    if vehicles is not None:
        if vehicles > MAX_ROUTES:
            raise InstanceError(
                f"VEHICLES {vehicles} is more than the {MAX_ROUTES} routes a problem may have",
                doc.keys["VEHICLES"].line,
            )
        return vehicles
    matches = _FLEET_IN_NAME.findall(name(doc) or "")
    if matches:
        k = int(matches[-1])
        return min(k + max(2, math.ceil(0.1 * k)), MAX_ROUTES)
    return min(max(1, customers), MAX_ROUTES)


def _routes(depots: list[int], fleet: int, customers: int) -> RoutesSpec:
    """A free count of routes from one depot; with several depots, `fleet` route slots at each one.

    RoutesSpec cannot say "at most `fleet` vehicles in all, each based at any depot", so several depots
    become `routes.each`: every depot gets the whole fleet (unused slots stay empty). This never forbids
    a solution the file allows, but it also lets an answer use up to fleet vehicles per depot.
    """
    min_count = 1 if customers else 0
    if len(depots) == 1:
        depot = label_of(depots[0])
        return RoutesSpec(count=None, min_count=min_count, max_count=fleet, empty_allowed=True, start=depot)
    slots = len(depots) * fleet
    if slots > MAX_ROUTES:
        raise InstanceError(
            f"{len(depots)} depots with {fleet} vehicles each is {slots} routes; at most {MAX_ROUTES} are supported"
        )
    each = [RouteEnds(start=label_of(d), end=label_of(d)) for d in depots for _ in range(fleet)]
    return RoutesSpec(count=len(each), each=each, empty_allowed=True)


def _per_node(doc: TsplibText, section_name: str, n: int, why: str) -> dict[int, float]:
    """`node value` rows for every node, value >= 0."""
    section = require(doc, section_name, why)
    table = node_table(section, 2, n)
    for node, ((value,), line) in table.items():
        if value < 0:
            raise InstanceError(f"node {node} has a negative value {value:g} in {section_name}", line)
    return {node: values[0] for node, (values, _) in table.items()}


def _service_times(doc: TsplibText, n: int, depots: set[int]) -> dict[int, float]:
    """SERVICE_TIME (the same for every customer) or SERVICE_TIME_SECTION (per node)."""
    if doc.section("SERVICE_TIME_SECTION") is not None:
        return _per_node(doc, "SERVICE_TIME_SECTION", n, "")
    value = positive(doc, "SERVICE_TIME", allow_zero=True)
    if value is None:
        return {}
    return {node: value for node in range(1, n + 1) if node not in depots}


def _windows(doc: TsplibText, n: int) -> dict[int, tuple[float, float]] | None:
    """TIME_WINDOW_SECTION rows `node earliest latest`, when present."""
    section = doc.section("TIME_WINDOW_SECTION")
    if section is None:
        return None
    windows = {}
    for node, ((early, late), line) in node_table(section, 3, n).items():
        if early > late:
            raise InstanceError(
                f"node {node} has a time window [{early:g}, {late:g}] that closes before it opens", line
            )
        windows[node] = (early, late)
    return windows


def _constraints(
    doc: TsplibText,
    capacity: float,
    depots: list[int],
    service: dict[int, float],
    windows: dict[int, tuple[float, float]] | None,
) -> list[Constraint]:
    """Capacity always; DISTANCE as a route-length limit; time windows or a duration limit when timed.

    In the CMT files DISTANCE bounds travel plus SERVICE_TIME, which only TimeWindows adds up, so with
    service times it is also stated as 'back at the depot by DISTANCE' (speed 1, leaving at 0).
    """
    limit = positive(doc, "DISTANCE")
    found: list[Constraint] = [Capacity(capacity=capacity)]
    if limit is not None:
        found.append(MaxRouteLength(limit=limit))
    if windows is not None:
        early, late = windows[depots[0]]
        found.append(TimeWindows(speed=1.0, start_time=early, end_by=late))
    elif limit is not None and any(v > 0 for v in service.values()):
        found.append(TimeWindows(speed=1.0, start_time=0.0, end_by=limit))
    return found
