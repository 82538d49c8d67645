"""The runs API (v1): create, read, page, stream, cancel and solve synchronously."""

from __future__ import annotations

import asyncio
import functools
import json
import time
from collections.abc import AsyncIterator
from typing import Annotated, Any

from fastapi import APIRouter, Header, Query, Request
from fastapi.responses import JSONResponse, StreamingResponse
from starlette.concurrency import run_in_threadpool

from app.api.deps import Sessions, sessions_of
from app.api.errors import ApiProblem
from app.api.idempotency import Complete, create_once
from app.api.schemas import CandidatePage, RunPage
from app.api.serialize import candidate_item, document_of
from app.config import Settings
from app.documents import RunDocument
from app.pipeline import RunInput, RunRequest
from app.problem.spec import ProblemSpec
from app.result import TERMINAL, RunStatus
from app.store import repository as repo
from app.store.db import read_session, write_session

router = APIRouter(prefix="/api/v1", tags=["runs"])

MAX_PAGE = 200
DEFAULT_TAKEOVER_S = Settings.model_fields["idempotency_takeover_s"].default
Limit = Annotated[int, Query(ge=1, le=MAX_PAGE, description="items per page")]


def _prepare(body: RunRequest) -> dict[str, Any] | None:
    """Parse an instance file now, so unreadable text is a 4xx naming the line, not a failed run."""
    if body.problem is not None:
        return body.problem.model_dump(mode="json")
    if body.instance is None:
        return None
    from app.problem.instances import InstanceError, parse_instance

    try:
        spec = parse_instance(body.instance.format, body.instance.text)
    except InstanceError as exc:
        raise ApiProblem(
            422, "Unreadable instance", f"instance.text: {exc}", field="instance.text", line=exc.line
        ) from exc
    return spec.model_dump(mode="json")


def _conversation_context(session: Any, body: RunRequest) -> tuple[str | None, list[str], ProblemSpec | None]:
    """The conversation a message continues (created if new), its earlier user turns and last solved spec."""
    if body.message is None:
        return None, [], None
    if body.conversation_id is None:
        conversation = repo.create_conversation(session, title=body.message.strip()[:80])
        return conversation.id, [], None
    if repo.get_conversation(session, body.conversation_id) is None:
        raise ApiProblem(
            404, "Not found", f"conversation_id: no conversation {body.conversation_id!r}", field="conversation_id"
        )
    history = [m.text for m in repo.list_messages(session, body.conversation_id) if m.role == "user"]
    previous = repo.last_solved_problem(session, body.conversation_id)
    return body.conversation_id, history, ProblemSpec.model_validate(previous) if previous is not None else None


def _check_message(body: RunRequest) -> None:
    if body.message is None:
        return
    if not body.message.strip():
        raise ApiProblem(422, "Empty message", "message: write what you want routed", field="message")


def check_generators(body: RunRequest, settings: Settings) -> None:
    """options.generators names the model's generators; with no model configured they could not run, and
    dropping them silently would answer a question the client did not ask, so it is a 422 naming the field."""
    asked = body.options.generators
    if asked and not settings.model_configured():
        names = ", ".join(repr(name) for name in dict.fromkeys(asked))
        raise ApiProblem(
            422,
            "No model configured",
            f"options.generators: {names} need a language model, and this server has none "
            "(ROUTEWRIGHT_LLM_BASE_URL and ROUTEWRIGHT_LLM_MODEL); leave the field out to use the classical solvers",
            field="options.generators",
        )


def create_run_record(
    sessions: Sessions,
    body: RunRequest,
    idempotency_key: str | None = None,
    takeover_s: float = DEFAULT_TAKEOVER_S,
    settings: Settings | None = None,
) -> RunDocument:
    """Validate, snapshot the conversation, store the run queued; the worker does the rest. With an
    Idempotency-Key, at most one run is ever made for the key (app/api/idempotency.py). `settings`: the
    server's, whose model the model's generators need (check_generators)."""
    _check_message(body)
    if settings is not None:
        check_generators(body, settings)
    problem = _prepare(body)
    store = functools.partial(_store, sessions, body, problem, idempotency_key)
    if idempotency_key is None:
        return store(None)
    return create_once(sessions, body, idempotency_key, takeover_s, store)


def _store(
    sessions: Sessions,
    body: RunRequest,
    problem: dict[str, Any] | None,
    idempotency_key: str | None,
    complete: Complete | None,
) -> RunDocument:
    """The run, its conversation and the user's message in one transaction (with the key's completion)."""
    with write_session(sessions) as session:
        conversation_id, history, previous = _conversation_context(session, body)
        run_input = RunInput(
            **body.model_dump(exclude={"conversation_id"}),
            conversation_id=conversation_id,
            history=history,
            previous_problem=previous,
        )
        run = repo.create_run(
            session,
            input=run_input.model_dump(mode="json", exclude_none=True),
            problem=problem,
            conversation_id=conversation_id,
            request_text=_request_text(body),
            idempotency_key=idempotency_key,
        )
        if complete is not None:
            complete(session, run.id)
        if conversation_id is not None and body.message is not None:
            repo.add_message(session, conversation_id, "user", body.message, run.id)
        return document_of(run)


def _request_text(body: RunRequest) -> str:
    if body.message is not None:
        return body.message[:2000]
    if body.instance is not None:
        return body.instance.text[:200]
    assert body.problem is not None
    return body.problem.name or f"{len(body.problem.locations)} locations"


@router.post("/runs", status_code=202, response_model=RunDocument, summary="Queue a run")
def create_run(
    body: RunRequest,
    request: Request,
    idempotency_key: Annotated[str | None, Header(max_length=200)] = None,
) -> JSONResponse:
    """Queue a ProblemSpec, an instance file or a message; answers at once with the queued run.
    The same Idempotency-Key with the same body returns the same run; another body with it is a 422, and
    while the first request with the key is still creating its run, 409 with Retry-After."""
    settings = request.app.state.settings
    document = create_run_record(sessions_of(request), body, idempotency_key, settings.idempotency_takeover_s, settings)
    return JSONResponse(document.as_json(), status_code=202, headers={"Location": f"/api/v1/runs/{document.id}"})


@router.get("/runs", response_model=RunPage, summary="Page through runs, newest first")
def list_runs(
    request: Request,
    cursor: str | None = None,
    limit: Limit = 50,
    status: str | None = None,
    q: str | None = Query(default=None, max_length=200, description="search in the request text"),
) -> RunPage:
    with read_session(sessions_of(request)) as session:
        try:
            runs, next_cursor = repo.list_runs(session, cursor=cursor, limit=limit, status=status, search=q)
        except ValueError as exc:
            raise ApiProblem(422, "Invalid cursor", f"cursor: {exc}", field="cursor") from exc
        return RunPage(items=[document_of(r, brief=True) for r in runs], next=next_cursor)


def _load(sessions: Sessions, run_id: str) -> repo.RunRecord:
    with read_session(sessions) as session:
        run = repo.get_run(session, run_id)
    if run is None:
        raise ApiProblem(404, "Not found", f"no run {run_id!r}", field="id")
    return run


@router.get("/runs/{run_id}", response_model=RunDocument, summary="One run with its best answer")
def get_run(run_id: str, request: Request) -> RunDocument:
    return document_of(_load(sessions_of(request), run_id))


@router.get("/runs/{run_id}/candidates", response_model=CandidatePage, summary="Every candidate of a run")
def list_candidates(run_id: str, request: Request, cursor: str | None = None, limit: Limit = 100) -> dict[str, Any]:
    sessions = sessions_of(request)
    _load(sessions, run_id)
    with read_session(sessions) as session:
        try:
            items, next_cursor = repo.list_candidates(session, run_id, cursor=cursor, limit=limit)
        except ValueError as exc:
            raise ApiProblem(422, "Invalid cursor", f"cursor: {exc}", field="cursor") from exc
        return {"items": [candidate_item(c) for c in items], "next": next_cursor}


@router.delete("/runs/{run_id}", response_model=RunDocument, summary="Stop a run, keeping its best so far")
def cancel_run(run_id: str, request: Request) -> RunDocument:
    sessions = sessions_of(request)
    _load(sessions, run_id)
    with write_session(sessions) as session:
        repo.request_cancel(session, run_id)
    return document_of(_load(sessions, run_id))


@router.get("/runs/{run_id}/events", summary="Server-sent events: progress, candidate, best, status, done")
async def run_events(
    run_id: str,
    request: Request,
    last_event_id: Annotated[str | None, Header()] = None,
    after: int | None = Query(default=None, ge=-1, le=repo.MAX_SEQ, description="resume after this sequence id"),
) -> StreamingResponse:
    sessions = sessions_of(request)
    await run_in_threadpool(_load, sessions, run_id)
    start = after if after is not None else _parse_last_id(last_event_id)
    client = request.client.host if request.client is not None else "unknown"
    streams: dict[str, int] = request.app.state.__dict__.setdefault("event_streams", {})
    allowed = request.app.state.settings.event_streams_per_client
    if streams.get(client, 0) >= allowed:
        detail = f"{client} already has {allowed} event streams open; close one, or poll the run instead"
        raise ApiProblem(429, "Too many event streams", detail, headers={"Retry-After": "5"})
    streams[client] = streams.get(client, 0) + 1  # one event loop: no other coroutine runs between these
    return StreamingResponse(
        _counted(streams, client, _event_stream(request, sessions, run_id, start)),
        media_type="text/event-stream",
        headers={"Cache-Control": "no-store", "X-Accel-Buffering": "no"},
    )


def _parse_last_id(value: str | None) -> int:
    """The Last-Event-ID a browser sends back (one of our ids); not a number: replay from the start."""
    try:
        seq = int(value) if value is not None else -1
    except ValueError:
        return -1
    if not -1 <= seq <= repo.MAX_SEQ:
        detail = f"Last-Event-ID: {seq} is not an event id"
        raise ApiProblem(400, "Invalid Last-Event-ID", detail, field="Last-Event-ID")
    return seq


def _events_after(sessions: Sessions, run_id: str, seq: int) -> tuple[list[repo.EventRecord], RunStatus]:
    with read_session(sessions) as session:
        events = repo.events_after(session, run_id, seq, 500)
        return events, repo.run_status(session, run_id) or RunStatus.failed


async def _counted(streams: dict[str, int], client: str, stream: AsyncIterator[str]) -> AsyncIterator[str]:
    """`stream`, with the client's count of open streams given back when it ends or the client leaves."""
    try:
        async for chunk in stream:
            yield chunk
    finally:
        streams[client] -= 1
        if streams[client] <= 0:
            del streams[client]


async def _event_stream(request: Request, sessions: Sessions, run_id: str, seq: int) -> AsyncIterator[str]:
    """Replay stored events after `seq`, then follow new ones until the run ends."""
    yield "retry: 1000\n\n"
    idle_since = time.monotonic()
    while not await request.is_disconnected():
        events, status = await run_in_threadpool(_events_after, sessions, run_id, seq)
        for event in events:
            seq = event.seq
            yield f"id: {event.seq}\nevent: {event.type}\ndata: {json.dumps(event.data)}\n\n"
            if event.type == "done":
                return
        if events:
            idle_since = time.monotonic()
        elif status.terminal and time.monotonic() - idle_since > 2.0:
            yield f"event: done\ndata: {json.dumps({'status': status})}\n\n"
            return
        elif time.monotonic() - idle_since > 15.0:
            yield ": keep-alive\n\n"
            idle_since = time.monotonic()
        await asyncio.sleep(0.25)


SOLVE_GRACE_S = 30.0  # beyond the time limit: interpreting, queueing and storing the result
SOLVE_POLL_S = 0.2  # a status-only read: the whole document is loaded once, when the run has ended


@router.post(
    "/solve",
    response_model=RunDocument,
    summary="Queue a run and wait for its answer",
    responses={202: {"model": RunDocument, "description": "Not finished within the wait; poll the Location"}},
)
async def solve_now(body: RunRequest, request: Request) -> JSONResponse:
    """For services that want one call: waits up to the time limit plus 30 s (or ROUTEWRIGHT_SOLVE_WAIT_S,
    if shorter) for a worker, then answers 200 with the finished run, or 202 with the run so far."""
    sessions = sessions_of(request)
    settings = request.app.state.settings
    document = await run_in_threadpool(create_run_record, sessions, body, None, DEFAULT_TAKEOVER_S, settings)
    assert document.id is not None
    run_id = document.id
    wait_s = body.options.time_limit_s + SOLVE_GRACE_S
    if (cap := request.app.state.settings.solve_wait_s) is not None:
        wait_s = min(wait_s, cap)
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        if await run_in_threadpool(_status, sessions, run_id) in TERMINAL:
            return JSONResponse(
                document_of(await run_in_threadpool(_load, sessions, run_id)).as_json(), status_code=200
            )
        await asyncio.sleep(SOLVE_POLL_S)
    document = document_of(await run_in_threadpool(_load, sessions, run_id))
    return JSONResponse(document.as_json(), status_code=202, headers={"Location": f"/api/v1/runs/{run_id}"})


def _status(sessions: Sessions, run_id: str) -> RunStatus | None:
    with read_session(sessions) as session:
        return repo.run_status(session, run_id)
