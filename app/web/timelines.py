"""A fleet run's day per vehicle: travel, waiting, service and breaks as segments along the clock.

The times are the verifier's (app/problem/timeline.py lays each route over its vehicle as the verifier
judges it), with the departure moved as late as it can go without any service leaving its window or the day
ending later (`latest_delay`), as the VROOM answer reports it: a van with no shift is not drawn waiting from
midnight. The verifier's own timing is that with no delay; the finish is the same. This module only cuts
each timeline into contiguous segments, so the page, the view JSON a client reads and the VROOM answer
cannot disagree. Nothing here measures a leg again.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any, Literal

from fastapi import APIRouter, Request
from pydantic import BaseModel, Field

from app.api.deps import sessions_of
from app.api.errors import ApiProblem
from app.problem.spec import Metric, ProblemSpec
from app.problem.timeline import BreakStep, FleetData, Step, Timeline, latest_delay
from app.result import BestAnswer
from app.store import repository as repo
from app.verify import compile_spec
from app.web.geometry import parse_spec

Kind = Literal["travel", "waiting", "service", "break"]
KINDS: tuple[Kind, ...] = ("travel", "waiting", "service", "break")
TINY = 1e-9  # a segment shorter than this (relative to the clock) is not drawn: nothing happens in it


@dataclass(frozen=True)
class Segment:
    """One stretch of a vehicle's day: what it does from `start` to `end`, and where (`place`: the stop or
    break it waits for or serves; for travel, `place` is where it drives from and `to` where it drives to)."""

    kind: Kind
    start: float
    end: float
    place: str
    to: str | None = None
    load: tuple[float, ...] | None = None  # on board after the service or during the break

    @property
    def length(self) -> float:
        return self.end - self.start


def _visit(segments: list[Segment], kind: Kind, start: float, end: float, place: str, **extra: Any) -> None:
    if end - start > TINY * max(1.0, abs(start)):
        segments.append(Segment(kind, start, end, place, **extra))


def segments_of(timeline: Timeline) -> list[Segment]:
    """The timeline's day cut into contiguous segments from its departure to its finish: on each leg, the
    breaks taken on it (driving up to the break, waiting for its window, the break), then the drive on,
    the waiting at the stop and its service. Their lengths add up to `finish - start.begin`."""
    out: list[Segment] = []
    clock = timeline.start.begin
    place = timeline.start.label
    stops = timeline.stops
    targets: list[Step | None] = [*stops, timeline.end]
    for k, target in enumerate(targets):
        to = target.label if target is not None else None
        for pause in (b for b in timeline.breaks if b.after == k):
            clock = _pause(out, clock, place, to, pause)
        if target is None:  # an open route: done after its last service (and breaks)
            break
        _visit(out, "travel", clock, target.arrival, place, to=target.label)
        if k == len(stops):  # the end depot
            clock = target.arrival
            break
        _visit(out, "waiting", target.arrival, target.begin, target.label)
        _visit(out, "service", target.begin, target.begin + target.service, target.label, load=target.load)
        clock, place = target.begin + target.service, target.label
    return out


def _pause(out: list[Segment], clock: float, place: str, to: str | None, pause: BreakStep) -> float:
    """Driving up to a break (part of the leg, or all of it), waiting for its window, the break itself."""
    _visit(out, "travel", clock, pause.arrival, place, to=to or pause.label)
    _visit(out, "waiting", pause.arrival, pause.begin, pause.label)
    _visit(out, "break", pause.begin, pause.begin + pause.service, pause.label, load=pause.load)
    return pause.begin + pause.service


def _step(step: Step | BreakStep) -> dict[str, Any]:
    return {
        "label": step.label,
        "arrival": step.arrival,
        "begin": step.begin,
        "waiting": step.waiting,
        "service": step.service,
        "load": list(step.load),
        "window": list(step.window) if step.window is not None else None,
        "missed": bool(getattr(step, "missed", False)),
    }


def day_of(fleet: FleetData, v: int, stops: list[str]) -> tuple[Timeline, float]:
    """Vehicle `v`'s timeline over `stops` as drawn, and how much later than the verifier's timing it
    leaves (see the module docstring)."""
    delay = latest_delay(fleet.timeline(v, stops))
    return fleet.timeline(v, stops, delay=delay), delay


def vehicle_day(name: str, number: int, timeline: Timeline, delay: float = 0.0) -> dict[str, Any]:
    """One vehicle's row: its name, its totals as the timeline has them, its segments, stops and breaks."""
    used = bool(timeline.stops)
    segments = segments_of(timeline) if used else []
    return {
        "vehicle": number,
        "name": name,
        "used": used,
        "start": timeline.start.begin,
        "delay": delay,  # after the verifier's departure (its shift's start, else 0)
        "finish": timeline.finish if used else timeline.start.begin,
        "duration": (timeline.finish - timeline.start.begin) if used else 0.0,
        "travel": timeline.travel,
        "waiting": timeline.waiting + timeline.break_waiting,
        "service": timeline.service,
        "breaks": timeline.break_service,
        "distance": timeline.distance,
        "cost": timeline.cost,
        "breaks_missed": timeline.breaks_missed,
        "depot": timeline.start.label,
        "end": timeline.end.label if timeline.end is not None else None,
        "segments": [{**asdict(s), "load": list(s.load) if s.load is not None else None} for s in segments],
        "stops": [_step(s) for s in timeline.stops],
        "pauses": [_step(b) for b in timeline.breaks],
    }


def names_of(spec: ProblemSpec) -> list[str]:
    """Each vehicle as the request names it (its name, else 'vehicle N'), a repeated name numbered so every
    row of the timeline is its own."""
    vehicles = spec.routes.vehicles or []
    names = [v.label(i) for i, v in enumerate(vehicles)]
    out = []
    for i, name in enumerate(names):
        out.append(name if names.count(name) == 1 else f"{name} ({names[: i + 1].count(name)})")
    return out


def answer_stops(depots: frozenset[str], known: dict[str, int], best: BestAnswer) -> list[list[str]]:
    """The answer's routes as the verifier reads them (app/verify/verifier.py _route_views): stops only,
    the depots at their ends (app/pipeline.py best_answer puts them there) and any unknown label left out."""
    return [[s for s in route.stops if s in known and s not in depots] for route in best.routes]


def fleet_times(spec: ProblemSpec, routes: list[list[str]]) -> list[list[tuple[float | None, float | None]]]:
    """For the map, the CSV and the GeoJSON of a fleet run: each visit's (arrival, load after it) along
    `routes` (labels from start depot to end depot, as the answer lists them), by the timelines the page
    draws; the load only with one capacity dimension. Empty for a run that is no fleet problem or whose
    distances are not known yet."""
    if spec.routes.vehicles is None or (spec.metric is Metric.road and spec.matrix is None):
        return []
    compiled = compile_spec(spec)
    fleet = compiled.fleet
    assert fleet is not None
    out: list[list[tuple[float | None, float | None]]] = []
    for v, labels in enumerate(routes[: len(spec.routes.vehicles)]):
        stops = [s for s in labels if s in compiled.index_of and s not in compiled.depots]
        timeline, _ = day_of(fleet, v, stops)
        times: list[tuple[float | None, float | None]] = [
            (s.arrival, s.load[0] if fleet.dims == 1 else None) for s in timeline.steps
        ]
        known = [s for s in labels if s in compiled.index_of]
        out.append(times if len(times) == len(known) else times[:1] + [(None, None)] * (len(known) - 1))
    return out


def fleet_layer(spec: ProblemSpec, best: BestAnswer | None) -> dict[str, Any] | None:
    """A fleet run's timelines (one row per vehicle, in the request's order) and the stops left out with
    their reasons; None for a run that is no fleet problem, or whose distances are not known yet (a run by
    road before the engine answered)."""
    vehicles = spec.routes.vehicles
    if vehicles is None:
        return None
    if spec.metric is Metric.road and spec.matrix is None:
        return None
    compiled = compile_spec(spec)
    fleet = compiled.fleet
    assert fleet is not None  # routes.vehicles is set
    routes = answer_stops(compiled.depots, compiled.index_of, best) if best is not None else []
    names = names_of(spec)
    days = []
    for v in range(len(vehicles)):
        stops = routes[v] if v < len(routes) else []
        timeline, delay = day_of(fleet, v, stops)
        days.append(vehicle_day(names[v], v + 1, timeline, delay))
    return {
        "vehicles": days,
        "unassigned": [{"stop": u.stop, "reason": u.reason} for u in best.unassigned] if best is not None else [],
        "dims": fleet.dims,
        "kinds": list(KINDS),
        "answered": best is not None,
    }


class SegmentOut(BaseModel):
    kind: Kind = Field(description="travel, waiting, service or break")
    start: float = Field(description="on the request's clock")
    end: float
    place: str = Field(description="the stop or break served or waited for; for travel, where the drive starts")
    to: str | None = Field(default=None, description="travel: where the drive goes (the next stop or end)")
    load: list[float] | None = Field(default=None, description="on board after the service, or during the break")


class VisitOut(BaseModel):
    label: str
    arrival: float
    begin: float = Field(description="service (or the break) begins: arrival plus waiting")
    waiting: float
    service: float
    load: list[float] = Field(description="on board after the visit, per capacity dimension")
    window: list[float] | None = Field(default=None, description="the window it began in")
    missed: bool = Field(default=False, description="no window was still open at arrival")


class VehicleDayOut(BaseModel):
    vehicle: int = Field(description="1-based: route i of the answer is vehicle i")
    name: str = Field(description="as the request names it: its name, else 'vehicle N'")
    used: bool
    start: float = Field(description="departure: its shift's start (else 0) plus `delay`")
    delay: float = Field(description="how much later than the verifier's timing it leaves, nobody waiting longer")
    finish: float = Field(description="back at its end, or its last service (or break) over on an open route")
    duration: float = Field(description="finish - start: the sum of the segments' lengths")
    travel: float
    waiting: float = Field(description="at stops and before breaks")
    service: float
    breaks: float = Field(description="time on breaks")
    distance: float
    cost: float
    breaks_missed: bool = Field(description="its breaks fit nowhere on this route (then none is drawn)")
    depot: str
    end: str | None
    segments: list[SegmentOut] = Field(description="contiguous, in time order, from start to finish")
    stops: list[VisitOut]
    pauses: list[VisitOut] = Field(description="the breaks as taken")


class UnassignedOut(BaseModel):
    stop: str
    reason: str = Field(description="why, in words naming the cause (a skill, a window, a capacity, ...)")


class FleetDays(BaseModel):
    vehicles: list[VehicleDayOut]
    unassigned: list[UnassignedOut]
    dims: int = Field(description="capacity dimensions (the length of every load)")
    kinds: list[Kind]
    answered: bool = Field(description="false while the run has no answer yet: every vehicle is then unused")


class RunTimelines(BaseModel):
    """A run's vehicle timelines, as its page draws them."""

    run: str
    status: str
    fleet: FleetDays | None = Field(description="null unless the run is a fleet problem (routes.vehicles)")


router = APIRouter(prefix="/api/v1", tags=["runs"])


@router.get(
    "/runs/{run_id}/timelines",
    response_model=RunTimelines,
    summary="A fleet run's day per vehicle: travel, waiting, service and breaks along the clock",
)
def run_timelines(run_id: str, request: Request) -> RunTimelines:
    """What the run page's timeline draws, for a client to draw it too: each vehicle's segments (from the
    verifier's timelines), its visits and totals, and the stops left out with their reasons. The API key
    guards it like every /api/ path."""
    run = repo.get_run(sessions_of(request), run_id)
    if run is None:
        raise ApiProblem(404, "Not found", f"no run {run_id!r}", field="id")
    spec = parse_spec(run.problem)
    layer = fleet_layer(spec, run.best) if spec is not None else None
    return RunTimelines(run=run.id, status=run.status.value, fleet=FleetDays.model_validate(layer) if layer else None)
