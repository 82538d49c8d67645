"""The paper's LLM route generator against a scripted model making the paper's typical mistakes."""

from __future__ import annotations

from typing import Any

from app.llm.client import ChatClient
from app.llm.route_generator import LLMRouteGenerator, parse_routes
from app.pipeline import solve_problem
from app.problem.spec import ProblemSpec
from app.solve.types import Budget, Candidate, SolveCallbacks
from app.verify import compile_spec, verify
from tests.llm.scripted import Reply, ScriptedServer

SPEC = ProblemSpec.model_validate(
    {
        "locations": [
            {"label": "D", "x": 0, "y": 0},
            {"label": "A", "x": 0, "y": 4},
            {"label": "B", "x": 4, "y": 4},
            {"label": "C", "x": 4, "y": 0},
        ],
        "routes": {"count": 1, "start": "D"},
    }
)

ANSWERS = [
    "Route 1: D -> A -> B -> D",  # misses C
    "Route 1: D -> A -> C -> A -> B -> D",  # repeats A
    "Route 1: D -> A -> C -> B -> D",  # feasible, crossing: 4 + 5.66 + 4 + 5.66
    "Route 1: D -> A -> B -> C -> D",  # the optimum, 16
]


def _script(body: dict[str, Any], number: int) -> Reply:
    return Reply(ANSWERS[min(number, len(ANSWERS) - 1)])


def test_violations_go_back_in_words_and_the_model_improves() -> None:
    problem = compile_spec(SPEC)
    with ScriptedServer(_script) as server, ChatClient(server.url, "scripted", timeout_s=2.0) as client:
        proposals = list(LLMRouteGenerator(client, repair_rounds=3, improve_rounds=2).generate(problem, Budget(10), []))
    verdicts = [verify(problem, p.routes) for p in proposals]
    assert [v.feasible for v in verdicts[:4]] == [False, False, True, True]
    assert verdicts[3].cost == 16.0 and verdicts[2].cost > 16.0
    first_prompt = server.requests[0].all_text
    assert "Distance matrix" in first_prompt and "starts at D" in first_prompt
    repair = server.requests[1].body["messages"][-1]["content"]
    assert "C is never visited" in repair
    assert "A is visited twice" in server.requests[2].body["messages"][-1]["content"]
    improve = server.requests[3].body["messages"][-1]["content"]
    assert "Earlier candidates" in improve and "feasible" in improve


def test_parse_keeps_mistakes_for_the_verifier() -> None:
    problem = compile_spec(SPEC)
    routes = parse_routes("Here you go:\nRoute 1: D -> A -> Z -> D\n", problem)
    assert routes == [["A", "Z"]]
    assert any(v.kind == "unknown_stop" for v in verify(problem, routes).violations)


def test_llm_candidates_sit_beside_the_solvers_and_the_answer_is_verified() -> None:
    """With the generator in the portfolio, its candidates are stored like any other; the best is verified."""
    seen: list[Candidate] = []
    with ScriptedServer(_script) as server, ChatClient(server.url, "scripted", timeout_s=2.0) as client:
        outcome = solve_problem(
            SPEC, 3.0, SolveCallbacks(on_candidate=seen.append), lead=[LLMRouteGenerator(client, 2, 0)]
        )
    generators = {c.generator for c in seen}
    assert "llm" in generators and len(generators) >= 2
    assert outcome.status == "succeeded" and outcome.best is not None
    assert outcome.best["feasible"] and outcome.best["total_cost"] == 16.0
