"""Scripted models for the shared dev cases: one that answers like a competent model and one that makes the
paper's typical mistakes (missing or repeated cities, a wrong depot, a wrong count).

Both read the request where a real model would, from the conversation quoted in the prompt, and answer in
the interpreter's protocol (template choice, then the spec; or the route generator's 'Route k:' lines). What
they know about a request is its case's ground truth (tests/llm/cases.py); they never see the built-in
interpreter's reading.
"""

from __future__ import annotations

import copy
import json
import re
from typing import Any

from app.library.match import match_template
from app.llm.prompts import conversation_block
from app.problem.spec import ProblemSpec
from tests.llm.cases import truth_spec, turns
from tests.llm.scripted import Reply, Script, purpose_of

# What the ground truth does not spell out as a spec: a competent model still formulates the infeasible request
# as written (3 routes from Depot, each at most 40 long); the verdict of infeasibility is the solver's to give.
STATED: dict[str, dict[str, Any]] = {
    "dev-bad-01": {"routes": {"count": 3, "start": "Depot"}, "constraints": [{"kind": "max_route_length", "limit": 40}]}
}
MISTAKES = ("missing city", "repeated city", "wrong depot", "wrong count")


def case_in(body: dict[str, Any], cases: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The case whose conversation the prompt quotes (the first user message holds it)."""
    prompt = body["messages"][1]["content"]
    return next((c for c in cases if conversation_block(turns(c), None) in prompt), None)


def knowledge(case: dict[str, Any]) -> dict[str, Any]:
    """{"spec": ProblemSpec as JSON} for a request that states a problem, else {"question": what to ask}."""
    spec = truth_spec(case)
    if spec is not None:
        return {"spec": spec.model_dump(mode="json")}
    if case["id"] in STATED:
        spec = ProblemSpec.model_validate({"locations": case["locations"], **STATED[case["id"]]})
        return {"spec": spec.model_dump(mode="json")}
    missing = case["expect"].get("missing")
    if missing:
        return {"question": f"Where is {', '.join(missing)}? Please give its coordinates."}
    return {"question": "Which places should the route visit, and where does it start and end?"}


def _choice(known: dict[str, Any]) -> str:
    if "question" in known:
        return json.dumps({"template": "none", "question": known["question"]})
    template = match_template(ProblemSpec.model_validate(known["spec"]))
    return json.dumps({"template": template.id if template else "none", "reason": "scripted"})


def _unknown() -> Reply:
    return Reply(status=500, body=json.dumps({"error": {"message": "scripted: this request is not in the cases"}}))


def competent_for(cases: list[dict[str, Any]]) -> Script:
    """Picks the template the request is exactly (or none), then answers its ground-truth spec; asks when the
    request lacks a needed fact."""

    def script(body: dict[str, Any], number: int) -> Reply:
        case = case_in(body, cases)
        if case is None:
            return _unknown()
        known = knowledge(case)
        if purpose_of(body) == "match":
            return Reply(_choice(known))
        return Reply(json.dumps(known.get("spec")))

    return script


def mistake_of(case: dict[str, Any], cases: list[dict[str, Any]]) -> str:
    """Which mistake the blundering model makes when interpreting this case."""
    return MISTAKES[[c["id"] for c in cases].index(case["id"]) % len(MISTAKES)]


def blundering_for(cases: list[dict[str, Any]]) -> Script:
    """Interprets with one typical mistake per case (corrected only when a repair quotes a validation error),
    and writes routes that always miss or repeat a city, start at a stop or have one route too many."""

    def script(body: dict[str, Any], number: int) -> Reply:
        purpose = purpose_of(body)
        if purpose == "routes":
            return Reply(blundered_routes(body))
        case = case_in(body, cases)
        if case is None:
            return _unknown()
        known = knowledge(case)
        if purpose == "match":
            return Reply(_choice(known))
        if purpose == "repair" or "spec" not in known:
            return Reply(json.dumps(known.get("spec")))
        return Reply(json.dumps(mistaken(known["spec"], mistake_of(case, cases))))

    return script


def mistaken(spec: dict[str, Any], kind: str) -> dict[str, Any]:
    """The spec with one of the paper's interpretation mistakes, on a stop no constraint names."""
    spec = copy.deepcopy(spec)
    parsed = ProblemSpec.model_validate(spec)
    named = {label for c in parsed.constraints for label in c.labels()} | set(parsed.depot_labels())
    free = [loc for loc in spec["locations"] if loc["label"] not in named]
    routes = spec["routes"]
    if kind == "missing city":
        spec["locations"].remove(free[-1])
    elif kind == "repeated city":
        spec["locations"].append(dict(free[0]))
    elif kind == "wrong depot":
        depot = free[0]["label"]
        if routes.get("each"):
            routes["each"][0] = {"start": depot, "end": depot}
        else:
            routes["start"] = depot
    elif routes.get("each"):  # wrong count: one day more than asked
        routes["each"].append(dict(routes["each"][-1]))
        routes["count"] = len(routes["each"])
    else:
        routes["count"] = routes["count"] + 1 if routes.get("count") is not None else 1
    return spec


# --- the route generator's side --------------------------------------------------------------------------

ENDS = re.compile(r"^(?:Every route|Route (\d+)) starts at (.+) and ends at (.+)\.$")
OPEN_END = "its last stop (open end)"
ROUTE_MISTAKES = ("missing city", "repeated city", "wrong depot", "wrong count")


def blundered_routes(body: dict[str, Any]) -> str:
    """Routes for the formulation in the prompt, with a different typical mistake each round."""
    lines = body["messages"][1]["content"].splitlines()
    stops = next(line for line in lines if line.startswith("Stops to visit: "))[16:].rstrip(".").split(", ")
    ends = [(m.group(2), None if m.group(3) == OPEN_END else m.group(3)) for m in map(ENDS.match, lines) if m]
    count_line = next(line for line in lines if line.startswith("Number of routes: "))[18:].rstrip(".")
    upper = int(count_line.removeprefix("at most ")) if count_line.removeprefix("at most ").isdigit() else None
    rounds = sum(1 for m in body["messages"] if m["role"] == "assistant")
    kind = ROUTE_MISTAKES[(rounds + len(stops)) % len(ROUTE_MISTAKES)]
    if kind == "wrong count" and upper is None:
        kind = "missing city"  # with no limit on the count, one more route is no mistake
    count = (upper or 1) + (1 if kind == "wrong count" else 0)
    routes = [stops[i::count] for i in range(count)]
    if kind == "missing city":
        last = max(i for i, route in enumerate(routes) if route)
        routes[last] = routes[last][:-1]
    elif kind == "repeated city":
        routes[-1] = [*routes[-1], stops[0]]
    written = []
    for number, route in enumerate(routes, start=1):
        start, end = ends[min(number - 1, len(ends) - 1)]
        if kind == "wrong depot" and number == 1 and route:
            start, end = route[0], route[0]
            route = route[1:]
        written.append(f"Route {number}: {' -> '.join([start, *route, *([end] if end else [])])}")
    return "\n".join(written)
