"""A run's result as types: its status, its best answer and its outcome.

The pipeline builds them, the worker stores them, the API answers with them (they are its response models)
and the pages draw them. They are frozen: what the verifier judged is not edited on the way. The store keeps
the best answer as JSON in its `best` column and turns it back into a BestAnswer when it reads a run.

This module imports no solver, no store and no web code, so every layer can use it.
"""

from __future__ import annotations

from enum import StrEnum
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from app.problem.spec import ProblemSpec


class RunStatus(StrEnum):
    """Where a run is: waiting, being solved, or ended (terminal) in one of four ways."""

    queued = "queued"
    running = "running"
    needs_input = "needs_input"
    succeeded = "succeeded"
    failed = "failed"
    cancelled = "cancelled"

    @property
    def terminal(self) -> bool:
        """Whether the run has ended: nothing will change it any more."""
        return self not in (RunStatus.queued, RunStatus.running)


TERMINAL = frozenset(status for status in RunStatus if status.terminal)


class _Frozen(BaseModel):
    # json_schema_serialization_defaults_required: a response always has every field, so /docs says so
    model_config = ConfigDict(frozen=True, json_schema_serialization_defaults_required=True)


class _ReadByKey(_Frozen):
    """`answer["routes"]` and `answer.get("lower_bound")` as well as attributes, for the readers (app/bench,
    some tests) written when the answer was a dict; new code reads attributes."""

    def __getitem__(self, key: str) -> Any:
        if key not in type(self).model_fields:
            raise KeyError(key)
        return getattr(self, key)

    def get(self, key: str, default: Any = None) -> Any:
        return getattr(self, key) if key in type(self).model_fields else default


class ViolationResult(_ReadByKey):
    """One broken rule as the verifier reports it (app.problem.view.Violation.as_dict)."""

    kind: str
    message: str
    route: int | None = None
    stop: str | None = None
    amount: float | None = None


class RouteResult(_ReadByKey):
    """One route of the answer, from its start depot to its end depot (none for an open route)."""

    stops: list[str]
    cost: float
    road: list[list[float]] | None = Field(
        default=None, description="metric 'road': the route along the roads, [lon, lat] points from start to end"
    )


class UnassignedStop(_ReadByKey):
    """A stop the answer leaves out, and why in words."""

    stop: str
    reason: str


class BestAnswer(_ReadByKey):
    """The best answer a run found, as the verifier judged it on the run's problem."""

    routes: list[RouteResult]
    total_cost: float
    feasible: bool
    violations: list[ViolationResult]
    optimal: bool
    lower_bound: float | None = None
    unassigned: list[UnassignedStop]
    generator: str | None = None

    def beats(self, other: BestAnswer | None) -> bool:
        """Whether this answer is better than `other`: a feasible answer first, then the lower cost."""
        if other is None or not other.feasible:
            return True
        return self.total_cost < other.total_cost - 1e-9 * max(1.0, abs(other.total_cost))


class RunOutcome(_Frozen):
    """How a run ended: its terminal status and everything the result document shows."""

    status: RunStatus
    problem: ProblemSpec | None = None
    template: str | None = None
    pathway: str | None = None
    best: BestAnswer | None = None
    question: str | None = None
    error: str | None = None
    interpreter: str | None = None
    reply: str | None = None
    candidates: int = 0
    elapsed_s: float = 0.0
    cost_history: list[dict[str, Any]] = Field(default_factory=list)  # {"t", "iteration", "best_cost"}
    notes: list[str] = Field(default_factory=list)  # what was assumed, disagreed on or only claimed by the model

    @field_validator("status")
    @classmethod
    def _ended(cls, status: RunStatus) -> RunStatus:
        if not status.terminal:
            raise ValueError(f"an outcome has a terminal status, not {status.value!r}")
        return status
