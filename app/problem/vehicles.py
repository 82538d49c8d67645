"""Vehicles as first-class entries of a fleet problem (`routes.vehicles` in a ProblemSpec).

Each vehicle has its own start and end (or open end), capacity in several dimensions, shift, skills, limits
and costs. Route i of an answer is driven by vehicle i. The rules these fields imply are checked by the
classes of app/problem/fleet_rules.py; the timing and loads they read are computed in app/problem/timeline.py.
"""

from __future__ import annotations

import math
from typing import Annotated, Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.problem.magnitudes import MAX_COUNT, MAX_SPEED, MIN_SPEED, Amount, Clock

Skill = Annotated[str, Field(min_length=1, max_length=100)]
Window = tuple[Clock, Clock]


def check_window(window: Window, where: str) -> None:
    """[earliest, latest] with earliest <= latest, both finite."""
    early, late = window
    if not (math.isfinite(early) and math.isfinite(late)) or early > late:
        raise ValueError(f"{where}: window must be [earliest, latest] with earliest <= latest")


class Break(BaseModel):
    """A driver's break: how long, and the windows it may start in (none: any time of the shift). A used
    vehicle takes each of its breaks exactly once, in the order listed, between two steps of its route or
    inside a leg (the vehicle drives part of the way, stops, drives on), never during a service."""

    model_config = ConfigDict(extra="forbid")

    name: str | None = Field(default=None, max_length=200)
    duration: Amount = 0.0
    windows: list[Window] | None = Field(default=None, max_length=MAX_COUNT)

    @model_validator(mode="after")
    def _check_windows(self) -> Self:
        for w in self.windows or []:
            check_window(w, f"break {self.name or ''} windows".replace("  ", " "))
        return self

    def label(self, index: int) -> str:
        return self.name if self.name else f"break {index + 1}"

    def all_windows(self) -> list[tuple[float, float]]:
        return sorted((float(a), float(b)) for a, b in self.windows or [])


class Vehicle(BaseModel):
    """One vehicle (or driver): where it starts and ends, what it carries, when it works, what it may do."""

    model_config = ConfigDict(extra="forbid")

    name: str | None = Field(default=None, max_length=200, description="how the request names the vehicle")
    start: str
    end: str | None = Field(
        default=None, description="the end depot; null or left out (as in VROOM): the route ends at its last stop"
    )
    capacity: list[Amount] | None = Field(
        default=None, max_length=100, description="per dimension (weight, volume, ...); null: unlimited"
    )
    shift: Window | None = Field(default=None, description="leaves its start at shift[0], back by shift[1]")
    skills: list[Skill] | None = Field(default=None, max_length=1000)
    breaks: list[Break] | None = Field(default=None, max_length=100, description="taken once each when used")
    max_tasks: int | None = Field(default=None, ge=0, le=MAX_COUNT)
    max_travel_time: Amount | None = None
    max_distance: Amount | None = None
    speed_factor: float = Field(
        default=1.0, ge=MIN_SPEED, le=MAX_SPEED, allow_inf_nan=False, description="travel times are divided by it"
    )
    fixed_cost: Amount = Field(default=0.0, description="charged once when the vehicle is used")
    cost_per_time: Amount = Field(default=0.0, description="per unit of travel time")
    cost_per_distance: Amount = Field(default=1.0, description="per unit of distance")

    @model_validator(mode="after")
    def _check_windows(self) -> Self:
        if self.shift is not None:
            check_window(self.shift, f"vehicle {self.label(0)} shift")
        return self

    def label(self, index: int) -> str:
        """How answers name the vehicle: its name, else 'vehicle N' (1-based)."""
        return self.name if self.name else f"vehicle {index + 1}"

    @property
    def skill_set(self) -> frozenset[str]:
        return frozenset(self.skills or ())
