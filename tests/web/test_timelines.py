"""The fleet timeline's segments (app/web/timelines.py) against the verifier's timelines and the VROOM answer.

The segments are cut from app/problem/timeline.py's timelines; these tests check the cut loses and invents
nothing: contiguous from departure to finish, each kind adding up to the verifier's totals, the day's length
the verifier's route duration, and on generated VROOM inputs the same travel, waiting and service as our
VROOM output of the same routes.
"""

from __future__ import annotations

import math
import random
from typing import Any

import pytest

from app.bench.fleet import generated
from app.problem.spec import ProblemSpec
from app.problem.timeline import Timeline
from app.result import BestAnswer, RouteResult, UnassignedStop
from app.verify import compile_spec, verify
from app.vroom.input import VroomInput, read_vroom
from app.vroom.output import vroom_solution
from app.web.geometry import route_points
from app.web.timelines import fleet_layer
from tests.web.fleet_problem import UNSERVABLE, VANS, two_vans_with_lunch

ROUTES = [["Library", "School"], ["Florist", "Bakery"]]


def _best(spec: ProblemSpec, routes: list[list[str]], reasons: dict[str, str] | None = None) -> BestAnswer:
    """A BestAnswer as the pipeline builds one: the verdict's costs and unassigned stops, depots at the ends."""
    verdict = verify(spec, routes)
    full = []
    for number, stops in enumerate(routes):
        ends = spec.routes.ends(number)
        full.append(RouteResult(stops=[ends.start, *stops] + ([ends.end] if ends.end else []), cost=0.0))
    why = reasons or {}
    return BestAnswer(
        routes=full,
        total_cost=verdict.cost,
        feasible=verdict.feasible,
        violations=[],
        optimal=False,
        unassigned=[UnassignedStop(stop=s, reason=why.get(s, "left out")) for s in verdict.unassigned],
    )


def _lengths(day: dict[str, Any], kind: str | None = None) -> float:
    return sum(s["end"] - s["start"] for s in day["segments"] if kind is None or s["kind"] == kind)


def _verifier_timelines(spec: ProblemSpec, routes: list[list[str]]) -> list[Timeline]:
    fleet = compile_spec(spec).fleet
    assert fleet is not None
    return [fleet.timeline(v, stops) for v, stops in enumerate(routes)]


def test_the_segments_add_up_to_the_verifiers_route_duration() -> None:
    """Two vans with lunch: each van's segments run without gap from departure to finish, their lengths add
    up to the verifier's route duration, and travel, waiting, service and breaks to its totals."""
    spec = ProblemSpec.model_validate(two_vans_with_lunch())
    assert verify(spec, ROUTES).feasible
    layer = fleet_layer(spec, _best(spec, ROUTES, {UNSERVABLE: "needs the skill crane, which no vehicle has"}))
    assert layer is not None
    assert [d["name"] for d in layer["vehicles"]] == list(VANS)
    for day, timeline in zip(layer["vehicles"], _verifier_timelines(spec, ROUTES), strict=True):
        duration = timeline.finish - timeline.start.begin
        assert duration > 0
        assert _lengths(day) + day["delay"] == pytest.approx(duration, abs=1e-9)
        assert day["duration"] == pytest.approx(_lengths(day), abs=1e-9)
        assert _lengths(day, "travel") == pytest.approx(timeline.travel, abs=1e-9)
        assert _lengths(day, "service") == pytest.approx(timeline.service, abs=1e-9)
        assert _lengths(day, "break") == pytest.approx(timeline.break_service, abs=1e-9)
        assert _lengths(day, "waiting") + day["delay"] == pytest.approx(
            timeline.waiting + timeline.break_waiting, abs=1e-9
        )
        segments = day["segments"]
        assert segments[0]["start"] == pytest.approx(timeline.start.begin + day["delay"])
        assert segments[-1]["end"] == pytest.approx(timeline.finish)
        for before, after in zip(segments, segments[1:], strict=False):
            assert after["start"] == pytest.approx(before["end"], abs=1e-9)
    kinds = {s["kind"] for d in layer["vehicles"] for s in d["segments"]}
    assert kinds == {"travel", "waiting", "service", "break"}
    florist = next(s for d in layer["vehicles"] for s in d["segments"] if s["kind"] == "waiting")
    assert florist["end"] <= 14 + 1e-9  # the waiting ends when the florist opens, or when lunch may begin
    assert layer["unassigned"] == [{"stop": UNSERVABLE, "reason": "needs the skill crane, which no vehicle has"}]


def test_a_break_inside_a_leg_and_after_the_last_stop_of_an_open_route() -> None:
    """A break whose window opens mid-leg cuts the drive in two (travel, break, travel); on an open route a
    break after the last stop ends the day; the lengths still add up."""
    spec = ProblemSpec.model_validate(
        {
            "locations": [
                {"label": "D", "x": 0, "y": 0},
                {"label": "A", "x": 10, "y": 0},
                {"label": "B", "x": 10, "y": 4},
            ],
            "routes": {
                "vehicles": [
                    {
                        "name": "long haul",
                        "start": "D",
                        "end": None,
                        "breaks": [
                            {"name": "coffee", "duration": 1, "windows": [[3, 4]]},
                            {"name": "rest", "duration": 2, "windows": [[30, 40]]},
                        ],
                    }
                ]
            },
        }
    )
    routes = [["A", "B"]]
    (timeline,) = _verifier_timelines(spec, routes)
    layer = fleet_layer(spec, _best(spec, routes))
    assert layer is not None
    (day,) = layer["vehicles"]
    kinds = [s["kind"] for s in day["segments"]]
    assert kinds == ["travel", "break", "travel", "travel", "waiting", "break"]
    first = day["segments"][0]
    assert (first["place"], first["to"], first["end"]) == ("D", "A", pytest.approx(3.0))
    assert day["delay"] == 0.0  # a route with breaks leaves at its shift's start
    assert _lengths(day) == pytest.approx(timeline.finish - timeline.start.begin)
    assert timeline.finish == pytest.approx(day["segments"][-1]["end"]) and timeline.end is None


def test_a_vehicle_without_breaks_leaves_late_instead_of_waiting() -> None:
    """No shift, a first stop opening at 50: the van is drawn leaving at 45 (the VROOM answer's start), not
    waiting from 0; the day still ends when the verifier's does."""
    spec = ProblemSpec.model_validate(
        {
            "locations": [
                {"label": "D", "x": 0, "y": 0},
                {"label": "A", "x": 5, "y": 0, "windows": [[50, 60]], "service_time": 1},
            ],
            "routes": {"vehicles": [{"start": "D", "end": "D"}, {"name": "spare", "start": "D", "end": "D"}]},
        }
    )
    routes: list[list[str]] = [["A"], []]
    (timeline, _) = _verifier_timelines(spec, routes)
    layer = fleet_layer(spec, _best(spec, routes))
    assert layer is not None
    first, spare = layer["vehicles"]
    assert first["name"] == "vehicle 1" and first["delay"] == pytest.approx(45.0)
    assert [s["kind"] for s in first["segments"]] == ["travel", "service", "travel"]
    assert first["finish"] == pytest.approx(timeline.finish) == pytest.approx(56.0)
    assert (spare["name"], spare["used"], spare["segments"]) == ("spare", False, [])


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_generated_vroom_inputs_agree_with_our_vroom_output(seed: int) -> None:
    """Random routes (feasible or not) over a generated VROOM input with shifts, breaks, windows, open ends
    and shipments: per route, travel, waiting and service (breaks included) add up to what our VROOM output
    of the same routes reports, and the start is its start step's arrival."""
    problem = read_vroom(VroomInput.model_validate(generated(seed, tasks=30)))
    spec = problem.spec
    rng = random.Random(seed)
    labels = [label for label in problem.tasks]
    rng.shuffle(labels)
    count = len(spec.routes.vehicles or [])
    routes: list[list[str]] = [[] for _ in range(count)]
    for label in labels[: len(labels) - 3]:
        routes[rng.randrange(count)].append(label)
    layer = fleet_layer(spec, _best(spec, routes))
    assert layer is not None
    answer = vroom_solution(problem, routes)
    by_vehicle = {r["vehicle"]: r for r in answer["routes"]}
    checked = 0
    for day, vehicle, stops in zip(layer["vehicles"], problem.vehicles, routes, strict=True):
        assert day["name"] == (vehicle.description or f"vehicle {vehicle.id}")
        if not stops:
            assert not day["used"] and vehicle.id not in by_vehicle
            continue
        route = by_vehicle[vehicle.id]
        assert round(_lengths(day, "travel")) == route["duration"]
        assert round(_lengths(day, "waiting")) == route["waiting_time"]
        assert round(_lengths(day, "service") + _lengths(day, "break")) == route["service"]
        assert round(day["start"]) == route["steps"][0]["arrival"]
        assert math.isclose(_lengths(day), day["finish"] - day["start"], abs_tol=1e-6)
        pauses = sum(1 for s in route["steps"] if s["type"] == "break")
        assert len(day["pauses"]) == pauses
        checked += 1
    assert checked >= 2


def test_a_problem_without_vehicles_has_no_timeline() -> None:
    spec = ProblemSpec.model_validate(
        {
            "locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 1, "y": 1}],
            "routes": {"count": 1, "start": "D"},
        }
    )
    assert fleet_layer(spec, None) is None


def test_the_map_and_the_downloads_read_the_same_arrivals_and_loads() -> None:
    """route_points (the map's hover, the CSV, the GeoJSON) of a fleet run: every visit's arrival and load
    is the timeline's, the start carrying the route's deliveries; an unused vehicle's end has none."""
    spec = ProblemSpec.model_validate(two_vans_with_lunch())
    layer = fleet_layer(spec, _best(spec, ROUTES))
    assert layer is not None
    full = [["Depot", *r, "Depot"] for r in ROUTES]
    for points, day in zip(route_points(spec, full), layer["vehicles"], strict=True):
        assert [p.arrival for p in points[1:-1]] == [s["arrival"] for s in day["stops"]]
        assert [p.load for p in points[1:-1]] == [s["load"][0] for s in day["stops"]]
        assert points[0].arrival == day["start"] and points[0].load == len(day["stops"])  # one crate each
        assert points[-1].arrival == pytest.approx(day["finish"])
    unused = route_points(spec, [full[0], ["Depot", "Depot"]])[1]
    assert [p.arrival for p in unused] == [8.0, None]


def test_a_break_that_fits_nowhere_is_flagged_not_drawn() -> None:
    """A lunch window that closed before the shift began: the verifier finds no placement; the day is drawn
    without it, flagged, and still adds up."""
    spec = ProblemSpec.model_validate(
        {
            "locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 3, "y": 4}],
            "routes": {
                "vehicles": [
                    {
                        "name": "late van",
                        "start": "D",
                        "end": "D",
                        "shift": [5, 20],
                        "breaks": [{"name": "lunch", "duration": 1, "windows": [[0, 1]]}],
                    }
                ]
            },
        }
    )
    verdict = verify(spec, [["A"]])
    assert "breaks" in {v.kind for v in verdict.violations}
    layer = fleet_layer(spec, _best(spec, [["A"]]))
    assert layer is not None
    (day,) = layer["vehicles"]
    assert day["breaks_missed"] is True and day["pauses"] == [] and day["breaks"] == 0
    assert "break" not in {s["kind"] for s in day["segments"]}
    assert _lengths(day) == pytest.approx(10.0) == pytest.approx(day["finish"] - day["start"])
