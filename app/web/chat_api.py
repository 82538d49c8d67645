"""JSON the chat page needs beyond the runs API: conversations with their messages, and reading an attached
file. Kept apart from app/api (the lead's) so it can be reviewed and moved there as one piece."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Query, Request
from pydantic import BaseModel, Field

from app.api.deps import sessions_of
from app.api.errors import ApiProblem
from app.pipeline import MAX_INSTANCE_CHARS
from app.web import data
from app.web.uploads import UploadError, read_upload

router = APIRouter(prefix="/api/v1", tags=["chat"])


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
    found = data.recent_conversations(sessions_of(request), limit)
    items = [
        {"id": c.id, "title": c.title, "updated_at": c.updated_at.isoformat(), "status": c.status, "runs": c.runs}
        for c in found
    ]
    return {"items": items, "next": None}


@router.get("/conversations/{conversation_id}", response_model=ConversationPublic, summary="One conversation")
def get_conversation(conversation_id: str, request: Request) -> dict[str, Any]:
    found = data.conversation(sessions_of(request), conversation_id)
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
