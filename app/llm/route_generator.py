"""The paper's LLM route generator, as one generator of the portfolio.

The model gets the structured formulation (the constraints in words, each route's ends, the objective, the
output format) and the distance matrix, and writes routes. The verifier's violations go back to it in words
until an answer is feasible or the repair rounds run out; then self-comparison rounds show it the earlier
candidates with their costs and ask it to improve on the best. The verifier judges every answer like any
other generator's; the model's own claims are never read.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence

from app.llm.client import ChatClient
from app.llm.errors import LlmError
from app.solve.types import Budget, Candidate, Proposal, Traits
from app.verify import Compiled, verify

MAX_STOPS = 60  # the matrix goes into the prompt; beyond this it stops being useful to a model
ROUTE_LINE = re.compile(r"^\s*(?:route|day|vehicle|robot)?\s*#?\s*(\d+)\s*[:.)-]\s*(.+)$", re.IGNORECASE)


class LLMRouteGenerator:
    """Routes written by a model, repaired from the verifier's words, then improved by self-comparison."""

    name = "llm"
    traits = Traits(share=0.5)  # half of the remaining time, as OR-Tools: the local search improves on it

    def __init__(self, client: ChatClient, repair_rounds: int = 3, improve_rounds: int = 2) -> None:
        self.client = client
        self.repair_rounds = repair_rounds
        self.improve_rounds = improve_rounds

    def supports(self, problem: Compiled) -> bool:
        return 0 < len(problem.stops) <= MAX_STOPS

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        messages = [{"role": "system", "content": SYSTEM}, {"role": "user", "content": formulation(problem)}]
        history: list[tuple[list[list[str]], float, bool]] = []
        for iteration in range(self.repair_rounds + self.improve_rounds):
            if budget.expired():
                return
            try:
                reply = self.client.complete(messages, purpose="generate.routes")
            except LlmError:
                return
            routes = parse_routes(reply.text, problem)
            yield Proposal(routes=routes, generator=self.name, iteration=iteration)
            verdict = verify(problem, routes)
            history.append((routes, verdict.cost, verdict.feasible))
            messages.append({"role": "assistant", "content": reply.text})
            if not verdict.feasible:
                if iteration + 1 >= self.repair_rounds and not any(ok for _, _, ok in history):
                    return  # the paper's bound on generation-verification cycles
                messages.append({"role": "user", "content": repair_prompt(verdict.messages())})
            else:
                messages.append({"role": "user", "content": improve_prompt(history)})


SYSTEM = (
    "You plan routes. Answer only with the routes, one line per route, in the format "
    "'Route 1: D -> A -> B -> D' (start and end depot included), in route order."
)


def formulation(problem: Compiled) -> str:
    """The structured problem formulation: ends, rules in words, objective, output format and the matrix."""
    spec = problem.spec
    lines = [f"Stops to visit: {', '.join(problem.stops)}."]
    for index in range(spec.route_slots()):
        ends = spec.routes.ends(index)
        end = ends.end if ends.end is not None else "its last stop (open end)"
        which = f"Route {index + 1}" if spec.routes.each is not None else "Every route"
        lines.append(f"{which} starts at {ends.start} and ends at {end}.")
    count = spec.routes.count
    upper = spec.routes.upper_count
    lines.append(f"Number of routes: {count}." if count is not None else f"Number of routes: at most {upper or 'any'}.")
    lines += [c.sentence() for c in spec.constraints]
    lines.append("Each stop is visited exactly once; depots appear only at the ends of a route.")
    lines.append(f"Minimise: {spec.objective.value.replace('_', ' ')}.")
    labels = [loc.label for loc in spec.locations]
    lines.append("Distance matrix (rows and columns in this order: " + ", ".join(labels) + "):")
    lines += [" ".join(f"{value:.2f}" for value in row) for row in problem.matrix]
    return "\n".join(lines)


def repair_prompt(violations: list[str]) -> str:
    shown = "\n".join(f"- {v}" for v in violations[:20])
    return f"Your solution breaks these constraints:\n{shown}\nRevise it so that every constraint holds."


def improve_prompt(history: list[tuple[list[list[str]], float, bool]]) -> str:
    """The self-comparison step: earlier candidates with their verified costs; improve on the best."""
    rows = [f"- cost {cost:.2f} ({'feasible' if ok else 'infeasible'}): {routes}" for routes, cost, ok in history]
    return (
        "Earlier candidates and their costs:\n" + "\n".join(rows) + "\nFind a feasible solution cheaper than the best."
    )


def parse_routes(text: str, problem: Compiled) -> list[list[str]]:
    """Routes from 'Route k: A -> B' lines, each route's own depots stripped from its ends; other labels are
    kept as written so the verifier can name a mistake instead of it being silently repaired."""
    found: dict[int, list[str]] = {}
    for line in text.splitlines():
        match = ROUTE_LINE.match(line)
        if match is None:
            continue
        labels = [part.strip().strip("'\"`*") for part in re.split(r"->|→|,", match.group(2)) if part.strip()]
        found[int(match.group(1))] = labels
    routes: list[list[str]] = []
    for number in sorted(found):
        labels = found[number]
        ends = problem.spec.routes.ends(min(len(routes), problem.spec.route_slots() - 1))
        if labels and labels[0] == ends.start:
            labels = labels[1:]
        if labels and ends.end is not None and labels[-1] == ends.end:
            labels = labels[:-1]
        routes.append(labels)
    return routes
