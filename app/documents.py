"""The run document: one shape for the API (its response model), the pages, the CLI and the downloads."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from app.result import BestAnswer, RunStatus


class _Document(BaseModel):
    model_config = ConfigDict(frozen=True, json_schema_serialization_defaults_required=True)


class RunProgress(_Document):
    candidates: int
    best_cost: float | None = None
    elapsed_s: float
    time_limit_s: float | None = None


class CostPoint(_Document):
    t: float
    iteration: int
    best_cost: float


class RunDocument(_Document):
    """A run as clients see it; every field is always present."""

    id: str | None
    status: RunStatus
    problem: dict[str, Any] | None = None
    template: str | None = None
    pathway: str | None = None
    interpreter: str | None = None
    progress: RunProgress
    best: BestAnswer | None = None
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

    def as_json(self) -> dict[str, Any]:
        """The document as JSON values (what the API sends and the downloads write)."""
        return self.model_dump(mode="json")


def run_document(
    *,
    id: str | None,
    status: RunStatus,
    problem: dict[str, Any] | None,
    template: str | None = None,
    pathway: str | None = None,
    interpreter: str | None = None,
    candidates: int = 0,
    best_cost: float | None = None,
    elapsed_s: float = 0.0,
    time_limit_s: float | None = None,
    best: BestAnswer | None = None,
    cost_history: list[dict[str, Any]] | None = None,
    notes: list[str] | None = None,
    question: str | None = None,
    error: str | None = None,
    conversation_id: str | None = None,
    created_at: str | None = None,
    finished_at: str | None = None,
) -> RunDocument:
    """Assemble the documented result document."""
    return RunDocument(
        id=id,
        status=status,
        problem=problem,
        template=template,
        pathway=pathway,
        interpreter=interpreter,
        progress=RunProgress(
            candidates=candidates, best_cost=best_cost, elapsed_s=elapsed_s, time_limit_s=time_limit_s
        ),
        best=best,
        cost_history=[CostPoint.model_validate(point) for point in cost_history or []],
        notes=list(notes or []),
        question=question,
        error=error,
        conversation_id=conversation_id,
        created_at=created_at,
        finished_at=finished_at,
    )
