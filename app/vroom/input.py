"""VROOM's documented input (docs/API.md of VROOM 1.15) read into a fleet ProblemSpec.

Jobs, shipments and vehicles over custom matrices: `matrices` per profile with `durations` and optional
`distances` and `costs`, or the older top-level `matrix` (durations). Every task and every distinct
vehicle start or end becomes a location whose matrix rows are its `location_index`'s; the spec's
distances are the `distances` matrix (the durations where none is given, with no cost per distance).
Costs follow VROOM: `per_hour` (default 3600) per hour of travel and `per_km` per km, so with the defaults
the cost is the travel time in seconds; a `costs` matrix replaces both.

Breaks become the vehicle's breaks (a break's `max_load` is refused). What this module does not model yet is
refused with the field named (`VroomInputError`): setup
times, per-type durations, several profiles, a vehicle without a start, coordinates without matrices.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from app.problem.magnitudes import MAX_MAGNITUDE
from app.problem.spec import ProblemSpec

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
    location_index: int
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
    depot_index: dict[str, int]  # depot label -> location_index
    has_distances: bool
    dims: int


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
        raise VroomInputError("matrices", "custom matrices are needed: this server calls no routing engine")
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


def read_vroom(data: VroomInput) -> VroomProblem:
    """The fleet ProblemSpec of a VROOM input; VroomInputError names the field of what it cannot take."""
    durations, distances, costs = _matrices(data)
    size = len(durations)
    dims = len(data.vehicles[0].capacity or [])
    rows: list[int] = []
    locations: list[dict[str, Any]] = []
    depot_index: dict[str, int] = {}

    def depot(index: int) -> str:
        label = f"depot {index}"
        if label not in depot_index:
            depot_index[label] = index
            rows.append(index)
            locations.append({"label": label})
        return label

    vehicles: list[dict[str, Any]] = []
    seen_vehicles: set[int] = set()
    for i, v in enumerate(data.vehicles):
        field = f"vehicles[{i}]"
        if v.id in seen_vehicles:
            raise VroomInputError(f"{field}.id", f"vehicle id {v.id} appears twice")
        seen_vehicles.add(v.id)
        if v.start_index is None:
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
        if distances is None and (v.costs.per_km or v.max_distance is not None):
            what = "costs.per_km" if v.costs.per_km else "max_distance"
            raise VroomInputError(f"{field}.{what}", "needs a distances matrix")
        if dims and v.capacity is None:
            raise VroomInputError(f"{field}.capacity", f"needed, with {dims} components like the first vehicle's")
        capacity = _amount(v.capacity, dims, f"{field}.capacity") if dims else None
        entry: dict[str, Any] = {
            "name": v.description or f"vehicle {v.id}",
            "start": depot(_index(v.start_index, size, f"{field}.start_index")),
            "end": depot(_index(v.end_index, size, f"{field}.end_index")) if v.end_index is not None else None,
            "capacity": capacity,
            "shift": list(v.time_window) if v.time_window is not None else None,
            "skills": [str(s) for s in v.skills] if v.skills else None,
            "breaks": breaks or None,
            "max_tasks": v.max_tasks,
            "max_travel_time": v.max_travel_time,
            "max_distance": v.max_distance,
            "speed_factor": v.speed_factor,
            "fixed_cost": v.costs.fixed,
            "cost_per_time": v.costs.per_hour / 3600 if costs is None else 0.0,
            "cost_per_distance": v.costs.per_km / 1000 if costs is None else 0.0,
        }
        if v.time_window is not None and v.time_window[0] > v.time_window[1]:
            raise VroomInputError(f"{field}.time_window", "must be [start, end] with start <= end")
        vehicles.append(entry)

    tasks: dict[str, Task] = {}
    constraints: list[dict[str, Any]] = []

    def stop(label: str, step: Step, field: str, fields: dict[str, Any]) -> None:
        _refuse_unmodelled(step, field)
        index = _index(step.location_index, size, f"{field}.location_index")
        windows = step.time_windows
        for k, (a, b) in enumerate(windows or []):
            if a > b:
                raise VroomInputError(f"{field}.time_windows[{k}]", "must be [start, end] with start <= end")
        rows.append(index)
        locations.append(
            {
                "label": label,
                "service_time": step.service,
                "windows": [list(w) for w in windows] if windows else None,
                **fields,
            }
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
        tasks[label] = Task("job", job.id, rows[-1], job.description, job.location, job.priority, delivery, pickup)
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
                kind, step.id, rows[-1], step.description, step.location, shipment.priority, delivered, picked
            )
            labels.append(label)
        constraints.append(
            {"kind": "pickup_delivery", "pickup": labels[0], "delivery": labels[1], "amount": amount if dims else None}
        )
    if not tasks:
        raise VroomInputError("jobs", "no job and no shipment to plan")

    def expand(matrix: Matrix) -> list[list[float]]:
        return [[float(matrix[a][b]) for b in rows] for a in rows]

    spec = ProblemSpec.model_validate(
        {
            "name": "VROOM input",
            "locations": locations,
            "metric": "matrix",
            "matrix": expand(distances if distances is not None else durations),
            "durations": expand(durations),
            "costs": expand(costs) if costs is not None else None,
            "routes": {"vehicles": vehicles},
            "constraints": constraints,
        }
    )
    return VroomProblem(
        spec=spec,
        tasks=tasks,
        vehicles=list(data.vehicles),
        depot_index=depot_index,
        has_distances=distances is not None,
        dims=dims,
    )
