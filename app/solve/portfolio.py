"""The portfolio: prove infeasibility or pick generators, share the time, judge every proposal.

Generators only propose; every proposal goes through the verifier, and the verdict alone decides what
is best. Exact generators run first on small problems: a verified proof ends the solve at once.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from app.problem.constraints import OnePerGroup, VisitExactly, _num
from app.problem.spec import Objective
from app.solve import bounds, parallel, tour_native
from app.solve.exact import ExactGenerator
from app.solve.local_search import LocalSearchGenerator
from app.solve.milp_tsp import MilpTSPGenerator
from app.solve.ortools_engine import ORToolsGenerator
from app.solve.pyvrp_engine import PyVRPGenerator
from app.solve.tsp_engine import TSPGenerator
from app.solve.types import Budget, Candidate, Generator, Proposal, SolveCallbacks
from app.verify import Compiled, verify
from app.verify.prover import infeasibility_reasons

PROGRESS_EVERY_S = 0.25
FIRST_SHARE = 0.6  # at most this part of the remaining time for a generator that is not the last


@dataclass
class SolveResult:
    """What a solve found: the best candidate (feasible if any was), whether it is proven optimal, and
    how the best feasible cost fell over time."""

    best: Candidate | None = None
    candidates: int = 0
    optimal: bool = False
    lower_bound: float | None = None
    cost_history: list[dict[str, Any]] = field(default_factory=list)
    cancelled: bool = False
    infeasible_reason: str | None = None
    problem: Compiled | None = field(default=None, repr=False)

    def unassigned_reason(self, stop: str) -> str:
        """Why a stop was left out of the best answer, in words."""
        problem = self.problem
        if problem is None or stop not in problem.index_of:
            return f"{stop} was not visited."
        visited = set()
        if self.best is not None:
            visited = {s for route in self.best.routes for s in route}
        spec = problem.spec
        why = []
        prize = spec.locations[problem.index_of[stop]].prize
        if prize is not None:
            if spec.objective is Objective.total_distance:
                why.append(
                    f"{stop} is optional; leaving it out costs its prize of {_num(prize)}, less than visiting "
                    "it would add."
                )
            else:
                why.append(f"{stop} is optional, and the objective ({spec.objective.value}) does not count prizes.")
        for c in spec.constraints:
            if isinstance(c, VisitExactly):
                why.append(
                    f"Exactly {c.k} of the {len(problem.stops)} stops are to be visited, and {stop} is not among "
                    "the chosen ones."
                )
            elif isinstance(c, OnePerGroup):
                for group in c.groups:
                    if stop in group:
                        chosen = [s for s in group if s in visited]
                        if chosen:
                            why.append(
                                f"{stop} shares a group with {', '.join(chosen)}, which is visited instead; "
                                "exactly one stop per group is."
                            )
                        else:
                            why.append(f"{stop} is in a group of which exactly one stop is to be visited.")
        if not why:
            if self.best is not None and not self.best.verdict.feasible:
                return f"{stop} is not visited in the best answer found, which breaks rules (see violations)."
            return f"{stop} was not visited."
        return " ".join(why)


# Measured (docs/benchmarks.md): the TSP engine and PyVRP beat our local search by far on what they take,
# so they keep most of the time; OR-Tools is weaker than the local search on CVRP/VRPTW, so it gets half
# and the local search improves on its best.
ENGINE_SHARE = {"tsp": 0.9, "ortools": 0.5, "milp": 1.0, "llm": 0.5}
# PyVRP keeps all the time once a feasible answer is in hand (the local search after it improved one answer
# in nine benchmark runs at 1 s, by 0.014 %, while the 10 % it took is worth more to PyVRP); with none by this
# share of its time it stops and the local search, which builds differently, gets the rest.
ENGINE_SHARE_UNTIL_FEASIBLE = {"pyvrp": 0.9}
TSP_SHARE_BEFORE_PROOF = 0.3  # the TSP engine finds the optimum fast; the MILP needs the rest to prove it
TSP_BEFORE_PROOF_MAX_S = 0.5  # the C loop reaches the optimum of 200 stops in well under this: the proof comes
# sooner (eil51 proven in 1.5 s at a 5 s limit when the TSP engine kept its whole share)
LOCAL_SEARCH_MAX_AFTER_ENGINE = 1500
# Measured on 1,200 stops in 3 fixed non-empty routes: OR-Tools found no first solution in its 0.5 s of a 1 s
# limit, and at 5 s it improved the local search's answer by 0.04 % while the local search alone went 2 %
# further in that time; so past this size OR-Tools is left out.
ORTOOLS_MAX_STOPS = 300
BOUND_SHARE, BOUND_MAX_S = 0.05, 0.5  # of the limit, for a lower bound where nothing else proves or bounds
MILP_MAX_STOPS = 200  # beyond this a proof rarely finishes in seconds and the TSP engine needs the time


def default_generators(problem: Compiled, seed: int = 0, twinned: bool = False) -> list[Generator]:
    """Generators by capability: the exact DP when it applies (it runs first: a proof ends the solve),
    then the strongest engine that supports the spec (a plain tour: the TSP engine; what PyVRP models:
    PyVRP; else OR-Tools), then the local search, which takes every kind, with the rest of the time.
    `twinned`: a twin will search the whole fleet beside PyVRP, so PyVRP itself searches with one spare
    vehicle (app/solve/pyvrp_engine.py, with_spare_one)."""
    gens: list[Generator] = []
    exact = ExactGenerator()
    if exact.supports(problem):
        gens.append(exact)
    engines: tuple[Generator, ...] = (
        TSPGenerator(seed=seed),
        PyVRPGenerator(seed=seed, spare_fleet=twinned),
        ORToolsGenerator(),
    )
    engine = next((e for e in engines if e.supports(problem)), None)
    if engine is not None and engine.name == "ortools" and len(problem.stops) > ORTOOLS_MAX_STOPS:
        engine = None  # the local search alone does better there (below)
    if engine is not None:
        gens.append(engine)
    milp = MilpTSPGenerator(max_stops=MILP_MAX_STOPS)
    if milp.supports(problem):  # a plain closed tour: prove the TSP engine's tour optimal
        gens.append(milp)
    # The local search takes every kind, so it follows an engine to improve on its answer; after the TSP
    # engine it has nothing to add (its moves are a subset), and past LOCAL_SEARCH_MAX_AFTER_ENGINE stops
    # its set-up alone (Python rows of the matrix) costs seconds that the engine would use better.
    if engine is None or (engine.name != "tsp" and len(problem.stops) <= LOCAL_SEARCH_MAX_AFTER_ENGINE):
        gens.append(LocalSearchGenerator(seed=seed))
    return gens


def solve(
    problem: Compiled,
    time_limit_s: float,
    callbacks: SolveCallbacks,
    should_stop: Callable[[], bool],
    generators: list[Generator] | None = None,
    seed: int = 0,
    twins: bool | None = None,
) -> SolveResult:
    """Run the portfolio within `time_limit_s`; stop early on a verified proof or when asked to.

    `generators` replaces the default choice (tests, benchmarks); `seed` makes the searches repeatable
    up to how far they get in the time. `twins`: run a second seed of PyVRP or the TSP engine on another
    core (app/solve/parallel.py); by default when more than one search may run at once and the generators
    are the default choice."""
    if twins is None:
        twins = generators is None and parallel.processes() >= 2
    chosen = generators if generators is not None else default_generators(problem, seed, twinned=twins)
    return _Run(problem, time_limit_s, callbacks, should_stop, seed=seed, twins=twins).go(chosen)


class _Run:
    def __init__(
        self,
        problem: Compiled,
        limit: float,
        callbacks: SolveCallbacks,
        should_stop: Callable[[], bool],
        seed: int = 0,
        twins: bool = False,
    ):
        self.problem = problem
        self.seed = seed
        self.twins = twins
        self.limit = limit
        self.callbacks = callbacks
        self.should_stop = should_stop
        self.started = time.monotonic()
        self.result = SolveResult(problem=problem)
        self.best_feasible: Candidate | None = None
        self.incumbents: list[Candidate] = []
        self.last_progress = 0.0

    def elapsed(self) -> float:
        return time.monotonic() - self.started

    def go(self, generators: list[Generator]) -> SolveResult:
        result = self.result
        reasons = infeasibility_reasons(self.problem)
        if reasons:
            result.infeasible_reason = " ".join(reasons)
            self._progress(final=True)
            return result
        reserve = self._bound_reserve(generators)
        for number, gen in enumerate(generators):
            if self.should_stop():
                result.cancelled = True
                break
            remaining = self.limit - reserve - self.elapsed()
            if remaining <= 0:
                break
            if not gen.supports(self.problem):
                continue
            last = number == len(generators) - 1
            # time an early generator leaves unused passes on
            share = 1.0 if last else ENGINE_SHARE.get(gen.name, FIRST_SHARE)
            if gen.name == "tsp" and any(g.name == "milp" for g in generators[number + 1 :]):
                share = min(TSP_SHARE_BEFORE_PROOF, TSP_BEFORE_PROOF_MAX_S / remaining)
            if not last and gen.name in ENGINE_SHARE_UNTIL_FEASIBLE:
                budget = self._until_feasible(remaining, ENGINE_SHARE_UNTIL_FEASIBLE[gen.name])
            else:
                budget = Budget(time_limit_s=remaining * share, should_stop=self.should_stop)
            done = False
            proposals = gen.generate(self.problem, budget, list(self.incumbents))
            if gen.name in parallel.TWINNED and self.twins:
                proposals = parallel.with_twin(gen.name, proposals, self.problem.spec, budget, self.seed)
            for proposal in proposals:
                done = self._take(proposal)
                if self.should_stop():
                    result.cancelled = True
                    done = True
                if done:
                    break
            close = getattr(proposals, "close", None)
            if close is not None:  # a generator left early: its cleanup (a twin's child) runs now
                close()
            if done:
                break
        if not result.cancelled and self.should_stop():
            result.cancelled = True
        if reserve > 0 and not result.optimal and not result.cancelled and self.best_feasible is not None:
            self._bound()
        self._progress(final=True)
        return result

    def _until_feasible(self, seconds: float, share: float) -> Budget:
        """All of `seconds`, but stopping at `share` of them while there is still no feasible answer."""
        give_up = time.monotonic() + share * seconds
        return Budget(
            time_limit_s=seconds,
            should_stop=lambda: self.should_stop() or (self.best_feasible is None and time.monotonic() >= give_up),
        )

    def _bound_reserve(self, generators: list[Generator]) -> float:
        """Time kept back for a lower bound (app/solve/bounds.py) where no generator brings a proof or a bound
        of its own (the DP proves small problems; the MILP bounds plain tours up to MILP_MAX_STOPS; the TSP
        engine's C loop bounds every plain tour by the Held-Karp penalties it chooses candidates by)."""
        bounding = {"exact", "milp"} | ({"tsp"} if tour_native.available() is not None else set())
        if any(g.name in bounding and g.supports(self.problem) for g in generators):
            return 0.0
        return min(BOUND_SHARE * self.limit, BOUND_MAX_S) if bounds.applies(self.problem) else 0.0

    def _bound(self) -> None:
        assert self.best_feasible is not None
        found = bounds.lower_bound(self.problem, max(0.0, self.limit - self.elapsed()))
        if found is not None:
            bound = min(found, self.best_feasible.verdict.cost)
            self.result.lower_bound = max(self.result.lower_bound or -math.inf, bound)

    def _take(self, proposal: Proposal) -> bool:
        """Verify one proposal, tell the observers; True when a verified proof ends the solve."""
        result = self.result
        verdict = verify(self.problem, proposal.routes)
        proven = proposal.proven_optimal and verdict.feasible
        candidate = Candidate(
            routes=[list(r) for r in proposal.routes],
            generator=proposal.generator,
            iteration=proposal.iteration,
            elapsed_s=self.elapsed(),
            verdict=verdict,
            proven_optimal=proven,
            lower_bound=proposal.lower_bound if verdict.feasible else None,
        )
        result.candidates += 1
        self.callbacks.on_candidate(candidate)
        improved = False
        if verdict.feasible:
            self.incumbents.append(candidate)
            if self.best_feasible is None or verdict.cost < self.best_feasible.verdict.cost - _tol(verdict.cost):
                self.best_feasible = candidate
                result.best = candidate
                improved = True
                result.cost_history.append(
                    {"t": round(candidate.elapsed_s, 6), "iteration": result.candidates, "best_cost": verdict.cost}
                )
                self.callbacks.on_best(candidate)
        elif self.best_feasible is None and _less_broken(candidate, result.best):
            result.best = candidate
        if verdict.feasible and proposal.lower_bound is not None and self.best_feasible is not None:
            bound = min(proposal.lower_bound, self.best_feasible.verdict.cost)
            result.lower_bound = max(result.lower_bound or -math.inf, bound)
        if proven and self.best_feasible is not None:
            result.lower_bound = max(result.lower_bound or -math.inf, verdict.cost)
            if math.isclose(verdict.cost, self.best_feasible.verdict.cost, rel_tol=1e-9, abs_tol=1e-9):
                result.optimal = True
                if not improved:
                    result.best = self.best_feasible
        self._progress()
        return result.optimal

    def _progress(self, final: bool = False) -> None:
        now = self.elapsed()
        if not final and now - self.last_progress < PROGRESS_EVERY_S:
            return
        self.last_progress = now
        best = self.best_feasible.verdict.cost if self.best_feasible is not None else None
        self.callbacks.on_progress(self.result.candidates, best, now)


def _tol(cost: float) -> float:
    return 1e-9 * max(1.0, abs(cost))


def _less_broken(candidate: Candidate, incumbent: Candidate | None) -> bool:
    if incumbent is None:
        return True
    a, b = candidate.verdict, incumbent.verdict
    return (len(a.violations), a.cost) < (len(b.violations), b.cost)
