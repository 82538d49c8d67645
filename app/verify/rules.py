"""The spec's constraints folded into the numbers solvers need, read once per solve.

Several constraints of one kind are folded to the tightest (lowest capacity, shortest length limit);
the verifier still checks every one of them, so folding is only a guide for the generators.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from app.problem.constraints import (
    EPS,
    Assignment,
    Capacity,
    MaxRouteLength,
    MaxStopsPerRoute,
    OnePerGroup,
    Precedence,
    TimeWindows,
    VisitExactly,
)
from app.verify.verifier import Compiled, Indexed, verify


def exceeds(value: float, limit: float) -> bool:
    """The verifier's tolerance: over the limit by more than rounding noise."""
    return value > limit + EPS * max(1.0, abs(limit))


@dataclass(frozen=True)
class Rules:
    """Side constraints as numbers; `None` means the kind is absent."""

    capacity: float | None = None
    max_length: float | None = None
    max_stops: int | None = None
    windows: tuple[TimeWindows, ...] = ()
    precedences: tuple[Precedence, ...] = ()
    pins: dict[str, int] = field(default_factory=dict)  # stop -> 0-based route index
    pin_conflicts: dict[str, tuple[int, ...]] = field(default_factory=dict)  # stop -> 1-based routes
    visit_exactly: tuple[int, ...] = ()
    groups: tuple[tuple[str, ...], ...] = ()

    @property
    def tw(self) -> TimeWindows | None:
        """The time-window rule the search models (the first; several are judged by the verifier)."""
        return self.windows[0] if self.windows else None

    @property
    def k(self) -> int | None:
        return self.visit_exactly[0] if self.visit_exactly else None


def rules_of(problem: Indexed) -> Rules:
    """Fold the spec's constraint list."""
    capacity = max_length = None
    max_stops = None
    windows: list[TimeWindows] = []
    precedences: list[Precedence] = []
    pinned: dict[str, set[int]] = {}
    ks: list[int] = []
    groups: list[tuple[str, ...]] = []
    for c in problem.spec.constraints:
        if isinstance(c, Capacity):
            capacity = c.capacity if capacity is None else min(capacity, c.capacity)
        elif isinstance(c, MaxRouteLength):
            max_length = c.limit if max_length is None else min(max_length, c.limit)
        elif isinstance(c, MaxStopsPerRoute):
            max_stops = c.limit if max_stops is None else min(max_stops, c.limit)
        elif isinstance(c, TimeWindows):
            windows.append(c)
        elif isinstance(c, Precedence):
            precedences.append(c)
        elif isinstance(c, Assignment):
            pinned.setdefault(c.stop, set()).add(c.route)
        elif isinstance(c, VisitExactly):
            if c.k not in ks:
                ks.append(c.k)
        elif isinstance(c, OnePerGroup):
            groups.extend(tuple(g) for g in c.groups)
    pins = {s: next(iter(r)) - 1 for s, r in pinned.items() if len(r) == 1}
    conflicts = {s: tuple(sorted(r)) for s, r in pinned.items() if len(r) > 1}
    return Rules(
        capacity=capacity,
        max_length=max_length,
        max_stops=max_stops,
        windows=tuple(windows),
        precedences=tuple(precedences),
        pins=pins,
        pin_conflicts=conflicts,
        visit_exactly=tuple(ks),
        groups=tuple(groups),
    )


@dataclass(frozen=True)
class Fleet:
    """How many routes and where each starts and ends, as solvers need it.

    `fixed` counts list exactly `count` routes (fewer when empties are allowed, trailing ones dropped);
    free counts list between `lo` non-empty and `hi` (None: unbounded) routes, all with the same ends.
    """

    fixed: bool
    count: int  # fixed: the count; free: the fewest route slots worth listing (lo or 1)
    lo: int
    hi: int | None
    empty_allowed: bool
    starts: tuple[str, ...]  # per slot for `each`, else one entry shared by every route
    ends: tuple[str | None, ...]

    def start(self, r: int) -> str:
        return self.starts[min(r, len(self.starts) - 1)]

    def end(self, r: int) -> str | None:
        return self.ends[min(r, len(self.ends) - 1)]

    @property
    def shared_ends(self) -> bool:
        return len(self.starts) == 1

    @property
    def upper(self) -> int | None:
        """The most routes an answer may list."""
        return self.count if self.fixed else self.hi

    def may_be_empty(self, nonempty_after: int) -> bool:
        """Whether a route may become empty, leaving `nonempty_after` non-empty routes."""
        if self.fixed:
            return self.empty_allowed
        return nonempty_after >= self.lo


def fleet_of(problem: Indexed) -> Fleet:
    routes = problem.spec.routes
    slots = problem.spec.route_slots()
    ends = [routes.ends(i) for i in range(slots)]
    fixed = routes.count is not None
    return Fleet(
        fixed=fixed,
        count=routes.count if routes.count is not None else max(1, routes.min_count),
        lo=routes.lower_count,
        hi=routes.upper_count,
        empty_allowed=routes.empty_allowed if fixed else True,
        starts=tuple(e.start for e in ends),
        ends=tuple(e.end for e in ends),
    )


def empty_lengths(problem: Compiled) -> list[float]:
    """What the verifier charges for an empty route in each route slot (asked of the verifier itself)."""
    slots = problem.spec.route_slots()
    return [float(c) for c in verify(problem, [[] for _ in range(slots)]).route_costs]
