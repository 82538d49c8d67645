"""The study: each generator on each request of the set, measured as the paper measures its LLM.

Per generator, one run per request, and from its stream of verified candidates:

- `first`: the first candidate it proposed, only judged (validity *without verification*: nothing the
  verifier says reaches the generator before it);
- `first_feasible`: the first candidate the verifier found feasible (the paper's *without iteration*);
- `final`: the best verified answer at the end (*with iteration*; its feasibility is validity *with
  verification*).

The generators: the construction heuristic of the local search alone (one shot: its answer is all three);
the portfolio with the exact DP switched off; the portfolio as shipped (its default choice, twins as the
product runs them); and the LLM route generator alone when a model is configured, else "not measured".
Where the exact DP takes no part (it supports none of the request's shape), the portfolio as shipped chooses
the very same generators as without it, so its run is shared rather than repeated, and the record says so.
"""

from __future__ import annotations

import copy
import json
import logging
import time
from collections import defaultdict
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from app.config import Settings, get_settings
from app.eval.ablation import SEED, construction_arm
from app.eval.study.problems import TYPES
from app.eval.study.reference import Reference, problem_of, read_set
from app.solve import parallel
from app.solve.portfolio import default_generators, solve
from app.solve.types import Candidate, Generator, SolveCallbacks
from app.verify import Compiled, compile_spec

log = logging.getLogger("app.eval.study")

GENERATORS = ("construction", "portfolio_no_dp", "portfolio", "llm", "llm_population", "llm_hybrid")
LLM_GENERATORS = ("llm", "llm_population", "llm_hybrid")
GENERATOR_NAMES = {
    "construction": "construction heuristic",
    "portfolio_no_dp": "portfolio without the exact DP",
    "portfolio": "portfolio as shipped",
    "llm": "LLM route generator",
    "llm_population": "LLM population refinement",
    "llm_hybrid": "portfolio, then LLM population from its incumbent",
}


@dataclass
class Answer:
    """One answer as the verifier judged it, and when it came (seconds into the run)."""

    feasible: bool
    cost: float | None
    generator: str | None
    elapsed_s: float = 0.0
    violations: list[str] = field(default_factory=list)


@dataclass
class Attempt:
    """One generator on one request. `status`: "run", "not measured" (no model configured) or "unsupported"
    (the generator does not take the request); `shared` names the generator whose run this one is."""

    generator: str
    status: str = "run"
    first: Answer | None = None
    first_feasible: Answer | None = None
    final: Answer | None = None
    candidates: int = 0
    model_calls: int = 0
    shared: str | None = None
    note: str | None = None
    # the hybrid: did a model's candidate ever beat the best the solvers had found before it?
    model_improved: bool | None = None


@dataclass
class StudyRecord:
    """One request: its best known answer and every generator's attempt."""

    id: str
    kind: str
    stops: int
    seed: int
    best_cost: float
    proven: bool
    attempts: dict[str, Attempt]


def _answer(candidate: Candidate | None) -> Answer | None:
    if candidate is None:
        return None
    verdict = candidate.verdict
    return Answer(
        feasible=verdict.feasible,
        cost=verdict.cost if verdict.feasible else None,
        generator=candidate.generator,
        elapsed_s=round(candidate.elapsed_s, 3),
        violations=verdict.messages()[:3],
    )


def run_attempt(
    name: str, problem: Compiled, time_limit_s: float, generators: list[Generator] | None, twins: bool
) -> Attempt:
    """One portfolio run over `generators` (None: its default choice), every candidate watched."""
    seen: list[Candidate] = []
    result = solve(
        problem, time_limit_s, SolveCallbacks(on_candidate=seen.append), lambda: False, generators, SEED, twins
    )
    return Attempt(
        generator=name,
        first=_answer(seen[0] if seen else None),
        first_feasible=_answer(next((c for c in seen if c.verdict.feasible), None)),
        final=_answer(result.best),
        candidates=result.candidates,
        model_improved=model_improved(seen) if name == "llm_hybrid" else None,
    )


def model_improved(seen: list[Candidate], model: str = "llm_population") -> bool | None:
    """Whether a `model` candidate beat every feasible candidate before it that another generator proposed
    (None when the model proposed nothing after one): whether the hybrid ever helps."""
    best: Candidate | None = None
    asked = False
    for candidate in seen:
        if candidate.generator == model and best is not None:
            asked = True
            if candidate.verdict.feasible and candidate.verdict.better_than(best.verdict):
                return True
        if candidate.verdict.feasible and candidate.generator != model:
            if best is None or candidate.verdict.better_than(best.verdict):
                best = candidate
    return False if asked else None


def construction_attempt(problem: Compiled) -> Attempt:
    """The construction heuristic alone: one answer, judged; it has no iteration."""
    arm = construction_arm(problem)
    answer = Answer(arm.feasible, arm.cost, arm.generator, 0.0, arm.violations[:3])
    return Attempt(
        generator="construction",
        first=answer,
        first_feasible=answer if answer.feasible else None,
        final=answer,
        candidates=1,
        note="one shot: no iteration",
    )


@dataclass(frozen=True)
class PopulationSettings:
    """The population refinement's parameters, as the study ran it (stated in the doc)."""

    population: int = 4
    rounds: int = 3
    shown: int = 3
    temperature: float = 0.7


class LlmRunner:
    """The model's rows: the LLM route generator alone with the product's rounds; the population refinement
    alone; and the hybrid, the portfolio as shipped followed by the population bred from its incumbent. Each
    run has a client (and LLM budget) of its own."""

    def __init__(self, settings: Settings, population: PopulationSettings | None = None) -> None:
        from app.llm.route_generator import LLMRouteGenerator

        product = LLMRouteGenerator(None)  # type: ignore[arg-type]  # only to read the product's rounds
        self.settings = settings
        self.rounds = (product.repair_rounds, product.improve_rounds)
        self.population = population or PopulationSettings()
        self.model = settings.llm_model
        self.calls = 0

    @contextmanager
    def _generator(self, kind: str) -> Iterator[Generator]:
        from app.llm.client import make_client
        from app.llm.population import LLMPopulationGenerator
        from app.llm.route_generator import LLMRouteGenerator

        def count(*args: Any) -> None:
            self.calls += 1

        client = make_client(self.settings, logger=count)
        assert client is not None, "LlmRunner needs ROUTEWRIGHT_LLM_BASE_URL and ROUTEWRIGHT_LLM_MODEL"
        p = self.population
        with client:
            if kind == "llm":
                yield LLMRouteGenerator(client, *self.rounds)
            else:
                yield LLMPopulationGenerator(
                    client, p.population, p.rounds, p.shown, p.temperature, from_incumbent=kind == "llm_hybrid"
                )

    def attempt(self, problem: Compiled, time_limit_s: float, kind: str = "llm") -> Attempt:
        before = self.calls
        with self._generator(kind) as generator:
            if not generator.supports(problem):
                return Attempt(kind, status="unsupported", note="more stops than the generator takes")
            if kind == "llm_hybrid":
                twins = parallel.processes() >= 2
                chosen = [*default_generators(problem, SEED, twinned=twins), generator]
                attempt = run_attempt(kind, problem, time_limit_s, chosen, twins)
            else:
                attempt = run_attempt(kind, problem, time_limit_s, [generator], twins=False)
        attempt.model_calls = self.calls - before
        return attempt


def configured_llm(settings: Settings | None = None) -> LlmRunner | None:
    """The LLM runner when a model is configured (base URL and model), else None: its rows are "not measured"."""
    settings = settings or get_settings()
    return LlmRunner(settings) if settings.llm_base_url and settings.llm_model else None


def run_request(reference: Reference, time_limit_s: float, llm: LlmRunner | None) -> StudyRecord:
    """Every generator on one request of the set."""
    problem = compile_spec(problem_of(reference).spec)
    twins = parallel.processes() >= 2
    attempts = {"construction": construction_attempt(problem)}
    shipped = default_generators(problem, SEED, twinned=twins)
    no_dp = [g for g in default_generators(problem, SEED, twinned=twins) if g.name != "exact"]
    attempts["portfolio_no_dp"] = run_attempt("portfolio_no_dp", problem, time_limit_s, no_dp, twins)
    if [g.name for g in shipped] == [g.name for g in no_dp]:
        shared = copy.deepcopy(attempts["portfolio_no_dp"])
        shared.generator, shared.shared = "portfolio", "portfolio_no_dp"
        attempts["portfolio"] = shared
    else:
        attempts["portfolio"] = run_attempt("portfolio", problem, time_limit_s, None, twins)
    for kind in LLM_GENERATORS:
        if llm is None:
            attempts[kind] = Attempt(kind, status="not measured", note="no model is configured")
        else:
            attempts[kind] = llm.attempt(problem, time_limit_s, kind)
    return StudyRecord(
        id=reference.id,
        kind=reference.kind,
        stops=reference.stops,
        seed=reference.seed,
        best_cost=reference.best_cost,
        proven=reference.proven,
        attempts=attempts,
    )


def _revive(attempt: Attempt) -> Attempt:
    """An Attempt rebuilt from asdict's plain dicts (its answers are dicts after the copy)."""
    for name in ("first", "first_feasible", "final"):
        value = getattr(attempt, name)
        if isinstance(value, dict):
            setattr(attempt, name, Answer(**value))
    return attempt


@dataclass
class Study:
    """The whole study: its configuration and one record per request."""

    set_file: str
    time_limit_s: float
    elapsed_s: float
    records: list[StudyRecord]
    model: str | None = None
    rounds: tuple[int, int] | None = None
    population: PopulationSettings | None = None
    references: list[Reference] = field(default_factory=list)


def run_study(
    set_file: Path, time_limit_s: float = 2.0, llm: LlmRunner | None = None, settings: Settings | None = None
) -> Study:
    """Every request of the set file through every generator; the LLM's when a model is configured."""
    llm = llm if llm is not None else configured_llm(settings)
    references = read_set(set_file)
    if not references:
        raise FileNotFoundError(f"{set_file} holds no study set: make it with `python -m app eval --study-set`")
    started = time.monotonic()
    records = []
    for reference in references:
        records.append(run_request(reference, time_limit_s, llm))
        log.info("%s done (%.1f s so far)", reference.id, time.monotonic() - started)
    return Study(
        set_file=set_file.name,
        time_limit_s=time_limit_s,
        elapsed_s=time.monotonic() - started,
        records=records,
        model=llm.model if llm is not None else None,
        rounds=llm.rounds if llm is not None else None,
        population=llm.population if llm is not None else None,
        references=references,
    )


# --- the measures -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Measures:
    """The study's measures over a group of attempts that ran.

    Costs are averaged over the `costed` attempts with both a first feasible and a final answer; the
    reduction is (first feasible - final) / first feasible of those means, as the paper's column follows
    from its two averages; `improved` counts the attempts whose final cost is lower; the gap is the mean of
    (final - best known) / best known over the attempts with a feasible final answer."""

    runs: int
    valid_first: int
    valid_verified: int
    costed: int
    cost_first_feasible: float | None
    cost_final: float | None
    improved: int
    gap: float | None
    gap_first: float | None = None  # the same for the first feasible answer

    @property
    def reduction(self) -> float | None:
        if self.cost_first_feasible is None or self.cost_final is None or self.cost_first_feasible == 0:
            return None
        return (self.cost_first_feasible - self.cost_final) / self.cost_first_feasible


def _lower(a: float, b: float) -> bool:
    return a < b - 1e-9 * max(1.0, abs(b))


def measure(pairs: list[tuple[Attempt, float]]) -> Measures:
    """The measures of (attempt, best known cost) pairs; only attempts that ran count."""
    ran = [(a, best) for a, best in pairs if a.status == "run"]
    costed = [
        (a.first_feasible.cost, a.final.cost)
        for a, _ in ran
        if a.first_feasible is not None
        and a.final is not None
        and a.first_feasible.cost is not None
        and a.final.cost is not None
    ]
    gaps = [(a.final.cost - best) / best for a, best in ran if a.final and a.final.cost is not None and best]
    firsts = [
        (a.first_feasible.cost - best) / best
        for a, best in ran
        if a.first_feasible and a.first_feasible.cost is not None and best
    ]
    return Measures(
        runs=len(ran),
        valid_first=sum(1 for a, _ in ran if a.first is not None and a.first.feasible),
        valid_verified=sum(1 for a, _ in ran if a.final is not None and a.final.feasible),
        costed=len(costed),
        cost_first_feasible=sum(x for x, _ in costed) / len(costed) if costed else None,
        cost_final=sum(y for _, y in costed) / len(costed) if costed else None,
        improved=sum(1 for x, y in costed if _lower(y, x)),
        gap=sum(gaps) / len(gaps) if gaps else None,
        gap_first=sum(firsts) / len(firsts) if firsts else None,
    )


def cells(study: Study) -> dict[tuple[str, str, int], list[tuple[Attempt, float]]]:
    """(generator, problem type, stops) -> its attempts with their best known costs, in table order."""
    found: dict[tuple[str, str, int], list[tuple[Attempt, float]]] = defaultdict(list)
    for record in study.records:
        for name, attempt in record.attempts.items():
            found[(name, record.kind, record.stops)].append((attempt, record.best_cost))
    order = {name: i for i, name in enumerate(GENERATORS)}
    kinds = {kind: i for i, kind in enumerate(TYPES)}
    return dict(sorted(found.items(), key=lambda item: (order[item[0][0]], kinds[item[0][1]], item[0][2])))


def by_size(study: Study, generator: str) -> dict[int, Measures]:
    """One generator's measures per size, over every problem type: what the figures draw."""
    found: dict[int, list[tuple[Attempt, float]]] = defaultdict(list)
    for record in study.records:
        found[record.stops].append((record.attempts[generator], record.best_cost))
    return {stops: measure(found[stops]) for stops in sorted(found)}


def write_records(study: Study, out: Path) -> None:
    """One JSON line per request, every attempt included."""
    with out.open("w", encoding="utf-8") as sink:
        for record in study.records:
            sink.write(json.dumps(asdict(record)) + "\n")
