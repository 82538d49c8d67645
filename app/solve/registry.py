"""Every generator the portfolio picks by itself, in the order it runs them: adding an engine is adding one
entry here (and its `traits`, declared on its class).

An entry names the generator, its role in the portfolio's choice and its module, and builds it; the module
is imported only when the generator is built, so a twin's child process (app/solve/parallel.py) imports
the one engine it runs and not every engine of the portfolio.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from functools import cache

from app.solve.types import Generator, traits_of

MILP_MAX_STOPS = 200  # beyond this a proof rarely finishes in seconds and the TSP engine needs the time


class Role(Enum):
    """Where a generator goes in the portfolio's choice (app/solve/portfolio.py, default_generators)."""

    FIRST = "first"  # runs first whenever it supports the spec: its proof ends the solve
    ENGINE = "engine"  # the first engine, in this order, that supports the spec is the one that runs
    PROVER = "prover"  # after the engine, when it supports the spec: proves the engine's answer
    LAST = "last"  # takes every kind; runs alone, or after an engine to improve on its answer


@dataclass(frozen=True)
class Entry:
    name: str  # the generator's own name, as its proposals carry it
    role: Role
    module: str  # where it lives (a child imports it ahead of its request)
    build: Callable[[int, bool], Generator]  # (seed, twinned) -> the generator

    def make(self, seed: int = 0, twinned: bool = False) -> Generator:
        """The generator; `twinned`: a twin will search beside it on another core."""
        return self.build(seed, twinned)


def _exact(seed: int, twinned: bool) -> Generator:
    from app.solve.exact import ExactGenerator

    return ExactGenerator()


def _tsp(seed: int, twinned: bool) -> Generator:
    from app.solve.tsp import TSPGenerator

    return TSPGenerator(seed=seed)


def _pyvrp(seed: int, twinned: bool) -> Generator:
    from app.solve.pyvrp_engine import PyVRPGenerator

    # with a twin searching the whole fleet beside it, PyVRP itself searches with one spare vehicle
    return PyVRPGenerator(seed=seed, spare_fleet=twinned)


def _ortools(seed: int, twinned: bool) -> Generator:
    from app.solve.ortools_engine import ORToolsGenerator

    return ORToolsGenerator()


def _ortools_fleet(seed: int, twinned: bool) -> Generator:
    from app.solve.ortools_fleet import ORToolsFleetGenerator

    return ORToolsFleetGenerator(seed=seed)


def _milp(seed: int, twinned: bool) -> Generator:
    from app.solve.milp_tsp import MilpTSPGenerator

    return MilpTSPGenerator(max_stops=MILP_MAX_STOPS)


def _local_search(seed: int, twinned: bool) -> Generator:
    from app.solve.local_search import LocalSearchGenerator

    return LocalSearchGenerator(seed=seed)


ENTRIES: tuple[Entry, ...] = (
    Entry("exact", Role.FIRST, "app.solve.exact", _exact),
    Entry("ortools_fleet", Role.ENGINE, "app.solve.ortools_fleet", _ortools_fleet),  # fleet problems only
    Entry("tsp", Role.ENGINE, "app.solve.tsp", _tsp),
    Entry("pyvrp", Role.ENGINE, "app.solve.pyvrp_engine", _pyvrp),
    Entry("ortools", Role.ENGINE, "app.solve.ortools_engine", _ortools),
    Entry("milp", Role.PROVER, "app.solve.milp_tsp", _milp),
    Entry("local_search", Role.LAST, "app.solve.local_search", _local_search),
)


def import_all() -> None:
    """Import every generator's module now: what a process that will run the portfolio wants done before its
    first solve (a forkserver that preloads app.solve.portfolio, app/isolation.py, gets them this way)."""
    for e in ENTRIES:
        importlib.import_module(e.module)


def entry(name: str) -> Entry | None:
    return next((e for e in ENTRIES if e.name == name), None)


def of_role(role: Role) -> list[Entry]:
    return [e for e in ENTRIES if e.role is role]


@cache
def twin_names() -> tuple[str, ...]:
    """The generators that declare a twin helps them (this imports every engine's module)."""
    return tuple(e.name for e in ENTRIES if traits_of(e.make()).twin)
