"""The LLM pathway states vehicles too: the formulate prompt says how (routes.vehicles, shifts and breaks in
minutes, several windows, skills, pickup_delivery) and its schema holds them; a model's fleet spec is
validated like any other, and where its vehicles differ from the built-in reading the reply says so."""

from __future__ import annotations

import copy
import json
from typing import Any

from app.interpret.builtin import interpret
from app.interpret.llm import interpret_with_llm
from app.llm import prompts
from app.llm.client import ChatClient
from tests.llm.conftest import CallLog
from tests.llm.scripted import Reply, ScriptedServer, purpose_of

REQUEST = (
    "Depot (0, 0). A (3, 4) needs 4, B (6, 0) needs 8, C (1, 5) needs 9. Van A (cap 12) works 8:00-16:00 with a "
    "30-minute lunch between 12 and 14, Van B (cap 20) works 9-17. B is open 9-12 and 14-17. Speed 1 unit per minute."
)


def _fleet_spec(capacity_b: float) -> dict[str, Any]:
    lunch = {"name": "lunch", "duration": 30, "windows": [[720, 810]]}
    return {
        "locations": [
            {"label": "Depot", "x": 0, "y": 0},
            {"label": "A", "x": 3, "y": 4, "delivery": [4]},
            {"label": "B", "x": 6, "y": 0, "delivery": [8], "windows": [[540, 720], [840, 1020]]},
            {"label": "C", "x": 1, "y": 5, "delivery": [9]},
        ],
        "routes": {
            "vehicles": [
                {
                    "name": "Van A",
                    "start": "Depot",
                    "end": "Depot",
                    "capacity": [12],
                    "shift": [480, 960],
                    "breaks": [lunch],
                },
                {"name": "Van B", "start": "Depot", "end": "Depot", "capacity": [capacity_b], "shift": [540, 1020]},
            ]
        },
    }


def _model(spec: dict[str, Any]) -> Any:
    def script(body: dict[str, Any], number: int) -> Reply:
        if purpose_of(body) == "match":
            return Reply(json.dumps({"template": prompts.NONE, "reason": "vehicles of their own"}))
        return Reply(json.dumps(spec))

    return script


def _read(spec: dict[str, Any], calls: CallLog) -> tuple[Any, ScriptedServer]:
    builtin = interpret([REQUEST])
    assert builtin.spec is not None and builtin.spec.routes.vehicles is not None, builtin.question
    with (
        ScriptedServer(_model(spec)) as server,
        ChatClient(server.url, "scripted", logger=calls, timeout_s=2.0) as chat,
    ):
        return interpret_with_llm([REQUEST], None, chat, builtin), server


def test_the_prompt_and_schema_let_a_model_state_vehicles(calls: CallLog) -> None:
    reading, server = _read(_fleet_spec(20), calls)
    formulate = server.requests[1].user_text
    assert "routes.vehicles" in formulate and "pickup_delivery" in formulate and "minutes since midnight" in formulate
    schema = prompts.answer_schema()
    vehicle = schema["$defs"]["Vehicle"]["properties"]
    assert {"name", "capacity", "shift", "breaks", "skills"} <= set(vehicle)
    assert {"windows", "delivery", "skills"} <= set(schema["$defs"]["Location"]["properties"])
    assert reading.interpreter == "llm", reading.notes
    assert [v.name for v in reading.spec.routes.vehicles] == ["Van A", "Van B"]
    assert not any("disagree on the vehicles" in n for n in reading.notes), reading.notes


def test_a_model_s_other_vehicles_are_noted_as_a_disagreement(calls: CallLog) -> None:
    reading, _ = _read(copy.deepcopy(_fleet_spec(25)), calls)
    assert reading.interpreter == "llm"
    note = next(n for n in reading.notes if "disagree on the vehicles" in n)
    assert "Van B (capacity 25" in note and "Van B (capacity 20" in note
