"""What a fleet problem's routes really do: each vehicle's timeline (arrival, waiting, service), its loads
after every step, and its travel time, distance and cost.

`FleetData` is read once from a spec (and its distance matrix); `FleetData.timeline(v, stops)` lays one
route of vehicle `v` over it. The rule checks (app/problem/fleet_rules.py), the verifier's cost and the
VROOM output (app/vroom/) all read the same timelines, so what is checked is what is reported.

Timing, as VROOM defines it: the vehicle leaves its start at its shift's start (0 without a shift); travel
is the duration matrix (else the distance) divided by the vehicle's speed factor; a stop's service begins at
arrival, or at the start of its first window still open at arrival (waiting until then); windows are
inclusive at both ends; service may run past a window's end. An open route finishes when its last service
ends. Loads: the deliveries of the route's single stops are on board at the start; a stop's delivery is
unloaded and its pickup loaded; a shipment's amount is loaded at its pickup and unloaded at its delivery.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.problem.constraints import EPS, PickupDelivery
from app.problem.spec import ProblemSpec
from app.problem.vehicles import Vehicle


def late(value: float, limit: float) -> bool:
    """The verifier's tolerance: after `limit` by more than rounding noise."""
    return value > limit + EPS * max(1.0, abs(limit))


@dataclass(frozen=True)
class Step:
    """One step of a timeline: the start, a stop, or the end (label is the depot's for start and end)."""

    label: str
    node: int
    arrival: float
    begin: float  # service start (arrival plus waiting)
    waiting: float
    service: float
    travel: float  # travel time so far, at arrival
    distance: float  # distance so far, at arrival
    load: tuple[float, ...]  # on board after the step
    window: tuple[float, float] | None = None  # the window service began in (None: no window)
    missed: bool = False  # no window of the stop was still open at arrival


@dataclass(frozen=True)
class BreakStep:
    """A break as taken: where in the route (after how many stops), when it begins, how long it lasts."""

    label: str
    after: int  # stops served before it
    arrival: float  # when the vehicle stops driving (or arrives) for it
    begin: float
    waiting: float
    service: float
    travel: float  # travel so far, the part of the leg driven before it included
    distance: float
    load: tuple[float, ...]
    window: tuple[float, float] | None = None


@dataclass(frozen=True)
class Timeline:
    """One vehicle's route: its start, its stops, its end (None for an open or unused route) and totals."""

    vehicle: int  # 0-based
    start: Step
    stops: list[Step]
    end: Step | None
    travel: float
    distance: float
    cost: float  # fixed cost plus the legs' cost; 0 for an unused vehicle
    breaks: tuple[BreakStep, ...] = ()
    breaks_missed: bool = False  # the vehicle has breaks and no placement keeps them (and the route) on time
    tail: float = 0.0  # an open route: when breaks after its last stop end

    @property
    def steps(self) -> list[Step]:
        return [self.start, *self.stops, *([self.end] if self.end is not None else [])]

    @property
    def finish(self) -> float:
        """When the route is done: arrival at its end, or the end of its last service."""
        if self.end is not None:
            return self.end.arrival
        last = self.stops[-1] if self.stops else self.start
        return max(last.begin + last.service, self.tail)

    @property
    def waiting(self) -> float:
        return sum(s.waiting for s in self.stops)

    @property
    def service(self) -> float:
        return sum(s.service for s in self.stops)

    @property
    def break_service(self) -> float:
        return sum(b.service for b in self.breaks)

    @property
    def break_waiting(self) -> float:
        return sum(b.waiting for b in self.breaks)


BreakData = tuple[list[tuple[float, float]], float]  # a break's windows (sorted) and duration


def begin_within(windows: Sequence[tuple[float, float]], arrival: float) -> tuple[float, tuple[float, float] | None]:
    """When service (or a break) begins for an arrival: in the first window still open; (inf, None) when
    every window has closed; at once when there are none."""
    for w in windows:
        if not late(arrival, w[1]):
            return max(arrival, w[0]), w
    return (float("inf"), None) if windows else (arrival, None)


def drive_leg(clock: float, travel: float, breaks: Sequence[BreakData]) -> list[tuple[float, float, float]] | None:
    """A leg of `travel` from `clock` with `breaks` taken on it, in order, each as early as its windows allow
    (the vehicle drives until it begins, the rest after; arriving first, it waits there): for each break
    (stopped driving at, begins at, driven before it), then the arrival as a last (arrival, arrival, travel).
    None when a break's windows have all closed."""
    out = []
    left = travel
    for windows, duration in breaks:
        begin, _ = begin_within(windows, clock)
        if begin == float("inf"):
            return None
        driven = min(left, begin - clock)
        out.append((clock + driven, begin, travel - left + driven))
        left -= driven
        clock = begin + duration
    out.append((clock + left, clock + left, travel))
    return out


def place_breaks(
    start: float,
    legs: Sequence[float],
    windows: Sequence[Sequence[tuple[float, float]]],
    service: Sequence[float],
    breaks: Sequence[BreakData],
    shift_end: float,
) -> list[int] | None:
    """How many breaks to take on each leg (legs[k] leads to stop k; the last to the end, 0 for an open
    route) so every stop's service begins in a window and the route is done by `shift_end`; None when no
    placement does. Exact: the earliest departure from each stop with b breaks taken dominates (later never
    helps), so the dynamic programme over (stop, breaks taken) keeps one time per state."""
    count = len(breaks)
    inf = float("inf")
    times = [[inf] * (count + 1) for _ in range(len(legs) + 1)]
    came: list[list[int]] = [[0] * (count + 1) for _ in range(len(legs) + 1)]
    times[0][0] = start
    for k, leg in enumerate(legs):
        for b in range(count + 1):
            clock = times[k][b]
            if clock == inf:
                continue
            for j in range(count - b + 1):
                driven = drive_leg(clock, leg, breaks[b : b + j])
                if driven is None:
                    break
                arrival = driven[-1][0]
                if k < len(service):
                    begin, _ = begin_within(windows[k], arrival)
                    if begin == inf:
                        continue
                    done = begin + service[k]
                else:
                    done = arrival
                if done < times[k + 1][b + j]:
                    times[k + 1][b + j], came[k + 1][b + j] = done, j
    if late(times[-1][count], shift_end):
        return None
    counts = [0] * len(legs)
    b = count
    for k in range(len(legs), 0, -1):
        counts[k - 1] = came[k][b]
        b -= came[k][b]
    return counts


@dataclass(frozen=True)
class FleetData:
    """A fleet problem's numbers, read once: vehicles, matrices, windows, amounts, skills, priorities."""

    vehicles: tuple[Vehicle, ...]
    labels: list[str]
    index_of: dict[str, int]
    distance: np.ndarray
    durations: np.ndarray
    costs: np.ndarray | None
    service: np.ndarray
    windows: list[list[tuple[float, float]]]
    delivery: np.ndarray  # (n, dims)
    pickup: np.ndarray  # (n, dims)
    shipment: dict[str, tuple[int, tuple[float, ...]]]  # label -> (+1 at the pickup, -1 at the delivery; amount)
    partner: dict[str, str]  # a shipment's pickup <-> delivery
    skills: list[frozenset[str]]
    priority: np.ndarray  # (n,)
    dims: int

    def travel_time(self, v: int, a: int, b: int) -> float:
        return float(self.durations[a, b]) / self.vehicles[v].speed_factor

    def leg_cost(self, v: int, a: int, b: int) -> float:
        if self.costs is not None:
            return float(self.costs[a, b])
        vehicle = self.vehicles[v]
        cost = 0.0
        if vehicle.cost_per_time:
            cost += vehicle.cost_per_time * self.travel_time(v, a, b)
        if vehicle.cost_per_distance:
            cost += vehicle.cost_per_distance * float(self.distance[a, b])
        return cost

    def single_deliveries(self, stops: Sequence[str]) -> np.ndarray:
        """What the vehicle loads at its start: the deliveries of the route's stops."""
        total = np.zeros(self.dims)
        for s in stops:
            total += self.delivery[self.index_of[s]]
        return total

    def breaks_of(self, v: int) -> list[BreakData]:
        return [(b.all_windows(), float(b.duration)) for b in self.vehicles[v].breaks or []]

    def timeline(self, v: int, stops: Sequence[str], delay: float = 0.0) -> Timeline:
        """Vehicle `v` driving `stops` in order from its start to its end (see the module docstring),
        leaving `delay` after its shift starts (0: as the verifier times it), its breaks where
        `place_breaks` puts them."""
        vehicle = self.vehicles[v]
        start = self.index_of[vehicle.start]
        clock = (float(vehicle.shift[0]) if vehicle.shift is not None else 0.0) + delay
        load = self.single_deliveries(stops)
        first = Step(vehicle.start, start, clock, clock, 0.0, 0.0, 0.0, 0.0, tuple(float(x) for x in load))
        if not stops:
            return Timeline(v, first, [], None, 0.0, 0.0, 0.0)
        nodes = [start, *(self.index_of[label] for label in stops)]
        end = self.index_of[vehicle.end] if vehicle.end is not None else None
        legs = [self.travel_time(v, a, b) for a, b in zip(nodes, nodes[1:], strict=False)]
        legs.append(self.travel_time(v, nodes[-1], end) if end is not None else 0.0)
        breaks = self.breaks_of(v)
        counts: list[int] | None = [0] * len(legs)
        if breaks:
            counts = place_breaks(
                clock,
                legs,
                [self.windows[n] for n in nodes[1:]],
                [float(self.service[n]) for n in nodes[1:]],
                breaks,
                float(vehicle.shift[1]) if vehicle.shift is not None else float("inf"),
            )
        missed_breaks = counts is None
        taken = counts if counts is not None else [0] * len(legs)
        names = [b.label(i) for i, b in enumerate(vehicle.breaks or [])]
        steps: list[Step] = []
        pauses: list[BreakStep] = []
        travel = distance = 0.0
        cost = vehicle.fixed_cost
        prev = start
        used = 0
        for k, leg in enumerate(legs):
            node = nodes[k + 1] if k < len(stops) else end
            leg_distance = float(self.distance[prev, node]) if node is not None else 0.0
            driven = drive_leg(clock, leg, breaks[used : used + taken[k]])
            assert driven is not None  # place_breaks found this placement
            for i, (stopped, begin, so_far) in enumerate(driven[:-1]):
                windows, duration = breaks[used + i]
                share = so_far / leg if leg > 0 else 0.0
                pauses.append(
                    BreakStep(
                        names[used + i],
                        len(steps),
                        stopped,
                        begin,
                        begin - stopped,
                        duration,
                        travel + so_far,
                        distance + share * leg_distance,
                        tuple(float(x) for x in load),
                        begin_within(windows, stopped)[1],
                    )
                )
            used += taken[k]
            arrival = driven[-1][0]
            travel += leg
            distance += leg_distance
            if node is not None:
                cost += self.leg_cost(v, prev, node)
            if k == len(stops):
                clock = arrival
                break
            assert node is not None
            label = stops[k]
            begin, window, missed = arrival, None, False
            wins = self.windows[node]
            if wins:
                open_ = next((w for w in wins if not late(arrival, w[1])), None)
                if open_ is None:
                    missed, window = True, wins[-1]
                else:
                    begin, window = max(arrival, open_[0]), open_
            load = load - self.delivery[node] + self.pickup[node]
            if label in self.shipment:
                sign, amount = self.shipment[label]
                load = load + sign * np.asarray(amount, dtype=float)
            service = float(self.service[node])
            steps.append(
                Step(
                    label,
                    node,
                    arrival,
                    begin,
                    begin - arrival,
                    service,
                    travel,
                    distance,
                    tuple(float(x) for x in load),
                    window,
                    missed,
                )
            )
            clock = begin + service
            prev = node
        last: Step | None = None
        tail = 0.0
        if end is not None and vehicle.end is not None:
            last = Step(vehicle.end, end, clock, clock, 0.0, 0.0, travel, distance, tuple(float(x) for x in load))
        else:
            tail = clock
        return Timeline(v, first, steps, last, travel, distance, cost, tuple(pauses), missed_breaks, tail)


def latest_delay(timeline: Timeline) -> float:
    """How much later than the verifier's timing the vehicle may leave, every service still beginning inside
    its window and the route done no later (as VROOM reports it: waiting absorbed by a later start). Leaving
    d later moves stop k's service by d minus the waiting up to and at k, when positive: so d is at most that
    waiting plus what is left of k's window, for every k, and at most the route's whole waiting. A route with
    breaks leaves on time (its breaks' windows would bound the delay too)."""
    if timeline.breaks or timeline.breaks_missed:
        return 0.0
    most = timeline.waiting
    waited = 0.0
    for step in timeline.stops:
        waited += step.waiting
        if step.window is not None:
            most = min(most, waited + max(0.0, step.window[1] - step.begin))
    return max(0.0, most)


def fleet_data(spec: ProblemSpec, distance: np.ndarray) -> FleetData | None:
    """The fleet numbers of a spec with routes.vehicles (None for any other spec)."""
    vehicles = spec.routes.vehicles
    if vehicles is None:
        return None
    n = len(spec.locations)
    dims = next((len(v.capacity) for v in vehicles if v.capacity is not None), 0)
    delivery = np.zeros((n, dims))
    pickup = np.zeros((n, dims))
    for i, loc in enumerate(spec.locations):
        if loc.delivery is not None and dims:
            delivery[i] = loc.delivery
        if loc.pickup is not None and dims:
            pickup[i] = loc.pickup
    shipment: dict[str, tuple[int, tuple[float, ...]]] = {}
    partner: dict[str, str] = {}
    for c in spec.constraints:
        if isinstance(c, PickupDelivery):
            amount = tuple(float(a) for a in c.amount) if c.amount is not None and dims else (0.0,) * dims
            shipment[c.pickup] = (1, amount)
            shipment[c.delivery] = (-1, amount)
            partner[c.pickup], partner[c.delivery] = c.delivery, c.pickup
    durations = np.asarray(spec.durations, dtype=float) if spec.durations is not None else distance
    return FleetData(
        vehicles=tuple(vehicles),
        labels=[loc.label for loc in spec.locations],
        index_of={loc.label: i for i, loc in enumerate(spec.locations)},
        distance=distance,
        durations=durations,
        costs=np.asarray(spec.costs, dtype=float) if spec.costs is not None else None,
        service=np.array([loc.service_time for loc in spec.locations], dtype=float),
        windows=[loc.all_windows() for loc in spec.locations],
        delivery=delivery,
        pickup=pickup,
        shipment=shipment,
        partner=partner,
        skills=[frozenset(loc.skills or ()) for loc in spec.locations],
        priority=np.array([loc.priority or 0 for loc in spec.locations], dtype=float),
        dims=dims,
    )
