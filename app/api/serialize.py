"""Store records -> the API's documents (the one place that knows both shapes)."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from app.documents import RunDocument, run_document
from app.store.repository import RunRecord


def _iso(value: datetime | None) -> str | None:
    return value.isoformat() if value is not None else None


def document_of(run: RunRecord, brief: bool = False) -> RunDocument:
    """The run document; `brief` leaves out the problem and cost history (for list pages)."""
    options = (run.input or {}).get("options", {})
    return run_document(
        id=run.id,
        status=run.status,
        problem=None if brief else run.problem,
        template=run.template,
        pathway=run.pathway,
        interpreter=run.interpreter,
        candidates=run.candidates,
        best_cost=run.best_cost,
        elapsed_s=run.elapsed_s,
        time_limit_s=options.get("time_limit_s"),
        best=run.best,
        cost_history=None if brief else run.cost_history,
        notes=run.notes,
        question=run.question,
        error=run.error,
        conversation_id=run.conversation_id,
        created_at=_iso(run.created_at),
        finished_at=_iso(run.finished_at),
    )


def candidate_item(candidate: Any) -> dict[str, Any]:
    return {
        "seq": candidate.seq,
        "routes": candidate.routes,
        "cost": candidate.cost,
        "feasible": candidate.feasible,
        "violations": candidate.violations,
        "generator": candidate.generator,
        "iteration": candidate.iteration,
        "elapsed_s": candidate.elapsed_s,
    }
