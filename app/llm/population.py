"""The paper's refinement as it describes it: a population of verified candidates, bred by the model.

Why a population: the paper's self-comparison is "inspired by genetic-algorithm-style refinement" (compare
candidates, keep the best, improve). A single chain of improve prompts (app/llm/route_generator.py) keeps
one line of descent; a population lets the model combine two good answers as a crossover would.

First `population` answers to the formulation alone (sampled at `temperature`, so they differ), each
verified; with `from_incumbent` the solvers' best feasible candidate joins them (the hybrid the paper names
as future work). Then each round shows the model the best `shown` members with their verified costs and
their violations in words and asks for `population` offspring, alternating "improve member i" and "combine
members i and j"; every offspring is verified and the population keeps its best `population` members (the
elite survive, so a later round's verified improvement is never lost). The rounds stop when they are done,
the run's budget is spent, or the model fails. Every call goes through the client with its temperature,
which the call log stores with the prompt.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from app.llm.client import ChatClient
from app.llm.errors import LlmError
from app.llm.route_generator import MAX_STOPS, SYSTEM, formulation, parse_routes
from app.solve.types import Budget, Candidate, Proposal, Traits
from app.verify import Compiled, Verdict, verify


@dataclass(frozen=True)
class Member:
    """One verified candidate of the population."""

    routes: list[list[str]]
    verdict: Verdict

    @property
    def rank(self) -> tuple[float, ...]:
        """Feasible first, then fewer violations, then the verifier's own order (cost)."""
        v = self.verdict
        return (0.0 if v.feasible else 1.0, float(len(v.violations)), *v.rank)


def describe(member: Member, number: int) -> str:
    """A member as the model sees it: its routes, its verified cost, and its violations in words."""
    routes = "\n".join(f"  Route {i + 1}: {' -> '.join(r) or '(empty)'}" for i, r in enumerate(member.routes))
    v = member.verdict
    state = f"feasible, cost {v.cost:.2f}" if v.feasible else "infeasible: " + "; ".join(v.messages()[:5])
    return f"Candidate {number} ({state}):\n{routes}"


def offspring_prompt(members: list[Member], task: str) -> str:
    """One breeding request: the best members so far, then what to make of them."""
    shown = "\n".join(describe(m, i + 1) for i, m in enumerate(members))
    return (
        "The best candidates so far, each verified (route lists leave out the depots):\n"
        f"{shown}\n{task} Answer with the routes only, in the required format."
    )


def tasks(count: int, shown: int) -> list[str]:
    """`count` breeding tasks over `shown` members, alternating improve and combine (a crossover needs two)."""
    found = []
    for k in range(count):
        i = k % max(1, shown)
        if k % 2 == 1 and shown >= 2:
            j = (i + 1) % shown
            found.append(
                f"Combine candidates {i + 1} and {j + 1}: keep the good parts of each and write one feasible "
                "solution cheaper than both."
            )
        else:
            found.append(f"Improve candidate {i + 1}: fix any violation and make it cheaper.")
    return found


class LLMPopulationGenerator:
    """Routes bred by the model over rounds from a verified population (see the module's docstring)."""

    name = "llm_population"
    traits = Traits(share=0.5)

    def __init__(
        self,
        client: ChatClient,
        population: int = 4,
        rounds: int = 3,
        shown: int = 3,
        temperature: float = 0.7,
        from_incumbent: bool = False,
    ) -> None:
        self.client = client
        self.population = max(1, population)
        self.rounds = max(0, rounds)
        self.shown = max(1, shown)
        self.temperature = temperature
        self.from_incumbent = from_incumbent

    def supports(self, problem: Compiled) -> bool:
        return 0 < len(problem.stops) <= MAX_STOPS

    def _ask(self, messages: list[dict[str, str]], purpose: str) -> str | None:
        try:
            return self.client.complete(messages, purpose=purpose, temperature=self.temperature).text
        except LlmError:
            return None

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        opening = [{"role": "system", "content": SYSTEM}, {"role": "user", "content": formulation(problem)}]
        members: list[Member] = []
        if self.from_incumbent:
            feasible = [c for c in incumbents if c.verdict.feasible]
            if feasible:
                top = min(feasible, key=lambda c: c.verdict.rank)
                members.append(Member([list(r) for r in top.routes], top.verdict))
        for _ in range(self.population):
            if budget.expired():
                return
            text = self._ask(opening, "generate.population.seed")
            if text is None:
                return
            routes = parse_routes(text, problem)
            yield Proposal(routes=routes, generator=self.name, iteration=0)
            members.append(Member(routes, verify(problem, routes)))
        for round_number in range(1, self.rounds + 1):
            members = sorted(members, key=lambda m: m.rank)[: self.population]
            best = members[: self.shown]
            for task in tasks(self.population, len(best)):
                if budget.expired():
                    return
                text = self._ask(
                    [*opening, {"role": "user", "content": offspring_prompt(best, task)}], "generate.population"
                )
                if text is None:
                    return
                routes = parse_routes(text, problem)
                yield Proposal(routes=routes, generator=self.name, iteration=round_number)
                members.append(Member(routes, verify(problem, routes)))
