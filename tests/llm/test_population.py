"""The population refinement (app/llm/population.py) against a scripted model on loopback: what the model is
shown (costs and violations in words), that a later round's verified improvement is kept, that the budget
holds, that the temperature is sent and logged, and the hybrid start from the solvers' incumbent."""

from __future__ import annotations

from typing import Any

from app.llm.budget import LlmBudget
from app.llm.client import ChatClient
from app.llm.population import LLMPopulationGenerator, Member, tasks
from app.problem.spec import ProblemSpec
from app.solve.portfolio import solve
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
MISSES_C = "Route 1: D -> A -> B -> D"
CROSSING = "Route 1: D -> A -> C -> B -> D"  # feasible, 4 + 5.66 + 4 + 5.66
OPTIMUM = "Route 1: D -> A -> B -> C -> D"  # 16
REPEATS_A = "Route 1: D -> A -> A -> B -> C -> D"


class Breeder:
    """Seeds: one answer missing C, then the crossing tour. Breeding: 'improve' in the first round gives the
    optimum; everything after that (and every 'combine') gives an answer that visits A twice."""

    def __init__(self) -> None:
        self.seeds = 0
        self.bred = 0

    def __call__(self, body: dict[str, Any], number: int) -> Reply:
        messages = body["messages"]
        if len(messages) == 2:
            self.seeds += 1
            return Reply(MISSES_C if self.seeds == 1 else CROSSING)
        self.bred += 1
        asked = messages[-1]["content"]
        return Reply(OPTIMUM if self.bred == 1 and "Improve candidate 1" in asked else REPEATS_A)


class Calls(list[tuple[Any, ...]]):
    def __call__(self, *args: Any) -> None:
        self.append(args)


def _run(script: Any, generator_options: dict[str, Any], budget: LlmBudget | None = None) -> tuple[Any, ...]:
    problem = compile_spec(SPEC)
    calls = Calls()
    with ScriptedServer(script) as server, ChatClient(server.url, "scripted", logger=calls, budget=budget) as client:
        generator = LLMPopulationGenerator(client, **generator_options)
        result = solve(problem, 10.0, SolveCallbacks(), lambda: False, [generator], 0, twins=False)
    return problem, result, server.requests, calls


def test_a_later_rounds_verified_improvement_is_kept_and_violations_go_back_in_words() -> None:
    problem, result, requests, calls = _run(Breeder(), {"population": 2, "rounds": 2, "shown": 2})
    assert len(requests) == 2 + 2 * 2  # two seeds, then two offspring in each of two rounds
    first_breeding = requests[2].body["messages"][-1]["content"]
    assert "C is never visited" in first_breeding  # the broken seed's violations, in words
    assert "feasible, cost 19.31" in first_breeding  # the crossing tour with its verified cost
    assert "Combine candidates 2 and 1" in requests[3].body["messages"][-1]["content"]
    second_round = requests[4].body["messages"][-1]["content"]
    assert second_round.index("feasible, cost 16.00") < second_round.index("feasible, cost 19.31")  # best first
    assert result.best is not None and result.best.verdict.feasible and result.best.verdict.cost == 16.0
    assert result.best.generator == "llm_population" and result.best.iteration == 1
    assert all(r.body["temperature"] == 0.7 for r in requests)
    assert [c[-1] for c in calls] == [0.7] * len(requests) and all(len(c) == 9 for c in calls)
    assert verify(problem, [["A", "A", "B", "C"]]).feasible is False  # what later rounds sent is never kept


def test_the_budget_holds() -> None:
    """120 tokens a call (the scripted usage): a budget of 360 tokens allows three calls, whatever the rounds."""
    _, result, requests, _ = _run(Breeder(), {"population": 4, "rounds": 3}, LlmBudget(seconds=30, max_tokens=360))
    assert len(requests) == 3
    assert result.best is not None and result.best.verdict.cost > 16.0  # the third call was a seed, no breeding


def test_the_hybrid_starts_from_the_solvers_incumbent() -> None:
    problem = compile_spec(SPEC)
    routes = [["A", "B", "C"]]
    incumbent = Candidate(routes=routes, generator="tsp", iteration=0, elapsed_s=0.0, verdict=verify(problem, routes))
    seen: list[str] = []

    def script(body: dict[str, Any], number: int) -> Reply:
        seen.append(body["messages"][-1]["content"])
        return Reply(CROSSING)

    with ScriptedServer(script) as server, ChatClient(server.url, "scripted") as client:
        generator = LLMPopulationGenerator(client, population=1, rounds=1, from_incumbent=True, temperature=0.2)
        proposals = list(generator.generate(problem, Budget(10.0), [incumbent]))
    assert len(proposals) == 2 and server.requests[0].body["temperature"] == 0.2
    assert "Candidate 1 (feasible, cost 16.00):\n  Route 1: A -> B -> C" in seen[1]  # the incumbent is shown first


def test_breeding_alternates_improve_and_combine() -> None:
    assert [t.split(":")[0] for t in tasks(4, 3)] == [
        "Improve candidate 1",
        "Combine candidates 2 and 3",
        "Improve candidate 3",
        "Combine candidates 1 and 2",
    ]
    assert all(t.startswith("Improve") for t in tasks(3, 1))  # one member: nothing to combine
    broken = Member([["A"]], verify(compile_spec(SPEC), [["A"]]))
    assert broken.rank[0] == 1.0


def test_through_a_real_server_every_call_is_stored_with_its_temperature(tmp_path: Any) -> None:
    """options.generators ["llm_population"] on a live server: the population's candidates are stored beside the
    solvers', and llm_calls keeps each call's purpose, prompt and temperature (sent from the run's child)."""
    import httpx
    from sqlalchemy import create_engine, text

    from tests.api.conftest import wait_for
    from tests.llm.test_pipeline_live import _server

    with ScriptedServer(Breeder()) as model:
        server = _server(tmp_path, model.url, budget_s=20)
        try:
            with httpx.Client(base_url=server.url, timeout=30) as client:
                options = {"time_limit_s": 5, "generators": ["llm_population"], "population_size": 2}
                body = {
                    "problem": SPEC.model_dump(mode="json", exclude_none=True),
                    "options": options | {"population_rounds": 1},
                }
                run_id = client.post("/api/v1/runs", json=body).json()["id"]
                document = wait_for(client, run_id)
                candidates = client.get(f"/api/v1/runs/{run_id}/candidates").json()["items"]
        finally:
            server.stop()
    assert document["status"] == "succeeded" and document["best"]["total_cost"] == 16.0
    ours = [c for c in candidates if c["generator"] == "llm_population"]
    assert len(ours) == 4 and [c["feasible"] for c in ours] == [False, True, True, False]
    engine = create_engine(f"sqlite:///{tmp_path / 'llm.db'}")
    try:
        with engine.connect() as connection:
            rows = connection.execute(text("SELECT run_id, purpose, temperature, messages FROM llm_calls ORDER BY id"))
            calls = [dict(row._mapping) for row in rows]
    finally:
        engine.dispose()
    assert [c["purpose"] for c in calls] == ["generate.population.seed"] * 2 + ["generate.population"] * 2
    assert all(c["run_id"] == run_id and c["temperature"] == 0.7 for c in calls)
    assert "C is never visited" in calls[2]["messages"]  # the stored prompt carries the violations in words
