"""ProblemSpec: the structured problem formulation every later stage reads.

A spec names places (locations), how distance is measured (metric), how many routes there are and where
each starts and ends (routes), the side constraints (from the vocabulary in constraints.py) and the
objective. Depots are the labels that routes start or end at; every other location is a stop.
"""

from __future__ import annotations

import math
from enum import StrEnum
from typing import Annotated, Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.problem.constraints import Constraint
from app.problem.magnitudes import MAX_COORDINATE, MAX_COUNT, MAX_MAGNITUDE, Amount, Clock

MAX_LOCATIONS = 10_000  # the dense distance matrix is n x n float64: 10,000 locations are 800 MB


class Metric(StrEnum):
    """How the distance between two locations is measured."""

    euclidean = "euclidean"
    euc_2d = "euc_2d"  # TSPLIB: euclidean rounded to the nearest integer, floor(d + 0.5)
    euclidean_trunc1 = "euclidean_trunc1"  # DIMACS/Solomon: floor(10 d) / 10
    haversine_km = "haversine_km"  # great circle on a sphere of radius 6371.0 km
    matrix = "matrix"  # an explicit matrix in ProblemSpec.matrix, rows in location order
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
    def integral(self) -> bool:
        """Every leg a whole number by construction."""
        return self is Metric.euc_2d or self.tsplib_type is not None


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
        return self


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

    @model_validator(mode="after")
    def _check_shape(self) -> Self:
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

    def ends(self, index: int) -> RouteEnds:
        """The ends of route `index` (0-based)."""
        if self.each is not None:
            return self.each[index]
        assert self.start is not None
        end = None if self.open_end else (self.end if self.end is not None else self.start)
        return RouteEnds(start=self.start, end=end)

    @property
    def route_order_matters(self) -> bool:
        """Route i is day i when routes differ in their ends (and for assignment/precedence constraints)."""
        return self.each is not None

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
        return self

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
        if self.metric is Metric.haversine_km:
            missing = [loc.label for loc in self.locations if loc.lat is None]
            what = "lat/lon"
        else:
            missing = [loc.label for loc in self.locations if loc.x is None]
            what = "x/y"
        if missing:
            shown = ", ".join(repr(m) for m in missing[:5])
            raise ValueError(f"locations: metric {self.metric.value!r} needs {what} for {shown}")

    # --- derived facts, used by the verifier and the solvers -------------------------------------------

    def route_slots(self) -> int:
        """How many routes the spec describes individually (1 for a free count with shared ends)."""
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
