"""Fleet facts -> a fleet ProblemSpec (routes.vehicles): vehicles of their own, shifts, breaks, several
windows per stop, skills and shipments, read by app/interpret/fleet_vehicles.py, shifts.py, stop_windows.py,
skills.py and shipments.py.

A request is a fleet problem when it names its vehicles, gives them different capacities, or states a
shift, a break, a stop open in several windows or a skill; vans all alike stay a count and a capacity. The
other facts carry over: the depot starts and ends every vehicle, a capacity said for all is each vehicle's,
a stop's demand is its delivery, a departure and a deadline are a shift, a length limit and a stop cap are
each vehicle's `max_distance` and `max_tasks`, the speed is each vehicle's `speed_factor` (travel minutes are
distance over it), and a pickup-and-delivery pair is a `pickup_delivery` constraint. What a fleet spec
cannot hold yet (day rules, order rules other than shipments, another objective, optional stops with
prizes, going back to reload) is asked about, quoting the request, never dropped.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import TypeVar

from app.interpret.facts import EVERY, BreakWords, Facts, SkillWords, VehicleWords
from app.interpret.fleet_vehicles import VEHICLE
from app.interpret.places import Place
from app.problem.constraints import PickupDelivery
from app.problem.spec import Location, Metric, ProblemSpec, RoutesSpec
from app.problem.vehicles import Break, Vehicle

FAR = 100_000.0  # minutes: "no closing time", as in app/interpret/assemble.py
T = TypeVar("T")
MAX_FREE = 50  # vehicles offered when the request says "as many as needed" (unused ones cost nothing)


@dataclass
class FleetReading:
    """The fleet spec, or what a question must ask; and the notes saying how it was read."""

    spec: ProblemSpec | None = None
    missing: str | None = None
    notes: list[str] = field(default_factory=list)


def fleet_wanted(facts: Facts) -> bool:
    """The facts need vehicles of their own: named or unlike vehicles, shifts, breaks, windows, skills."""
    vehicles = facts.vehicles
    unlike = (
        len({v.capacity for v in vehicles}) > 1
        or any(v.named for v in vehicles)
        or len(vehicles) > 1
        and (facts.count is not None and facts.count != len(vehicles))
    )
    return bool(unlike or timed(facts) or facts.stop_windows or facts.skill_rules)


def timed(facts: Facts) -> bool:
    """A shift or break to keep. One shift for everyone with no speed and no break is the routes' time span,
    with nothing in the plan to time: it bounds no route (untimed_shift says so)."""
    named = {k for k in facts.shifts if k != EVERY and not re.fullmatch(_ONE_NOUN, k, re.IGNORECASE)}
    return bool(facts.breaks or named or (facts.shifts and facts.speed is not None))


def untimed_shift(facts: Facts) -> str | None:
    """The note for a shift said of everyone that bounds no route, as no travel speed is given."""
    shift = next(iter(facts.shifts.values()), None)
    if shift is None or timed(facts):
        return None
    return (
        f"The shift {_clock(shift[0])}-{_clock(shift[1])} bounds no route: no travel speed is given, so the plan "
        "has no times to keep."
    )


def _words(text: str) -> set[str]:
    return {w[:-1] if w.endswith("s") and len(w) > 3 else w for w in re.findall(r"[a-z0-9]+", text.casefold())}


def find_vehicle(words: str, vehicles: list[VehicleWords]) -> list[int]:
    """Indices of the vehicles the words name: the name itself, else every vehicle whose name and traits
    hold all the words ("the refrigerated van", "the truck")."""
    key = words.casefold().strip()
    exact = [i for i, v in enumerate(vehicles) if v.name.casefold() == key]
    if exact:
        return exact
    wanted = _words(words) - {"the", "our", "a", "an"}
    return [i for i, v in enumerate(vehicles) if wanted and wanted <= _words(v.name) | set(v.traits)]


def _clock(minutes: float) -> str:
    if minutes >= FAR:
        return "no end"
    day, rest = divmod(int(round(minutes)), 24 * 60)
    return f"{rest // 60}:{rest % 60:02d}" + (f" (day {day + 1})" if day else "")


def _minutes(value: float) -> str:
    return f"{value:g}-minute" if value < 60 or value % 60 else f"{value / 60:g}-hour"


def _fleet_of(facts: Facts, stops: int) -> list[VehicleWords] | str:
    """The vehicles: those listed, else the drivers a shift, break or skill names, else the count said."""
    listed = list(facts.vehicles)
    said_of = [k for k in (*facts.shifts, *facts.breaks) if k != EVERY]
    said_of += [r.vehicle for r in facts.skill_rules]
    unknown = [k for k in dict.fromkeys(said_of) if not find_vehicle(k, listed)]
    quoted = {r.vehicle: r.sentence for r in facts.skill_rules}
    unknown = [f'"{k}" (in "{quoted[k]}")' if k in quoted else k for k in unknown]
    people = [k for k in unknown if re.fullmatch(r"[A-Z][a-z]+", k)]
    if listed:
        if unknown:
            return f"which vehicle {unknown[0]} is: I read the vehicles {', '.join(v.name for v in listed)}"
        return listed
    if people:
        drivers = [VehicleWords(name=p, named=True) for p in people]
        if facts.count is not None and facts.count > len(drivers):
            drivers += [VehicleWords(name=f"vehicle {i}") for i in range(len(drivers) + 1, facts.count + 1)]
        elif facts.count is not None and facts.count < len(drivers):
            return f"how many vehicles there are: you mention {facts.count}, and the drivers {', '.join(people)}"
        leftover = [k for k in unknown if k not in people]
        if leftover:
            return f"which vehicle {leftover[0]} is: I read the drivers {', '.join(people)}"
        return drivers
    if unknown:
        return f"which vehicle {unknown[0]} is: the request lists no vehicles by name"
    n = facts.count or facts.max_count or (min(stops, MAX_FREE) if facts.free_count else 1)
    return [VehicleWords(name=f"vehicle {i}") for i in range(1, max(1, n) + 1)]


_ONE_NOUN = rf"(?:{VEHICLE}|drivers?|couriers?|riders?|technicians?|techs?)"  # "the van", "the driver"


def _one_vehicle_said(facts: Facts) -> Facts:
    """ "The van works 8-16" with no vehicle listed is the one vehicle of the plan: its shift is every
    vehicle's when the count is one or not said (a listed van, or several, keep the words to be found)."""
    if facts.vehicles or (facts.count or 1) > 1:
        return facts
    bare = {k for k in (*facts.shifts, *facts.breaks) if re.fullmatch(_ONE_NOUN, k, re.IGNORECASE)}
    if not bare:
        return facts
    shifts = {EVERY if k in bare else k: v for k, v in facts.shifts.items()}
    breaks: dict[str, list[BreakWords]] = {}
    for k, v in facts.breaks.items():
        breaks.setdefault(EVERY if k in bare else k, []).extend(v)
    named = [k.lower() for k in bare if re.fullmatch(VEHICLE, k, re.IGNORECASE)]  # "the van": named "van"
    vehicles = [VehicleWords(name=named[0])] if len(set(named)) == 1 and facts.count in (None, 1) else []
    return replace(facts, shifts=shifts, breaks=breaks, vehicles=vehicles)


def _breaks(said: list[BreakWords]) -> list[Break] | str:
    found = []
    for b in said:
        windows = None
        if b.within is not None:
            early, late = b.within
            if late - b.duration < early:
                return (
                    f"when the {_minutes(b.duration)} {b.name} can be taken: it does not fit between "
                    f"{_clock(early)} and {_clock(late)}"
                )
            windows = [(early, late - b.duration if late < FAR else FAR)]
        found.append(Break(name=b.name, duration=b.duration, windows=windows))
    return found


def _not_kept(facts: Facts, places: list[Place]) -> str | None:
    """What a fleet spec cannot hold yet, as the question to ask."""
    if facts.reloads:
        return (
            f"whether the vehicles may go back to reload: I cannot yet plan a vehicle returning to its depot to "
            f'reload within its shift ("{facts.reloads}"). Say "no reloads" to plan one trip per vehicle'
        )
    if facts.per_route:
        return "where each vehicle starts: with vehicles of their own, every vehicle starts at one depot for now"
    shipped = set(facts.shipments)
    if any((a, b) not in shipped for a, b, _ in facts.precedence):
        return (
            "whether the order rules can be dropped: with vehicles of their own I can keep only pickups before "
            "deliveries"
        )
    if facts.assignments or facts.excluded_days or facts.visit_exactly is not None or facts.one_per_group:
        return "whether the day and group rules can be dropped: with vehicles of their own I cannot keep them yet"
    if facts.objective not in (None, "total_distance"):
        return "whether total distance may be the goal: with vehicles of their own I minimise their total cost"
    if any(p.prize is not None for p in places):
        return "whether every stop must be served: optional stops with prizes are not kept with vehicles of their own"
    return None


def _skills(rules: list[SkillWords], fleet: list[VehicleWords], places: list[Place]) -> dict[str, str] | str:
    """Stop label -> the skill only its vehicle has; a question when the words find no vehicle or stop."""
    found: dict[str, str] = {}
    for rule in rules:
        matched = find_vehicle(rule.vehicle, fleet)
        if len(matched) != 1:
            which = "no vehicle" if not matched else f"{len(matched)} vehicles"
            return f'which vehicle "{rule.vehicle}" is in "{rule.sentence}": it names {which} I read'
        target = _words(rule.target) - {"the", "a", "an", "our", "my", "all", "at", "to", "stop", "order", "delivery"}
        exact = [p for p in places if p.label.casefold() == rule.target.casefold()]
        stops = exact or [p for p in places if target and target <= _words(" ".join([p.label, *p.aliases]))]
        if not stops:
            stops = [p for p in places if target & _words(p.label)]
        if len(stops) != 1:
            return f'which stop "{rule.target}" is in "{rule.sentence}"'
        found[stops[0].label] = fleet[matched[0]].name
    return found


def fleet_problem(places: list[Place], depots: tuple[str, str | None], facts: Facts, latlon: bool) -> FleetReading:
    """The fleet spec of these places (depots included) and facts, or the question to ask."""
    out = FleetReading()
    start, end = depots
    missing = _not_kept(facts, places)
    if missing:
        out.missing = missing
        return out
    stops = [p for p in places if p.label not in {start, end}]
    facts = _one_vehicle_said(facts)
    fleet = _fleet_of(facts, len(stops))
    if isinstance(fleet, str):
        out.missing = fleet
        return out
    skills = _skills(facts.skill_rules, fleet, stops)
    if isinstance(skills, str):
        out.missing = skills
        return out
    timed = bool(facts.shifts or facts.breaks or facts.stop_windows) or any(p.window for p in stops)
    if timed and facts.speed is None:
        out.missing = (
            "how fast the vehicles travel (for example '30 km/h' or '1 unit per minute'), so that the shifts, "
            "breaks and windows can be kept"
        )
        return out
    every_cap = facts.capacity
    dims = any(v.capacity is not None for v in fleet) or every_cap is not None
    vehicles: list[Vehicle] = []
    for v in fleet:
        shift = _own(v, fleet, facts.shifts) or facts.shifts.get(EVERY)
        if shift is None and (facts.start_time is not None or facts.end_by is not None):
            shift = (facts.start_time or 0.0, facts.end_by if facts.end_by is not None else FAR)
        breaks = _breaks([*(_own(v, fleet, facts.breaks) or []), *facts.breaks.get(EVERY, [])])
        if isinstance(breaks, str):
            out.missing = breaks
            return out
        capacity = v.capacity if v.capacity is not None else every_cap
        vehicles.append(
            Vehicle(
                name=v.name,
                start=start,
                end=None if facts.open_end and end is None else (end or start),
                capacity=[capacity] if capacity is not None else None,
                shift=shift,
                breaks=breaks or None,
                skills=[v.name] if v.name in skills.values() else None,
                max_tasks=facts.max_stops,
                max_distance=facts.max_length,
                speed_factor=facts.speed or 1.0,
            )
        )
    locations = [_location(p, latlon, facts, skills, dims, {start, end}) for p in places]
    constraints = [
        PickupDelivery(
            pickup=a, delivery=b, amount=[amount] if dims and (amount := facts.shipment_amounts.get((a, b))) else None
        )
        for a, b in facts.shipments
    ]
    out.spec = ProblemSpec(
        locations=locations,
        metric=Metric.haversine_km if latlon else Metric.euclidean,
        routes=RoutesSpec(vehicles=vehicles),
        constraints=list(constraints),
    )
    out.notes.append(in_words(out.spec))
    if facts.by_road and latlon:
        out.notes.append("With vehicles of their own I used great-circle distances, not the road engine's, for now.")
    return out


def _own(v: VehicleWords, fleet: list[VehicleWords], said: Mapping[str, T]) -> T | None:
    """What a shift or break said of this vehicle by its name or other words ("the truck") gives it."""
    if v.name in said:
        return said[v.name]
    index = fleet.index(v)
    for key, value in said.items():
        if key != EVERY and find_vehicle(key, fleet) == [index]:
            return value
    return None


def _location(
    p: Place, latlon: bool, facts: Facts, skills: dict[str, str], dims: bool, depots: set[str | None]
) -> Location:
    depot = p.label in depots
    windows = facts.stop_windows.get(p.label)
    window = None if windows or p.window is None or depot else (p.window[0], min(p.window[1], FAR))
    return Location(
        label=p.label,
        x=None if latlon else p.x,
        y=None if latlon else p.y,
        lat=p.lat if latlon else None,
        lon=p.lon if latlon else None,
        service_time=0.0 if depot else p.service or 0.0,
        window=window,
        windows=None if depot else windows,
        delivery=[p.demand] if dims and p.demand and not depot else None,
        skills=[skills[p.label]] if p.label in skills and not depot else None,
    )


def in_words(spec: ProblemSpec) -> str:
    """The vehicles as read, each with its capacity, shift and breaks: the reading restated in the answer."""
    vehicles = spec.routes.vehicles or []
    parts = []
    for i, v in enumerate(vehicles):
        said = [f"carries {v.capacity[0]:g}" if v.capacity else "no capacity limit"]
        if v.shift is not None:
            leaves, back = v.shift
            said.append(f"works {_clock(leaves)}-{_clock(back)}" if back < FAR else f"leaves at {_clock(leaves)}")
        for b in v.breaks or []:
            window = ""
            if b.windows:
                early, late = b.windows[0]
                window = (
                    f" starting at {_clock(early)}"
                    if early == late
                    else f" starting between {_clock(early)} and {_clock(late)} (over by {_clock(late + b.duration)})"
                    if late < FAR
                    else f" after {_clock(early)}"
                )
            said.append(f"a {_minutes(b.duration)} {b.name or 'break'}{window}")
        if v.skills:
            served = [loc.label for loc in spec.locations if loc.skills and set(loc.skills) <= set(v.skills)]
            said.append(f"the only one to serve {', '.join(served)}")
        parts.append(f"{v.label(i)} ({', '.join(said)})")
    several = [loc.label for loc in spec.locations if loc.windows]
    text = f"I read {len(vehicles)} vehicle{'s' if len(vehicles) != 1 else ''}: {'; '.join(parts)}."
    for label in several:
        shown = " and ".join(f"{_clock(a)}-{_clock(b)}" for a, b in spec.location(label).all_windows())
        text += f" {label} is open {shown}."
    shipments = [c for c in spec.constraints if isinstance(c, PickupDelivery)]
    for c in shipments:
        what = f"The {c.amount[0]:g} picked up" if c.amount else "What is picked up"
        text += f" {what} at {c.pickup} is delivered to {c.delivery} by the same vehicle."
    return text + " A stop no vehicle can serve is left out, with the reason."


def fleet_facts_from_spec(spec: ProblemSpec, facts: Facts) -> None:
    """A solved fleet spec read back into `facts` (and what fleet_problem needs to build it again), so a
    follow-up can change one vehicle and keep the rest: the depot, each vehicle by name with its capacity,
    shift and breaks, the stops' windows and skills, the shipments, the speed and the vehicles' limits.
    (app/interpret/specfacts.py reads the other specs back; it calls this for routes.vehicles.)"""
    vehicles = spec.routes.vehicles or []
    if not vehicles:
        return
    first = vehicles[0]
    facts.start, facts.end = first.start, first.end if first.end not in (None, first.start) else None
    facts.open_end = True if first.end is None else None
    facts.count = facts.max_count = facts.free_count = None
    facts.vehicles = [
        VehicleWords(name=v.label(i), capacity=v.capacity[0] if v.capacity else None, named=True)
        for i, v in enumerate(vehicles)
    ]
    facts.shifts = {v.label(i): (float(v.shift[0]), float(v.shift[1])) for i, v in enumerate(vehicles) if v.shift}
    facts.breaks = {
        v.label(i): [
            BreakWords(
                duration=float(b.duration),
                within=(b.windows[0][0], b.windows[0][1] + b.duration if b.windows[0][1] < FAR else FAR)
                if b.windows
                else None,
                name=b.name or "break",
            )
            for b in v.breaks
        ]
        for i, v in enumerate(vehicles)
        if v.breaks
    }
    facts.stop_windows = {
        loc.label: [(float(a), float(b)) for a, b in loc.windows] for loc in spec.locations if loc.windows
    }
    facts.skill_rules = [
        SkillWords(vehicle=v.label(i), target=loc.label, sentence=f"only {v.label(i)} serves {loc.label}")
        for loc in spec.locations
        if loc.skills
        for i, v in enumerate(vehicles)
        if set(loc.skills) <= set(v.skills or [])
    ]
    shipments = [c for c in spec.constraints if isinstance(c, PickupDelivery)]
    facts.shipments = [(c.pickup, c.delivery) for c in shipments]
    facts.precedence = [(c.pickup, c.delivery, True) for c in shipments]
    facts.shipment_amounts = {(c.pickup, c.delivery): c.amount[0] for c in shipments if c.amount}
    facts.speed = first.speed_factor if all(v.speed_factor == first.speed_factor for v in vehicles) else None
    facts.max_length = first.max_distance
    facts.max_stops = first.max_tasks


def fleet_places(spec: ProblemSpec, places: list[Place]) -> None:
    """The stops' amounts as the demands fleet_problem makes deliveries of again."""
    for place in places:
        loc = next((loc for loc in spec.locations if loc.label == place.label), None)
        if loc is not None and loc.delivery:
            place.demand = loc.delivery[0]
