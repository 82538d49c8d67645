"""The page routes (chat, history, run detail) and `install_web`, which mounts them with their assets.

Pages are server-rendered Jinja2 with one context object each; the scripts in static/js add the live parts
(streaming progress, figures, sending messages) and never write user or model text as HTML.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any
from urllib.parse import urlencode

from fastapi import APIRouter, Depends, FastAPI, Form, Request
from fastapi.responses import HTMLResponse, JSONResponse, RedirectResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import ValidationError
from starlette.concurrency import run_in_threadpool

from app.api.auth import LoginRequired, require_key
from app.api.chat import ConversationSummary, conversation, recent_conversations
from app.api.deps import sessions_of
from app.api.errors import ApiProblem
from app.api.serialize import candidate_item, document_of
from app.documents import RunDocument
from app.pipeline import RunOptions, RunRequest
from app.problem.spec import ProblemSpec
from app.result import RunStatus
from app.store import repository as repo
from app.web import assets, auth, data, downloads, timelines
from app.web.figures import may_have_improved, run_view
from app.web.geometry import parse_spec
from app.web.history import HistoryQuery, HistoryRow, history_page
from app.web.rendering import render
from app.web.summary import instance_title, location_rows, summarise
from app.web.timelines import fleet_layer, names_of

router = APIRouter(include_in_schema=False)
CANDIDATES_PER_PAGE = 100


@dataclass(frozen=True)
class Example:
    """A template's example request, one click away on the chat page."""

    id: str
    title: str
    request: str


@dataclass(frozen=True)
class ChatPage:
    conversations: list[ConversationSummary]
    examples: list[Example]
    conversation_id: str | None
    time_limit_s: float
    model: str | None  # the configured model's name: the composer then offers its routes (None: no model)


@dataclass(frozen=True)
class HistoryPage:
    rows: list[HistoryRow]
    query: HistoryQuery
    next_url: str | None
    statuses: tuple[RunStatus, ...]
    templates: list[tuple[str, str]]


@dataclass(frozen=True)
class RunPage:
    run: RunDocument
    request_text: str | None
    instance_title: str | None  # a run of an uploaded instance file is titled by it, not by the file's first lines
    summary: dict[str, Any] | None
    locations: list[dict[str, Any]]
    more_locations: int
    spec_json: str
    messages: list[dict[str, Any]]
    candidates: list[dict[str, Any]]
    candidates_next_url: str | None
    template_title: str | None
    time_limit_s: float
    can_rerun: bool
    terminal: bool
    generators: list[str]  # the model's generators the run was asked for ("let the model propose routes too")
    fleet: dict[str, Any] | None = None  # a fleet run: each vehicle's day and the stops left out (timelines.py)
    vehicle_names: list[str] | None = None  # a fleet run: route i's vehicle, as the request names it


def _examples() -> list[Example]:
    return [Example(t.id, t.title, t.example_request) for t in data.templates()]


@router.get("/", response_class=HTMLResponse)
def chat(request: Request, c: str | None = None) -> Response:
    sessions = sessions_of(request)
    page = ChatPage(
        conversations=recent_conversations(sessions),
        examples=_examples(),
        conversation_id=c if c and conversation(sessions, c) is not None else None,
        time_limit_s=request.app.state.settings.default_time_limit_s,
        model=_model_name(request),
    )
    return render(request, "chat.html", page, title="Chat")


def _model_name(request: Request) -> str | None:
    settings = request.app.state.settings
    return str(settings.llm_model) if settings.model_configured() else None


def asked_generators(run_input: dict[str, Any]) -> list[str]:
    """The model's generators a run was asked for (options.generators, as stored with its input)."""
    options = run_input.get("options") or {}
    return [str(name) for name in options.get("generators") or []]


@router.get("/runs", response_class=HTMLResponse)
def runs(request: Request) -> Response:
    query = HistoryQuery.from_params(dict(request.query_params))
    rows, cursor = history_page(sessions_of(request), query)
    next_url = "/runs?" + urlencode(query.params(cursor=cursor)) if cursor else None
    page = HistoryPage(
        rows=rows,
        query=query,
        next_url=next_url,
        statuses=tuple(RunStatus),
        templates=[(t.id, t.title) for t in data.templates()],
    )
    return render(request, "runs.html", page, title="History")


@router.get("/runs/{run_id}", response_class=HTMLResponse)
def run_detail(request: Request, run_id: str, candidates: str | None = None) -> Response:
    sessions = sessions_of(request)
    run = data.get_run(sessions, run_id)
    if run is None:
        return render(request, "not_found.html", {"what": f"run {run_id}"}, title="Not found", status_code=404)
    spec = parse_spec(run.problem)
    items, cursor = data.candidate_page(sessions, run.id, candidates, CANDIDATES_PER_PAGE)
    messages = (conversation(sessions, run.conversation_id) or {}).get("messages", []) if run.conversation_id else []
    titles = {t.id: t.title for t in data.templates()}
    document = document_of(run)
    title = instance_title(spec) if spec is not None and run.input.get("instance") is not None else None
    page = RunPage(
        run=document,
        request_text=run.request_text,
        instance_title=title,
        summary=summarise(spec) if spec is not None else None,
        locations=location_rows(spec) if spec is not None else [],
        more_locations=max(0, len(spec.locations) - len(location_rows(spec))) if spec is not None else 0,
        spec_json=json.dumps(run.problem, indent=2) if run.problem is not None else "",
        messages=messages,
        candidates=[candidate_item(c) for c in items],
        candidates_next_url=f"/runs/{run.id}?{urlencode({'candidates': cursor})}#candidates" if cursor else None,
        template_title=titles.get(run.template or ""),
        time_limit_s=document.progress.time_limit_s or request.app.state.settings.default_time_limit_s,
        can_rerun=spec is not None,
        terminal=run.terminal,
        generators=asked_generators(run.input),
        fleet=fleet_layer(spec, run.best) if spec is not None else None,
        vehicle_names=names_of(spec) if spec is not None and spec.routes.vehicles is not None else None,
    )
    return render(request, "run.html", page, title=title or f"Run {run.id[:8]}")


@router.post("/runs/{run_id}/rerun")
async def rerun(request: Request, run_id: str, time_limit_s: float = Form(gt=0, le=3600)) -> Response:
    """Solve the same problem again with another time limit; answers with the new run's page. The model's
    generators the run was asked for are asked again while a model is configured."""
    sessions = sessions_of(request)
    run = await run_in_threadpool(data.get_run, sessions, run_id)
    if run is None or run.problem is None:
        raise ApiProblem(404, "Not found", f"no run {run_id!r} with a problem to solve again", field="id")
    from app.api.runs import create_run_record

    options = RunOptions(time_limit_s=time_limit_s)
    if request.app.state.settings.model_configured():
        try:  # the stored options as they were asked (a run stored under an older schema: the time limit only)
            options = RunOptions.model_validate({**(run.input.get("options") or {}), "time_limit_s": time_limit_s})
        except ValidationError:
            pass
    body = RunRequest(problem=ProblemSpec.model_validate(run.problem), options=options)
    created = await run_in_threadpool(create_run_record, sessions, body)
    return RedirectResponse(f"/runs/{created.id}", status_code=303)


@router.get("/runs/{run_id}/view.json")
def view_json(request: Request, run_id: str) -> JSONResponse:
    """What a run's card and figures draw (see app.web.figures); the page scripts poll it while a run is live."""
    sessions = sessions_of(request)
    run = data.get_run(sessions, run_id)
    if run is None:
        raise ApiProblem(404, "Not found", f"no run {run_id!r}", field="id")
    points = data.candidate_points(sessions, run.id)
    first = data.first_feasible(sessions, run.id) if may_have_improved(run, points) else None
    view = run_view(run, points, repo.run_reply(sessions, run.id), first)
    return JSONResponse(view, headers={"Cache-Control": "no-store"})


def api_docs_page(request: Request, assets_url: str) -> Response:
    """The /docs page (app.api.apidocs routes it): Swagger UI's files from `assets_url`, under the pages' CSP."""
    return render(request, "apidocs.html", {"assets": assets_url}, title="API")


def install_web(app: FastAPI) -> None:
    """Mount the pages, downloads, vendored assets and /static on `app`.

    Everything that shows runs needs the API key's cookie when a key is configured (app.api.auth.require_key;
    the login form is app.web.auth's); the vendored assets and /static hold no data and stay open."""
    signed_in = [Depends(require_key)]
    app.add_exception_handler(LoginRequired, auth.on_login_required)
    app.include_router(auth.router)
    app.include_router(assets.router)
    app.include_router(downloads.router, dependencies=signed_in)
    app.include_router(router, dependencies=signed_in)
    app.include_router(timelines.router)  # under /api/: app.api.guards.ApiKey asks for the key
    app.mount("/static", StaticFiles(directory=assets.STATIC_DIR), name="static")
