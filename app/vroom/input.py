"""VROOM's documented input (docs/API.md of VROOM 1.15) read into a fleet ProblemSpec.

Jobs, shipments and vehicles over custom matrices: `matrices` per profile with `durations` and optional
`distances` and `costs`, or the older top-level `matrix` (durations). Every task and every distinct
vehicle start or end becomes a location whose matrix rows are its `location_index`'s; the spec's
distances are the `distances` matrix (the durations where none is given, with no cost per distance).
Costs follow VROOM: `per_hour` (default 3600) per hour of travel and `per_km` per km, so with the defaults
the cost is the travel time in seconds; a `costs` matrix replaces both.

Without matrices, places given as coordinates (`location`, a vehicle's `start` and `end`: [lon, lat]) are
measured by the road engine, as VROOM asks OSRM or Valhalla, travelling by the vehicles' `profile` (car,
bike or foot, by any of VROOM's, OSRM's or Valhalla's names): the spec is metric 'road', its distances road
km (VROOM's metres are km x 1000 here: `max_distance` in, distances out) and its durations road seconds,
filled in by app/roads/resolve.py before the run solves.

Breaks become the vehicle's breaks (a break's `max_load` is refused). What this module does not model yet is
refused with the field named (`VroomInputError`): setup times, per-type durations, several profiles, a
vehicle without a start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from app.problem.magnitudes import MAX_MAGNITUDE
from app.problem.spec import PROFILE_NAMES, ProblemSpec, Profile

Uint = Annotated[int, Field(ge=0, le=int(MAX_MAGNITUDE))]
Id = Annotated[int, Field(ge=0, le=2**64 - 1)]
TimeWindow = tuple[Uint, Uint]
Matrix = list[list[Uint]]


class VroomInputError(ValueError):
    """Input VROOM's format allows but that is malformed or not modelled here, naming the field."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field


class _Model(BaseModel):
    model_config = ConfigDict(extra="ignore")


class Step(_Model):
    """A job, or one end of a shipment."""

    id: Id
    description: str | None = None
    location: list[float] | None = None
    location_index: Uint | None = None
    setup: Uint = 0
    service: Uint = 0
    setup_per_type: dict[str, Uint] | None = None
    service_per_type: dict[str, Uint] | None = None
    time_windows: list[TimeWindow] | None = None


class Job(Step):
    amount: list[Uint] | None = None  # deprecated: a delivery, when neither delivery nor pickup is given
    delivery: list[Uint] | None = None
    pickup: list[Uint] | None = None
    skills: list[Uint] | None = None
    priority: int = Field(default=0, ge=0, le=100)


class Shipment(_Model):
    pickup: Step
    delivery: Step
    amount: list[Uint] | None = None
    skills: list[Uint] | None = None
    priority: int = Field(default=0, ge=0, le=100)


class Costs(_Model):
    fixed: Uint = 0
    per_hour: Uint = 3600
    per_task_hour: Uint = 0
    per_km: Uint = 0


class VehicleBreak(_Model):
    id: Id
    time_windows: list[TimeWindow] | None = None
    service: Uint = 0
    description: str | None = None
    max_load: list[Uint] | None = None


class Vehicle(_Model):
    id: Id
    profile: str = "car"
    description: str | None = None
    start: list[float] | None = None
    start_index: Uint | None = None
    end: list[float] | None = None
    end_index: Uint | None = None
    capacity: list[Uint] | None = None
    costs: Costs = Field(default_factory=Costs)
    skills: list[Uint] | None = None
    type: str | None = None
    time_window: TimeWindow | None = None
    breaks: list[VehicleBreak] | None = None
    speed_factor: float = Field(default=1.0, gt=0, le=5)
    max_tasks: Uint | None = None
    max_travel_time: Uint | None = None
    max_distance: Uint | None = None
    steps: list[dict[str, Any]] | None = None  # a hint for the search in VROOM; not used here


class ProfileMatrices(_Model):
    durations: Matrix | None = None
    distances: Matrix | None = None
    costs: Matrix | None = None


class VroomInput(_Model):
    """A VROOM problem, as its docs/API.md describes the input."""

    jobs: list[Job] = Field(default_factory=list, max_length=5000)
    shipments: list[Shipment] = Field(default_factory=list, max_length=2500)
    vehicles: list[Vehicle] = Field(min_length=1, max_length=1000)
    matrices: dict[str, ProfileMatrices] | None = None
    matrix: Matrix | None = None


TaskType = Literal["job", "pickup", "delivery"]


@dataclass(frozen=True)
class Task:
    """What a stop of the spec is in VROOM's terms."""

    type: TaskType
    id: int
    location_index: int | None  # None when places are coordinates (no matrices)
    description: str | None
    location: list[float] | None
    priority: int
    delivery: list[int]  # what VROOM counts as delivered at this step
    pickup: list[int]  # and as picked up


@dataclass(frozen=True)
class VroomProblem:
    """The spec read from a VROOM input, and how to name its stops and vehicles back in VROOM's terms."""

    spec: ProblemSpec
    tasks: dict[str, Task]  # stop label -> task
    vehicles: list[Vehicle]  # route i is vehicles[i]
    depot_index: dict[str, int]  # depot label -> location_index (over matrices)
    has_distances: bool
    dims: int
    depot_location: dict[str, list[float]] | None = None  # depot label -> [lon, lat] (places as coordinates)
    metres: float = 1.0  # VROOM's metres in one unit of the spec's distance (1000: road km)
    fields: dict[str, str] | None = None  # location label -> the input's field that placed it

    @property
    def by_road(self) -> bool:
        """Places are coordinates, measured by the road engine (metric 'road')."""
        return self.depot_location is not None


def _by_road(data: VroomInput) -> bool:
    """No matrices, and places given as coordinates: the road engine measures them."""
    if data.matrices is not None or data.matrix is not None:
        return False
    steps: list[Step] = [*data.jobs, *(s for shipment in data.shipments for s in (shipment.pickup, shipment.delivery))]
    return any(s.location is not None for s in steps) or any(v.start or v.end for v in data.vehicles)


def coordinates(value: list[float] | None, field: str) -> tuple[float, float]:
    """A place as VROOM writes it, [lon, lat], checked: (lat, lon)."""
    if value is None:
        raise VroomInputError(field, "needed: with no matrices, every place is [lon, lat] for the road engine")
    if len(value) != 2 or not all(math.isfinite(v) for v in value):
        raise VroomInputError(field, "must be [lon, lat]: two finite numbers")
    lon, lat = value
    if not (-180 <= lon <= 180 and -90 <= lat <= 90):
        raise VroomInputError(field, f"[{lon:g}, {lat:g}] is no [lon, lat]: longitude within ±180, latitude ±90")
    return lat, lon


def _matrices(data: VroomInput) -> tuple[Matrix, Matrix | None, Matrix | None]:
    profiles = sorted({v.profile for v in data.vehicles})
    if len(profiles) > 1:
        raise VroomInputError("vehicles[].profile", f"one profile at a time for now; got {', '.join(profiles)}")
    if data.matrices is not None:
        profile = data.matrices.get(profiles[0])
        if profile is None:
            raise VroomInputError("matrices", f"no matrices for the vehicles' profile {profiles[0]!r}")
        if profile.durations is None:
            raise VroomInputError(f"matrices.{profiles[0]}.durations", "a durations matrix is needed")
        found = (profile.durations, profile.distances, profile.costs)
        where = f"matrices.{profiles[0]}"
    elif data.matrix is not None:
        found, where = (data.matrix, None, None), "matrix"
    else:
        raise VroomInputError(
            "matrices", "custom matrices are needed, or every place as [lon, lat] coordinates for the road engine"
        )
    size = len(found[0])
    for name, m in zip(("durations", "distances", "costs"), found, strict=True):
        if m is None:
            continue
        label = where if where == "matrix" else f"{where}.{name}"
        if len(m) != size or any(len(row) != size for row in m):
            raise VroomInputError(label, f"must be square, {size} x {size} like the durations")
    if size == 0:
        raise VroomInputError(where, "the matrix is empty")
    return found


def _index(value: int | None, size: int, field: str) -> int:
    if value is None:
        raise VroomInputError(field, "needed: locations are given as matrix indices")
    if value >= size:
        raise VroomInputError(field, f"{value} is beyond the matrix ({size} x {size}, indices 0 to {size - 1})")
    return value


def _refuse_unmodelled(step: Step, field: str) -> None:
    if step.setup:
        raise VroomInputError(f"{field}.setup", "setup times are not modelled yet")
    if step.setup_per_type or step.service_per_type:
        raise VroomInputError(f"{field}.service_per_type", "durations per vehicle type are not modelled yet")


def _amount(value: list[int] | None, dims: int, field: str) -> list[int]:
    if value is None:
        return [0] * dims
    if len(value) != dims:
        raise VroomInputError(field, f"has {len(value)} components, the first vehicle's capacity {dims}")
    return list(value)


class _Places:
    """Where the spec's locations are: matrix rows (`location_index`), or coordinates for the road engine."""

    def __init__(self, data: VroomInput) -> None:
        self.by_road = _by_road(data)
        self.size = 0
        if self.by_road:
            profiles = sorted({v.profile for v in data.vehicles})
            if len(profiles) > 1:
                raise VroomInputError("vehicles[].profile", f"one profile at a time for now; got {', '.join(profiles)}")
            self.profile: Profile | None = PROFILE_NAMES.get(profiles[0].strip().lower())
            if self.profile is None:
                names = ", ".join(sorted(PROFILE_NAMES))
                raise VroomInputError(
                    "vehicles[0].profile", f"{profiles[0]!r} is no profile the road engine travels by ({names})"
                )
            self.durations: Matrix | None = None
            self.distances: Matrix | None = None
            self.costs: Matrix | None = None
        else:
            self.durations, self.distances, self.costs = _matrices(data)
            self.size = len(self.durations)
            self.profile = None  # the matrices are the profile's own
        self.rows: list[int] = []  # matrix row per location, in location order
        self.locations: list[dict[str, Any]] = []
        self.depot_index: dict[str, int] = {}
        self.depot_location: dict[str, list[float]] = {}
        self.fields: dict[str, str] = {}

    def depot(self, index: int | None, location: list[float] | None, field: str) -> str:
        """The depot label of a vehicle's start or end (`field`: vehicles[i].start or .end; its matrix
        index is field + "_index")."""
        if self.by_road:
            lat, lon = coordinates(location, field)
            key = [lon, lat]
            label = next((d for d, at in self.depot_location.items() if at == key), f"depot {len(self.depot_location)}")
            if label not in self.depot_location:
                self.depot_location[label] = key
                self.locations.append({"label": label, "lat": lat, "lon": lon})
                self.fields[label] = field
            return label
        row = _index(index, self.size, f"{field}_index")
        label = f"depot {row}"
        if label not in self.depot_index:
            self.depot_index[label] = row
            self.rows.append(row)
            self.locations.append({"label": label})
        return label

    def stop(self, label: str, step: Step, field: str, fields: dict[str, Any]) -> None:
        """A task's location: its matrix row, or its coordinates."""
        place: dict[str, Any] = {}
        if self.by_road:
            lat, lon = coordinates(step.location, f"{field}.location")
            place = {"lat": lat, "lon": lon}
            self.fields[label] = f"{field}.location"
        else:
            self.rows.append(_index(step.location_index, self.size, f"{field}.location_index"))
        self.locations.append({"label": label, **place, **fields})

    def row(self) -> int | None:
        """The matrix row of the location added last (None for coordinates)."""
        return None if self.by_road else self.rows[-1]


def read_vroom(data: VroomInput) -> VroomProblem:
    """The fleet ProblemSpec of a VROOM input; VroomInputError names the field of what it cannot take."""
    places = _Places(data)
    distances, costs = places.distances, places.costs
    by_road = places.by_road
    dims = len(data.vehicles[0].capacity or [])

    vehicles: list[dict[str, Any]] = []
    seen_vehicles: set[int] = set()
    for i, v in enumerate(data.vehicles):
        field = f"vehicles[{i}]"
        if v.id in seen_vehicles:
            raise VroomInputError(f"{field}.id", f"vehicle id {v.id} appears twice")
        seen_vehicles.add(v.id)
        if by_road and v.start is None:
            raise VroomInputError(f"{field}.start", "a vehicle needs a start [lon, lat] (open starts are not modelled)")
        if not by_road and v.start_index is None:
            what = "start_index" if v.start is None else "start"
            raise VroomInputError(f"{field}.{what}", "a vehicle needs a start_index (open starts are not modelled)")
        breaks = []
        for k, pause in enumerate(v.breaks or []):
            if pause.max_load is not None:
                raise VroomInputError(f"{field}.breaks[{k}].max_load", "a break's max_load is not modelled yet")
            for w, (a, b) in enumerate(pause.time_windows or []):
                if a > b:
                    raise VroomInputError(
                        f"{field}.breaks[{k}].time_windows[{w}]", "must be [start, end] with start <= end"
                    )
            breaks.append(
                {
                    "name": f"break {pause.id}",
                    "duration": pause.service,
                    "windows": [list(w) for w in pause.time_windows] if pause.time_windows else None,
                }
            )
        if v.costs.per_task_hour:
            raise VroomInputError(f"{field}.costs.per_task_hour", "a cost per task hour is not modelled yet")
        if costs is not None and v.costs.per_hour != 3600:
            raise VroomInputError(f"{field}.costs.per_hour", "a custom costs matrix excludes per_hour")
        if not by_road and distances is None and (v.costs.per_km or v.max_distance is not None):
            what = "costs.per_km" if v.costs.per_km else "max_distance"
            raise VroomInputError(f"{field}.{what}", "needs a distances matrix")
        if dims and v.capacity is None:
            raise VroomInputError(f"{field}.capacity", f"needed, with {dims} components like the first vehicle's")
        capacity = _amount(v.capacity, dims, f"{field}.capacity") if dims else None
        has_end = (v.end if by_road else v.end_index) is not None
        metres = 1000.0 if by_road else 1.0  # VROOM's metres in a unit of the spec's distance: road km
        entry: dict[str, Any] = {
            "name": v.description or f"vehicle {v.id}",
            "start": places.depot(v.start_index, v.start, f"{field}.start"),
            "end": places.depot(v.end_index, v.end, f"{field}.end") if has_end else None,
            "capacity": capacity,
            "shift": list(v.time_window) if v.time_window is not None else None,
            "skills": [str(s) for s in v.skills] if v.skills else None,
            "breaks": breaks or None,
            "max_tasks": v.max_tasks,
            "max_travel_time": v.max_travel_time,
            "max_distance": v.max_distance / metres if v.max_distance is not None else None,
            "speed_factor": v.speed_factor,
            "fixed_cost": v.costs.fixed,
            "cost_per_time": v.costs.per_hour / 3600 if costs is None else 0.0,
            "cost_per_distance": v.costs.per_km * metres / 1000 if costs is None else 0.0,
        }
        if v.time_window is not None and v.time_window[0] > v.time_window[1]:
            raise VroomInputError(f"{field}.time_window", "must be [start, end] with start <= end")
        vehicles.append(entry)

    tasks: dict[str, Task] = {}
    constraints: list[dict[str, Any]] = []

    def stop(label: str, step: Step, field: str, fields: dict[str, Any]) -> None:
        _refuse_unmodelled(step, field)
        windows = step.time_windows
        for k, (a, b) in enumerate(windows or []):
            if a > b:
                raise VroomInputError(f"{field}.time_windows[{k}]", "must be [start, end] with start <= end")
        places.stop(
            label,
            step,
            field,
            {"service_time": step.service, "windows": [list(w) for w in windows] if windows else None, **fields},
        )

    seen_jobs: set[int] = set()
    for i, job in enumerate(data.jobs):
        field = f"jobs[{i}]"
        if job.id in seen_jobs:
            raise VroomInputError(f"{field}.id", f"job id {job.id} appears twice")
        seen_jobs.add(job.id)
        legacy = job.amount is not None and job.delivery is None and job.pickup is None
        delivery = _amount(job.amount if legacy else job.delivery, dims, f"{field}.delivery")
        pickup = _amount(job.pickup, dims, f"{field}.pickup")
        label = f"job {job.id}"
        stop(
            label,
            job,
            field,
            {
                "delivery": delivery if dims else None,
                "pickup": pickup if dims else None,
                "skills": [str(s) for s in job.skills] if job.skills else None,
                "priority": job.priority or None,
            },
        )
        tasks[label] = Task("job", job.id, places.row(), job.description, job.location, job.priority, delivery, pickup)
    seen: dict[str, set[int]] = {"pickup": set(), "delivery": set()}
    for i, shipment in enumerate(data.shipments):
        field = f"shipments[{i}]"
        amount = _amount(shipment.amount, dims, f"{field}.amount")
        labels = []
        for kind in ("pickup", "delivery"):
            step: Step = getattr(shipment, kind)
            if step.id in seen[kind]:
                raise VroomInputError(f"{field}.{kind}.id", f"{kind} id {step.id} appears twice")
            seen[kind].add(step.id)
            label = f"{kind} {step.id}"
            extra = {"skills": [str(s) for s in shipment.skills] if shipment.skills else None}
            stop(label, step, f"{field}.{kind}", {**extra, "priority": shipment.priority or None})
            none = [0] * dims
            delivered, picked = (none, amount) if kind == "pickup" else (amount, none)
            tasks[label] = Task(
                kind, step.id, places.row(), step.description, step.location, shipment.priority, delivered, picked
            )
            labels.append(label)
        constraints.append(
            {"kind": "pickup_delivery", "pickup": labels[0], "delivery": labels[1], "amount": amount if dims else None}
        )
    if not tasks:
        raise VroomInputError("jobs", "no job and no shipment to plan")

    rows = places.rows

    def expand(matrix: Matrix) -> list[list[float]]:
        return [[float(matrix[a][b]) for b in rows] for a in rows]

    # the road engine's km and seconds by the vehicles' profile, filled in before solving
    numbers: dict[str, Any] = {"metric": "road", "profile": places.profile}
    if places.durations is not None:
        numbers = {
            "metric": "matrix",
            "matrix": expand(distances if distances is not None else places.durations),
            "durations": expand(places.durations),
            "costs": expand(costs) if costs is not None else None,
        }
    spec = ProblemSpec.model_validate(
        {
            "name": "VROOM input",
            "locations": places.locations,
            **numbers,
            "routes": {"vehicles": vehicles},
            "constraints": constraints,
        }
    )
    return VroomProblem(
        spec=spec,
        tasks=tasks,
        vehicles=list(data.vehicles),
        depot_index=places.depot_index,
        has_distances=distances is not None or by_road,
        dims=dims,
        depot_location=places.depot_location if by_road else None,
        metres=1000.0 if by_road else 1.0,
        fields=places.fields if by_road else None,
    )
