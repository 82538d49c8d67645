"""The rules a fleet problem's data implies: one class per kind, each with its check and its sentence.

A vehicle's capacity, shift, skills and limits and a stop's windows are data on the vehicle and the
location (app/problem/vehicles.py, app/problem/spec.py); the kinds here turn that data into rules, so a
spec cannot carry a capacity that nobody checks. `fleet_rules(spec)` lists the kinds that apply; the
verifier runs them beside the spec's own constraints. Checks read each route's timeline (app/problem/
timeline.py) from the SolutionView and return Violations in words; sentences say the rule for this spec.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import ClassVar

from app.problem.constraints import _exceeds, _num
from app.problem.spec import ProblemSpec
from app.problem.timeline import Timeline, late
from app.problem.vehicles import Vehicle
from app.problem.view import RouteView, SolutionView, Violation


def _routes(view: SolutionView) -> Iterator[tuple[RouteView, Timeline, Vehicle, str]]:
    """Each used route with its timeline, its vehicle and the vehicle's name."""
    assert view.fleet is not None
    for r, t in zip(view.routes, view.timelines, strict=True):
        if not r.is_empty:
            vehicle = view.fleet.vehicles[t.vehicle]
            yield r, t, vehicle, vehicle.label(t.vehicle)


def _listed(values: list[str], most: int = 4) -> str:
    shown = ", ".join(values[:most])
    return shown + (f" and {len(values) - most} more" if len(values) > most else "")


@dataclass(frozen=True)
class VehicleCapacity:
    """Every vehicle's load, after every step (the start included), within its capacity in every dimension."""

    kind: ClassVar[str] = "vehicle_capacity"
    capacities: tuple[tuple[str, tuple[float, ...]], ...]

    def sentence(self) -> str:
        shown = "; ".join(f"{name} {', '.join(_num(c) for c in cap)}" for name, cap in self.capacities)
        return f"No vehicle's load may exceed its capacity in any dimension at any step ({shown})."

    def check(self, view: SolutionView) -> list[Violation]:
        found = []
        for r, t, vehicle, name in _routes(view):
            if vehicle.capacity is None:
                continue
            for step in t.steps:
                pairs = enumerate(zip(step.load, vehicle.capacity, strict=True))
                over = [(d, x - c) for d, (x, c) in pairs if _exceeds(x, c)]
                if over:
                    d, amount = over[0]
                    where = "leaving its start" if step is t.start else f"after {step.label}"
                    found.append(
                        Violation(
                            self.kind,
                            f"Route {r.number} ({name}) carries {_num(step.load[d])} in dimension {d + 1} {where}, "
                            f"{_num(amount)} over its capacity of {_num(vehicle.capacity[d])}.",
                            route=r.number,
                            stop=None if step is t.start else step.label,
                            amount=amount,
                        )
                    )
                    break
        return found


@dataclass(frozen=True)
class StopWindows:
    """Service at each stop begins inside one of its windows (inclusive); an early vehicle waits."""

    kind: ClassVar[str] = "stop_windows"
    several: bool  # some stop has more than one window

    def sentence(self) -> str:
        which = "one of its time windows" if self.several else "its time window"
        return f"Service at each stop must begin within {which}; a vehicle that arrives early waits."

    def check(self, view: SolutionView) -> list[Violation]:
        found = []
        for r, t, _, name in _routes(view):
            for step in t.stops:
                if step.missed and step.window is not None:
                    found.append(
                        Violation(
                            self.kind,
                            f"Route {r.number} ({name}) reaches {step.label} at {_num(step.arrival)}, "
                            f"{_num(step.arrival - step.window[1])} after its last window "
                            f"[{_num(step.window[0])}, {_num(step.window[1])}] closes.",
                            route=r.number,
                            stop=step.label,
                            amount=step.arrival - step.window[1],
                        )
                    )
        return found


@dataclass(frozen=True)
class Shift:
    """Each used vehicle leaves at its shift's start and is done (back at its end, or its last service over)
    by the shift's end."""

    kind: ClassVar[str] = "shift"
    shifts: tuple[tuple[str, float, float], ...]

    def sentence(self) -> str:
        shown = "; ".join(f"{name} {_num(a)}-{_num(b)}" for name, a, b in self.shifts)
        return f"Each vehicle works within its shift, start to finish ({shown})."

    def check(self, view: SolutionView) -> list[Violation]:
        found = []
        for r, t, vehicle, name in _routes(view):
            if vehicle.shift is None or not late(t.finish, vehicle.shift[1]):
                continue
            what = f"back at {t.end.label}" if t.end is not None else "done"
            found.append(
                Violation(
                    self.kind,
                    f"Route {r.number} ({name}) is {what} at {_num(t.finish)}, {_num(t.finish - vehicle.shift[1])} "
                    f"after its shift ends at {_num(vehicle.shift[1])}.",
                    route=r.number,
                    amount=t.finish - vehicle.shift[1],
                )
            )
        return found


@dataclass(frozen=True)
class Skills:
    """A stop that requires skills is served only by a vehicle that has all of them."""

    kind: ClassVar[str] = "skills"

    def sentence(self) -> str:
        return "A stop that requires skills may only be served by a vehicle that has every one of them."

    def check(self, view: SolutionView) -> list[Violation]:
        assert view.fleet is not None
        found = []
        for r, _, vehicle, name in _routes(view):
            has = vehicle.skill_set
            for label in r.stops:
                missing = sorted(view.fleet.skills[view.index_of[label]] - has)
                if missing:
                    found.append(
                        Violation(
                            self.kind,
                            f"Route {r.number} ({name}) serves {label}, which needs the skill "
                            f"{_listed(missing)} that {name} lacks.",
                            route=r.number,
                            stop=label,
                        )
                    )
        return found


@dataclass(frozen=True)
class MaxTasks:
    """A vehicle serves at most its `max_tasks` stops."""

    kind: ClassVar[str] = "max_tasks"

    def sentence(self) -> str:
        return "No vehicle may serve more stops than its max_tasks."

    def check(self, view: SolutionView) -> list[Violation]:
        return [
            Violation(
                self.kind,
                f"Route {r.number} ({name}) serves {len(r.stops)} stops, {len(r.stops) - vehicle.max_tasks} more "
                f"than its limit of {vehicle.max_tasks}.",
                route=r.number,
                amount=float(len(r.stops) - vehicle.max_tasks),
            )
            for r, _, vehicle, name in _routes(view)
            if vehicle.max_tasks is not None and len(r.stops) > vehicle.max_tasks
        ]


@dataclass(frozen=True)
class MaxTravelTime:
    """A vehicle's travel time (waiting and service not counted) is at most its `max_travel_time`."""

    kind: ClassVar[str] = "max_travel_time"

    def sentence(self) -> str:
        return "No vehicle may travel longer than its max_travel_time (waiting and service not counted)."

    def check(self, view: SolutionView) -> list[Violation]:
        return [
            Violation(
                self.kind,
                f"Route {r.number} ({name}) travels for {_num(t.travel)}, {_num(t.travel - vehicle.max_travel_time)} "
                f"over its limit of {_num(vehicle.max_travel_time)}.",
                route=r.number,
                amount=t.travel - vehicle.max_travel_time,
            )
            for r, t, vehicle, name in _routes(view)
            if vehicle.max_travel_time is not None and _exceeds(t.travel, vehicle.max_travel_time)
        ]


@dataclass(frozen=True)
class MaxDistance:
    """A vehicle drives at most its `max_distance`."""

    kind: ClassVar[str] = "max_distance"

    def sentence(self) -> str:
        return "No vehicle may drive farther than its max_distance."

    def check(self, view: SolutionView) -> list[Violation]:
        return [
            Violation(
                self.kind,
                f"Route {r.number} ({name}) drives {_num(t.distance)}, {_num(t.distance - vehicle.max_distance)} "
                f"over its limit of {_num(vehicle.max_distance)}.",
                route=r.number,
                amount=t.distance - vehicle.max_distance,
            )
            for r, t, vehicle, name in _routes(view)
            if vehicle.max_distance is not None and _exceeds(t.distance, vehicle.max_distance)
        ]


@dataclass(frozen=True)
class Breaks:
    """Each used vehicle takes each of its breaks once, in order, each beginning inside one of its windows,
    between steps or inside a leg but never during a service, and its route still on time (the timeline
    places them: app/problem/timeline.py, place_breaks)."""

    kind: ClassVar[str] = "breaks"
    breaks: tuple[tuple[str, int], ...]  # vehicle name, how many breaks

    def sentence(self) -> str:
        shown = "; ".join(f"{name} {count}" for name, count in self.breaks)
        return (
            "Each vehicle that is used takes each of its breaks once, starting within one of the break's "
            f"windows, with every stop still on time and within its shift ({shown})."
        )

    def check(self, view: SolutionView) -> list[Violation]:
        found = []
        for r, t, vehicle, name in _routes(view):
            if not t.breaks_missed:
                continue
            late_stop = any(step.missed for step in t.stops)
            off_shift = vehicle.shift is not None and late(t.finish, vehicle.shift[1])
            if late_stop or off_shift:
                continue  # the stop's window or the shift is reported on its own
            labels = ", ".join(b.label(i) for i, b in enumerate(vehicle.breaks or []))
            found.append(
                Violation(
                    self.kind,
                    f"Route {r.number} ({name}) cannot take its breaks ({labels}) within their windows and "
                    "still serve every stop in its window and finish within its shift.",
                    route=r.number,
                )
            )
        return found


FleetRule = VehicleCapacity | StopWindows | Shift | Skills | MaxTasks | MaxTravelTime | MaxDistance | Breaks
FLEET_RULE_KINDS: tuple[type[FleetRule], ...] = (
    Breaks,
    VehicleCapacity,
    StopWindows,
    Shift,
    Skills,
    MaxTasks,
    MaxTravelTime,
    MaxDistance,
)


def fleet_rules(spec: ProblemSpec) -> list[FleetRule]:
    """The rules the spec's vehicles and stops imply ([] for a spec without routes.vehicles)."""
    vehicles = spec.routes.vehicles
    if vehicles is None:
        return []
    named = [(v.label(i), v) for i, v in enumerate(vehicles)]
    found: list[FleetRule] = []
    caps = tuple((name, tuple(float(c) for c in v.capacity)) for name, v in named if v.capacity is not None)
    if caps:
        found.append(VehicleCapacity(caps))
    windows = [loc.all_windows() for loc in spec.locations]
    if any(windows):
        found.append(StopWindows(several=any(len(w) > 1 for w in windows)))
    shifts = tuple((name, float(v.shift[0]), float(v.shift[1])) for name, v in named if v.shift is not None)
    if shifts:
        found.append(Shift(shifts))
    if any(loc.skills for loc in spec.locations):
        found.append(Skills())
    if any(v.max_tasks is not None for v in vehicles):
        found.append(MaxTasks())
    if any(v.max_travel_time is not None for v in vehicles):
        found.append(MaxTravelTime())
    if any(v.max_distance is not None for v in vehicles):
        found.append(MaxDistance())
    breaks = tuple((name, len(v.breaks)) for name, v in named if v.breaks)
    if breaks:
        found.append(Breaks(breaks))
    return found
