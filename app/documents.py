"""The run document: one shape for the API, the CLI and the evaluation harness."""

from __future__ import annotations

from typing import Any


def run_document(
    *,
    id: str | None,
    status: str,
    problem: dict[str, Any] | None,
    template: str | None = None,
    pathway: str | None = None,
    interpreter: str | None = None,
    candidates: int = 0,
    best_cost: float | None = None,
    elapsed_s: float = 0.0,
    time_limit_s: float | None = None,
    best: dict[str, Any] | None = None,
    cost_history: list[dict[str, float]] | None = None,
    notes: list[str] | None = None,
    question: str | None = None,
    error: str | None = None,
    conversation_id: str | None = None,
    created_at: str | None = None,
    finished_at: str | None = None,
) -> dict[str, Any]:
    """Assemble the documented result document; every key is always present."""
    return {
        "id": id,
        "status": status,
        "problem": problem,
        "template": template,
        "pathway": pathway,
        "interpreter": interpreter,
        "progress": {
            "candidates": candidates,
            "best_cost": best_cost,
            "elapsed_s": elapsed_s,
            "time_limit_s": time_limit_s,
        },
        "best": best,
        "cost_history": cost_history or [],
        "notes": list(notes or []),
        "question": question,
        "error": error,
        "conversation_id": conversation_id,
        "created_at": created_at,
        "finished_at": finished_at,
    }
