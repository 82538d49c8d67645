"""The portfolio: prove infeasibility or pick generators, share the time, judge every proposal.

Generators only propose; every proposal goes through the verifier, and the verdict alone decides what
is best. Exact generators run first on small problems: a verified proof ends the solve at once. Which
generators run comes from the registry (app/solve/registry.py); how much time each gets, and whether a
twin runs beside it, from what it declares (`Traits`, app/solve/types.py).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

from app.problem.constraints import OnePerGroup, VisitExactly, _num
from app.problem.spec import Objective
from app.solve import bounds, parallel, registry
from app.solve.registry import Role
from app.solve.types import Budget, Candidate, Generator, Proposal, SolveCallbacks, traits_of
from app.verify import Compiled, verify
from app.verify.prover import infeasibility_reasons, unserved_reason

registry.import_all()  # the engines load with the portfolio, not inside a solve's time

PROGRESS_EVERY_S = 0.25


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
        if problem.fleet is not None:
            return unserved_reason(problem, stop)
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


BOUND_SHARE, BOUND_MAX_S = 0.05, 0.5  # of the limit, for a lower bound where nothing else proves or bounds
# and besides, for the route bound (bounds.route_bound_applies), from limits where its share reaches
# ROUTE_BOUND_MIN_S: it needs 0.3-1.7 CPU-s on the 100-stop benchmarks (docs/benchmarks.md), a quarter of a core
# or less under load, and passes on what it leaves
ROUTE_BOUND_SHARE, ROUTE_BOUND_MAX_S, ROUTE_BOUND_MIN_S = 0.4, 2.5, 0.75
# in a twin's child the route bound's time comes out of the second search only, so it may take more
TWIN_ROUTE_BOUND_SHARE, TWIN_ROUTE_BOUND_MAX_S = 0.6, 4.0


def default_generators(problem: Compiled, seed: int = 0, twinned: bool = False) -> list[Generator]:
    """Generators by capability, from the registry (app/solve/registry.py): the FIRST ones that apply (the
    exact DP: a proof ends the solve), then the first ENGINE that supports the spec (a plain tour: the TSP
    engine; what PyVRP models: PyVRP; else OR-Tools) unless the spec is over the engine's `most_stops`, then
    the PROVERs that apply (the MILP: it proves the TSP engine's tour optimal), then the LAST, which takes
    every kind: alone, or after an engine that it may improve on (`last_improves`) up to its
    `most_stops_after_engine`. `twinned`: a twin will search beside the engine (PyVRP then searches with one
    spare vehicle itself, app/solve/pyvrp_engine.py, with_spare_one)."""
    gens = [g for g in (e.make(seed, twinned) for e in registry.of_role(Role.FIRST)) if g.supports(problem)]
    engine = next(
        (g for g in (e.make(seed, twinned) for e in registry.of_role(Role.ENGINE)) if g.supports(problem)), None
    )
    if engine is not None:
        most = traits_of(engine).most_stops
        if most is not None and len(problem.stops) > most:
            engine = None  # the last generator alone does better there
    if engine is not None:
        gens.append(engine)
    gens += [g for g in (e.make(seed, twinned) for e in registry.of_role(Role.PROVER)) if g.supports(problem)]
    for last in (e.make(seed, twinned) for e in registry.of_role(Role.LAST)):
        most = traits_of(last).most_stops_after_engine
        if engine is None or (traits_of(engine).last_improves and (most is None or len(problem.stops) <= most)):
            gens.append(last)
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
        self.found_bound: float | None = None  # computed here
        self.twin_bound: float | None = None  # the route bound, from the twin's child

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
        route_s = self._route_share() if reserve > 0.0 else 0.0
        bounded = reserve <= 0.0  # the bound runs first, before the first search that runs (beside its twin)
        warm_after = False
        for number, gen in enumerate(generators):
            if self.should_stop():
                result.cancelled = True
                break
            if not gen.supports(self.problem):
                continue
            traits = traits_of(gen)
            twinned = traits.twin and self.twins
            if twinned and not parallel.starts_in_time(self.limit - self.elapsed()):
                twinned, warm_after = False, True  # a fresh child would only import; one is started after
            if not bounded and not twinned:
                self._bound(reserve, route_s)
                bounded = True
            remaining = self.limit - self.elapsed()
            if remaining <= 0:
                break
            last = number == len(generators) - 1
            # time an early generator leaves unused passes on
            share = 1.0 if last else traits.share
            before_proof = traits.share_before_proof
            if before_proof is not None and any(traits_of(g).proves for g in generators[number + 1 :]):
                share = min(before_proof[0], before_proof[1] / remaining)
            if not last and traits.share_until_feasible is not None:
                budget = self._until_feasible(remaining, traits.share_until_feasible)
            else:
                budget = Budget(time_limit_s=remaining * share, should_stop=self.should_stop)
            done = False
            proposals = gen.generate(self.problem, budget, list(self.incumbents))
            if twinned:
                first, twin_bound_s = None, 0.0
                if not bounded and route_s > 0.0 and self._twin_bounds(budget, route_s):
                    # the trees here once the twin has started; the route bound in the twin, before its search
                    twin_bound_s = min(TWIN_ROUTE_BOUND_SHARE * self.limit, TWIN_ROUTE_BOUND_MAX_S)
                    first, bounded = partial(self._bound, reserve - route_s, 0.0), True
                elif not bounded:  # the whole bound here, the twin searching meanwhile
                    first, bounded = partial(self._bound, reserve, route_s), True
                proposals = parallel.with_twin(
                    gen.name, proposals, self.problem.spec, budget, self.seed, first, twin_bound_s, self._twin_bound
                )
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
        self._state_bound()
        self._progress(final=True)
        if warm_after:
            parallel.keep_warm()  # the next solve of this process then twins at once
        return result

    def _until_feasible(self, seconds: float, share: float) -> Budget:
        """All of `seconds`, but stopping at `share` of them while there is still no feasible answer."""
        give_up = time.monotonic() + share * seconds
        return Budget(
            time_limit_s=seconds,
            should_stop=lambda: self.should_stop() or (self.best_feasible is None and time.monotonic() >= give_up),
        )

    def _bound_reserve(self, generators: list[Generator]) -> float:
        """Time for a lower bound (app/solve/bounds.py) where no generator that applies brings a proof or a bound
        of its own (`brings_bound`: the DP proves small problems; the MILP bounds plain tours up to
        registry.MILP_MAX_STOPS; the TSP engine's C loop bounds every plain tour). The bound runs before the
        search, so what it leaves of this goes to the search. Where a twin searches, this process runs only the
        tree bounds, once the twin has started, and the twin's child the route bound before its own search:
        the route bound's time comes out of the second search, not the first."""
        if any(traits_of(g).brings_bound and g.supports(self.problem) for g in generators):
            return 0.0
        if not bounds.applies(self.problem):
            return 0.0
        return self._route_share() + min(BOUND_SHARE * self.limit, BOUND_MAX_S)

    def _route_share(self) -> float:
        """The route bound's part of the reserve; the tree bounds keep their own beside it, so where the route
        bound does not converge in time the bound stated is no weaker than theirs alone."""
        if ROUTE_BOUND_SHARE * self.limit >= ROUTE_BOUND_MIN_S and bounds.route_bound_applies(self.problem):
            return min(ROUTE_BOUND_SHARE * self.limit, ROUTE_BOUND_MAX_S)
        return 0.0

    @staticmethod
    def _twin_bounds(budget: Budget, route_s: float) -> bool:
        """Whether the twin's child runs the route bound: a warm one starts at once; a fresh one spends its first
        COLD_START_S importing, and then still needs at least the share this process would give the bound."""
        return parallel.warm_child() or budget.remaining() >= parallel.COLD_START_S + route_s + parallel.MIN_SECONDS

    def _bound(self, seconds: float, route_s: float) -> None:
        """Compute the lower bound within `seconds`, `route_s` of them for the route bound (an answer found so
        far starts its master)."""
        routes = self.best_feasible.routes if self.best_feasible is not None else []
        seconds = min(seconds, max(0.0, self.limit - self.elapsed()))
        self.found_bound = bounds.lower_bound(self.problem, seconds, routes, self.should_stop, route_s)

    def _twin_bound(self, value: float) -> None:
        """The route bound the twin's child computed before its search (called from the twin's reader)."""
        self.twin_bound = bounds.rounded_up(self.problem, value)

    def _state_bound(self) -> None:
        """The bound beside the best answer, never above its cost, unless the answer is proven optimal."""
        found = [b for b in (self.found_bound, self.twin_bound) if b is not None]
        if not found or self.result.optimal or self.best_feasible is None or self.result.cancelled:
            return
        bound = min(max(found), self.best_feasible.verdict.cost)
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
            if self.best_feasible is None or verdict.better_than(self.best_feasible.verdict):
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
            if not self.best_feasible.verdict.better_than(verdict):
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


def _less_broken(candidate: Candidate, incumbent: Candidate | None) -> bool:
    if incumbent is None:
        return True
    a, b = candidate.verdict, incumbent.verdict
    return (len(a.violations), *a.rank) < (len(b.violations), *b.rank)
