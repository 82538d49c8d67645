"""Health, readiness and the template library."""

from __future__ import annotations

import base64
from typing import Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import JSONResponse

from app.api.deps import sessions_of
from app.api.errors import ApiProblem
from app.api.schemas import TemplatePage

router = APIRouter()


@router.get("/healthz", tags=["health"], summary="The process is up")
@router.get("/livez", tags=["health"], include_in_schema=False)
def healthz() -> dict[str, str]:
    return {"status": "ok"}


@router.get("/readyz", tags=["health"], summary="The database is reachable and migrated")
def readyz(request: Request) -> JSONResponse:
    from app.store.db import migrations_current

    sessions = sessions_of(request)
    try:
        engine = sessions.kw["bind"]
        current = migrations_current(engine)
        database = "ok" if current else "migrations pending"
    except Exception as exc:  # noqa: BLE001 - readiness reports any database failure as not ready
        current, database = False, f"unreachable: {type(exc).__name__}"
    workers = request.app.state.worker_status()
    body = {"status": "ready" if current else "not ready", "database": database, "workers": workers}
    return JSONResponse(body, status_code=200 if current else 503)


@router.get("/api/v1/templates", tags=["templates"], response_model=TemplatePage, summary="The template library")
def list_templates(cursor: str | None = None, limit: int = Query(default=100, ge=1, le=200)) -> dict[str, Any]:
    from app.library.loader import load_templates

    templates = load_templates()
    ids = [t.id for t in templates]
    start = 0
    if cursor is not None:
        after = _decode_cursor(cursor)
        if after not in ids:
            raise ApiProblem(
                422, "Invalid cursor", f"cursor: {cursor!r} is not a cursor from this list", field="cursor"
            )
        start = ids.index(after) + 1
    page = templates[start : start + limit]
    more = start + limit < len(templates)
    next_cursor = _encode_cursor(page[-1].id) if more and page else None
    return {"items": [t.model_dump(mode="json") for t in page], "next": next_cursor}


def _encode_cursor(template_id: str) -> str:
    return base64.urlsafe_b64encode(f"template:{template_id}".encode()).decode().rstrip("=")


def _decode_cursor(cursor: str) -> str | None:
    try:
        text = base64.urlsafe_b64decode(cursor + "=" * (-len(cursor) % 4)).decode()
    except (ValueError, UnicodeDecodeError):
        return None
    return text.removeprefix("template:") if text.startswith("template:") else None
