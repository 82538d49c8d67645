"""JSON the chat page needs beyond the runs API: conversations with their messages, and reading an attached
file. The chat page's sidebar and the run page read conversations through the same two functions."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from typing import Any

from fastapi import APIRouter, Depends, Query, Request
from pydantic import BaseModel, Field

from app.api.auth import require_key
from app.api.deps import Sessions, sessions_of
from app.api.errors import ApiProblem
from app.api.uploads import UploadError, read_upload
from app.pipeline import MAX_INSTANCE_CHARS
from app.store import repository as repo

# the chat page's own calls: the login cookie when a key is configured, as the pages need
router = APIRouter(prefix="/api/v1", tags=["chat"], dependencies=[Depends(require_key)])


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


class MessagePublic(BaseModel):
    id: int
    role: str
    text: str
    run_id: str | None
    created_at: str


class ConversationPublic(BaseModel):
    id: str
    title: str | None
    created_at: str
    messages: list[MessagePublic]


class ConversationBrief(BaseModel):
    id: str
    title: str
    updated_at: str
    status: str
    runs: int


class ConversationPage(BaseModel):
    items: list[ConversationBrief]
    next: str | None


class FileText(BaseModel):
    filename: str = Field(min_length=1, max_length=300)
    text: str = Field(min_length=1, max_length=MAX_INSTANCE_CHARS)


class FileReading(BaseModel):
    kind: str = Field(description="'instance' (send as instance with this format) or 'problem' (send as problem)")
    format: str | None = None
    problem: dict[str, Any] | None = None


@router.get("/conversations", response_model=ConversationPage, summary="Recent conversations, most recent first")
def list_conversations(request: Request, limit: int = Query(default=30, ge=1, le=100)) -> dict[str, Any]:
    found = recent_conversations(sessions_of(request), limit)
    items = [
        {"id": c.id, "title": c.title, "updated_at": c.updated_at.isoformat(), "status": c.status, "runs": c.runs}
        for c in found
    ]
    return {"items": items, "next": None}


@router.get("/conversations/{conversation_id}", response_model=ConversationPublic, summary="One conversation")
def get_conversation(conversation_id: str, request: Request) -> dict[str, Any]:
    found = conversation(sessions_of(request), conversation_id)
    if found is None:
        raise ApiProblem(404, "Not found", f"no conversation {conversation_id!r}", field="conversation_id")
    return found


@router.post("/files/read", response_model=FileReading, summary="Read an attached file (CSV or instance text)")
def read_file(body: FileText) -> dict[str, Any]:
    """Say how to submit a file: an instance's format, or the ProblemSpec a CSV of locations makes."""
    try:
        return read_upload(body.filename, body.text)
    except UploadError as exc:
        raise ApiProblem(422, "Unreadable file", str(exc), field="text") from exc
