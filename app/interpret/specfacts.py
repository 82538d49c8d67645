"""A solved ProblemSpec read back as places and Facts, so a follow-up can change one fact and keep the rest,
and the difference between two specs told in words ("Routes: 1 -> 2", "Dropped F").
"""

from __future__ import annotations

from app.interpret.facts import Facts
from app.interpret.fleet_spec import fleet_facts_from_spec, fleet_places
from app.interpret.places import Place, PlaceBook
from app.problem.constraints import (
    Assignment,
    Capacity,
    MaxRouteLength,
    MaxStopsPerRoute,
    OnePerGroup,
    Precedence,
    TimeWindows,
    VisitExactly,
)
from app.problem.spec import Metric, ProblemSpec


def book_from_spec(spec: ProblemSpec) -> PlaceBook:
    """The spec's locations as Places (demand, service, window and prize kept)."""
    book = PlaceBook()
    for loc in spec.locations:
        book.add(
            Place(
                label=loc.label,
                x=loc.x,
                y=loc.y,
                lat=loc.lat,
                lon=loc.lon,
                demand=loc.demand or None,
                service=loc.service_time or None,
                window=loc.window,
                prize=loc.prize,
            )
        )
    if spec.routes.vehicles:
        fleet_places(spec, list(book))  # a fleet's amounts ride in its deliveries
    return book


def facts_from_spec(spec: ProblemSpec) -> tuple[Facts, list[list[str]]]:
    """What the spec says, as Facts (every field stated) and its groups."""
    facts = Facts()
    routes = spec.routes
    if routes.each is not None:
        facts.per_route = {i: (e.start, e.end) for i, e in enumerate(routes.each, start=1)}
        facts.per_route_open = all(e.end is None for e in routes.each)
        facts.count = len(routes.each)
    else:
        facts.start = routes.start
        facts.end = routes.end if routes.end != routes.start else None
        facts.open_end = routes.open_end or None
        facts.count = routes.count
        facts.max_count = routes.max_count
        facts.free_count = True if routes.count is None and routes.max_count is None else None
    facts.empty_allowed = routes.empty_allowed
    groups: list[list[str]] = []
    for c in spec.constraints:
        if isinstance(c, MaxRouteLength):
            facts.max_length = c.limit
        elif isinstance(c, MaxStopsPerRoute):
            facts.max_stops = c.limit
        elif isinstance(c, Capacity):
            facts.capacity = c.capacity
        elif isinstance(c, TimeWindows):
            facts.speed, facts.start_time, facts.end_by = c.speed, c.start_time, c.end_by
        elif isinstance(c, Precedence):
            facts.precedence.append((c.before, c.after, c.same_route))
        elif isinstance(c, Assignment):
            facts.assignments[c.stop] = c.route
        elif isinstance(c, VisitExactly):
            facts.visit_exactly = c.k
        elif isinstance(c, OnePerGroup):
            facts.one_per_group = True
            groups = [list(g) for g in c.groups]
    facts.objective = spec.objective.value
    if spec.metric is Metric.road:  # a follow-up of a plan by road stays on the roads, with its profile
        facts.by_road, facts.profile = True, spec.profile.value if spec.profile is not None else None
    fleet_facts_from_spec(spec, facts)  # each vehicle by name, so "Van B carries 25 now" changes only Van B
    return facts, groups


def is_latlon(spec: ProblemSpec) -> bool:
    return spec.metric in (Metric.haversine_km, Metric.road)


def _routes_words(spec: ProblemSpec) -> str:
    routes = spec.routes
    if routes.each is not None:
        bases = ", ".join(f"{e.start}" + (f"->{e.end}" if e.end not in (e.start, None) else "") for e in routes.each)
        return f"{len(routes.each)} routes ({bases})"
    count = (
        routes.count
        if routes.count is not None
        else (f"up to {routes.max_count}" if routes.max_count else "as many as needed")
    )
    end = "open end" if routes.open_end else (routes.end or routes.start)
    return f"{count} route(s) from {routes.start} to {end}"


NOTHING_CHANGED = "Nothing changed in the problem."


def describe_changes(old: ProblemSpec, new: ProblemSpec) -> list[str]:
    """What a follow-up changed, in words."""
    changes = []
    if _routes_words(old) != _routes_words(new):
        changes.append(f"Routes: {_routes_words(old)} -> {_routes_words(new)}.")
    old_labels = [loc.label for loc in old.locations]
    new_labels = [loc.label for loc in new.locations]
    added = [label for label in new_labels if label not in old_labels]
    dropped = [label for label in old_labels if label not in new_labels]
    if added:
        changes.append(f"Added {', '.join(added)}.")
    if dropped:
        changes.append(f"Dropped {', '.join(dropped)}.")
    before = {loc.label: loc for loc in old.locations}
    for loc in new.locations:  # "Nowa Huta is 7 boxes, not 4": a stop's own values
        was = before.get(loc.label)
        for name, said in (("demand", "needs"), ("service_time", "takes"), ("window", "window")):
            if was is not None and getattr(was, name) != getattr(loc, name):
                changes.append(f"{loc.label} {said}: {getattr(was, name)} -> {getattr(loc, name)}.")
    old_c = {c.sentence() for c in old.constraints}
    new_c = {c.sentence() for c in new.constraints}
    changes += [f"New rule: {s}" for s in sorted(new_c - old_c)]
    changes += [f"Removed rule: {s}" for s in sorted(old_c - new_c)]
    if old.objective != new.objective:
        changes.append(f"Objective: {old.objective.value} -> {new.objective.value}.")
    return changes or [NOTHING_CHANGED]
