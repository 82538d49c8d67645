"""Small named problems and a way to store finished runs through the repository (no mocks, no worker)."""

from __future__ import annotations

from typing import Any

from app.pipeline import RunInput, best_answer
from app.problem.spec import ProblemSpec
from app.solve.types import Candidate
from app.store import repository as repo
from app.store.db import SessionFactory
from app.verify import compile_spec, verify

XSS = '<img src=x onerror="window.__xss=1"><script>window.__xss=2</script>'


def two_routes(name: str = "two vans from D") -> dict[str, Any]:
    """Two routes from depot D over four stops with a length limit: a plain, drawable x/y problem."""
    return {
        "name": name,
        "locations": [
            {"label": "D", "x": 0, "y": 0},
            {"label": "A", "x": 3, "y": 4, "demand": 2},
            {"label": "B", "x": 6, "y": 0, "demand": 1},
            {"label": "C", "x": -2, "y": 5, "demand": 3},
            {"label": "E", "x": -4, "y": -1, "demand": 1},
        ],
        "routes": {"count": 2, "start": "D"},
        "constraints": [{"kind": "max_route_length", "limit": 40}, {"kind": "capacity", "capacity": 5}],
    }


def geo_trip() -> dict[str, Any]:
    """Three Midwest cities by lat/lon from Chicago: a haversine problem drawn on the offline world map."""
    return {
        "name": "Chicago loop",
        "locations": [
            {"label": "Chicago", "lat": 41.8781, "lon": -87.6298},
            {"label": "Milwaukee", "lat": 43.0389, "lon": -87.9065},
            {"label": "Detroit", "lat": 42.3314, "lon": -83.0458},
            {"label": "Indianapolis", "lat": 39.7684, "lon": -86.1581},
        ],
        "metric": "haversine_km",
        "routes": {"count": 1, "start": "Chicago"},
    }


def store_finished_run(
    sessions: SessionFactory,
    problem: dict[str, Any],
    candidates: list[list[list[str]]],
    request_text: str | None = None,
    conversation_id: str | None = None,
    template: str | None = None,
    reply: str | None = None,
    notes: list[str] | None = None,
    options: dict[str, Any] | None = None,
) -> str:
    """Queue a run, claim it and finish it with the given candidate routes (the last feasible one is best),
    exactly as a worker would: every candidate verified and stored, then the result."""
    spec = ProblemSpec.model_validate(problem)
    run_input = RunInput.model_validate(
        {"problem": spec, "conversation_id": conversation_id, **({"options": options} if options else {})}
    )
    run = repo.create_run(
        sessions,
        input=run_input.model_dump(mode="json", exclude_none=True),
        problem=spec.model_dump(mode="json"),
        conversation_id=conversation_id,
        request_text=request_text or spec.name,
    )
    claim = repo.claim_next_run(sessions, "test", lease_s=60)
    assert claim is not None and claim.run_id == run.id
    compiled = compile_spec(spec)
    stored, best, history = [], None, []
    for seq, routes in enumerate(candidates):
        verdict = verify(compiled, routes)
        elapsed = 0.1 * (seq + 1)
        found = Candidate(
            routes=routes,
            generator=("construct", "local_search")[seq % 2],
            iteration=seq,
            elapsed_s=elapsed,
            verdict=verdict,
        )
        stored.append(
            repo.NewCandidate(
                seq,
                routes,
                verdict.cost,
                verdict.feasible,
                [v.as_dict() for v in verdict.violations],
                found.generator,
                seq,
                elapsed,
            )
        )
        if verdict.feasible and (best is None or verdict.cost < best.verdict.cost):
            best = found
            history.append({"t": elapsed, "iteration": seq, "best_cost": verdict.cost})
    repo.add_candidates(sessions, run.id, claim.lease_token, stored, repo.Progress(len(stored), None, 0.5))
    document = best_answer(spec, _Result(best)) if best is not None else None
    repo.finish_run(
        sessions,
        run.id,
        claim.lease_token,
        "succeeded" if best else "failed",
        best=document,
        cost_history=history,
        template=template,
        reply=reply,
        notes=notes or [],
        elapsed_s=0.5,
        error=None if best else "No feasible answer was found.",
    )
    return run.id


class _Result:
    """The few facts best_answer reads from a solve result."""

    def __init__(self, best: Candidate) -> None:
        self.best = best
        self.optimal = False
        self.lower_bound = best.verdict.cost * 0.95

    def unassigned_reason(self, stop: str) -> str:
        return "optional"
