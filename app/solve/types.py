"""The shapes every generator shares: what it proposes, the budget it gets, and what observers hear."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from app.verify import Compiled, Verdict


@dataclass(frozen=True)
class Proposal:
    """Routes a generator proposes (stop labels per route, depots left out). Claims are not trusted:
    `proven_optimal` counts only for an exact generator whose proposal the verifier finds feasible, and
    `lower_bound` is a bound on the objective the generator proved."""

    routes: list[list[str]]
    generator: str
    iteration: int = 0
    proven_optimal: bool = False
    lower_bound: float | None = None


@dataclass(frozen=True)
class Candidate:
    """A proposal with the verifier's verdict and when it was found (seconds since the solve began)."""

    routes: list[list[str]]
    generator: str
    iteration: int
    elapsed_s: float
    verdict: Verdict
    proven_optimal: bool = False
    lower_bound: float | None = None


@dataclass
class Budget:
    """A wall-clock budget with a cooperative stop flag (a cancelled run sets it)."""

    time_limit_s: float
    started: float = field(default_factory=time.monotonic)
    should_stop: Callable[[], bool] = lambda: False

    def elapsed(self) -> float:
        return time.monotonic() - self.started

    def remaining(self) -> float:
        return max(0.0, self.time_limit_s - self.elapsed())

    def expired(self) -> bool:
        return self.remaining() <= 0.0 or self.should_stop()


class Generator(Protocol):
    """A plug-in that proposes candidate routes for the specs it supports. What the portfolio needs to know
    about it beyond that it declares as `traits` (a `Traits`); one that declares nothing gets the defaults.
    The ones the portfolio picks by itself are listed in app/solve/registry.py."""

    name: str

    def supports(self, problem: Compiled) -> bool: ...

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]: ...


FLEET_REASON = "vehicles of their own (routes.vehicles): only the fleet engine models them"

FIRST_SHARE = 0.6  # at most this part of the remaining time for a generator that is not the last


@dataclass(frozen=True)
class Traits:
    """What a generator declares for the portfolio (app/solve/portfolio.py): how much time it takes, whether
    it brings its own bound, whether a twin helps it, and where the portfolio stops picking it."""

    share: float = FIRST_SHARE  # of the remaining time when it is not the last; unused time passes on
    # keeps all its time once a feasible answer is in hand; with none by this share of it, it stops
    share_until_feasible: float | None = None
    # (share, most seconds) when a later generator proves answers optimal and needs the rest for it
    share_before_proof: tuple[float, float] | None = None
    proves: bool = False  # proves (or bounds) an earlier generator's answer, given the time after it
    brings_bound: bool = False  # a proof or lower bound of its own: no time kept back for app/solve/bounds.py
    twin: bool = False  # randomised by its seed: a second copy on another core helps (app/solve/parallel.py)
    most_stops: int | None = None  # the portfolio picks it up to this many stops, though it supports more
    most_stops_after_engine: int | None = None  # as the last generator after an engine: up to this many stops
    last_improves: bool = True  # the last generator (the local search) may improve on its answers


def traits_of(generator: Generator) -> Traits:
    """The generator's declared traits; the defaults when it declares none."""
    found = getattr(generator, "traits", None)
    if isinstance(found, Traits):
        return found
    return Traits()


@dataclass
class SolveCallbacks:
    """Observers of a solve, as PyVRP's callbacks: the worker stores what they report; solvers never
    touch the store."""

    on_candidate: Callable[[Candidate], None] = lambda c: None
    on_best: Callable[[Candidate], None] = lambda c: None
    on_progress: Callable[[int, float | None, float], None] = lambda count, best, elapsed: None
    # before solving a message run: {"problem", "template", "pathway", "interpreter"}, so the page can show
    # how the request was understood while the search runs
    on_interpreted: Callable[[dict[str, Any]], None] = lambda reading: None
    # one model call: (purpose, model, messages, response, prompt_tokens, completion_tokens, latency_s, error)
    on_llm_call: Callable[..., None] = lambda *args: None


YIELD_GAP_S = 0.1  # at most this often an improving proposal; the final best always


def spaced(proposals: Iterable[Proposal], gap_s: float = YIELD_GAP_S) -> Iterator[Proposal]:
    """An engine's stream of ever better proposals, at most one per `gap_s` (each is verified and stored, so a
    burst of small improvements would flood the store), and always the last one."""
    last = 0.0
    pending: Proposal | None = None
    for pending in proposals:
        now = time.monotonic()
        if last == 0.0 or now - last >= gap_s:
            last = now
            yield pending
            pending = None
    if pending is not None:
        yield pending
