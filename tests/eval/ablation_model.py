"""A scripted model for the ablation: it reads each case as a competent model would (the ProblemSpec built
from the case's own ground truth) and writes routes from a fixed per-case plan, so the expected Table 1
numbers follow from the plan alone.

Plans (labels without depots are what the verifier sees):
- dev-tsp-01: a feasible tour in listed order first; the optimum when asked to improve (iteration helps).
- dev-md1-01: first misses H; fixed only when the feedback names H ("H is never visited"); improving gives
  the same routes again (iteration does not help).
- dev-dpd-01: the optimum at once; the same again when asked to improve.
- dev-ml-03: visits Q1 twice in every answer, so no arm is ever valid.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from tests.llm.scripted import Reply

DATA = Path(__file__).resolve().parent / "data" / "ablation_cases.jsonl"
LLM_CASES = ("dev-tsp-01", "dev-md1-01", "dev-dpd-01", "dev-ml-03")
TEMPLATE = {
    "tsp": "tsp",
    "multi_day_one_depot": "multi_day_one_depot",
    "multi_day_depot_per_day": "multi_day_depot_per_day",
    "max_length": "max_route_length",
}

TSP_FIRST = "Route 1: D -> A -> B -> C -> E -> F -> D"
TSP_BEST = "Route 1: D -> E -> A -> F -> B -> C -> D"
MD1_MISSING_H = "Route 1: Depot -> D -> C -> E -> F -> A -> B -> Depot\nRoute 2: Depot -> G -> Depot"
MD1_FIXED = "Route 1: Depot -> D -> C -> E -> F -> H -> A -> B -> Depot\nRoute 2: Depot -> G -> Depot"
DPD_BEST = "Route 1: H1 -> A -> H1\nRoute 2: H2 -> G -> B -> F -> D -> E -> C -> H2"
ML_REPEATS_Q1 = (
    "Route 1: Home -> Q7 -> Q9 -> Q2 -> Home\nRoute 2: Home -> Q8 -> Q1 -> Q6 -> Home\n"
    "Route 3: Home -> Q5 -> Q3 -> Q4 -> Q1 -> Home"
)


def load_cases(ids: tuple[str, ...] | None = None) -> list[dict[str, Any]]:
    cases = [json.loads(line) for line in DATA.read_text(encoding="utf-8").splitlines() if line.strip()]
    return [c for c in cases if ids is None or c["id"] in ids]


def spec_of(case: dict[str, Any]) -> dict[str, Any]:
    """The ProblemSpec a competent model writes: the case's locations and ground-truth structure."""
    expect = case["expect"]
    routes: dict[str, Any] = {"count": expect["num_routes"], "empty_allowed": expect["allow_empty_routes"]}
    starts, ends = expect["route_starts"], expect["route_ends"]
    if len(set(starts)) == 1 and starts == ends:
        routes["start"] = starts[0]
    else:
        routes["each"] = [{"start": s, "end": e} for s, e in zip(starts, ends, strict=True)]
    constraints = []
    if expect["max_route_length"] is not None:
        constraints.append({"kind": "max_route_length", "limit": expect["max_route_length"]})
    return {
        "locations": case["locations"],
        "metric": case["metric"],
        "routes": routes,
        "constraints": constraints,
        "objective": "total_distance",
    }


def route_cost(case: dict[str, Any], text: str) -> float:
    """Total euclidean length of 'Route k: A -> B' lines, from the case's coordinates (independent of the app)."""
    where = {loc["label"]: (loc["x"], loc["y"]) for loc in case["locations"]}
    total = 0.0
    for line in text.splitlines():
        stops = [s.strip() for s in line.split(":", 1)[1].split("->")]
        total += sum(math.dist(where[a], where[b]) for a, b in zip(stops, stops[1:], strict=False))
    return total


class AblationModel:
    """The script for ScriptedServer: interpretation requests and route-writing requests."""

    def __init__(self, cases: list[dict[str, Any]]) -> None:
        self.cases = cases

    def __call__(self, body: dict[str, Any], number: int) -> Reply:
        messages = body["messages"]
        if messages[0]["content"].startswith("You plan routes"):
            return Reply(self._routes(messages))
        return Reply(self._interpretation(messages))

    def _case_quoted(self, text: str) -> dict[str, Any]:
        quoted = text.split("<<<", 1)[1]
        return next(c for c in self.cases if c["text"] in quoted)

    def _interpretation(self, messages: list[dict[str, str]]) -> str:
        asked = messages[-1]["content"]
        case = self._case_quoted(messages[1]["content"])
        if "Template library:" in asked:
            return json.dumps({"template": TEMPLATE[case["category"]], "reason": "scripted"})
        return json.dumps(spec_of(case))

    def _routes(self, messages: list[dict[str, str]]) -> str:
        formulation = messages[1]["content"]
        last = messages[-1]["content"]
        first = len(messages) == 2
        if "Stops to visit: A, B, C, E, F." in formulation:
            return TSP_FIRST if first else TSP_BEST
        if "Stops to visit: A, B, C, D, E, F, G, H." in formulation:
            if first:
                return MD1_MISSING_H
            return MD1_FIXED if "H is never visited" in last or last.startswith("Earlier candidates") else MD1_MISSING_H
        if "Stops to visit: A, B, C, D, E, F, G." in formulation:
            return DPD_BEST
        if "Q1" in formulation:
            return ML_REPEATS_Q1
        raise AssertionError(f"no plan for this formulation: {formulation[:200]}")
