"""What a road engine answers, whichever it is: road kilometres and seconds between points, and the errors
that tell a point off the roads (the request's fault, named) from an engine that cannot answer (a fallback)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from app.problem.spec import Profile

Point = tuple[float, float]  # (lat, lon)

DEFAULT_COSTING = "auto"  # car: the fastest route by car, as Valhalla's and OSRM's defaults are
COSTINGS = {Profile.car: "auto", Profile.bicycle: "bicycle", Profile.foot: "pedestrian"}  # Valhalla's names
TRAVEL = {Profile.car: "by car", Profile.bicycle: "by bicycle", Profile.foot: "on foot"}  # said in the notes


def costing_of(profile: Profile | None) -> str:
    """Valhalla's costing for a spec's profile (car when it names none); a server's client maps it on."""
    return COSTINGS[profile or Profile.car]


class RoadsUnavailable(Exception):
    """The engine could not answer (no tiles, down, too slow, nonsense): the run falls back and says why."""


class OffRoad(ValueError):
    """Some points have no road to or from them in the engine's area: `where` are their indices, so the
    answer can name the places instead of planning with a made-up distance."""

    def __init__(self, where: Sequence[int], why: str) -> None:
        super().__init__(why)
        self.where = list(where)
        self.why = why


@dataclass(frozen=True)
class RoadMatrix:
    """km[i][j] and seconds[i][j] along the engine's chosen route from point i to point j."""

    km: np.ndarray
    seconds: np.ndarray


class RoadEngine(Protocol):
    """A road engine: embedded (app/roads/embedded.py) or a server over HTTP."""

    @property
    def name(self) -> str:
        """How the notes name it ("Valhalla 3.9.1, embedded, tiles in DIR")."""
        ...

    def matrix(self, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> RoadMatrix:
        """Every pair's road km and seconds; raises OffRoad or RoadsUnavailable."""
        ...

    def shape(self, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> list[Point]:
        """The road from the first point through the others in order, as (lat, lon) points; raises
        RoadsUnavailable when the engine gives none."""
        ...
