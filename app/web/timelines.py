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

from app.problem.spec import Metric, ProblemSpec
from app.problem.timeline import BreakStep, FleetData, Step, Timeline, latest_delay
from app.result import BestAnswer
from app.verify import compile_spec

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
