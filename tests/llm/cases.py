"""The shared dev cases (tests/llm/data) as a competent model would know them, and the scorer check.py uses.

`truth_spec` writes a case's ground truth (`expect`) as the ProblemSpec a model that understood the request
would answer; `score` is check.py's own `score_case`, loaded from the verbatim copy in data/, so the LLM and
the built-in interpreter are judged by exactly the rule the evaluation uses.
"""

from __future__ import annotations

import importlib.util
import json
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from types import ModuleType
from typing import Any

from app.pipeline import RunInput, RunOutcome, execute
from app.problem.spec import ProblemSpec
from app.solve.types import Candidate, SolveCallbacks

DATA = Path(__file__).resolve().parent / "data"


def load_cases() -> list[dict[str, Any]]:
    return [json.loads(line) for line in (DATA / "dev.jsonl").read_text().splitlines() if line.strip()]


def turns(case: dict[str, Any]) -> list[str]:
    """The user's messages, oldest first (the ground truth is for the state after the last)."""
    return list(case.get("turns") or [case.get("text") or ""])


@lru_cache(maxsize=1)
def checker() -> ModuleType:
    """check.py, imported from its copy in data/ (it is a script, not a package module)."""
    spec = importlib.util.spec_from_file_location("nl_cases_check", DATA / "check.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def score(case: dict[str, Any], answer: dict[str, Any]) -> tuple[bool, str]:
    """check.py's verdict on one answer line."""
    ok, message = checker().score_case(case, answer)
    return bool(ok), str(message)


def run_case(
    case: dict[str, Any],
    on_llm_call: Callable[..., None] = lambda *args: None,
    generators: list[str] | None = None,
    time_limit_s: float = 2.0,
) -> tuple[RunOutcome, list[Candidate]]:
    """The case through app.pipeline.execute as the worker runs a message (earlier turns as history), with
    whatever model the settings name; returns the outcome and every candidate the solve verified."""
    said = turns(case)
    options = {"time_limit_s": time_limit_s, "generators": generators}
    run_input = RunInput.model_validate({"message": said[-1], "history": said[:-1], "options": options})
    seen: list[Candidate] = []
    callbacks = SolveCallbacks(on_candidate=seen.append, on_llm_call=on_llm_call)
    return execute(run_input, None, callbacks, lambda: False), seen


def answer_line(case: dict[str, Any], outcome: RunOutcome) -> dict[str, Any]:
    """A run's outcome as an answer line, mapped as the eval harness maps it."""
    line: dict[str, Any] = {"id": case["id"], "outcome": "error", "routes": []}
    if outcome.status == "succeeded" and outcome.best:
        line["outcome"] = "solved"
        line["routes"] = [list(route["stops"]) for route in outcome.best["routes"]]
    elif outcome.status == "needs_input":
        line["outcome"] = "clarify"
    return line


def truth_spec(case: dict[str, Any]) -> ProblemSpec | None:
    """The ProblemSpec the case's ground truth describes; None for bad inputs that have no problem to state."""
    expect = case["expect"]
    if "stops" not in expect:
        return None
    depots = [*expect["route_starts"], *(end for end in expect["route_ends"] if end is not None)]
    optional = expect.get("optional_stops") or {}
    wanted = {*depots, *expect["stops"], *optional}
    locations = [_location(loc, expect) for loc in case["locations"] if loc["label"] in wanted]
    objective = "longest_route" if expect["objective"] == "max_route_length" else "total_distance"
    return ProblemSpec.model_validate(
        {
            "locations": locations,
            "metric": case["metric"],
            "routes": _routes(expect),
            "constraints": _constraints(expect),
            "objective": objective,
        }
    )


def _location(loc: dict[str, Any], expect: dict[str, Any]) -> dict[str, Any]:
    label = loc["label"]
    out: dict[str, Any] = {"label": label}
    out.update({key: loc[key] for key in ("x", "y", "lat", "lon") if key in loc})
    demands = expect.get("demands") or {}
    if label in demands:
        out["demand"] = demands[label]
    time = expect.get("time") or {}
    if label in (time.get("service_min") or {}):
        out["service_time"] = time["service_min"][label]
    if label in (time.get("windows_min") or {}):
        out["window"] = time["windows_min"][label]
    optional = expect.get("optional_stops") or {}
    if label in optional:
        out["prize"] = optional[label]
    return out


def _ends(start: str, end: str | None) -> dict[str, Any]:
    if end is None:
        return {"start": start, "open_end": True}
    return {"start": start} if end == start else {"start": start, "end": end}


def _routes(expect: dict[str, Any]) -> dict[str, Any]:
    starts, ends = expect["route_starts"], expect["route_ends"]
    if expect["num_routes"] is None:
        return {"count": None, "min_count": 1, "max_count": expect.get("max_routes"), **_ends(starts[0], ends[0])}
    shape: dict[str, Any] = {"count": expect["num_routes"], "empty_allowed": bool(expect["allow_empty_routes"])}
    if len(set(zip(starts, ends, strict=True))) == 1:
        return {**shape, **_ends(starts[0], ends[0])}
    return {**shape, "each": [{"start": s, "end": e} for s, e in zip(starts, ends, strict=True)]}


def _constraints(expect: dict[str, Any]) -> list[dict[str, Any]]:
    found: list[dict[str, Any]] = []
    if expect.get("max_route_length") is not None:
        found.append({"kind": "max_route_length", "limit": expect["max_route_length"]})
    if expect.get("capacity") is not None:
        found.append({"kind": "capacity", "capacity": expect["capacity"]})
    time = expect.get("time")
    if time:  # the cases count speed per hour and time in minutes; the spec's speed is distance per time unit
        window = {"speed": time["speed"] / 60.0, "start_time": time["start_min"], "end_by": time["depot_close_min"]}
        found.append({"kind": "time_windows", **window})
    found += [{"kind": "precedence", "before": a, "after": b} for a, b in expect.get("precedence") or []]
    assigned = (expect.get("fixed_assignments") or {}).items()
    found += [{"kind": "assignment", "stop": stop, "route": day} for stop, day in assigned]
    return found
