"""The VROOM-compatible endpoint: a problem in VROOM's input format, answered in VROOM's output format.

`POST /api/v1/vroom?time_limit_s=S` reads the body as VROOM 1.15's docs/API.md describes it
(app/vroom/input.py), stores a run of the fleet ProblemSpec like any other (its `Location` header names
it), waits for the worker, and answers 200 with the verified best answer in VROOM's output (app/vroom/
output.py). Input the format allows but that is malformed or not modelled yet is a 422 problem+json naming
the field, carrying VROOM's `code` 2 and `error` too.

Jobs given as coordinates without matrices are measured by the configured road engine, as VROOM asks OSRM;
with none configured that is a 422 naming `matrices`. The answer then carries `notes` (where its distances
and times came from: the engine, or the great-circle fallback when it did not answer), and a place the
engine cannot put on a road is a 422 with VROOM's `code` 3 (a routing error) naming the job's field.
"""

from __future__ import annotations

import asyncio
import dataclasses
import time
from typing import Annotated

from fastapi import APIRouter, Query, Request
from fastapi.responses import JSONResponse
from pydantic import ValidationError
from starlette.concurrency import run_in_threadpool

from app.api.deps import Sessions, sessions_of
from app.api.errors import ApiProblem
from app.api.runs import SOLVE_GRACE_S, SOLVE_POLL_S, create_run_record
from app.api.serialize import document_of
from app.config import Settings
from app.documents import RunDocument
from app.pipeline import RunOptions, RunRequest
from app.problem.spec import ProblemSpec
from app.result import TERMINAL, RunStatus
from app.store import repository as repo
from app.store.db import read_session
from app.vroom.input import VroomInput, VroomInputError, VroomProblem, read_vroom
from app.vroom.output import vroom_solution

router = APIRouter(prefix="/api/v1", tags=["vroom"])

TimeLimit = Annotated[float, Query(gt=0, le=3600, description="seconds of search")]


def _read(body: VroomInput) -> VroomProblem:
    try:
        return read_vroom(body)
    except VroomInputError as exc:
        raise ApiProblem(422, "Invalid VROOM input", str(exc), field=exc.field, code=2, error=str(exc)) from exc
    except ValidationError as exc:
        first = exc.errors()[0]
        detail = str(first.get("msg", "invalid input")).removeprefix("Value error, ")
        raise ApiProblem(422, "Invalid VROOM input", detail, code=2, error=detail) from exc


def _status(sessions: Sessions, run_id: str) -> RunStatus | None:
    with read_session(sessions) as session:
        return repo.run_status(session, run_id)


def _document(sessions: Sessions, run_id: str) -> RunDocument:
    with read_session(sessions) as session:
        run = repo.get_run(session, run_id)
    assert run is not None
    return document_of(run)


def _need_roads(problem: VroomProblem, settings: Settings) -> None:
    """Places as coordinates need a road engine to measure them: a 422 naming `matrices` without one."""
    if problem.by_road and not (settings.roads_tiles or settings.roads_url):
        detail = (
            "matrices: the places are [lon, lat] coordinates and no road engine is configured to measure them "
            "(ROUTEWRIGHT_ROADS_TILES or ROUTEWRIGHT_ROADS_URL); send custom matrices instead"
        )
        raise ApiProblem(422, "Invalid VROOM input", detail, field="matrices", code=2, error=detail)


def _off_the_roads(problem: VroomProblem, document: RunDocument) -> None:
    """A run by road that failed before solving (the engine could not place some of its points): a 422 with
    VROOM's code 3 naming the first such place's field, not an internal error."""
    spec = document.problem or {}
    if not problem.by_road or document.status is not RunStatus.failed or spec.get("metric") != "road":
        return
    if spec.get("matrix") is not None:
        return
    error = document.error or "the road engine could not place every location"
    fields = problem.fields or {}
    field = next((fields[label] for label in fields if repr(label) in error), None)
    raise ApiProblem(422, "Places off the roads", error, field=field, code=3, error=error)


def _answer(problem: VroomProblem, document: RunDocument, location: str) -> JSONResponse:
    """VROOM's output for the run's best answer; a run with no feasible answer is VROOM's code 1."""
    _off_the_roads(problem, document)
    if problem.by_road and document.problem is not None:  # the engine's numbers, as the run resolved them
        problem = dataclasses.replace(problem, spec=ProblemSpec.model_validate(document.problem))
    best = document.best
    if document.status is not RunStatus.succeeded or best is None or not best.feasible:
        error = document.error or "no feasible answer was found"
        return JSONResponse({"code": 1, "error": error}, status_code=500, headers={"Location": location})
    routes = [[s for s in r.stops if s in problem.tasks] for r in best.routes]
    reasons = {u.stop: u.reason for u in best.unassigned}
    solving_ms = int(round(document.progress.elapsed_s * 1000))
    body = vroom_solution(problem, routes, reasons, solving_ms)
    if problem.by_road:
        body["notes"] = document.notes  # where the distances and times came from, the fallback named
    return JSONResponse(body, status_code=200, headers={"Location": location})


@router.post(
    "/vroom",
    summary="Solve a problem in VROOM's input format; answered in VROOM's output format",
    responses={202: {"model": RunDocument, "description": "Not finished within the wait; poll the Location"}},
)
async def solve_vroom(body: VroomInput, request: Request, time_limit_s: TimeLimit = 5.0) -> JSONResponse:
    """Waits up to the time limit plus 30 s (or ROUTEWRIGHT_SOLVE_WAIT_S, if shorter) for a worker, then
    answers 200 with VROOM's output, or 202 with the run so far."""
    problem = _read(body)
    _need_roads(problem, request.app.state.settings)
    sessions = sessions_of(request)
    run_body = RunRequest(problem=problem.spec, options=RunOptions(time_limit_s=time_limit_s))
    document = await run_in_threadpool(create_run_record, sessions, run_body)
    assert document.id is not None
    run_id = document.id
    location = f"/api/v1/runs/{run_id}"
    wait_s = time_limit_s + SOLVE_GRACE_S
    if (cap := request.app.state.settings.solve_wait_s) is not None:
        wait_s = min(wait_s, cap)
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        if await run_in_threadpool(_status, sessions, run_id) in TERMINAL:
            return _answer(problem, await run_in_threadpool(_document, sessions, run_id), location)
        await asyncio.sleep(SOLVE_POLL_S)
    document = await run_in_threadpool(_document, sessions, run_id)
    return JSONResponse(document.as_json(), status_code=202, headers={"Location": location})
