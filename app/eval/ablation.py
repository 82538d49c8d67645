"""The paper's ablation (its Table 1 and the 95.38 %/85.63 % validity comparison) for whatever interpreter
and generators are configured, run by the product's own code.

Each case is read once by the configured interpreter, then solved in three arms, each a separate run:

- `first`: the generator's first answer without the verifier's feedback, which the verifier only judges:
  the LLM route generator with one round (no repairs, no self-comparison), or, with no model configured,
  the construction heuristic of the classical local search.
- `verified`: the portfolio, every candidate verified (and, for the model, the violations sent back in
  words), stopped at its first verified-feasible candidate: the answer "without iteration".
- `refined`: the same run to its end (the model's self-comparison rounds, or the solvers' remaining
  time): the answer "with iteration".

With a model the generator is the LLM route generator alone, so the figures are the model's, not the
classical solvers' that the product would run after it.
"""

from __future__ import annotations

import json
import logging
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from app.config import Settings, get_settings
from app.eval.cases import read_cases, turns_of
from app.interpret.builtin import interpret
from app.interpret.types import Interpretation
from app.solve.portfolio import solve
from app.solve.types import Candidate, Generator, SolveCallbacks
from app.verify import Compiled, compile_spec, infeasibility_reasons, verify

log = logging.getLogger("app.eval.ablation")
SEED = 0  # the product's seed (pipeline.solve_problem)


@dataclass
class Arm:
    """One arm's answer for one case, as the verifier judged it."""

    feasible: bool = False
    cost: float | None = None
    generator: str | None = None
    candidates: int = 0
    model_calls: int = 0
    violations: list[str] = field(default_factory=list)
    routes: list[list[str]] = field(default_factory=list)


@dataclass
class CaseRecord:
    """One case: how it was read and, when it was solvable, the three arms. `status` is "run" for a case
    that counts, else why it does not: clarify, error, infeasible (proven before any search) or
    unsupported (the generator does not take it)."""

    id: str
    category: str | None = None
    template: str | None = None
    pathway: str | None = None
    interpreter: str | None = None
    status: str = "error"
    message: str | None = None
    first: Arm | None = None
    verified: Arm | None = None
    refined: Arm | None = None


# --- the arms ---------------------------------------------------------------------------------------------


def _arm_from(best: Candidate | None, candidates: int, calls: int = 0) -> Arm:
    if best is None:
        return Arm(candidates=candidates, model_calls=calls, violations=["no candidate"])
    verdict = best.verdict
    return Arm(
        feasible=verdict.feasible,
        cost=verdict.cost if verdict.feasible else None,
        generator=best.generator,
        candidates=candidates,
        model_calls=calls,
        violations=verdict.messages()[:5],
        routes=[list(route) for route in best.routes],
    )


def portfolio_arm(
    problem: Compiled, time_limit_s: float, generators: list[Generator] | None, until_feasible: bool
) -> Arm:
    """The portfolio as the product runs it (`generators=None`: its default choice); with `until_feasible`
    it is stopped, by its own cooperative stop, as soon as one candidate is verified feasible."""
    found = False

    def seen(candidate: Candidate) -> None:
        nonlocal found
        found = found or candidate.verdict.feasible

    result = solve(
        problem, time_limit_s, SolveCallbacks(on_candidate=seen), lambda: until_feasible and found, generators, SEED
    )
    return _arm_from(result.best, result.candidates)


def construction_arm(problem: Compiled) -> Arm:
    """The classical local search's first answer (app/solve/local_search/construct.py), before any descent."""
    from app.solve.local_search.construct import first_answer

    routes = first_answer(problem, SEED)
    verdict = verify(problem, routes)
    return Arm(
        feasible=verdict.feasible,
        cost=verdict.cost if verdict.feasible else None,
        generator="construction",
        candidates=1,
        violations=verdict.messages()[:5],
        routes=routes,
    )


class BuiltinSetup:
    """No model: the built-in interpreter and the classical portfolio."""

    interpreter = "built-in"
    first_generator = "construction heuristic"

    def read(self, turns: list[str]) -> Interpretation:
        return interpret(turns)

    def supports(self, problem: Compiled) -> bool:
        return True

    def first(self, problem: Compiled, time_limit_s: float) -> Arm:
        return construction_arm(problem)

    def solved(self, problem: Compiled, time_limit_s: float, until_feasible: bool) -> Arm:
        return portfolio_arm(problem, time_limit_s, None, until_feasible)


class LlmSetup:
    """A configured model: the LLM interpreter (built-in reading as cross-check and fallback) and the LLM
    route generator alone, with the product's rounds unless told otherwise. Every read and every arm gets its
    own client, hence its own LLM budget, as a run does in the product."""

    first_generator = "LLM route generator, first answer"

    def __init__(self, settings: Settings, rounds: tuple[int, int] | None = None) -> None:
        from app.llm.route_generator import LLMRouteGenerator

        product = LLMRouteGenerator(None)  # type: ignore[arg-type]  # only to read the product's rounds
        self.settings = settings
        self.rounds = rounds or (product.repair_rounds, product.improve_rounds)
        self.interpreter = f"LLM ({settings.llm_model})"
        self.calls = 0

    @contextmanager
    def _client(self) -> Iterator[Any]:
        from app.llm.client import make_client

        def count(*args: Any) -> None:
            self.calls += 1

        client = make_client(self.settings, logger=count)
        assert client is not None, "LlmSetup needs ROUTEWRIGHT_LLM_BASE_URL and ROUTEWRIGHT_LLM_MODEL"
        with client:
            yield client

    def read(self, turns: list[str]) -> Interpretation:
        from app.interpret.llm import interpret_with_llm

        builtin = interpret(turns)
        with self._client() as client:
            return interpret_with_llm(turns, None, client, builtin)

    def supports(self, problem: Compiled) -> bool:
        from app.llm.route_generator import LLMRouteGenerator

        return LLMRouteGenerator(None, *self.rounds).supports(problem)  # type: ignore[arg-type]  # no call made

    def _run(self, problem: Compiled, time_limit_s: float, rounds: tuple[int, int], until_feasible: bool) -> Arm:
        from app.llm.route_generator import LLMRouteGenerator

        before = self.calls
        with self._client() as client:
            arm = portfolio_arm(problem, time_limit_s, [LLMRouteGenerator(client, *rounds)], until_feasible)
        arm.model_calls = self.calls - before
        return arm

    def first(self, problem: Compiled, time_limit_s: float) -> Arm:
        """One round: the first answer, no violations sent back, no self-comparison."""
        return self._run(problem, time_limit_s, (1, 0), until_feasible=False)

    def solved(self, problem: Compiled, time_limit_s: float, until_feasible: bool) -> Arm:
        return self._run(problem, time_limit_s, self.rounds, until_feasible)


Setup = BuiltinSetup | LlmSetup


def configured_setup(settings: Settings | None = None) -> Setup:
    """The LLM setup when a model is configured (base URL and model), else the built-in one."""
    settings = settings or get_settings()
    return LlmSetup(settings) if settings.llm_base_url and settings.llm_model else BuiltinSetup()


# --- one case, every case -----------------------------------------------------------------------------


def run_case(case: dict[str, Any], setup: Setup, time_limit_s: float) -> CaseRecord:
    """Read the case, then run the three arms; a failure is this case's "error", never the run's."""
    category = case.get("category")
    record = CaseRecord(id=str(case.get("id")), category=category if isinstance(category, str) else None)
    try:
        reading = setup.read(turns_of(case))
    except Exception as exc:  # noqa: BLE001  one bad case must not stop the study
        log.exception("reading %s failed", record.id)
        record.message = f"interpreter error: {exc}"
        return record
    record.template, record.pathway, record.interpreter = reading.template, reading.pathway, reading.interpreter
    if reading.error is not None or reading.question is not None or reading.spec is None:
        record.status = "error" if reading.error is not None else "clarify"
        record.message = reading.error or reading.question
        return record
    try:
        problem = compile_spec(reading.spec)
        reasons = infeasibility_reasons(problem)
        if reasons:
            record.status, record.message = "infeasible", " ".join(reasons)
            return record
        if not setup.supports(problem):
            record.status, record.message = "unsupported", f"{setup.first_generator} does not take this problem"
            return record
        record.first = setup.first(problem, time_limit_s)
        record.verified = setup.solved(problem, time_limit_s, until_feasible=True)
        record.refined = setup.solved(problem, time_limit_s, until_feasible=False)
    except Exception as exc:  # noqa: BLE001
        log.exception("solving %s failed", record.id)
        record.message = f"solver error: {exc}"
        return record
    record.status = "run"
    return record


@dataclass
class Ablation:
    """The study: its configuration and one record per case."""

    cases: str
    interpreter: str
    first_generator: str
    generator: str
    time_limit_s: float
    elapsed_s: float
    records: list[CaseRecord]
    rounds: tuple[int, int] | None = None


def run_ablation(
    path: str | Path, time_limit_s: float = 2.0, setup: Setup | None = None, settings: Settings | None = None
) -> Ablation:
    """Every case of `path` through the configured (or given) setup."""
    setup = setup or configured_setup(settings)
    started = time.monotonic()
    records = []
    for case in read_cases(Path(path)):
        record = run_case(case, setup, time_limit_s)
        records.append(record)
        log.info("%s: %s (%.1f s so far)", record.id, record.status, time.monotonic() - started)
    llm = isinstance(setup, LlmSetup)
    return Ablation(
        cases=Path(path).name,
        interpreter=setup.interpreter,
        first_generator=setup.first_generator,
        generator="LLM route generator" if llm else "classical portfolio",
        time_limit_s=time_limit_s,
        elapsed_s=time.monotonic() - started,
        records=records,
        rounds=setup.rounds if isinstance(setup, LlmSetup) else None,
    )


# --- the measures -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Measures:
    """Table 1's measures over a group of runs.

    `valid_first`/`valid_verified` count runs whose `first`/`refined` answer is verified feasible. Costs are
    averaged over the `costed` runs that have a feasible answer both without iteration (`verified`) and with
    it (`refined`); `improved` counts those whose refined cost is lower."""

    runs: int
    valid_first: int
    valid_verified: int
    costed: int
    cost_without: float | None
    cost_with: float | None
    improved: int

    @property
    def reduction(self) -> float | None:
        """The reduction of the average cost, (without - with) / without: how the paper's column follows
        from its two averages (287.87 -> 272.66 is its 5.28 %)."""
        if self.cost_without is None or self.cost_with is None or self.cost_without == 0:
            return None
        return (self.cost_without - self.cost_with) / self.cost_without


def _lower(a: float, b: float) -> bool:
    return a < b - 1e-9 * max(1.0, abs(b))


def measure(records: list[CaseRecord]) -> Measures:
    """The measures of the records that ran (status "run")."""
    arms = [(r.first, r.verified, r.refined) for r in records if r.status == "run"]
    runs = [(a, b, c) for a, b, c in arms if a is not None and b is not None and c is not None]
    pairs = [(b.cost, c.cost) for _, b, c in runs if b.cost is not None and c.cost is not None]
    return Measures(
        runs=len(runs),
        valid_first=sum(1 for a, _, _ in runs if a.feasible),
        valid_verified=sum(1 for _, _, c in runs if c.feasible),
        costed=len(pairs),
        cost_without=sum(a for a, _ in pairs) / len(pairs) if pairs else None,
        cost_with=sum(b for _, b in pairs) / len(pairs) if pairs else None,
        improved=sum(1 for a, b in pairs if _lower(b, a)),
    )


def by_category(record: CaseRecord) -> str:
    """The case's own category, else what it was read as."""
    return record.category or by_template(record)


def by_template(record: CaseRecord) -> str:
    """The template it was matched to, or "formulated" (the paper's problem types: 1-3 are templates, 4 is
    what the model formulates itself), whichever template a formulated spec is closest to."""
    if record.pathway == "formulated":
        return "formulated"
    return record.template or "(not read)"


def first_answer_costs(records: list[CaseRecord]) -> tuple[int, float | None, float | None]:
    """(runs, mean cost of the first answer, mean final cost) over the runs whose first answer was already
    feasible: what the whole verified search adds to a generator's one-shot answer (not in Table 1)."""
    pairs = [
        (r.first.cost, r.refined.cost)
        for r in records
        if r.status == "run" and r.first and r.refined and r.first.cost is not None and r.refined.cost is not None
    ]
    if not pairs:
        return 0, None, None
    return len(pairs), sum(a for a, _ in pairs) / len(pairs), sum(b for _, b in pairs) / len(pairs)


def grouped(records: list[CaseRecord], key: Callable[[CaseRecord], str]) -> dict[str, Measures]:
    """Measures per group, in name order, of the groups with at least one run."""
    groups: dict[str, list[CaseRecord]] = defaultdict(list)
    for record in records:
        if record.status == "run":
            groups[key(record)].append(record)
    return {name: measure(groups[name]) for name in sorted(groups)}


def write_records(records: list[CaseRecord], out: Path) -> None:
    """One JSON line per case, every arm included, for a reader who wants more than the tables."""
    with out.open("w", encoding="utf-8") as sink:
        for record in records:
            sink.write(json.dumps(asdict(record)) + "\n")
