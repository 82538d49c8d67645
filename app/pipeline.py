"""interpret -> solve -> refine -> result, as plain functions of values.

The worker (or the CLI) calls `execute` with the run's input and callbacks that store what happens; nothing
here imports the store, the API or the worker.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from typing import TYPE_CHECKING, Literal, Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.problem.spec import Metric, ProblemSpec
from app.result import BestAnswer, RouteResult, RunOutcome, RunStatus, UnassignedStop, ViolationResult

if TYPE_CHECKING:
    from app.llm.client import ChatClient
from app.solve.portfolio import SolveResult, default_generators, solve
from app.solve.types import Generator, SolveCallbacks
from app.verify import compile_spec

MAX_INSTANCE_CHARS = 2_000_000
MAX_TURNS = 12  # of one conversation, re-read by the interpreter for each new message
MAX_CONVERSATION_CHARS = 60_000
MAX_MESSAGE_CHARS = 50_000  # a long page of text; the built-in readers slow down past this (files: "instance")


class InstanceText(BaseModel):
    """A benchmark file's text and its format."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["tsplib", "vrplib", "solomon"]
    text: str = Field(min_length=1, max_length=MAX_INSTANCE_CHARS)


class RunOptions(BaseModel):
    """How long to search, and (later) which generators to use."""

    model_config = ConfigDict(extra="forbid")

    time_limit_s: float = Field(default=10.0, gt=0, le=3600, allow_inf_nan=False)
    generators: list[Literal["llm", "llm_population"]] | None = Field(
        default=None,
        description="generators to add to the portfolio (each needs a configured model): 'llm' is the paper's "
        "method, 'llm_population' its refinement over a population of verified candidates",
    )
    population_size: int = Field(default=4, ge=1, le=20, description="'llm_population': candidates kept")
    population_rounds: int = Field(default=3, ge=0, le=20, description="'llm_population': breeding rounds")


class RunRequest(BaseModel):
    """What a client submits: exactly one of a ProblemSpec, an instance file's text or a message."""

    model_config = ConfigDict(extra="forbid")

    problem: ProblemSpec | None = None
    instance: InstanceText | None = None
    message: str | None = Field(default=None, max_length=MAX_MESSAGE_CHARS)
    conversation_id: str | None = None
    options: RunOptions = Field(default_factory=RunOptions)

    @model_validator(mode="after")
    def _exactly_one(self) -> Self:
        given = [name for name in ("problem", "instance", "message") if getattr(self, name) is not None]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of 'problem', 'instance' or 'message'"
                + (f" (got {', '.join(given)})" if given else "")
            )
        return self


class RunInput(RunRequest):
    """A run as the worker sees it: the request plus the conversation it continues, snapshotted by the
    API when the run was created so the pipeline never reads the store."""

    history: list[str] = Field(default_factory=list, description="earlier user messages, oldest first")
    previous_problem: ProblemSpec | None = None


def best_answer(problem: ProblemSpec, result: SolveResult) -> BestAnswer | None:
    """The run's best answer, built from the verifier's verdict on the solve's best candidate."""
    best = result.best
    if best is None:
        return None
    routes = []
    for number, stops in enumerate(best.routes, start=1):
        ends = problem.routes.ends(min(number - 1, problem.route_slots() - 1))
        full = [ends.start, *stops] + ([ends.end] if ends.end is not None else [])
        routes.append(RouteResult(stops=full, cost=best.verdict.route_costs[number - 1]))
    return BestAnswer(
        routes=routes,
        total_cost=best.verdict.cost,
        feasible=best.verdict.feasible,
        violations=[ViolationResult.model_validate(v.as_dict()) for v in best.verdict.violations],
        optimal=result.optimal,
        lower_bound=result.lower_bound,
        unassigned=[UnassignedStop(stop=s, reason=result.unassigned_reason(s)) for s in best.verdict.unassigned],
        generator=best.generator,
    )


MIN_SEARCH_SHARE = 0.05  # of the time limit, for the search when compiling took the rest


def solve_problem(
    problem: ProblemSpec,
    time_limit_s: float,
    callbacks: SolveCallbacks | None = None,
    should_stop: Callable[[], bool] = lambda: False,
    seed: int = 0,
    lead: Sequence[Generator] = (),
) -> RunOutcome:
    """Solve a ready ProblemSpec and describe the outcome; `lead` generators (the LLM's) run first."""
    started = time.monotonic()
    compiled = compile_spec(problem)
    generators = [*lead, *default_generators(compiled, seed)] if lead else None
    # the limit covers compiling too (a second for 5,000 locations), but the search always gets a little
    left = max(time_limit_s - (time.monotonic() - started), MIN_SEARCH_SHARE * time_limit_s)
    result = solve(compiled, left, callbacks or SolveCallbacks(), should_stop, generators=generators, seed=seed)
    best = best_answer(problem, result)
    road_notes: list[str] = []
    if best is not None and problem.metric is Metric.road:  # each route drawn along the roads
        from app.roads.geometry import road_lines

        lines, road_notes = road_lines(problem, [route.stops for route in best.routes])
        drawn = [route.model_copy(update={"road": line}) for route, line in zip(best.routes, lines, strict=True)]
        best = best.model_copy(update={"routes": drawn})
    error: str | None = None
    if result.cancelled:
        status = RunStatus.cancelled
    elif best is not None and best.feasible:
        status = RunStatus.succeeded
    else:
        status = RunStatus.failed
        error = result.infeasible_reason or "No feasible answer was found within the time limit."
    return RunOutcome(
        status=status,
        problem=problem,
        best=best,
        error=error,
        cost_history=result.cost_history,
        candidates=result.candidates,
        elapsed_s=time.monotonic() - started,
        notes=road_notes,
    )


def execute(
    run_input: RunInput,
    problem: ProblemSpec | None,
    callbacks: SolveCallbacks,
    should_stop: Callable[[], bool],
) -> RunOutcome:
    """Run one request end to end: interpret a message if there is one, then solve."""
    time_limit = run_input.options.time_limit_s
    if problem is None and run_input.problem is not None:
        problem = run_input.problem
    if problem is None and run_input.instance is not None:
        from app.problem.instances import parse_instance

        problem = parse_instance(run_input.instance.format, run_input.instance.text)
    with ExitStack() as stack:
        client = _model_client(run_input, callbacks, stack)
        lead = _llm_route_generators(run_input, client)
        if problem is not None:
            problem, road_notes, road_error = _with_roads(problem, callbacks)
            if road_error is not None:
                return RunOutcome(status=RunStatus.failed, problem=problem, error=road_error, reply=road_error)
            outcome = solve_problem(problem, time_limit, callbacks, should_stop, lead=lead)
            outcome = outcome.model_copy(update={"notes": [*road_notes, *outcome.notes]})
            return outcome.model_copy(update={"reply": describe(outcome, notes=road_notes)})
        return _interpret_and_solve(run_input, callbacks, should_stop, client, lead)


def _model_client(run_input: RunInput, callbacks: SolveCallbacks, stack: ExitStack) -> ChatClient | None:
    """One client per run, when a model is configured and the run has use for it, so interpreting and
    generating share one budget (ROUTEWRIGHT_LLM_BUDGET_S) and one log."""
    if run_input.message is None and not run_input.options.generators:
        return None
    from app.config import get_settings
    from app.llm.client import make_client

    client = make_client(get_settings(), logger=callbacks.on_llm_call)
    return stack.enter_context(client) if client is not None else None


def _llm_route_generators(run_input: RunInput, client: ChatClient | None) -> list[Generator]:
    """The model's generators asked for (options.generators), in that order, when a model is configured: the
    paper's LLM route generator, and its population refinement (app/llm/population.py)."""
    options = run_input.options
    if client is None or not options.generators:
        return []
    from app.llm.population import LLMPopulationGenerator
    from app.llm.route_generator import LLMRouteGenerator

    made: list[Generator] = []
    for name in dict.fromkeys(options.generators):
        if name == "llm":
            made.append(LLMRouteGenerator(client))
        else:
            made.append(LLMPopulationGenerator(client, options.population_size, options.population_rounds))
    return made


def _interpret_and_solve(
    run_input: RunInput,
    callbacks: SolveCallbacks,
    should_stop: Callable[[], bool],
    client: ChatClient | None,
    lead: Sequence[Generator] = (),
) -> RunOutcome:
    from app.interpret.builtin import interpret
    from app.interpret.llm import read_with_llm

    assert run_input.message is not None
    conversation, cut = recent_turns([*run_input.history, run_input.message])
    reading = interpret(conversation, run_input.previous_problem)
    unverified: list[str] = []
    if client is not None:  # a model is configured: match or formulate with it, the built-in reading as cross-check
        # (with what the built-in readers could not read only noted: the model may read it)
        unread = frozenset(reading.unread)
        check = interpret(conversation, run_input.previous_problem, settled=unread) if unread else reading
        llm_reading = read_with_llm(conversation, run_input.previous_problem, client, check)
        if llm_reading.interpretation.interpreter == "builtin" and check is not reading:
            # the model could not be used: the built-in question about what it could not read stands
            reading = reading.model_copy(update={"notes": [*reading.notes, *llm_reading.interpretation.notes[-1:]]})
        else:
            reading = llm_reading.interpretation
        unverified = llm_reading.unverified
    read = RunOutcome(
        status=RunStatus.failed,
        problem=reading.spec,
        template=reading.template,
        pathway=reading.pathway,
        interpreter=reading.interpreter,
    )
    if reading.error:
        return read.model_copy(update={"error": reading.error, "reply": reading.error})
    if reading.question or reading.spec is None:
        question = reading.question or "Which places should the route visit, and where does it start?"
        return read.model_copy(update={"status": RunStatus.needs_input, "question": question, "reply": question})
    spec, road_notes, road_error = _with_roads(reading.spec)
    if road_error is not None:
        return read.model_copy(update={"problem": spec, "error": road_error, "reply": road_error})
    reading = reading.model_copy(update={"spec": spec, "notes": [*reading.notes, *road_notes]})
    common = {"template": reading.template, "pathway": reading.pathway, "interpreter": reading.interpreter}
    callbacks.on_interpreted({"problem": spec.model_dump(mode="json"), **common})
    solved = solve_problem(spec, run_input.options.time_limit_s, callbacks, should_stop, lead=lead)
    outcome = solved.model_copy(update=common)
    claims = _self_check(client, conversation, unverified, outcome)
    read_notes = [*([_cut_note(cut, run_input.previous_problem)] if cut else []), *reading.changes, *reading.notes]
    notes = [*read_notes, *solved.notes, *claims]
    return outcome.model_copy(update={"notes": notes, "reply": describe(outcome, notes=read_notes, after=claims)})


def _with_roads(
    problem: ProblemSpec, callbacks: SolveCallbacks | None = None
) -> tuple[ProblemSpec, list[str], str | None]:
    """A spec of metric 'road' with the road engine's numbers put in (app/roads/resolve.py), the notes on
    where they came from, or the error naming the places off the roads. The resolved spec is stored as the
    run's problem at once (`callbacks`), so an answer judged again later reads the same numbers."""
    if problem.metric is not Metric.road:
        return problem, [], None
    from app.roads.resolve import RoadsError, resolve_roads

    try:
        resolved, notes = resolve_roads(problem)
    except RoadsError as exc:
        return problem, [], str(exc)
    if callbacks is not None:
        callbacks.on_interpreted({"problem": resolved.model_dump(mode="json")})
    return resolved, notes, None


def recent_turns(turns: list[str]) -> tuple[list[str], int]:
    """The newest turns the interpreter re-reads (at most MAX_TURNS and MAX_CONVERSATION_CHARS; the newest
    message always), and how many older ones were left out. Each turn re-reads the ones before it, so an
    uncapped conversation grew the work of every turn; the last solved problem carries what came before."""
    kept: list[str] = []
    size = 0
    for turn in reversed(turns):
        if kept and (len(kept) >= MAX_TURNS or size + len(turn) > MAX_CONVERSATION_CHARS):
            break
        kept.append(turn)
        size += len(turn)
    return kept[::-1], len(turns) - len(kept)


def _cut_note(cut: int, previous: ProblemSpec | None) -> str:
    carried = " (the last solved problem carries what they said)" if previous is not None else ""
    return f"I read only your latest messages of this conversation; the {cut} before them were not read again{carried}."


def _self_check(
    client: ChatClient | None, conversation: list[str], unverified: list[str], outcome: RunOutcome
) -> list[str]:
    """The model's own claims on the requirements no constraint kind expresses (one call, in the run's budget)."""
    if not unverified:
        return []
    from app.llm.self_check import self_check

    best = outcome.best
    routes = [route.stops for route in best.routes] if outcome.status == RunStatus.succeeded and best else None
    return self_check(client, conversation, unverified, routes)


def describe(outcome: RunOutcome, notes: list[str] | None = None, after: list[str] | None = None) -> str:
    """The assistant's reply in words: what was assumed or changed, routes, costs, proof or gap, then what is
    only the model's claim about them (`after`)."""
    lines = list(notes or [])
    best = outcome.best
    if outcome.status == RunStatus.failed and outcome.error:
        lines.append(outcome.error)
    if best is not None:
        for number, route in enumerate(best.routes, start=1):
            lines.append(f"Route {number}: {' -> '.join(route.stops)} ({route.cost:.6g})")
        proof = (
            "proven optimal"
            if best.optimal
            else (f"lower bound {best.lower_bound:.6g}" if best.lower_bound is not None else "no optimality proof")
        )
        verdict = "verified feasible" if best.feasible else f"{len(best.violations)} constraints violated"
        lines.append(f"Total {best.total_cost:.6g}; {verdict}; {proof}.")
    return "\n".join([*lines, *(after or [])])
