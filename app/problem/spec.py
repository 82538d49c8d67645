"""ProblemSpec: the structured problem formulation every later stage reads.

A spec names places (locations), how distance is measured (metric), how many routes there are and where
each starts and ends (routes), the side constraints (from the vocabulary in constraints.py) and the
objective. Depots are the labels that routes start or end at; every other location is a stop.
"""

from __future__ import annotations

import math
from enum import StrEnum
from typing import Annotated, Any, ClassVar, Self

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator

from app.problem.constraints import Constraint, PickupDelivery, TimeWindows
from app.problem.magnitudes import MAX_COORDINATE, MAX_COUNT, MAX_MAGNITUDE, Amount, Clock
from app.problem.vehicles import Skill, Vehicle, Window, check_window

MAX_LOCATIONS = 10_000  # the dense distance matrix is n x n float64: 10,000 locations are 800 MB


class Metric(StrEnum):
    """How the distance between two locations is measured."""

    euclidean = "euclidean"
    euc_2d = "euc_2d"  # TSPLIB: euclidean rounded to the nearest integer, floor(d + 0.5)
    euclidean_trunc1 = "euclidean_trunc1"  # DIMACS/Solomon: floor(10 d) / 10
    haversine_km = "haversine_km"  # great circle on a sphere of radius 6371.0 km
    matrix = "matrix"  # an explicit matrix in ProblemSpec.matrix, rows in location order
    road = "road"  # lat/lon; the road engine's km (app/roads) put into ProblemSpec.matrix (and seconds into durations)
    # TSPLIB's other coordinate types from x/y, with their integer rounding (app/problem/tsplib_metrics.py)
    tsplib_att = "tsplib_att"  # pseudo-Euclidean ATT
    tsplib_geo = "tsplib_geo"  # TSPLIB's GEO: x = latitude, y = longitude in DDD.MM, on its idealised sphere
    tsplib_ceil_2d = "tsplib_ceil_2d"
    tsplib_man_2d = "tsplib_man_2d"
    tsplib_max_2d = "tsplib_max_2d"

    @property
    def tsplib_type(self) -> str | None:
        """The TSPLIB EDGE_WEIGHT_TYPE a tsplib_* metric computes, else None."""
        return self.value.removeprefix("tsplib_").upper() if self.value.startswith("tsplib_") else None

    @property
    def geometric(self) -> bool:
        """Distances straight from coordinates that keep the triangle inequality (up to rounding to 0.1 or
        1): no route is shortened by a detour, so a leg is its own shortest path. Explicit matrices and
        TSPLIB's coarser roundings make no such promise."""
        return self in (Metric.euclidean, Metric.euc_2d, Metric.euclidean_trunc1, Metric.haversine_km)

    @property
    def tabled(self) -> bool:
        """Distances read from ProblemSpec.matrix, not computed from coordinates: an explicit matrix, or the
        road engine's once app/roads has resolved the spec."""
        return self in (Metric.matrix, Metric.road)

    @property
    def integral(self) -> bool:
        """Every leg a whole number by construction."""
        return self is Metric.euc_2d or self.tsplib_type is not None


class Profile(StrEnum):
    """How the road engine travels between the places of a metric 'road' spec (VROOM's vehicle `profile`)."""

    car = "car"  # Valhalla's 'auto', OSRM's 'driving': the fastest route by car
    bicycle = "bicycle"  # Valhalla's 'bicycle', OSRM's 'cycling'
    foot = "foot"  # Valhalla's 'pedestrian', OSRM's 'walking'


PROFILE_NAMES = {  # the names VROOM, OSRM and Valhalla give the same profile
    **dict.fromkeys(("car", "auto", "driving"), Profile.car),
    **dict.fromkeys(("bicycle", "bike", "cycling"), Profile.bicycle),
    **dict.fromkeys(("foot", "pedestrian", "walking", "walk"), Profile.foot),
}


def profile_named(value: Any) -> Any:
    """A profile by any of its names ('bike', 'pedestrian', 'Car'); anything else is left to be refused."""
    if isinstance(value, str):
        return PROFILE_NAMES.get(value.strip().lower(), value)
    return value


class Objective(StrEnum):
    """What the best answer minimises."""

    total_distance = "total_distance"  # sum of every leg, plus the prizes of skipped optional stops
    longest_route = "longest_route"  # length of the longest route (balanced days)
    longest_leg = "longest_leg"  # the longest single leg of any route (bottleneck)


class Location(BaseModel):
    """One place: a depot or a stop, with what the constraints need to know about it."""

    model_config = ConfigDict(extra="forbid")

    label: Annotated[str, Field(min_length=1, max_length=200)]
    x: float | None = None
    y: float | None = None
    lat: float | None = Field(default=None, ge=-90, le=90)
    lon: float | None = Field(default=None, ge=-180, le=180)
    demand: Amount = 0.0
    service_time: Amount = 0.0
    window: tuple[Clock, Clock] | None = Field(
        default=None, description="earliest and latest start of service, in the spec's time unit"
    )
    prize: Amount | None = Field(
        default=None,
        description="set for an optional stop: leaving it out adds this prize to the cost",
    )
    # fleet problems (routes.vehicles) only:
    windows: list[Window] | None = Field(
        default=None, max_length=MAX_COUNT, description="several windows: service starts inside one of them"
    )
    delivery: list[Amount] | None = Field(
        default=None, max_length=100, description="per capacity dimension, loaded at the vehicle's start"
    )
    pickup: list[Amount] | None = Field(
        default=None, max_length=100, description="per capacity dimension, carried to the vehicle's end"
    )
    skills: list[Skill] | None = Field(default=None, max_length=1000, description="the vehicle must have all")
    priority: int | None = Field(default=None, ge=0, le=100, description="served first when not all can be")

    FLEET_FIELDS: ClassVar[tuple[str, ...]] = ("windows", "delivery", "pickup", "skills", "priority")

    @model_validator(mode="after")
    def _check_coordinates(self) -> Self:
        for name in ("x", "y", "lat", "lon"):
            value = getattr(self, name)
            if value is not None and not math.isfinite(value):
                raise ValueError(f"location {self.label!r}: {name} must be a finite number")
            if value is not None and abs(value) > MAX_COORDINATE:
                raise ValueError(f"location {self.label!r}: {name} must be within ±{MAX_COORDINATE:g}")
        if (self.x is None) != (self.y is None):
            raise ValueError(f"location {self.label!r}: give both x and y, or neither")
        if (self.lat is None) != (self.lon is None):
            raise ValueError(f"location {self.label!r}: give both lat and lon, or neither")
        if self.window is not None:
            early, late = self.window
            if not (math.isfinite(early) and math.isfinite(late)) or early > late:
                raise ValueError(f"location {self.label!r}: window must be [earliest, latest] with earliest <= latest")
        if self.windows is not None:
            if self.window is not None:
                raise ValueError(f"location {self.label!r}: give window or windows, not both")
            for w in self.windows:
                check_window(w, f"location {self.label!r} windows")
        return self

    def all_windows(self) -> list[tuple[float, float]]:
        """Every window of the stop, earliest first; [] when it is always open."""
        if self.windows is not None:
            return sorted((float(a), float(b)) for a, b in self.windows)
        return [(float(self.window[0]), float(self.window[1]))] if self.window is not None else []


class RouteEnds(BaseModel):
    """Where one route starts and ends; end None is an open path that ends at its last stop."""

    model_config = ConfigDict(extra="forbid")

    start: str
    end: str | None


class RoutesSpec(BaseModel):
    """How many routes (days, vehicles, robots) and where each begins and ends.

    `each` gives every route its own ends, in route (day) order, and then fixes the count. Otherwise every
    route uses `start`/`end`, and the count is `count` if set, else anything from `min_count` to `max_count`.
    """

    model_config = ConfigDict(extra="forbid")

    count: int | None = Field(default=1, ge=1, le=MAX_COUNT)
    min_count: int = Field(default=1, ge=0, le=MAX_COUNT)
    max_count: int | None = Field(default=None, ge=1, le=MAX_COUNT)
    empty_allowed: bool = False
    start: str | None = None
    end: str | None = None
    open_end: bool = Field(default=False, description="with no `each`: routes end at their last stop")
    each: list[RouteEnds] | None = None
    vehicles: list[Vehicle] | None = Field(
        default=None,
        max_length=MAX_COUNT,
        description="a fleet: route i is driven by vehicle i, each with its own ends, capacity, shift and costs",
    )
    allow_unassigned: bool | None = Field(
        default=None,
        description="stops no vehicle can serve are left unassigned with a reason (default: true with vehicles)",
    )

    @model_validator(mode="after")
    def _check_shape(self) -> Self:
        if self.vehicles is not None:
            return self._check_fleet(self.vehicles)
        if self.allow_unassigned:
            raise ValueError("routes.allow_unassigned: leaving stops unassigned needs routes.vehicles")
        if self.open_end and self.end is not None:
            raise ValueError(f"routes: open_end means routes end at their last stop, but end {self.end!r} is given")
        if self.each is not None:
            if "count" not in self.model_fields_set:
                self.count = len(self.each)
            if self.count is not None and self.count != len(self.each):
                raise ValueError(f"routes.count is {self.count} but routes.each lists {len(self.each)} routes")
            if not self.each:
                raise ValueError("routes.each must list at least one route")
            self.count = len(self.each)
        elif self.start is None:
            raise ValueError("routes.start is required unless routes.each gives every route its ends")
        if self.count is None and self.max_count is not None and self.min_count > self.max_count:
            raise ValueError(f"routes.min_count {self.min_count} exceeds routes.max_count {self.max_count}")
        return self

    def _check_fleet(self, vehicles: list[Vehicle]) -> Self:
        if not vehicles:
            raise ValueError("routes.vehicles must list at least one vehicle")
        for name in ("each", "start", "end"):
            if getattr(self, name) is not None:
                raise ValueError(f"routes.{name}: with routes.vehicles, each vehicle gives its own start and end")
        if self.open_end:
            raise ValueError("routes.open_end: with routes.vehicles, a vehicle with end null has an open end")
        if "empty_allowed" in self.model_fields_set and not self.empty_allowed:
            raise ValueError("routes.empty_allowed: a fleet may leave vehicles unused")
        if "count" in self.model_fields_set and self.count != len(vehicles):
            raise ValueError(f"routes.count is {self.count} but routes.vehicles lists {len(vehicles)} vehicles")
        self.count = len(vehicles)
        self.empty_allowed = True
        return self

    @property
    def unassigned_allowed(self) -> bool:
        """Stops may be left out (each with its reason); the default for fleet problems, as in VROOM."""
        if self.allow_unassigned is not None:
            return self.allow_unassigned
        return self.vehicles is not None

    def ends(self, index: int) -> RouteEnds:
        """The ends of route `index` (0-based)."""
        if self.vehicles is not None:
            vehicle = self.vehicles[index]
            return RouteEnds(start=vehicle.start, end=vehicle.end)
        if self.each is not None:
            return self.each[index]
        assert self.start is not None
        end = None if self.open_end else (self.end if self.end is not None else self.start)
        return RouteEnds(start=self.start, end=end)

    @property
    def route_order_matters(self) -> bool:
        """Route i is day i when routes differ in their ends (and for assignment/precedence constraints)."""
        return self.each is not None or self.vehicles is not None

    @property
    def upper_count(self) -> int | None:
        """The most routes an answer may have, None when unbounded."""
        return self.count if self.count is not None else self.max_count

    @property
    def lower_count(self) -> int:
        """The fewest non-empty routes an answer may have."""
        if self.count is not None:
            return 0 if self.empty_allowed else self.count
        return self.min_count


class ProblemSpec(BaseModel):
    """The whole problem; the verifier reads this and nothing else."""

    model_config = ConfigDict(extra="forbid")

    name: str | None = None
    locations: list[Location] = Field(min_length=1, max_length=MAX_LOCATIONS)
    metric: Metric = Metric.euclidean
    matrix: list[list[float]] | None = Field(
        default=None, description="with metric 'matrix': distances, rows and columns in location order"
    )
    durations: list[list[float]] | None = Field(
        default=None,
        description="fleet problems: travel times, rows in location order (else distance); divided by each "
        "vehicle's speed_factor",
    )
    costs: list[list[float]] | None = Field(
        default=None,
        description="fleet problems: the cost of each leg, replacing the vehicles' time and distance costs",
    )
    profile: Annotated[Profile | None, BeforeValidator(profile_named)] = Field(
        default=None,
        description="metric 'road': how the road engine travels: car (the default; also 'auto', 'driving'), "
        "bicycle ('bike', 'cycling') or foot ('pedestrian', 'walking')",
    )
    routes: RoutesSpec
    constraints: list[Constraint] = Field(default_factory=list)
    objective: Objective = Objective.total_distance

    @model_validator(mode="after")
    def _check_references(self) -> Self:
        labels = [loc.label for loc in self.locations]
        seen: set[str] = set()
        for label in labels:
            if label in seen:
                raise ValueError(f"locations: label {label!r} appears more than once")
            seen.add(label)
        for index in range(self.route_slots()):
            ends = self.routes.ends(index)
            for which, end in (("start", ends.start), ("end", ends.end)):
                if end is not None and end not in seen:
                    raise ValueError(f"routes: route {index + 1} {which} {end!r} is not a location")
        self._check_metric()
        self._check_road_clocks()
        depots = set(self.depot_labels())
        for constraint in self.constraints:
            for label in constraint.labels():
                if label not in seen:
                    raise ValueError(f"constraints: {constraint.kind} names {label!r}, which is not a location")
                if label in depots:
                    raise ValueError(
                        f"constraints: {constraint.kind} names depot {label!r}; constraints name stops, "
                        "and a depot is only a route's start or end"
                    )
        if self.routes.vehicles is not None:
            self._check_fleet(self.routes.vehicles)
        else:
            self._check_not_fleet()
        return self

    def _check_not_fleet(self) -> None:
        """Fleet-only fields need routes.vehicles; the engines of other specs do not read them."""
        for name in ("durations", "costs"):
            if name == "durations" and self.metric is Metric.road:
                continue  # the road engine's seconds, kept beside its km (fleet problems travel by them)
            if getattr(self, name) is not None:
                raise ValueError(f"{name}: a {name} matrix needs routes.vehicles")
        for i, loc in enumerate(self.locations):
            for name in Location.FLEET_FIELDS:
                if getattr(loc, name) is not None:
                    raise ValueError(f"locations[{i}].{name}: needs routes.vehicles (a fleet problem)")
        for c in self.constraints:
            if isinstance(c, PickupDelivery):
                raise ValueError("constraints: pickup_delivery needs routes.vehicles (a fleet problem)")

    def _check_fleet(self, vehicles: list[Vehicle]) -> None:
        """A fleet problem: vehicles' fields and the stops' fleet fields, one set of capacity dimensions."""
        if self.objective is not Objective.total_distance:
            raise ValueError("objective: a fleet problem minimises its vehicles' costs (total_distance)")
        for c in self.constraints:
            if not isinstance(c, PickupDelivery):
                raise ValueError(
                    f"constraints: {c.kind} is not combined with routes.vehicles; give the vehicles' own "
                    "capacity, shift and limits instead"
                )
        n = len(self.locations)
        for name in ("durations", "costs"):
            matrix = getattr(self, name)
            if matrix is None:
                continue
            if len(matrix) != n or any(len(row) != n for row in matrix):
                raise ValueError(f"{name}: needs an {n} x {n} matrix in location order")
            for i, row in enumerate(matrix):
                for j, v in enumerate(row):
                    if not (0 <= v <= MAX_MAGNITUDE):
                        raise ValueError(f"{name}[{i}][{j}]: {v:g} is not a value from 0 to {MAX_MAGNITUDE:g}")
        dims = {len(v.capacity) for v in vehicles if v.capacity is not None}
        if len(dims) > 1:
            raise ValueError(f"routes.vehicles: capacities have different dimensions {sorted(dims)}")
        dim = next(iter(dims), None)
        amounts: list[tuple[str, list[float]]] = []
        depots = set(self.depot_labels())
        for i, loc in enumerate(self.locations):
            if loc.demand:
                raise ValueError(f"locations[{i}].demand: a fleet problem gives delivery or pickup amounts")
            if loc.prize is not None:
                raise ValueError(f"locations[{i}].prize: a fleet problem gives priorities instead")
            for name in ("delivery", "pickup"):
                value = getattr(loc, name)
                if value is not None:
                    amounts.append((f"locations[{i}].{name}", value))
            if loc.label in depots and any(getattr(loc, f) is not None for f in Location.FLEET_FIELDS):
                raise ValueError(f"locations[{i}]: depot {loc.label!r} is no stop: no amounts, windows or skills")
        paired: set[str] = set()
        for k, c in enumerate(self.constraints):
            if isinstance(c, PickupDelivery):
                for label in c.labels():
                    if label in paired:
                        raise ValueError(f"constraints[{k}]: {label!r} is already in another pickup_delivery")
                    paired.add(label)
                if c.amount is not None:
                    amounts.append((f"constraints[{k}].amount", c.amount))
        for where, value in amounts:
            if dim is None and any(value):
                raise ValueError(f"{where}: an amount needs every vehicle's capacity (routes.vehicles[].capacity)")
            if dim is not None and len(value) != dim:
                raise ValueError(f"{where}: has {len(value)} dimensions, the vehicles' capacity {dim}")

    def _check_metric(self) -> None:
        n = len(self.locations)
        if self.metric is Metric.matrix:
            if self.matrix is None or len(self.matrix) != n or any(len(row) != n for row in self.matrix):
                raise ValueError(f"matrix: metric 'matrix' needs an {n} x {n} matrix in location order")
            for i, row in enumerate(self.matrix):
                for j, v in enumerate(row):
                    if not (0 <= v <= MAX_MAGNITUDE):  # also false for NaN
                        raise ValueError(f"matrix[{i}][{j}]: {v:g} is not a distance from 0 to {MAX_MAGNITUDE:g}")
            return
        if self.metric is Metric.road:
            self._check_road(n)
        if self.metric in (Metric.haversine_km, Metric.road):
            missing = [loc.label for loc in self.locations if loc.lat is None]
            what = "lat/lon"
        else:
            missing = [loc.label for loc in self.locations if loc.x is None]
            what = "x/y"
        if missing:
            shown = ", ".join(repr(m) for m in missing[:5])
            raise ValueError(f"locations: metric {self.metric.value!r} needs {what} for {shown}")

    def _check_road_clocks(self) -> None:
        """A profile, and time windows that count the road engine's seconds, need metric 'road' (and its
        seconds once its kilometres are in)."""
        if self.profile is not None and self.metric is not Metric.road:
            raise ValueError(
                f"profile: {self.profile.value!r} says how the road engine travels, which needs metric 'road', "
                f"not {self.metric.value!r}"
            )
        for k, c in enumerate(self.constraints):
            if not isinstance(c, TimeWindows) or c.time_unit_s is None:
                continue
            if self.metric is not Metric.road:
                raise ValueError(
                    f"constraints[{k}].time_unit_s: travel by the road engine's seconds needs metric 'road', "
                    f"not {self.metric.value!r} (its travel is distance / speed)"
                )
            if self.matrix is not None and self.durations is None:
                raise ValueError(
                    f"constraints[{k}].time_unit_s: the road engine's seconds (durations) are missing beside its "
                    "kilometres (matrix)"
                )

    def _check_road(self, n: int) -> None:
        """The road engine's numbers, once app/roads has put them in: n x n, finite, within the bounds."""
        for name in ("matrix", "durations"):
            table = getattr(self, name)
            if table is None:
                continue
            if len(table) != n or any(len(row) != n for row in table):
                raise ValueError(f"{name}: metric 'road' has an {n} x {n} {name} in location order, or none")
            for i, row in enumerate(table):
                for j, v in enumerate(row):
                    if not (0 <= v <= MAX_MAGNITUDE):
                        raise ValueError(f"{name}[{i}][{j}]: {v:g} is not a value from 0 to {MAX_MAGNITUDE:g}")

    # --- derived facts, used by the verifier and the solvers -------------------------------------------

    def route_slots(self) -> int:
        """How many routes the spec describes individually (1 for a free count with shared ends)."""
        if self.routes.vehicles is not None:
            return len(self.routes.vehicles)
        if self.routes.each is not None:
            return len(self.routes.each)
        return 1

    def depot_labels(self) -> list[str]:
        """Every label a route starts or ends at, in first-seen order."""
        found: dict[str, None] = {}
        for index in range(self.route_slots()):
            ends = self.routes.ends(index)
            found[ends.start] = None
            if ends.end is not None:
                found[ends.end] = None
        return list(found)

    def stop_labels(self) -> list[str]:
        """Every location that is not a depot, in location order."""
        depots = set(self.depot_labels())
        return [loc.label for loc in self.locations if loc.label not in depots]

    def location(self, label: str) -> Location:
        for loc in self.locations:
            if loc.label == label:
                return loc
        raise KeyError(label)
