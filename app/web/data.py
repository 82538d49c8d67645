"""What the pages read, through the store's repository only (never its tables), and the template library."""

from __future__ import annotations

from typing import Any

from app.api.deps import Sessions
from app.store import repository as repo

CANDIDATE_CAP = 20_000  # the cost figure and the table stop there; the API pages through all of them


def get_run(sessions: Sessions, run_id: str) -> repo.RunRecord | None:
    return repo.get_run(sessions, run_id)


def candidate_points(sessions: Sessions, run_id: str, cap: int = CANDIDATE_CAP) -> list[repo.CandidatePoint]:
    """The cost of every stored candidate of a run, in the order found, up to `cap` (no routes)."""
    return repo.candidate_points(sessions, run_id, cap)


def first_feasible(sessions: Sessions, run_id: str) -> repo.CandidateRecord | None:
    """The run's first feasible candidate, with its routes: the "before" of the before/after figure."""
    return repo.first_feasible_candidate(sessions, run_id)


def candidate_page(
    sessions: Sessions, run_id: str, cursor: str | None, limit: int
) -> tuple[list[repo.CandidateRecord], str | None]:
    """One page of a run's candidates; a bad cursor starts again from the first."""
    try:
        return repo.list_candidates(sessions, run_id, cursor=cursor, limit=limit)
    except ValueError:
        return repo.list_candidates(sessions, run_id, cursor=None, limit=limit)


def templates() -> list[Any]:
    """The template library: the chat's examples and the history's titles."""
    from app.library.loader import load_templates

    return list(load_templates())
