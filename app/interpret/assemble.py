"""Facts and places -> ProblemSpec: the defaults a dispatcher would assume, each one noted.

Defaults: one closed route unless a count is stated; a free count when capacity, a length limit or a stop cap is given
without one; every route visits at least one stop unless an empty route is allowed; total distance.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from app.interpret.facts import Facts
from app.interpret.fleet_spec import fleet_problem, fleet_wanted, untimed_shift
from app.interpret.places import Place, PlaceBook
from app.problem.constraints import (
    Assignment,
    Capacity,
    Constraint,
    MaxRouteLength,
    MaxStopsPerRoute,
    OnePerGroup,
    Precedence,
    TimeWindows,
    VisitExactly,
)
from app.problem.spec import Location, Metric, Objective, ProblemSpec, Profile, RouteEnds, RoutesSpec

FAR_FUTURE = 100_000.0  # minutes; stands in for "no closing time" in a window written as "after 14:00"


@dataclass
class Assembly:
    """The spec (or why there is none) and what was assumed on the way."""

    spec: ProblemSpec | None = None
    notes: list[str] = field(default_factory=list)
    missing: str | None = None  # a fact the spec cannot do without, for the question stage


def _location(place: Place, latlon: bool) -> Location:
    window = None
    if place.window is not None:
        early, late = place.window
        window = (early, late if late != float("inf") else FAR_FUTURE)
    return Location(
        label=place.label,
        x=None if latlon else place.x,
        y=None if latlon else place.y,
        lat=place.lat if latlon else None,
        lon=place.lon if latlon else None,
        demand=place.demand or 0.0,
        service_time=place.service or 0.0,
        window=window,
        prize=place.prize,
    )


def _routes(facts: Facts, depot: str | None, stops: int) -> RoutesSpec | str:
    """The routes block, or a description of what is missing."""
    if facts.per_route:
        numbers = sorted(facts.per_route)
        days = max(max(numbers), facts.count or 0)
        each = []
        moves = any(e is not None and e != s for s, e in facts.per_route.values())  # a day from one base to another
        open_days = facts.per_route_open or (facts.open_end and not moves)  # "no return to Luna" is that move's
        for n in range(1, days + 1):
            base = facts.per_route.get(n)
            if base is None:
                if depot is None:
                    return f"which base route {n} starts from"
                base = (depot, depot)
            elsewhere = base[1] is not None and base[1] != base[0]  # "I sleep in Hostal Sol (no return to Luna)"
            end = base[1] if elsewhere else None if open_days else base[1]
            each.append(RouteEnds(start=base[0], end=end))
        return RoutesSpec(count=None, each=each, empty_allowed=bool(facts.empty_allowed))
    if depot is None:
        return "where the routes start"
    end = facts.end
    open_end = bool(facts.open_end) and end is None
    count = facts.count
    if count is None and facts.max_count is not None and facts.empty_allowed:
        count = facts.max_count  # "up to 2 days, an empty day is allowed": 2 days, one may be empty
    if count is not None:
        return RoutesSpec(count=count, start=depot, end=end, open_end=open_end, empty_allowed=bool(facts.empty_allowed))
    if (
        facts.max_count is not None
        or facts.free_count
        or facts.capacity is not None
        or facts.max_length is not None
        or facts.max_stops is not None
    ):
        return RoutesSpec(
            count=None,
            min_count=1,
            max_count=facts.max_count,
            start=depot,
            end=end,
            open_end=open_end,
            empty_allowed=True,
        )
    return RoutesSpec(count=1, start=depot, end=end, open_end=open_end, empty_allowed=False)


def _constraints(facts: Facts, book: PlaceBook, depots: set[str], notes: list[str]) -> list[Constraint]:
    found: list[Constraint] = []
    if facts.max_length is not None:
        found.append(MaxRouteLength(limit=facts.max_length))
    if facts.capacity is not None:
        found.append(Capacity(capacity=facts.capacity))
    if facts.max_stops is not None:
        found.append(MaxStopsPerRoute(limit=facts.max_stops))
    timed = any(p.window is not None for p in book) or facts.end_by is not None
    if timed:
        start = facts.start_time if facts.start_time is not None else 0.0
        if facts.start_time is None:
            notes.append("No departure time was given; I assumed the routes leave at 0:00 (waiting is allowed).")
        found.append(TimeWindows(speed=facts.speed or 1.0, start_time=start, end_by=facts.end_by))
    for before, after, same in facts.precedence:
        found.append(Precedence(before=before, after=after, same_route=same))
    for stop, route in facts.assignments.items():
        if stop not in depots:
            found.append(Assignment(stop=stop, route=route))
    if facts.visit_exactly is not None:
        found.append(VisitExactly(k=facts.visit_exactly))
    return found


def _days_left(facts: Facts, count: int | None) -> dict[str, int] | str:
    """Each stop said not to be on some days, put on the one day left ("can't be on Monday" of a two-day
    plan is Tuesday); a question when more than one day, or none, is left, or the count is not fixed."""
    found: dict[str, int] = {}
    for stop, days in facts.excluded_days.items():
        said = ", ".join(f"day {d}" for d in days)
        fixed = facts.assignments.get(stop)
        if fixed is not None:
            if fixed in days:
                return f"which day {stop} is on: it is put on day {fixed} but also said not to be on {said}"
            continue
        if count is None:
            return f"which day {stop} should be on: it can't be on {said}, and the number of days is not fixed"
        left = [d for d in range(1, count + 1) if d not in days]
        if len(left) != 1:
            options = " or ".join(f"day {d}" for d in left) or "no day at all"
            return f"which day {stop} should be on: it can't be on {said}, which leaves {options}"
        found[stop] = left[0]
    return found


def assemble(book: PlaceBook, facts: Facts, latlon: bool, groups: list[list[str]] | None = None) -> Assembly:
    """Build the ProblemSpec; `missing` says what a question must ask when one cannot be built."""
    out = Assembly()
    timed = any(p.window is not None for p in book) or facts.end_by is not None
    if facts.max_duration is not None and facts.max_length is None:
        if facts.speed is None:
            out.missing = (
                f"how fast the routes travel, so that a limit of {facts.max_duration:g} minutes becomes a distance "
                "(for example '5 km/h')"
            )
            return out
        if timed or facts.service is not None or any(p.service for p in book):
            out.missing = (
                f"whether the {facts.max_duration:g}-minute limit on a route counts the time at the stops and any "
                "waiting, or only the travel (say it as a distance, for example 'no route over 2.5 km')"
            )
            return out
        facts = replace(facts, max_length=facts.max_duration * facts.speed)  # travel time at speed
    depot = facts.start
    if facts.service is not None:
        for place in book:
            if place.service is None:
                place.service = facts.service
    if fleet_wanted(facts) and depot is not None and not facts.per_route:
        return _fleet(book, facts, latlon, out)
    out.notes += [note] if (note := untimed_shift(facts)) else []
    if facts.reloads and facts.count is not None and facts.capacity is not None:
        out.missing = (
            f'how to plan the reloads ("{facts.reloads}"): I cannot yet plan {facts.count} route(s) that each go '
            "back to reload; say 'as many trips as needed' to plan every trip as its own route"
        )
        return out
    if facts.reloads:  # no solver keeps a reload within one vehicle's day yet: each trip is its own route
        out.notes.append(
            f"I planned going back to {depot} to reload as separate trips, one route each, from {depot} and back; "
            "nothing ties the trips to one vehicle's day."
        )
    routes = _routes(facts, depot, len(book))
    if isinstance(routes, str):
        out.missing = routes
        return out
    spec_depots = {routes.ends(i).start for i in range(len(routes.each or [None]))}
    spec_depots |= {e for i in range(len(routes.each or [None])) if (e := routes.ends(i).end) is not None}
    kept = []
    for place in book:
        if place.role == "depot" and place.label not in spec_depots:
            out.notes.append(f"{place.label} is listed as a depot but no route uses it, so it is left out.")
            book.set_aside += [
                (a, b) for a, b in ((place.x, place.y), (place.lat, place.lon)) if a is not None and b is not None
            ]
            continue  # its position is accounted for: left out, and said so
        kept.append(place)
    for place in kept:
        if place.label in spec_depots:
            place.service = None if place.service == facts.service else place.service
            place.demand = None if not place.demand else place.demand
    constraints = _constraints(facts, book, spec_depots, out.notes)
    count = len(routes.each) if routes.each is not None else routes.count
    left = _days_left(facts, count)
    if isinstance(left, str):
        out.missing = left
        return out
    constraints += [Assignment(stop=stop, route=day) for stop, day in left.items() if stop not in spec_depots]
    if facts.one_per_group and groups:
        constraints.append(OnePerGroup(groups=groups))
    objective = Objective(facts.objective) if facts.objective else Objective.total_distance
    road = latlon and (facts.by_road is True or (facts.by_road is None and _inside_road_tiles(kept)))
    if facts.by_road and not latlon:
        out.notes.append(
            "Road distances need real places (latitude and longitude); on your grid I used straight lines."
        )
    if road:  # the windows' clock is minutes: the road engine's seconds over 60
        constraints = [
            c.model_copy(update={"time_unit_s": 60.0}) if isinstance(c, TimeWindows) else c for c in constraints
        ]
    out.spec = ProblemSpec(
        locations=[_location(p, latlon) for p in kept],
        metric=Metric.road if road else Metric.haversine_km if latlon else Metric.euclidean,
        profile=Profile(facts.profile) if road and facts.profile else None,
        routes=routes,
        constraints=constraints,
        objective=objective,
    )
    return out


def _fleet(book: PlaceBook, facts: Facts, latlon: bool, out: Assembly) -> Assembly:
    """Vehicles of their own (app/interpret/fleet_spec.py): the places the vehicles' depots keep, and the rest."""
    assert facts.start is not None
    depots = {facts.start, facts.end}
    kept = [p for p in book if p.role != "depot" or p.label in depots]
    for place in book:
        if place not in kept:
            out.notes.append(f"{place.label} is listed as a depot but no route uses it, so it is left out.")
            book.set_aside += [
                (a, b) for a, b in ((place.x, place.y), (place.lat, place.lon)) if a is not None and b is not None
            ]
    reading = fleet_problem(kept, (facts.start, facts.end), facts, latlon)
    out.spec, out.missing, out.notes = reading.spec, reading.missing, [*out.notes, *reading.notes]
    return out


def _inside_road_tiles(places: list[Place]) -> bool:
    """Real places inside the configured road tiles' area travel by road unless the text says otherwise."""
    from app.config import get_settings

    if not get_settings().roads_tiles:
        return False
    from app.roads.resolve import inside_tiles

    return inside_tiles([(p.lat, p.lon) for p in places if p.lat is not None and p.lon is not None])
