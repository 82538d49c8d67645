"""The LLM interpreter: match or formulate, as the method describes.

Call 1 shows the model the template library and the conversation and asks for a template id or "none"
(or the question to ask when a needed fact is missing). On a match, call 2 fills that template's parameters
(its example as the pattern); on none, call 2 formulates from the constraint vocabulary with one library
example as the single-shot guide. The answer is data only: it is parsed as JSON and validated into
ProblemSpec, and a validation error goes back to the model in words for a bounded number of repairs. The
built-in reading is the cross-check: facts on which the two disagree are noted. Requirements the vocabulary
cannot express come back as `unverified` for the pipeline's self-check. Any failure gives the built-in
reading back, saying why the model could not be used.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol, TypeVar

from pydantic import ValidationError

from app.interpret.matching import pathway
from app.interpret.street_addresses import pin_to_index
from app.interpret.types import Interpretation
from app.library.loader import Template, get_template, load_templates
from app.library.match import closest_template
from app.llm import prompts
from app.llm.client import ChatResult
from app.llm.jsontext import first_json_object
from app.problem.spec import ProblemSpec

MAX_REPAIRS = 2
MAX_QUESTION_CHARS = 500
UNCHECKED_READING = (
    "The built-in interpreter could not read this request on its own, so nothing cross-checks the model's reading "
    "of it: check the places, depots and counts above."
)
T = TypeVar("T")


class Chat(Protocol):
    """What the interpreter needs of a client (ChatClient has it)."""

    def complete(self, messages: list[dict[str, str]], schema: dict[str, Any] | None, purpose: str) -> ChatResult: ...


class StillInvalid(Exception):
    """The model's answers stayed invalid after every repair."""


@dataclass(frozen=True)
class LlmReading:
    """The interpretation, plus the requirements the model kept that no field or constraint kind expresses
    (the pipeline asks the model to self-check them once the routes exist)."""

    interpretation: Interpretation
    unverified: list[str] = field(default_factory=list)


def interpret_with_llm(
    messages: list[str], previous: ProblemSpec | None, client: Chat | None, builtin: Interpretation
) -> Interpretation:
    """The model's reading of the conversation, or the built-in reading with a note saying why not."""
    return read_with_llm(messages, previous, client, builtin).interpretation


def read_with_llm(
    messages: list[str], previous: ProblemSpec | None, client: Chat | None, builtin: Interpretation
) -> LlmReading:
    """interpret_with_llm with the unverified requirements kept apart for the self-check."""
    if builtin.error is not None:
        return LlmReading(builtin)  # refusals and proven conflicts are the built-in interpreter's deterministic answers
    if client is None:
        return LlmReading(_fallback(builtin, "no model is configured"))
    try:
        return _interpret(messages, previous, client, builtin)
    except Exception as exc:  # noqa: BLE001  any failure of this path must leave the run with the built-in reading
        return LlmReading(_fallback(builtin, str(exc) or type(exc).__name__))


def _fallback(builtin: Interpretation, reason: str) -> Interpretation:
    note = f"The model could not be used: {reason}; the built-in interpreter read the request."
    return builtin.model_copy(update={"notes": [*builtin.notes, note], "interpreter": "builtin"})


def _interpret(messages: list[str], previous: ProblemSpec | None, client: Chat, builtin: Interpretation) -> LlmReading:
    templates = load_templates()
    choice, question = _choose(client, messages, previous, templates)
    if question is not None:  # a needed fact is missing: ask, rather than solve a guess
        return LlmReading(Interpretation(question=question, interpreter="llm"))
    notes: list[str] = []
    if choice is not None:
        asked = prompts.fill_messages(messages, previous, choice)
        purpose = "interpret.fill"
    else:
        example = _guide(builtin, templates)
        asked = prompts.formulate_messages(messages, previous, example)
        purpose = "interpret.formulate"
    spec, unverified = _ask(client, asked, prompts.answer_schema(), purpose, _to_spec)
    way, template_id = pathway(spec)
    if choice is not None and template_id != choice.id:
        notes.append(f"The model took this for the template {choice.id!r}, but its formulation is not exactly that.")
    notes += [f"Not verified mathematically (the model was asked to respect it): {text}" for text in unverified]
    spec, pinned = pin_to_index(spec, builtin)  # street addresses at the road map's points, not the model's guess
    notes += pinned
    notes += disagreements(spec, builtin.spec) if builtin.spec is not None else [UNCHECKED_READING]
    reading = Interpretation(spec=spec, template=template_id, pathway=way, notes=notes, interpreter="llm")
    return LlmReading(reading, unverified)


def _choose(
    client: Chat, messages: list[str], previous: ProblemSpec | None, templates: list[Template]
) -> tuple[Template | None, str | None]:
    """Call 1: the template the model picks (None for "none"), and its question when a needed fact is missing."""
    ids = {t.id for t in templates}

    def parse(data: dict[str, Any]) -> tuple[str, str | None]:
        value = data.get("template")
        if not isinstance(value, str) or (value != prompts.NONE and value not in ids):
            raise ValueError(f'"template" must be one of {", ".join(sorted(ids))} or "{prompts.NONE}", got {value!r}')
        question = data.get(prompts.QUESTION)
        if question is not None and not isinstance(question, str):
            raise ValueError(f'"{prompts.QUESTION}" must be text, got {question!r}')
        question = " ".join((question or "").split())[:MAX_QUESTION_CHARS]
        return value, question or None

    asked = prompts.match_messages(messages, previous, templates)
    picked, question = _ask(client, asked, prompts.match_schema(templates), "interpret.match", parse)
    return (None if picked == prompts.NONE else get_template(picked)), question


def _guide(builtin: Interpretation, templates: list[Template]) -> Template:
    """The single-shot example for formulating: the built-in reading's closest template, else tsp."""
    if builtin.spec is not None:
        closest = closest_template(builtin.spec, templates)
        if closest is not None:
            return closest
    return next((t for t in templates if t.id == "tsp"), templates[0])


def _to_spec(data: dict[str, Any]) -> tuple[ProblemSpec, list[str]]:
    data = dict(data)
    unverified = data.pop(prompts.UNVERIFIED, None) or []
    if not isinstance(unverified, list) or not all(isinstance(u, str) for u in unverified):
        raise ValueError(f'"{prompts.UNVERIFIED}" must be a list of strings')
    return ProblemSpec.model_validate(data), [u.strip() for u in unverified if u.strip()]


def _ask(
    client: Chat,
    messages: list[dict[str, str]],
    schema: dict[str, Any],
    purpose: str,
    parse: Callable[[dict[str, Any]], T],
) -> T:
    """One question, then up to MAX_REPAIRS follow-ups that quote the validation error back to the model."""
    conversation = list(messages)
    for round_ in range(MAX_REPAIRS + 1):
        result = client.complete(conversation, schema, purpose if round_ == 0 else f"{purpose}.repair")
        try:
            return parse(first_json_object(result.text))
        except ValidationError as exc:
            error = validation_text(exc)
        except ValueError as exc:
            error = str(exc)
        conversation += [{"role": "assistant", "content": result.text}, prompts.repair_message(error)]
    raise StillInvalid(f"its answer was still invalid after {MAX_REPAIRS} repairs ({error})")


def validation_text(exc: ValidationError) -> str:
    """Pydantic's errors as one line of 'where: what' parts, the words the model is asked to fix."""
    parts = []
    for error in exc.errors():
        where = ".".join(str(part) for part in error["loc"]) or "(top level)"
        parts.append(f"{where}: {error['msg']}")
    return "; ".join(parts)


# --- the cross-check with the built-in reading ----------------------------------------------------------


def disagreements(model: ProblemSpec, builtin: ProblemSpec | None) -> list[str]:
    """Notes on the facts where the model's spec and the built-in reading differ: the places and their
    coordinates, the route count, the depots, the kinds of constraint, the objective and the vehicles."""
    if builtin is None:
        return []
    notes = []

    def differ(fact: str, ours: object, theirs: object) -> None:
        if str(ours).casefold() != str(theirs).casefold():  # labels are matched ignoring case, as the user's are
            notes.append(
                f"The model and the built-in reading disagree on {fact}: the model read {ours}, "
                f"the built-in interpreter {theirs}."
            )

    differ("the number of locations", len(model.locations), len(builtin.locations))
    places = _only_in(model, builtin)
    if places:
        notes.append(f"The model and the built-in reading disagree on the places: {places}.")
    differ("the number of routes", _route_count(model), _route_count(builtin))
    differ("the depots", ", ".join(model.depot_labels()), ", ".join(builtin.depot_labels()))
    differ("the kinds of constraint", _kinds(model), _kinds(builtin))
    differ("the objective", model.objective.value, builtin.objective.value)
    differ("the vehicles", _vehicles(model), _vehicles(builtin))
    theirs = {loc.label.casefold(): loc for loc in builtin.locations}
    for loc in model.locations:
        other = theirs.get(loc.label.casefold())
        if other is not None and not _same_place(_coords(loc), _coords(other)):
            differ(f"where {loc.label} is", _coords(loc), _coords(other))
    return notes


def _only_in(model: ProblemSpec, builtin: ProblemSpec) -> str:
    """The places only one of the two readings has (labels compared ignoring case), in words; "" if none."""
    ours = {loc.label.casefold(): loc.label for loc in model.locations}
    theirs = {loc.label.casefold(): loc.label for loc in builtin.locations}
    extra = [label for key, label in ours.items() if key not in theirs]
    missing = [label for key, label in theirs.items() if key not in ours]
    parts = [f"only the model's reading has {', '.join(extra)}"] if extra else []
    parts += [f"only the built-in reading has {', '.join(missing)}"] if missing else []
    return "; ".join(parts)


def _kinds(spec: ProblemSpec) -> str:
    return ", ".join(sorted({c.kind for c in spec.constraints})) or "none"


def _vehicles(spec: ProblemSpec) -> str:
    """Each vehicle by its name with its capacity and shift, in words; "none" for routes of a count."""
    vehicles = spec.routes.vehicles
    if vehicles is None:
        return "none"
    shown = []
    for i, v in enumerate(vehicles):
        said = [f"capacity {', '.join(f'{c:g}' for c in v.capacity)}" if v.capacity else "no capacity"]
        said += [f"shift {v.shift[0]:g}-{v.shift[1]:g}"] if v.shift is not None else []
        said += [f"{len(v.breaks)} break(s)"] if v.breaks else []
        shown.append(f"{v.label(i)} ({', '.join(said)})")
    return "; ".join(shown)


def _route_count(spec: ProblemSpec) -> str:
    routes = spec.routes
    if routes.count is not None:
        return str(routes.count)
    return f"{routes.min_count} to {routes.max_count if routes.max_count is not None else 'any number'}"


def _coords(loc: Any) -> tuple[float, float] | None:
    if loc.x is not None:
        return (loc.x, loc.y)
    if loc.lat is not None:
        return (loc.lat, loc.lon)
    return None


def _same_place(a: tuple[float, float] | None, b: tuple[float, float] | None) -> bool:
    if a is None or b is None:
        return a is b
    return all(math.isclose(p, q, rel_tol=1e-6, abs_tol=1e-6) for p, q in zip(a, b, strict=True))
