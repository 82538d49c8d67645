"""What the pages read, through the store's repository only (never its tables), and the template library."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from typing import Any

from app.api.deps import Sessions
from app.store import repository as repo

CANDIDATE_CAP = 20_000  # the cost figure and the table stop there; the API pages through all of them


def get_run(sessions: Sessions, run_id: str) -> repo.RunRecord | None:
    return repo.get_run(sessions, run_id)


def candidate_points(sessions: Sessions, run_id: str, cap: int = CANDIDATE_CAP) -> list[repo.CandidatePoint]:
    """The cost of every stored candidate of a run, in the order found, up to `cap` (no routes)."""
    return repo.candidate_points(sessions, run_id, cap)


def candidate_page(
    sessions: Sessions, run_id: str, cursor: str | None, limit: int
) -> tuple[list[repo.CandidateRecord], str | None]:
    """One page of a run's candidates; a bad cursor starts again from the first."""
    try:
        return repo.list_candidates(sessions, run_id, cursor=cursor, limit=limit)
    except ValueError:
        return repo.list_candidates(sessions, run_id, cursor=None, limit=limit)


@dataclass(frozen=True)
class ConversationSummary:
    """A conversation as the chat's sidebar lists it: its title and its newest run."""

    id: str
    title: str
    updated_at: datetime
    status: str
    runs: int


def recent_conversations(sessions: Sessions, limit: int = 30) -> list[ConversationSummary]:
    """Conversations with runs, most recently active first (the store's listing reads no run's answer)."""
    return [
        ConversationSummary(c.id, (c.title or c.request_text or "Conversation")[:80], c.updated_at, c.status, c.runs)
        for c in repo.recent_conversations(sessions, limit)
    ]


def conversation(sessions: Sessions, conversation_id: str) -> dict[str, Any] | None:
    """A conversation with its messages, oldest first; None if there is none with this id."""
    found = repo.get_conversation(sessions, conversation_id)
    if found is None:
        return None
    return {
        "id": found.id,
        "title": found.title,
        "created_at": found.created_at.isoformat(),
        "messages": [
            {"id": m.id, "role": m.role, "text": m.text, "run_id": m.run_id, "created_at": m.created_at.isoformat()}
            for m in repo.list_messages(sessions, conversation_id)
        ],
    }


def reply_of(sessions: Sessions, run: repo.RunRecord) -> str | None:
    """The assistant's message about this run, if the run is part of a conversation and has one yet."""
    if run.conversation_id is None:
        return None
    replies = [
        m.text
        for m in repo.list_messages(sessions, run.conversation_id)
        if m.run_id == run.id and m.role == "assistant"
    ]
    return replies[-1] if replies else None


def templates() -> list[Any]:
    """The template library: the chat's examples and the history's titles."""
    from app.library.loader import load_templates

    return list(load_templates())


def interpreter_available() -> bool:
    """Whether plain-language messages can be answered (the API says 422 otherwise)."""
    try:
        import app.interpret.builtin  # noqa: F401
    except ImportError:
        return False
    return True
