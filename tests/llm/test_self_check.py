"""The self-check of requirements the vocabulary cannot express: after solving, one bounded call shows the model
the routes and each such requirement; its answer is recorded as its own claim, never as verified, and a model
that cannot answer leaves the requirement plainly unchecked."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from typing import Any

from app.llm.self_check import parse, self_check
from app.pipeline import RunInput, RunOutcome, execute
from app.solve.types import SolveCallbacks
from tests.llm.conftest import CallLog
from tests.llm.scripted import Reply, Script, ScriptedServer, purpose_of

REQUEST = (
    "Shortest round trip from Depot through A, B and C, and please stay off the ring road.\n"
    "Depot (0, 0)\nA (0, 4)\nB (4, 4)\nC (4, 0)"
)
REQUIREMENT = "stay off the ring road"
SPEC = {
    "locations": [
        {"label": "Depot", "x": 0, "y": 0},
        {"label": "A", "x": 0, "y": 4},
        {"label": "B", "x": 4, "y": 4},
        {"label": "C", "x": 4, "y": 0},
    ],
    "routes": {"count": 1, "start": "Depot"},
    "unverified_requirements": [REQUIREMENT],
}
CLAIM = {"checks": [{"number": 1, "met": True, "reason": "every leg is a straight street"}]}


def formulating(self_check_reply: Reply) -> Script:
    """Says no template fits, formulates the tour keeping the ring road in words, then answers the self-check."""

    def script(body: dict[str, Any], number: int) -> Reply:
        purpose = purpose_of(body)
        if purpose == "match":
            return Reply(json.dumps({"template": "none", "reason": "an extra requirement"}))
        if purpose == "self_check":
            return self_check_reply
        return Reply(json.dumps(SPEC))

    return script


def run(model_at: Callable[..., None], script: Script, budget_s: float = 20.0) -> tuple[RunOutcome, CallLog, Any]:
    calls = CallLog()
    with ScriptedServer(script) as server:
        model_at(server.url, budget_s=budget_s)
        run_input = RunInput.model_validate({"message": REQUEST, "options": {"time_limit_s": 2}})
        outcome = execute(run_input, None, SolveCallbacks(on_llm_call=calls), lambda: False)
    return outcome, calls, server


def test_the_model_s_claim_is_recorded_as_its_own_and_not_as_verified(model_at: Callable[..., None]) -> None:
    outcome, calls, server = run(model_at, formulating(Reply(json.dumps(CLAIM))))
    assert outcome.status == "succeeded" and outcome.interpreter == "llm", outcome.reply
    assert [c["purpose"] for c in calls] == ["interpret.match", "interpret.formulate", "self_check"]
    assert all(c["error"] is None for c in calls)
    asked = server.requests[2].user_text
    assert outcome.best is not None
    (route,) = outcome.best["routes"]
    assert f"Route 1: {' -> '.join(route['stops'])}" in asked and f"1. {REQUIREMENT}" in asked
    assert REQUEST.splitlines()[0] in asked  # the conversation, quoted as data
    claim = (
        f'The model\'s own claim, NOT verified mathematically: the routes meet the requirement "{REQUIREMENT}" '
        "(every leg is a straight street)."
    )
    assert claim in outcome.notes
    lines = outcome.reply.splitlines() if outcome.reply else []
    assert claim in lines and lines.index(claim) > next(i for i, line in enumerate(lines) if line.startswith("Total "))
    assert outcome.best["feasible"] is True  # the verified part stands apart from the claim


def test_a_model_that_says_not_met_is_quoted_as_saying_so(model_at: Callable[..., None]) -> None:
    answer = {"checks": [{"number": 1, "met": False, "reason": "A to B is on the ring road"}]}
    outcome, _, _ = run(model_at, formulating(Reply(json.dumps(answer))))
    assert any(
        n.startswith("The model's own claim, NOT verified mathematically: the routes do not meet")
        for n in outcome.notes
    )


def test_a_model_down_at_self_check_time_leaves_the_requirement_unchecked(model_at: Callable[..., None]) -> None:
    down = Reply(status=500, body=json.dumps({"error": {"message": "scripted 500"}}))
    outcome, calls, _ = run(model_at, formulating(down))
    assert outcome.status == "succeeded" and outcome.interpreter == "llm"
    assert [c["purpose"] for c in calls][2:] and all(c["purpose"] == "self_check" and c["error"] for c in calls[2:])
    [note] = [n for n in outcome.notes if n.startswith("Unchecked:")]
    assert f'"{REQUIREMENT}" was not verified mathematically' in note and "could not be asked" in note
    assert not any("own claim" in n for n in outcome.notes)


def test_a_spent_budget_leaves_the_requirement_unchecked_within_it(model_at: Callable[..., None]) -> None:
    """The self-check is the run's last model call: a slow answer cannot stretch the run past its budget."""
    started = time.monotonic()
    outcome, calls, _ = run(model_at, formulating(Reply(json.dumps(CLAIM), delay_s=6.0)), budget_s=2.0)
    assert time.monotonic() - started < 2.0 + 1.5
    assert outcome.status == "succeeded" and calls[-1]["purpose"] == "self_check" and calls[-1]["error"]
    [note] = [n for n in outcome.notes if n.startswith("Unchecked:")]
    assert REQUIREMENT in note


def test_an_unreadable_or_partial_answer_is_unchecked_for_what_it_misses() -> None:
    class Canned:
        def __init__(self, text: str) -> None:
            self.text = text

        def complete(self, messages: list[dict[str, str]], schema: Any, purpose: str) -> Any:
            return type("Result", (), {"text": self.text})()

    routes = [["D", "A", "D"]]
    notes = self_check(Canned("no idea"), ["x"], ["quiet streets"], routes)
    assert notes == [
        'Unchecked: the requirement "quiet streets" was not verified mathematically, and the model\'s answer could '
        "not be read: the reply holds no JSON object."
    ]
    partial = json.dumps({"checks": [{"number": 2, "met": True, "reason": "yes"}]})
    first, second = self_check(Canned(partial), ["x"], ["quiet streets", "no tolls"], routes)
    assert first.startswith("Unchecked:") and "did not answer" in first and "own claim" in second
    assert self_check(Canned(partial), ["x"], ["quiet streets"], None)[0].endswith(
        "no feasible answer to check it against."
    )
    assert self_check(None, ["x"], [], routes) == []
    assert parse('{"checks": [{"number": 1, "met": "yes"}, {"number": 1, "met": false}]}') == {1: (False, "")}
