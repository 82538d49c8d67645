"""What the pages read, through the store's repository only (never its tables), and the template library."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from typing import Any

from app.api.deps import Sessions
from app.store import repository as repo

CANDIDATE_CAP = 20_000  # the cost figure and the table stop there; the API pages through all of them
CONVERSATION_SCAN = 300  # newest runs looked at to list recent conversations (see recent_conversations)


def get_run(sessions: Sessions, run_id: str) -> repo.RunRecord | None:
    return repo.get_run(sessions, run_id)


def all_candidates(sessions: Sessions, run_id: str, cap: int = CANDIDATE_CAP) -> list[repo.CandidateRecord]:
    """Every stored candidate of a run, in the order found, up to `cap`."""
    found: list[repo.CandidateRecord] = []
    cursor: str | None = None
    while len(found) < cap:
        page, cursor = repo.list_candidates(sessions, run_id, cursor=cursor, limit=min(1_000, cap - len(found)))
        found.extend(page)
        if cursor is None:
            break
    return found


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
    """Conversations with recent runs, most recently active first.

    Found through the newest runs, as the store has no conversation listing yet; a conversation whose last
    run is older than the newest CONVERSATION_SCAN runs drops off the list (it stays reachable by its link)."""
    seen: dict[str, ConversationSummary] = {}
    counts: dict[str, int] = {}
    cursor: str | None = None
    scanned = 0
    while scanned < CONVERSATION_SCAN:
        runs, cursor = repo.list_runs(sessions, cursor=cursor, limit=100)
        scanned += len(runs)
        for run in runs:
            if run.conversation_id is None:
                continue
            counts[run.conversation_id] = counts.get(run.conversation_id, 0) + 1
            if run.conversation_id not in seen and len(seen) < limit:
                seen[run.conversation_id] = _summary(sessions, run)
        if cursor is None:
            break
    return [ConversationSummary(c.id, c.title, c.updated_at, c.status, counts.get(c.id, c.runs)) for c in seen.values()]


def _summary(sessions: Sessions, run: repo.RunRecord) -> ConversationSummary:
    assert run.conversation_id is not None
    conversation = repo.get_conversation(sessions, run.conversation_id)
    title = (conversation.title if conversation else None) or (run.request_text or "Conversation")
    return ConversationSummary(run.conversation_id, title[:80], run.created_at, run.status, 1)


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
    """The template library, or nothing while it is not installed (the chat then shows no examples)."""
    try:
        from app.library.loader import load_templates
    except ImportError:
        return []
    return list(load_templates())


def interpreter_available() -> bool:
    """Whether plain-language messages can be answered (the API says 422 otherwise)."""
    try:
        import app.interpret.builtin  # noqa: F401
    except ImportError:
        return False
    return True
