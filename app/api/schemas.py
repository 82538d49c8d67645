"""Response shapes of the JSON API, named by role; they document /docs and validate what is sent."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, Field


class ViolationPublic(BaseModel):
    kind: str
    message: str
    route: int | None = None
    stop: str | None = None
    amount: float | None = None


class RoutePublic(BaseModel):
    stops: list[str]
    cost: float


class UnassignedPublic(BaseModel):
    stop: str
    reason: str


class BestPublic(BaseModel):
    routes: list[RoutePublic]
    total_cost: float
    feasible: bool
    violations: list[ViolationPublic]
    optimal: bool
    lower_bound: float | None = None
    unassigned: list[UnassignedPublic]
    generator: str | None = None


class ProgressPublic(BaseModel):
    candidates: int
    best_cost: float | None = None
    elapsed_s: float
    time_limit_s: float | None = None


class CostPoint(BaseModel):
    t: float
    iteration: int
    best_cost: float


class RunDocument(BaseModel):
    id: str | None
    status: str
    problem: dict[str, Any] | None = None
    template: str | None = None
    pathway: str | None = None
    interpreter: str | None = None
    progress: ProgressPublic
    best: BestPublic | None = None
    cost_history: list[CostPoint]
    notes: list[str] = Field(
        default_factory=list,
        description=(
            "What the answer rests on besides the verifier, in words: assumptions the interpreter made, where the "
            "model's and the built-in reading disagree, requirements the constraint vocabulary cannot express and "
            "the model's own claims about them (NOT verified mathematically). Empty when there is nothing to say, "
            "and for runs stored before notes were kept."
        ),
    )
    question: str | None = None
    error: str | None = None
    conversation_id: str | None = None
    created_at: str | None = None
    finished_at: str | None = None


class RunPage(BaseModel):
    items: list[RunDocument]
    next: str | None


class CandidatePublic(BaseModel):
    seq: int
    routes: list[list[str]]
    cost: float
    feasible: bool
    violations: list[ViolationPublic]
    generator: str
    iteration: int
    elapsed_s: float


class CandidatePage(BaseModel):
    items: list[CandidatePublic]
    next: str | None


class TemplatePublic(BaseModel):
    id: str
    title: str
    description: str
    example_request: str
    example_spec: dict[str, Any]
    output_format: str


class TemplatePage(BaseModel):
    items: list[TemplatePublic]
    next: str | None
