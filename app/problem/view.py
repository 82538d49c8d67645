"""A solution laid over a problem's distance matrix: what each constraint's check reads.

The verifier builds one SolutionView per candidate; constraint checks only read it, so each check is a
small pure function of the routes as they really are (depots added, legs measured).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # the timeline module reads the spec, which reads the constraints, which read this module
    from app.problem.timeline import FleetData, Timeline


@dataclass(frozen=True)
class Violation:
    """One broken rule, in words and numbers: which constraint, route (1-based), stop and by how much."""

    kind: str
    message: str
    route: int | None = None
    stop: str | None = None
    amount: float | None = None

    def as_dict(self) -> dict[str, object]:
        return {
            "kind": self.kind,
            "message": self.message,
            "route": self.route,
            "stop": self.stop,
            "amount": self.amount,
        }


@dataclass(frozen=True)
class RouteView:
    """One route with its depots: `nodes` are location indices from start to end (end omitted if open)."""

    number: int  # 1-based, as users count days
    start: str
    end: str | None
    stops: list[str]
    nodes: list[int]
    legs: np.ndarray  # leg lengths along nodes

    @property
    def length(self) -> float:
        return float(self.legs.sum()) if self.legs.size else 0.0

    @property
    def is_empty(self) -> bool:
        return not self.stops


@dataclass(frozen=True)
class SolutionView:
    """Every route of a candidate over one problem's locations and matrix."""

    routes: list[RouteView]
    matrix: np.ndarray
    index_of: dict[str, int]
    demand: np.ndarray
    service_time: np.ndarray
    windows: list[tuple[float, float] | None]
    position: dict[str, tuple[int, int]] = field(default_factory=dict)  # label -> (route number, index)
    fleet: FleetData | None = None  # fleet problems: the vehicles' numbers
    timelines: list[Timeline] = field(default_factory=list)  # fleet problems: one per route, in route order
    durations: np.ndarray | None = None  # the spec's travel seconds (metric 'road'), as time windows may read them

    def visited(self, label: str) -> bool:
        return label in self.position
