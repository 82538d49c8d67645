"""VROOM's format in and out, against VROOM 1.15 itself (pyvroom): VROOM's own answers judged feasible by our
verifier at the cost VROOM reports, our output shaped as VROOM's, and our answers at least as good in VROOM's
order (priority, then tasks assigned, then cost) on small inputs."""

from __future__ import annotations

import copy
from typing import Any

import pytest

from app.solve.portfolio import solve
from app.solve.types import SolveCallbacks
from app.verify import compile_spec, verify
from app.vroom.input import VroomInput, VroomInputError, VroomProblem, read_vroom
from app.vroom.output import vroom_rank, vroom_solution
from tests.fleet.vroom_cases import generated, pyvroom_solution

pytest.importorskip("vroom")

EXAMPLE_2: dict[str, Any] = {  # VROOM's docs/example_2.json
    "vehicles": [{"id": 0, "start_index": 0, "end_index": 3}],
    "jobs": [{"id": 1414, "location_index": 1}, {"id": 1515, "location_index": 2}],
    "matrices": {
        "car": {"durations": [[0, 2104, 197, 1299], [2103, 0, 2255, 3152], [197, 2256, 0, 1102], [1299, 3153, 1102, 0]]}
    },
}

MIXED: dict[str, Any] = {  # a late window, a shipment, a pickup, a second vehicle with a fixed cost
    "vehicles": [
        {"id": 1, "start_index": 0, "end_index": 0, "time_window": [0, 10000], "capacity": [5]},
        {"id": 2, "start_index": 0, "capacity": [5], "costs": {"fixed": 5000}},
    ],
    "jobs": [
        {"id": 10, "location_index": 1, "time_windows": [[500, 600]], "delivery": [2], "service": 30},
        {"id": 11, "location_index": 2, "pickup": [1], "priority": 3},
    ],
    "shipments": [
        {"pickup": {"id": 5, "location_index": 1}, "delivery": {"id": 5, "location_index": 2}, "amount": [1]}
    ],
    "matrices": {"car": {"durations": [[0, 100, 200], [100, 0, 100], [200, 100, 0]]}},
}


def ours(data: dict[str, Any], seconds: float = 1.0) -> tuple[VroomProblem, dict[str, Any]]:
    problem = read_vroom(VroomInput.model_validate(data))
    result = solve(compile_spec(problem.spec), seconds, SolveCallbacks(), lambda: False)
    assert result.best is not None and result.best.verdict.feasible
    reasons = {s: result.unassigned_reason(s) for s in result.best.verdict.unassigned}
    return problem, vroom_solution(problem, result.best.routes, reasons)


def routes_of(problem: VroomProblem, solution: dict[str, Any]) -> list[list[str]]:
    """A VROOM answer's routes as stop labels per vehicle, in our vehicle order."""
    at = {v.id: i for i, v in enumerate(problem.vehicles)}
    routes: list[list[str]] = [[] for _ in problem.vehicles]
    for route in solution["routes"]:
        routes[at[route["vehicle"]]] = [
            f"{s['type']} {s['id']}" for s in route["steps"] if "id" in s and s["type"] != "break"
        ]
    return routes


def shape(value: Any) -> Any:
    """The keys at every level (lists by their first item), values left out."""
    if isinstance(value, dict):
        return {k: shape(v) for k, v in value.items() if k != "computing_times"}
    if isinstance(value, list):
        return [shape(value[0])] if value and isinstance(value[0], dict) else "list"
    return type(value).__name__


@pytest.mark.parametrize("data", [EXAMPLE_2, MIXED], ids=["example_2", "mixed"])
def test_output_has_vroom_s_shape_and_is_as_good(data: dict[str, Any]) -> None:
    """Same keys at every level as VROOM's own answer, every step type in VROOM's words, and no worse."""
    reference = pyvroom_solution(data)
    problem, mine = ours(data)
    assert shape(mine)["summary"] == shape(reference)["summary"]
    assert shape(mine["routes"][0]) == shape(reference["routes"][0]) or _same_but_description(mine, reference)
    for route in mine["routes"]:
        types = [s["type"] for s in route["steps"]]
        assert types[0] == "start" and set(types[1:-1]) <= {"job", "pickup", "delivery"}
    assert vroom_rank(mine, problem) <= vroom_rank(reference, problem)


def _same_but_description(mine: dict[str, Any], reference: dict[str, Any]) -> bool:
    a, b = shape(mine["routes"][0]), shape(reference["routes"][0])
    a.pop("description", None)
    b.pop("description", None)
    return bool(a == b)


def test_example_2_answer_is_vroom_s() -> None:
    """VROOM's documented answer to its example 2: cost 5461, arrivals 2104, 4359, 5461."""
    _, mine = ours(EXAMPLE_2)
    assert mine["summary"]["cost"] == 5461 and mine["summary"]["duration"] == 5461
    assert [s["arrival"] for s in mine["routes"][0]["steps"]] == [0, 2104, 4359, 5461]
    assert [s.get("id") for s in mine["routes"][0]["steps"]] == [None, 1414, 1515, None]


def test_load_and_start_time_as_vroom_reports_them() -> None:
    """The start carries the route's deliveries; the load after each step; the start moved late enough that
    nobody waits for job 10's window."""
    problem, mine = ours(MIXED)
    route = mine["routes"][0]
    assert route["steps"][0]["load"] == [2]  # job 10's delivery aboard at the start
    assert route["steps"][-1]["load"] == [1]  # job 11's pickup brought home
    assert route["waiting_time"] == 0 and route["steps"][0]["arrival"] > 0
    assert mine["summary"]["priority"] == 3 and mine["summary"]["routes"] == 1
    assert vroom_rank(mine, problem) == (0, 0, 400)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_vroom_s_answers_are_feasible_here_at_vroom_s_cost(seed: int) -> None:
    """On generated inputs mixing every kind, VROOM's own routes pass our verifier, and our VROOM output of them
    reports the cost, durations and priority VROOM reports: the two read the format alike. (`distance`, which
    docs/API.md promises with a distances matrix, pyvroom 1.15.2's to_dict leaves out; we write it.)"""
    data = generated(seed, tasks=20)
    reference = pyvroom_solution(data)
    problem = read_vroom(VroomInput.model_validate(data))
    routes = routes_of(problem, reference)
    verdict = verify(problem.spec, routes)
    assert verdict.feasible, verdict.messages()
    again = vroom_solution(problem, routes)
    for key in ("cost", "duration", "service", "priority", "unassigned", "delivery", "pickup"):
        assert again["summary"][key] == reference["summary"][key], key
    assert {(u["type"], u["id"]) for u in again["unassigned"]} == {
        (u["type"], u["id"]) for u in reference["unassigned"]
    }


def test_tasks_no_vehicle_can_serve_are_unassigned_with_their_reason() -> None:
    """A skill nobody has and a window that closes before anyone arrives: unassigned, saying why."""
    _, mine = ours(generated(1, tasks=8))
    reasons = {u["id"]: u["reason"] for u in mine["unassigned"]}
    assert "skill" in reasons[900] and "window" in reasons[901]
    assert all(u["type"] == "job" for u in mine["unassigned"] if u["id"] in (900, 901))


def test_an_unassigned_shipment_is_listed_twice() -> None:
    data = copy.deepcopy(MIXED)
    data["shipments"][0]["skills"] = [7]
    _, mine = ours(data)
    assert sorted((u["type"], u["id"]) for u in mine["unassigned"]) == [("delivery", 5), ("pickup", 5)]


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda d: d["jobs"][0].update(location_index=9), "jobs[0].location_index"),
        (lambda d: d["vehicles"][0].update(end_index=4), "vehicles[0].end_index"),
        (lambda d: d["vehicles"][0].update(breaks=[{"id": 1, "max_load": [1]}]), "vehicles[0].breaks[0].max_load"),
        (lambda d: d["jobs"][1].update(setup=5), "jobs[1].setup"),
        (lambda d: d["jobs"][1].update(delivery=[1, 2]), "jobs[1].delivery"),
        (lambda d: d["vehicles"][1].update(profile="bike"), "vehicles[].profile"),
        (lambda d: d.pop("matrices"), "matrices"),
        (lambda d: d["vehicles"][1].update(costs={"per_km": 3}), "vehicles[1].costs.per_km"),
        (lambda d: d["jobs"].append({"id": 10, "location_index": 1}), "jobs[2].id"),
    ],
)
def test_malformed_input_names_the_field(change: Any, field: str) -> None:
    data = copy.deepcopy(MIXED)
    change(data)
    with pytest.raises(VroomInputError) as caught:
        read_vroom(VroomInput.model_validate(data))
    assert caught.value.field == field


BREAK_IN_A_LEG: dict[str, Any] = {  # the lunch window opens half-way to the job
    "vehicles": [
        {
            "id": 1,
            "start_index": 0,
            "end_index": 0,
            "time_window": [0, 100000],
            "breaks": [{"id": 7, "time_windows": [[500, 600]], "service": 300}],
        }
    ],
    "jobs": [{"id": 1, "location_index": 1, "service": 10}],
    "matrices": {"car": {"durations": [[0, 1000], [1000, 0]]}},
}


def test_a_break_inside_a_leg_is_reported_as_vroom_reports_it() -> None:
    """VROOM drives 500 s, breaks at 500 for 300 s, drives on: the same steps, arrivals and travel here, the
    break's service in the summary's."""
    reference = pyvroom_solution(BREAK_IN_A_LEG)
    problem, mine = ours(BREAK_IN_A_LEG)

    def steps(solution: dict[str, Any]) -> list[tuple[Any, ...]]:
        return [(s["type"], s.get("id"), s["arrival"], s["duration"]) for s in solution["routes"][0]["steps"]]

    assert (
        steps(mine)
        == steps(reference)
        == [("start", None, 0, 0), ("break", 7, 500, 500), ("job", 1, 1300, 1000), ("end", None, 2310, 2000)]
    )
    assert mine["summary"]["service"] == reference["summary"]["service"] == 310
    assert vroom_rank(mine, problem) == vroom_rank(reference, problem)
