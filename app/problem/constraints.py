"""The constraint vocabulary: one class per kind, each owning its schema, its check and its sentence.

Adding a kind is adding one class here and naming it in `Constraint`; the verifier, the API schema and
the prompts pick it up from the union. Checks read a SolutionView and return Violations in words.
"""

from __future__ import annotations

from typing import Annotated, Literal, Self

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.problem.magnitudes import MAX_COUNT, Amount, Clock, PositiveAmount, Speed
from app.problem.view import SolutionView, Violation

EPS = 1e-9


def _exceeds(value: float, limit: float) -> bool:
    """True when value is over limit by more than rounding noise."""
    return value > limit + EPS * max(1.0, abs(limit))


def _num(value: float) -> str:
    """A number as people read it: no trailing zeros, at most 3 decimals."""
    text = f"{value:.3f}".rstrip("0").rstrip(".")
    return text if text not in ("-0", "") else "0"


class _Kind(BaseModel):
    model_config = ConfigDict(extra="forbid")

    def labels(self) -> list[str]:
        """Location labels this constraint names (checked to exist by the spec)."""
        return []


class MaxRouteLength(_Kind):
    """No route (legs from and to its depots included) longer than `limit`."""

    kind: Literal["max_route_length"] = "max_route_length"
    limit: PositiveAmount

    def sentence(self) -> str:
        return f"No route may be longer than {_num(self.limit)}."

    def check(self, view: SolutionView) -> list[Violation]:
        return [
            Violation(
                self.kind,
                f"Route {r.number} is {_num(r.length)} long, {_num(r.length - self.limit)} over the "
                f"limit of {_num(self.limit)}.",
                route=r.number,
                amount=r.length - self.limit,
            )
            for r in view.routes
            if _exceeds(r.length, self.limit)
        ]


class MaxStopsPerRoute(_Kind):
    """At most `limit` stops on any route (depots not counted)."""

    kind: Literal["max_stops_per_route"] = "max_stops_per_route"
    limit: int = Field(ge=1, le=MAX_COUNT)

    def sentence(self) -> str:
        return f"No route may visit more than {self.limit} stops."

    def check(self, view: SolutionView) -> list[Violation]:
        return [
            Violation(
                self.kind,
                f"Route {r.number} visits {len(r.stops)} stops, {len(r.stops) - self.limit} more than "
                f"the limit of {self.limit}.",
                route=r.number,
                amount=float(len(r.stops) - self.limit),
            )
            for r in view.routes
            if len(r.stops) > self.limit
        ]


class Capacity(_Kind):
    """The demands on one route add up to at most `capacity` (orders are never split)."""

    kind: Literal["capacity"] = "capacity"
    capacity: PositiveAmount

    def sentence(self) -> str:
        return f"Each vehicle carries at most {_num(self.capacity)}; the demands on a route must fit."

    def check(self, view: SolutionView) -> list[Violation]:
        found = []
        for r in view.routes:
            load = float(sum(view.demand[view.index_of[s]] for s in r.stops))
            if _exceeds(load, self.capacity):
                found.append(
                    Violation(
                        self.kind,
                        f"Route {r.number} carries {_num(load)}, {_num(load - self.capacity)} over the "
                        f"capacity of {_num(self.capacity)}.",
                        route=r.number,
                        amount=load - self.capacity,
                    )
                )
        return found


class TimeWindows(_Kind):
    """Service at each stop starts inside its window; early arrivals wait.

    Travel time is distance / `speed`, or with metric 'road' and `time_unit_s` the road engine's seconds
    (the spec's `durations`) divided by `time_unit_s`; every route leaves its start at `start_time`;
    `end_by` is the latest arrival back at the end depot. Windows and service times live on the locations.
    """

    kind: Literal["time_windows"] = "time_windows"
    speed: Speed = 1.0
    start_time: Clock = 0.0
    end_by: Clock | None = None
    time_unit_s: PositiveAmount | None = Field(
        default=None,
        description="metric 'road': seconds in one unit of the windows' clock (60 when it counts minutes); travel "
        "times are then the road engine's seconds divided by it and `speed` is not read. Left out on a road spec, "
        "the road engine's answer sets it (the second, minute or hour nearest what `speed` implies) and says so",
    )

    def sentence(self) -> str:
        if self.time_unit_s is not None:
            pace = f"travel times are the road engine's, in units of {_num(self.time_unit_s)} s"
        else:
            pace = f"travel at speed {_num(self.speed)}"
        text = f"Each stop's service must start within its time window; {pace}, leaving at {_num(self.start_time)}"
        if self.end_by is not None:
            text += f", back at the depot by {_num(self.end_by)}"
        return text + "."

    def travel(self, distance: np.ndarray, seconds: np.ndarray | None) -> np.ndarray:
        """The travel times of legs (`distance` and `seconds`: the same legs' distances and road seconds, any
        shape): the road engine's seconds in this rule's unit when it counts by them, else distance / speed.
        The verifier and every engine take travel times from here, so what is searched is what is judged."""
        if self.time_unit_s is None:
            by_distance: np.ndarray = np.asarray(distance, dtype=float) / self.speed
            return by_distance
        if seconds is None:
            raise ValueError("time_windows.time_unit_s: travel counts the road engine's seconds, and there are none")
        by_road: np.ndarray = np.asarray(seconds, dtype=float) / self.time_unit_s
        return by_road

    def schedule(self, view: SolutionView, number: int) -> list[tuple[str, float, float]]:
        """(label, arrival, service start) for each stop and the end depot of route `number`."""
        route = view.routes[number - 1]
        clock = self.start_time
        out: list[tuple[str, float, float]] = []
        labels = route.stops + ([route.end] if route.end is not None else [])
        nodes = route.nodes
        seconds = None
        if self.time_unit_s is not None and view.durations is not None:
            seconds = view.durations[nodes[:-1], nodes[1:]] if len(nodes) > 1 else np.zeros(0)
        for leg, label in zip(self.travel(route.legs, seconds), labels, strict=True):
            arrival = clock + float(leg)
            idx = view.index_of[label]
            window = view.windows[idx]
            begin = max(arrival, window[0]) if window is not None else arrival
            out.append((label, arrival, begin))
            clock = begin + float(view.service_time[idx])
        return out

    def check(self, view: SolutionView) -> list[Violation]:
        found = []
        for r in view.routes:
            if r.is_empty:
                continue
            for position, (label, arrival, begin) in enumerate(self.schedule(view, r.number)):
                is_end = r.end is not None and position == len(r.stops)
                window = view.windows[view.index_of[label]]
                if is_end:
                    if self.end_by is not None and _exceeds(arrival, self.end_by):
                        found.append(
                            Violation(
                                self.kind,
                                f"Route {r.number} is back at {label} at {_num(arrival)}, "
                                f"{_num(arrival - self.end_by)} after it closes at {_num(self.end_by)}.",
                                route=r.number,
                                stop=label,
                                amount=arrival - self.end_by,
                            )
                        )
                    continue
                if window is not None and _exceeds(begin, window[1]):
                    found.append(
                        Violation(
                            self.kind,
                            f"Route {r.number} reaches {label} at {_num(arrival)}, {_num(begin - window[1])} "
                            f"after its window [{_num(window[0])}, {_num(window[1])}] closes.",
                            route=r.number,
                            stop=label,
                            amount=begin - window[1],
                        )
                    )
        return found


class Precedence(_Kind):
    """`before` is visited before `after`: earlier on the same route, or on an earlier route (day)."""

    kind: Literal["precedence"] = "precedence"
    before: str
    after: str
    same_route: bool = False

    @model_validator(mode="after")
    def _distinct(self) -> Self:
        if self.before == self.after:
            raise ValueError(f"precedence: {self.before!r} cannot come before itself")
        return self

    def labels(self) -> list[str]:
        return [self.before, self.after]

    def sentence(self) -> str:
        where = " on the same route" if self.same_route else " (on an earlier day, or earlier the same day)"
        return f"{self.before} must be visited before {self.after}{where}."

    def check(self, view: SolutionView) -> list[Violation]:
        if not (view.visited(self.before) and view.visited(self.after)):
            return []
        (rb, ib), (ra, ia) = view.position[self.before], view.position[self.after]
        if self.same_route and rb != ra:
            return [
                Violation(
                    self.kind,
                    f"{self.before} is on route {rb} and {self.after} on route {ra}; they must share a route.",
                    route=ra,
                    stop=self.after,
                )
            ]
        if (rb, ib) < (ra, ia):
            return []
        return [
            Violation(
                self.kind,
                f"{self.after} (route {ra}, stop {ia + 1}) comes before {self.before} (route {rb}, stop "
                f"{ib + 1}), but {self.before} must come first.",
                route=ra,
                stop=self.after,
            )
        ]


class Assignment(_Kind):
    """`stop` is visited on route (day) number `route`, counted from 1."""

    kind: Literal["assignment"] = "assignment"
    stop: str
    route: int = Field(ge=1, le=MAX_COUNT)

    def labels(self) -> list[str]:
        return [self.stop]

    def sentence(self) -> str:
        return f"{self.stop} must be visited on route (day) {self.route}."

    def check(self, view: SolutionView) -> list[Violation]:
        if not view.visited(self.stop):
            return []  # a missed stop is reported by the coverage check
        actual = view.position[self.stop][0]
        if actual == self.route:
            return []
        return [
            Violation(
                self.kind,
                f"{self.stop} is on route {actual}, but it must be on route {self.route}.",
                route=actual,
                stop=self.stop,
            )
        ]


class VisitExactly(_Kind):
    """Exactly `k` of the stops are visited (the others are left out); which ones is for the solver."""

    kind: Literal["visit_exactly"] = "visit_exactly"
    k: int = Field(ge=0, le=MAX_COUNT)

    def sentence(self) -> str:
        return f"Exactly {self.k} of the stops must be visited."

    def check(self, view: SolutionView) -> list[Violation]:
        visited = sum(len(r.stops) for r in view.routes)
        if visited == self.k:
            return []
        return [
            Violation(
                self.kind,
                f"{visited} stops are visited, but exactly {self.k} must be.",
                amount=float(visited - self.k),
            )
        ]


class OnePerGroup(_Kind):
    """Exactly one stop of each group is visited; group members are otherwise optional."""

    kind: Literal["one_per_group"] = "one_per_group"
    groups: list[Annotated[list[str], Field(min_length=1)]] = Field(min_length=1)

    def labels(self) -> list[str]:
        return [label for group in self.groups for label in group]

    def sentence(self) -> str:
        shown = "; ".join("{" + ", ".join(g) + "}" for g in self.groups)
        return f"Exactly one stop from each group must be visited: {shown}."

    def check(self, view: SolutionView) -> list[Violation]:
        found = []
        for number, group in enumerate(self.groups, start=1):
            hits = [label for label in group if view.visited(label)]
            if len(hits) != 1:
                picked = ", ".join(hits) if hits else "none"
                found.append(
                    Violation(
                        self.kind,
                        f"Group {number} ({', '.join(group)}) has {len(hits)} stops visited ({picked}); "
                        "exactly one must be.",
                        amount=float(len(hits) - 1),
                    )
                )
        return found


class PickupDelivery(_Kind):
    """A shipment: `amount` is loaded at `pickup` and unloaded at `delivery`, on the same vehicle, pickup
    first; both are served or (where stops may be left unassigned) neither. Fleet problems only."""

    kind: Literal["pickup_delivery"] = "pickup_delivery"
    pickup: str
    delivery: str
    amount: list[Amount] | None = Field(default=None, max_length=100, description="per capacity dimension")

    @model_validator(mode="after")
    def _distinct(self) -> Self:
        if self.pickup == self.delivery:
            raise ValueError(f"pickup_delivery: {self.pickup!r} cannot be its own delivery")
        return self

    def labels(self) -> list[str]:
        return [self.pickup, self.delivery]

    def sentence(self) -> str:
        what = f" {', '.join(_num(a) for a in self.amount)}" if self.amount else ""
        return (
            f"The shipment{what} picked up at {self.pickup} is delivered to {self.delivery} by the same vehicle, "
            "pickup first."
        )

    def check(self, view: SolutionView) -> list[Violation]:
        p, d = view.visited(self.pickup), view.visited(self.delivery)
        if not p and not d:
            return []
        if p != d:
            served, missed = (self.pickup, self.delivery) if p else (self.delivery, self.pickup)
            return [
                Violation(
                    self.kind,
                    f"{served} is served but {missed}, the other end of its shipment, is not; both or neither.",
                    route=view.position[served][0],
                    stop=missed,
                )
            ]
        (rp, ip), (rd, id_) = view.position[self.pickup], view.position[self.delivery]
        if rp != rd:
            return [
                Violation(
                    self.kind,
                    f"The pickup at {self.pickup} is on route {rp} and its delivery to {self.delivery} on route "
                    f"{rd}; one vehicle must carry the shipment.",
                    route=rd,
                    stop=self.delivery,
                )
            ]
        if ip < id_:
            return []
        return [
            Violation(
                self.kind,
                f"Route {rd} delivers to {self.delivery} (stop {id_ + 1}) before picking up at {self.pickup} "
                f"(stop {ip + 1}).",
                route=rd,
                stop=self.delivery,
            )
        ]


Constraint = Annotated[
    MaxRouteLength
    | MaxStopsPerRoute
    | Capacity
    | TimeWindows
    | Precedence
    | Assignment
    | VisitExactly
    | OnePerGroup
    | PickupDelivery,
    Field(discriminator="kind"),
]

CONSTRAINT_KINDS: tuple[type[_Kind], ...] = (
    MaxRouteLength,
    MaxStopsPerRoute,
    Capacity,
    TimeWindows,
    Precedence,
    Assignment,
    VisitExactly,
    OnePerGroup,
    PickupDelivery,
)
FLEET_ONLY_KINDS: tuple[type[_Kind], ...] = (PickupDelivery,)  # only with routes.vehicles (a fleet problem)
