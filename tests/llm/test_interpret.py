"""The LLM interpreter against a scripted model on loopback: match or formulate, the prompts it sends,
repairs that quote the validation error, the cross-check with the built-in reading, and every fallback."""

from __future__ import annotations

import json
import time

import pytest

from app.interpret.builtin import interpret
from app.interpret.llm import UNCHECKED_READING, disagreements, interpret_with_llm
from app.interpret.types import Interpretation
from app.library.loader import Template, get_template, load_templates
from app.library.match import closest_template, match_template
from app.llm.breaker import breaker_for
from app.llm.budget import LlmBudget
from app.llm.client import ChatClient
from app.problem.spec import Objective
from tests.llm.conftest import CallLog
from tests.llm.scripted import (
    Reply,
    Script,
    ScriptedServer,
    competent,
    invalid_json,
    no_json_schema,
    status,
    violation_then_repair,
    wrong_counts,
)


def run(script: Script, template: Template, calls: CallLog, **options: object) -> tuple[object, ScriptedServer]:
    """Interpret the template's example request through the scripted model; return the reading and server."""
    request = [template.example_request]
    builtin = interpret(request)
    settings: dict[str, object] = {"timeout_s": 2.0, "max_retries": 1, "backoff_s": 0.05}
    settings.update(options)
    with ScriptedServer(script) as server, ChatClient(server.url, "scripted", logger=calls, **settings) as chat:  # type: ignore[arg-type]
        reading = interpret_with_llm(request, None, chat, builtin)
    return reading, server


@pytest.mark.parametrize("template", load_templates(), ids=lambda t: t.id)
def test_recorded_conversation_per_template(template: Template, calls: CallLog) -> None:
    """A competent model: call 1 shows the whole library and the request, call 2 the chosen template's example
    and the schema; the answer is matched to that template and interpreted by the llm."""
    assert match_template(template.example_spec) == template
    reading, server = run(competent(), template, calls)
    assert reading.interpreter == "llm", reading.notes
    assert (reading.pathway, reading.template) == ("matched", template.id)
    assert reading.spec == template.example_spec
    match, fill = server.requests
    for entry in load_templates():
        assert entry.id in match.user_text and entry.title in match.user_text and entry.description in match.user_text
    assert template.example_request in match.user_text
    assert template.description in fill.user_text and '"properties"' in fill.user_text
    assert repr(template.id) in fill.user_text and template.title in fill.user_text
    assert json.dumps(template.example_spec.model_dump(mode="json"), separators=(",", ":")) in fill.user_text
    assert fill.user_text.count(template.example_request) == 2  # the pattern and the conversation
    assert [c["purpose"] for c in calls] == ["interpret.match", "interpret.fill"]
    assert all(c["error"] is None for c in calls)
    assert [c["messages"] for c in calls] == [r.body["messages"] for r in server.requests]  # the recording


@pytest.mark.parametrize("template", load_templates(), ids=lambda t: t.id)
def test_recorded_formulation_per_template(template: Template, calls: CallLog) -> None:
    """A model that says no template fits: the formulate prompt holds the vocabulary, the request, and one
    library entry as the single-shot guide, the one closest to the built-in reading."""
    reading, server = run(competent(match=False), template, calls)
    formulate = server.requests[1].user_text
    guide_part, conversation = formulate.split("<<<", 1)
    assert "No template of the library fits" in formulate and formulate.count("Example request:") == 1
    assert all(f"- {name}:" in formulate for name in ("capacity", "time_windows", "precedence", "assignment"))
    assert template.example_request in conversation
    [guide] = [t for t in load_templates() if t.example_request in guide_part]
    builtin = interpret([template.example_request]).spec
    assert builtin is not None and guide == closest_template(builtin)
    assert repr(guide.id) in guide_part and guide.title in guide_part
    assert json.dumps(guide.example_spec.model_dump(mode="json"), separators=(",", ":")) in guide_part
    assert [c["purpose"] for c in calls] == ["interpret.match", "interpret.formulate"]
    assert reading.interpreter == "llm" and reading.spec == template.example_spec


def test_formulates_with_one_example_when_the_model_says_none(calls: CallLog) -> None:
    """'none' leads to the formulate prompt: the vocabulary and one example; pathway comes from the spec."""
    template = get_template("precedence")
    reading, server = run(competent(match=False), template, calls)
    formulate = server.requests[1].user_text
    assert "No template of the library fits" in formulate and "max_route_length" in formulate
    assert "one_per_group" in formulate and "Example request:" in formulate
    assert formulate.count("Example request:") == 1
    assert reading.interpreter == "llm" and reading.pathway == "matched" and reading.template == "precedence"


def test_a_server_without_json_schema_is_answered_in_text(calls: CallLog) -> None:
    reading, server = run(no_json_schema(competent(prose=True)), get_template("capacitated"), calls)
    assert reading.interpreter == "llm" and reading.template == "capacitated"
    assert ["response_format" in r.body for r in server.requests] == [True, False, False]


def test_a_missing_location_is_noted_as_a_disagreement(calls: CallLog) -> None:
    """The model drops a city; the built-in reading found it, and the reply says the two disagree."""
    reading, _ = run(wrong_counts(), get_template("tsp"), calls)
    assert reading.interpreter == "llm"
    assert any("disagree on the number of locations" in n for n in reading.notes), reading.notes


def test_schema_violation_is_repaired_with_the_error_text(calls: CallLog) -> None:
    reading, server = run(violation_then_repair(), get_template("tsp"), calls)
    assert reading.interpreter == "llm" and reading.spec == get_template("tsp").example_spec
    repair = server.requests[2].body["messages"]
    assert repair[-2]["role"] == "assistant" and "Atlantis" in repair[-2]["content"]
    assert "routes: route 1 start 'Atlantis' is not a location" in repair[-1]["content"]
    assert [c["purpose"] for c in calls] == ["interpret.match", "interpret.fill", "interpret.fill.repair"]


def test_still_invalid_after_repairs_falls_back(calls: CallLog) -> None:
    template = get_template("tsp")
    reading, server = run(invalid_json(), template, calls)
    assert len(server.requests) == 3  # the question and two repairs
    assert reading.interpreter == "builtin" and reading == _builtin_with_note(template, reading.notes[-1])
    assert reading.notes[-1].startswith("The model could not be used: its answer was still invalid after 2 repairs")


def test_a_down_model_falls_back_and_opens_the_breaker(calls: CallLog) -> None:
    """500s past the retries: the built-in reading answers; after three such runs the breaker is open and
    the fourth run does not call the server at all."""
    template = get_template("tsp")
    with ScriptedServer(status(500)) as server:
        breaker_for(server.url, threshold=3, cooldown_s=60)
        request = [template.example_request]
        for _ in range(4):
            with ChatClient(server.url, "m", timeout_s=2, max_retries=1, backoff_s=0.02, logger=calls) as chat:
                reading = interpret_with_llm(request, None, chat, interpret(request))
            assert reading.interpreter == "builtin" and reading.spec is not None
            assert "could not be used" in reading.notes[-1]
        assert "circuit breaker" in reading.notes[-1]
        assert len(server.requests) == 6 == len(calls)


def test_a_spent_budget_falls_back_within_it(calls: CallLog) -> None:
    """A model too slow for the run's budget: the built-in reading answers once the budget is spent."""
    template = get_template("tsp")
    started = time.monotonic()
    reading, _ = run(lambda body, n: Reply("{}", delay_s=3.0), template, calls, budget=LlmBudget(seconds=1.0))
    assert time.monotonic() - started < 1.5
    assert reading.interpreter == "builtin" and "could not be used" in reading.notes[-1]


def test_no_model_configured_is_the_builtin_reading() -> None:
    request = [get_template("tsp").example_request]
    reading = interpret_with_llm(request, None, None, interpret(request))
    assert reading.interpreter == "builtin" and reading.notes[-1].startswith("The model could not be used: no model")


def _builtin_with_note(template: Template, note: str) -> object:
    builtin = interpret([template.example_request])
    return builtin.model_copy(update={"notes": [*builtin.notes, note]})


def test_a_follow_up_shows_the_previous_problem(calls: CallLog) -> None:
    """With a previous problem, both prompts quote it so the model edits it rather than starting over."""
    template = get_template("tsp")
    request = [template.example_request, "Also visit H at (3, 3)."]
    with ScriptedServer(competent()) as server, ChatClient(server.url, "m", logger=calls) as chat:
        interpret_with_llm(request, template.example_spec, chat, interpret(request[-1:], template.example_spec))
    for sent in server.requests:
        assert "The previous problem" in sent.user_text and "Also visit H at (3, 3)." in sent.user_text
        assert '"label":"Depot"' in sent.user_text


def test_an_unknown_template_id_is_sent_back_for_repair(calls: CallLog) -> None:
    template = get_template("tsp")

    def script(body: dict, n: int) -> Reply:
        return Reply('{"template": "vrp_deluxe"}') if n == 0 else competent()(body, n)

    reading, server = run(script, template, calls)
    assert "'vrp_deluxe'" in server.requests[1].body["messages"][-1]["content"]
    assert reading.interpreter == "llm" and reading.template == "tsp"


def test_make_client_needs_a_base_url_and_a_model() -> None:
    from app.config import Settings
    from app.llm.client import make_client

    assert make_client(Settings(llm_base_url=None, llm_model="m")) is None
    made = make_client(Settings(llm_base_url="http://127.0.0.1:9/v1", llm_model="m", llm_budget_s=7))
    assert made is not None and made.budget.seconds == 7
    made.close()


def test_a_model_that_finds_a_fact_missing_asks_instead_of_guessing(calls: CallLog) -> None:
    """C has no coordinates: the model's "question" ends the reading with it; no spec is asked for."""
    request = ["Shortest round trip from the depot (0, 0) through A (3, 8), B (10, 2), C, and D (7, 7)."]
    question = "Where is C? Please give its coordinates."

    def script(body: dict, n: int) -> Reply:
        return Reply(json.dumps({"template": "none", "question": question}))

    with ScriptedServer(script) as server, ChatClient(server.url, "m", logger=calls) as chat:
        reading = interpret_with_llm(request, None, chat, interpret(request))
    assert (reading.question, reading.spec, reading.interpreter) == (question, None, "llm")
    assert len(server.requests) == 1 and '"question"' in server.requests[0].user_text
    assert server.requests[0].body["response_format"]["json_schema"]["schema"]["properties"]["question"]


def test_a_reading_the_builtin_could_not_cross_check_says_so(calls: CallLog) -> None:
    """The built-in interpreter asked a question (no spec to compare): the model's reading carries a note that
    nothing cross-checked it, instead of passing for a checked one."""
    template = get_template("tsp")
    request = [template.example_request]
    unread = Interpretation(question="Which places?")
    with ScriptedServer(competent()) as server, ChatClient(server.url, "m", logger=calls) as chat:
        reading = interpret_with_llm(request, None, chat, unread)
    assert reading.interpreter == "llm" and reading.spec == template.example_spec
    assert UNCHECKED_READING in reading.notes


def test_the_cross_check_names_dropped_constraints_and_another_objective() -> None:
    model = get_template("balanced_days").example_spec
    dropped = model.model_copy(update={"objective": Objective.total_distance})
    assert any("disagree on the objective" in n for n in disagreements(model, dropped))
    limited = get_template("max_route_length").example_spec
    unlimited = limited.model_copy(update={"constraints": []})
    [note] = [n for n in disagreements(limited, unlimited) if "kinds of constraint" in n]
    assert "the model read max_route_length, the built-in interpreter none" in note
    renamed = limited.model_copy(update={"routes": limited.routes.model_copy(update={"start": "CAMPSITE"})})
    assert disagreements(limited, limited) == [] and not any("depots" in n for n in disagreements(limited, renamed))
