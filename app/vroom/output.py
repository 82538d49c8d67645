"""Routes of a VROOM problem written in VROOM's output format (docs/API.md of VROOM 1.15), as its own
answers write it, so a client can swap us in.

The rules: `summary.duration` and a route's `duration` are travel seconds only; breaks are steps of type
`break` (no location; a break inside a leg reports the travel driven before it) whose service counts in
`service`; a step's `duration` is the
travel so far at its arrival; a step's `load` is the load after the step, on every step (start and end
too), the start carrying every delivery of the route's jobs; a shipment's priority counts at its pickup and
at its delivery; every task on no route is in `unassigned` (a shipment as a `pickup` and a `delivery`
entry) with our `reason`; a route's cost is its vehicle's fixed cost plus round(travel seconds x per_hour /
3600 + metres x per_km / 1000), or the sum of the `costs` matrix over its legs. Times come from the
verifier's timeline (app/problem/timeline.py), the start moved as late as it can go without any service
moving out of its window or the route ending later, as VROOM reports it. Over coordinates (no matrices)
steps name their `location` instead of a `location_index`, and distances are the road engine's metres; the
spec must then be the run's resolved one (its road km and seconds in).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from app.problem.timeline import BreakStep, FleetData, Step, Timeline, latest_delay
from app.verify import compile_spec
from app.vroom.input import Task, VroomProblem


def _int(value: float) -> int:
    return int(round(value))


def _sum(rows: Sequence[Sequence[int]], dims: int) -> list[int]:
    return [sum(r[d] for r in rows) for d in range(dims)]


def route_cost(problem: VroomProblem, fleet: FleetData, v: int, timeline: Timeline) -> int:
    """VROOM's cost of one used route (see the module docstring)."""
    vehicle = problem.vehicles[v]
    if fleet.costs is not None:
        nodes = [s.node for s in timeline.steps]
        legs = sum(float(fleet.costs[a, b]) for a, b in zip(nodes, nodes[1:], strict=False))
        return vehicle.costs.fixed + _int(legs)
    travel = timeline.travel * vehicle.costs.per_hour / 3600
    distance = timeline.distance * problem.metres * vehicle.costs.per_km / 1000 if problem.has_distances else 0.0
    return vehicle.costs.fixed + _int(travel + distance)


def _step(problem: VroomProblem, step: Step, kind: str, task: Task | None) -> dict[str, Any]:
    out: dict[str, Any] = {"type": kind}
    if task is not None:
        if task.location is not None:
            out["location"] = task.location
        if task.location_index is not None:
            out["location_index"] = task.location_index
        out["id"] = task.id
        if task.description is not None:
            out["description"] = task.description
    elif problem.depot_location is not None:
        out["location"] = problem.depot_location[step.label]
    else:
        out["location_index"] = problem.depot_index[step.label]
    out.update(
        {
            "setup": 0,
            "service": _int(step.service),
            "waiting_time": _int(step.waiting),
        }
    )
    if task is not None:
        out["job"] = task.id  # VROOM's deprecated key, still in its answers
    if problem.dims:
        out["load"] = [_int(x) for x in step.load]
    out["arrival"] = _int(step.arrival)
    out["duration"] = _int(step.travel)
    if problem.has_distances:
        out["distance"] = _int(step.distance * problem.metres)
    out["violations"] = []
    return out


def _break_step(problem: VroomProblem, pause: BreakStep, vroom_id: int) -> dict[str, Any]:
    """A break as VROOM writes it: no location, its service, the load aboard, the travel so far."""
    out: dict[str, Any] = {
        "type": "break",
        "id": vroom_id,
        "setup": 0,
        "service": _int(pause.service),
        "waiting_time": _int(pause.waiting),
    }
    if problem.dims:
        out["load"] = [_int(x) for x in pause.load]
    out["arrival"] = _int(pause.arrival)
    out["duration"] = _int(pause.travel)
    if problem.has_distances:
        out["distance"] = _int(pause.distance * problem.metres)
    out["violations"] = []
    return out


def _route(problem: VroomProblem, fleet: FleetData, v: int, stops: Sequence[str]) -> dict[str, Any]:
    early = fleet.timeline(v, stops)
    timeline = fleet.timeline(v, stops, delay=latest_delay(early))
    tasks = [problem.tasks[s] for s in stops]
    ids = {f"break {b.id}": b.id for b in problem.vehicles[v].breaks or []}
    pauses = {k: [b for b in timeline.breaks if b.after == k] for k in range(len(stops) + 1)}
    steps = [_step(problem, timeline.start, "start", None)]
    steps += [_break_step(problem, b, ids[b.label]) for b in pauses[0]]
    for k, (s, t) in enumerate(zip(timeline.stops, tasks, strict=True)):
        steps.append(_step(problem, s, t.type, t))
        steps += [_break_step(problem, b, ids[b.label]) for b in pauses[k + 1]]
    if timeline.end is not None:
        steps.append(_step(problem, timeline.end, "end", None))
    vehicle = problem.vehicles[v]
    route: dict[str, Any] = {"vehicle": vehicle.id, "cost": route_cost(problem, fleet, v, timeline)}
    if problem.dims:
        route["delivery"] = _sum([t.delivery for t in tasks], problem.dims)
        route["amount"] = route["delivery"]  # VROOM's deprecated key, still in its answers
        route["pickup"] = _sum([t.pickup for t in tasks], problem.dims)
    route.update(
        {
            "setup": 0,
            "service": _int(timeline.service + timeline.break_service),
            "duration": _int(timeline.travel),
            "waiting_time": _int(timeline.waiting + timeline.break_waiting),
            "priority": sum(t.priority for t in tasks),
        }
    )
    if problem.has_distances:
        route["distance"] = _int(timeline.distance * problem.metres)
    if vehicle.description is not None:
        route["description"] = vehicle.description
    route["steps"] = steps
    route["violations"] = []
    return route


def _unassigned(task: Task, reason: str | None) -> dict[str, Any]:
    out: dict[str, Any] = {"id": task.id, "type": task.type}
    if task.description is not None:
        out["description"] = task.description
    if task.location is not None:
        out["location"] = task.location
    if task.location_index is not None:
        out["location_index"] = task.location_index
    if reason is not None:
        out["reason"] = reason
    return out


def vroom_solution(
    problem: VroomProblem,
    routes: Sequence[Sequence[str]],
    reasons: Mapping[str, str] | None = None,
    solving_ms: int = 0,
) -> dict[str, Any]:
    """VROOM's output for `routes` (stop labels per vehicle, in vehicle order); `reasons`: why each stop on
    no route is unassigned, by label."""
    compiled = compile_spec(problem.spec)
    fleet = compiled.fleet
    assert fleet is not None
    out_routes = [_route(problem, fleet, v, stops) for v, stops in enumerate(routes) if stops]
    served = {s for r in routes for s in r}
    why = reasons or {}
    unassigned = [_unassigned(t, why.get(label)) for label, t in problem.tasks.items() if label not in served]
    summary: dict[str, Any] = {
        "cost": sum(r["cost"] for r in out_routes),
        "routes": len(out_routes),
        "unassigned": len(unassigned),
    }
    if problem.dims:
        summary["delivery"] = _sum([r["delivery"] for r in out_routes], problem.dims)
        summary["amount"] = summary["delivery"]
        summary["pickup"] = _sum([r["pickup"] for r in out_routes], problem.dims)
    for key in ("setup", "service", "duration", "waiting_time", "priority"):
        summary[key] = sum(r[key] for r in out_routes)
    if problem.has_distances:
        summary["distance"] = sum(r["distance"] for r in out_routes)
    summary["violations"] = []
    summary["computing_times"] = {"loading": 0, "solving": solving_ms, "routing": 0}
    return {"code": 0, "summary": summary, "unassigned": unassigned, "routes": out_routes}


def vroom_rank(solution: Mapping[str, Any], problem: VroomProblem) -> tuple[int, int, int]:
    """An answer's place in VROOM's order, smallest best: (priority left out, tasks left out, cost)."""
    total_priority = sum(t.priority for t in problem.tasks.values())
    summary = solution["summary"]
    return (total_priority - summary["priority"], summary["unassigned"], summary["cost"])
