"""Iterated local search for every constraint kind: construct, descend, then ruin-and-recreate rounds
with late-acceptance, adapting the penalty weights so the search moves through infeasible answers and
back. Proposals are yielded as the best answer the model deems feasible improves; the portfolio's
verifier is the judge.
"""

from __future__ import annotations

import random
import time
from collections.abc import Iterator, Sequence

from app.solve.local_search.construct import add_spare, build_initial, insert_optional
from app.solve.local_search.insertion import best_insertion
from app.solve.local_search.model import SearchModel, Weights
from app.solve.local_search.moves import Descent
from app.solve.local_search.state import Solution
from app.solve.types import YIELD_GAP_S, Budget, Candidate, Proposal, Traits
from app.verify import Compiled

HISTORY = 40  # late-acceptance list length
ADAPT_EVERY = 20  # iterations between penalty updates


class LocalSearchGenerator:
    """Own iterated local search; handles every kind in the vocabulary (by penalties)."""

    name = "local_search"
    # after an engine, past this many stops its set-up alone (Python rows of the matrix) costs seconds that
    # the engine would use better
    traits = Traits(most_stops_after_engine=1500)

    def __init__(self, seed: int = 0):
        self.seed = seed

    def supports(self, problem: Compiled) -> bool:
        return problem.fleet is None  # every kind but the vehicles of a fleet problem

    def generate(self, problem: Compiled, budget: Budget, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        yield from Engine(problem, budget, random.Random(self.seed)).run(incumbents)


class Engine:
    """One search run; `run` is a generator of proposals."""

    def __init__(self, problem: Compiled, budget: Budget, rng: random.Random):
        self.budget = budget
        self.rng = rng
        self.md = SearchModel(problem)
        self.base = self.md.initial_weights()
        self.sol = Solution(self.md, self.base.scaled(1.0))
        self.desc = Descent(self.sol, rng, budget.expired)
        self.best_value = float("inf")
        self.best_routes: list[list[int]] | None = None
        self.best_labels: list[list[str]] = []
        self.fallback_score = float("inf")
        self.fallback: list[list[int]] | None = None
        self.fallback_labels: list[list[str]] = []
        self.unyielded = False
        self.last_yield = 0.0
        self.iteration = 0
        self.history: list[float] = []
        self.infeasible_counts: dict[str, int] = {}
        orders_across = any(not same for _, _, same in self.md.orders)
        self.ordered = self.md.pinned or orders_across or not self.md.fleet.shared_ends

    # --- the run -------------------------------------------------------------------------------------

    def run(self, incumbents: Sequence[Candidate]) -> Iterator[Proposal]:
        """Construct (or start from the best incumbent), descend, then iterate until the budget ends or
        the best feasible answer has not improved for a while (never before one is found)."""
        sol, md = self.sol, self.md
        if not self._start_from(incumbents):
            build_initial(sol, self.rng)
        self.desc.run()
        self._repair_if_needed(always=True)
        yield from self._record()
        current = sol.cost()
        self.history = [current] * HISTORY
        stall_limit = max(500, 20 * md.m)
        since_best = 0
        while md.m and not self.budget.expired():
            self.iteration += 1
            snapshot = sol.copy_routes()
            before_best = self.best_value
            self._perturb()
            self._note_local_optimum()
            self._compact()
            self._repair_if_needed()
            yield from self._record()
            if self.iteration % ADAPT_EVERY == 0 and self._adapt():
                current = self._cost_of(snapshot)  # the same answer, priced with the new weights
                self.history = [current] * HISTORY
            current = self._accept(snapshot, current)
            since_best = 0 if self.best_value < before_best else since_best + 1
            if self.best_routes is not None and since_best >= stall_limit:
                break
            if since_best and since_best % 400 == 0 and self.best_routes is not None:
                sol.load_routes(self.best_routes)  # restart from the best
                current = sol.cost()
        yield from self._record(final=True)

    def _accept(self, snapshot: list[list[int]], current: float) -> float:
        """Late acceptance: keep the new answer if it beats the current one or the one HISTORY rounds
        ago; otherwise go back to the snapshot. Returns the current cost."""
        new = self.sol.cost()
        slot = self.iteration % HISTORY
        if new < current - 1e-12 or new <= self.history[slot]:
            current = new
        else:
            self.sol.load_routes(snapshot)
        if current < self.history[slot]:
            self.history[slot] = current
        return current

    def _cost_of(self, routes: list[list[int]]) -> float:
        """The penalised cost of other routes, leaving the solution as it was."""
        keep = self.sol.copy_routes()
        self.sol.load_routes(routes)
        cost = self.sol.cost()
        self.sol.load_routes(keep)
        return cost

    def _start_from(self, incumbents: Sequence[Candidate]) -> bool:
        """Begin from the best feasible incumbent when its labels all fit this problem."""
        good = [c for c in incumbents if c.verdict.feasible]
        if not good:
            return False
        best = min(good, key=lambda c: c.verdict.cost)
        node = {label: i for i, label in enumerate(self.md.labels[: self.md.m])}
        if any(s not in node for route in best.routes for s in route):
            return False
        upper = self.md.fleet.upper
        if upper is not None and len(best.routes) > upper:
            return False
        routes = [[node[s] for s in route] for route in best.routes]
        fleet = self.md.fleet
        while fleet.fixed and len(routes) < fleet.count:
            routes.append([])
        self.sol.load_routes(routes)
        add_spare(self.sol)
        return True

    # --- proposals -----------------------------------------------------------------------------------

    def _record(self, final: bool = False) -> Iterator[Proposal]:
        """Remember the best feasible (and the least broken) answer; yield it when due."""
        sol = self.sol
        if sol.feasible():
            value = sol.true_objective()
            if value < self.best_value - 1e-9 * max(1.0, abs(value)):
                self.best_value = value
                self.best_routes = sol.copy_routes()
                self.best_labels = sol.labels()
                self.unyielded = True
        elif self.best_routes is None:
            score = self._broken_score()
            if score < self.fallback_score:
                self.fallback_score = score
                self.fallback = sol.copy_routes()
                self.fallback_labels = sol.labels()
        now = time.monotonic()
        due = final or self.last_yield == 0.0 or now - self.last_yield >= YIELD_GAP_S
        if self.unyielded and due:
            self.unyielded = False
            self.last_yield = now
            yield Proposal(routes=self.best_labels, generator="local_search", iteration=self.iteration)
        elif final and self.best_routes is None and self.fallback is not None:
            yield Proposal(routes=self.fallback_labels, generator="local_search", iteration=self.iteration)

    def _broken_score(self) -> float:
        md = self.md
        v = self.sol.violations()
        demands = [d for d in md.demand[: md.m] if d > 0]
        unit = sum(demands) / len(demands) if demands else 1.0
        speed = md.speed
        missing = sum(1 for x in md.required if self.sol.route_of[x] < 0)
        return (
            v["capacity"] / unit
            + v["length"] / md.scale
            + v["time"] * speed / md.scale
            + v["stops"]
            + v["order"]
            + v["count"]
            + v["group"]
            + v["routes"]
            + 10 * missing
        )

    # --- perturbation --------------------------------------------------------------------------------

    def _perturb(self) -> None:
        sol, md, rng = self.sol, self.md, self.rng
        routed = [x for x in range(md.m) if sol.route_of[x] >= 0]
        if not routed:
            self._recreate([])
            return
        q_max = len(routed) if len(routed) <= 10 else min(len(routed) // 3 + 1, 40)  # tiny: rebuild it all
        q = rng.randint(min(2, len(routed)), q_max)
        pick = rng.random()
        if pick < 0.45:
            removed = self._ruin_near(routed, q)
        elif pick < 0.9:
            removed = self._ruin_strings(routed, q)
        else:
            removed = set(rng.sample(routed, min(q, len(routed))))
        sol.remove_nodes(removed)
        self._recreate(list(removed))
        touched = list(removed)
        for x in removed:
            touched.extend(md.neigh[x][:4])
        self.desc.run(touched)

    def _ruin_near(self, routed: list[int], q: int) -> set[int]:
        md, sol = self.md, self.sol
        seed = self.rng.choice(routed)
        out = {seed}
        frontier = [seed]
        while frontier and len(out) < q:
            nxt = []
            for x in frontier:
                for v in md.neigh[x]:
                    if len(out) >= q:
                        break
                    if v not in out and sol.route_of[v] >= 0:
                        out.add(v)
                        nxt.append(v)
            frontier = nxt
        return out

    def _ruin_strings(self, routed: list[int], q: int) -> set[int]:
        """SISR-style: cut a short string out of the routes near a seed stop."""
        md, sol, rng = self.md, self.sol, self.rng
        seed = rng.choice(routed)
        out: set[int] = set()
        seen_routes: set[int] = set()
        max_len = max(1, min(10, q))
        for v in [seed, *md.neigh[seed]]:
            if len(out) >= q:
                break
            r = sol.route_of[v]
            if r < 0 or r in seen_routes:
                continue
            seen_routes.add(r)
            route = sol.routes[r]
            length = rng.randint(1, min(max_len, len(route) - 2, q - len(out)))
            p = sol.pos_of[v]
            first = max(1, min(p - rng.randint(0, length - 1), len(route) - 1 - length))
            out.update(route[first : first + length])
        return out

    def _reseed(self, removed: list[int]) -> None:
        """Routes that must not be empty get the stop that fits them best, first: a removed one, or an
        optional one left out."""
        sol, md = self.sol, self.md
        fleet = md.fleet
        if fleet.fixed and fleet.empty_allowed:
            return
        out = [x for x in range(md.m) if md.optional[x] and sol.route_of[x] < 0 and x not in removed]
        pool = removed + self.rng.sample(out, min(len(out), 8))
        for r in range(len(sol.routes)):
            if sol.nst[r] or (not fleet.fixed and sol.nonempty >= fleet.lo):
                continue
            best: tuple[float, int] | None = None
            route = sol.routes[r]
            for x in pool:
                if sol.route_of[x] >= 0 or not md.allowed(x, r):
                    continue
                d = sol.delta([(r, [(r, 0, 0), (-1, x, x), (r, 1, len(route) - 1)])], inserted=(x,))
                if d is not None and (best is None or d < best[0]):
                    best = (d, x)
            if best is not None:
                x = best[1]
                sol.apply([(r, [(r, 0, 0), (-1, x, x), (r, 1, len(route) - 1)])], inserted=(x,))

    def _recreate(self, removed: list[int]) -> None:
        sol, md, rng = self.sol, self.md, self.rng
        style = rng.random()
        if style < 0.4:
            rng.shuffle(removed)
        elif style < 0.7 or md.capacity is None:
            start = md.start_of(0)
            removed.sort(key=lambda x: -md.D[start][x])
        else:
            removed.sort(key=lambda x: -md.demand[x])
        self._reseed(removed)
        blink = 0.1 if rng.random() < 0.5 else 0.0
        for x in removed:
            if sol.route_of[x] >= 0:
                continue
            best = best_insertion(sol, x, rng, blink)
            if best is None:
                continue
            if md.optional[x] and best[0] >= 0:
                continue
            sol.apply(best[1], inserted=(x,))
            add_spare(sol)
        if any(md.optional):
            out = [x for x in range(md.m) if md.optional[x] and sol.route_of[x] < 0]
            if out:
                insert_optional(sol, rng.sample(out, min(len(out), 8)), passes=1)

    def _compact(self) -> None:
        """Drop surplus empty routes when routes are interchangeable (a free count, shared ends)."""
        sol, fleet = self.sol, self.md.fleet
        if fleet.fixed or self.ordered:
            return
        if sum(1 for n in sol.nst if n == 0) <= 1:
            return
        routes = [r for r in sol.copy_routes() if r]
        sol.load_routes(routes)
        add_spare(sol)

    # --- penalties -----------------------------------------------------------------------------------

    def _repair_if_needed(self, always: bool = False) -> None:
        """An infeasible local optimum gets a descent with ten times the penalties, kept if it helps."""
        sol = self.sol
        if sol.feasible() or (not always and self.rng.random() < 0.5):
            return
        snapshot = sol.copy_routes()
        weights = sol.w
        for factor in (10.0, 100.0):
            sol.reweigh(weights.scaled(factor))
            self.desc.run(None if always or self.md.m <= 150 else self._troubled())
            if sol.feasible():
                break
        sol.reweigh(weights)
        if not sol.feasible():
            sol.load_routes(snapshot)

    def _troubled(self) -> list[int]:
        """Stops on routes that break a rule, with their nearest neighbours: where a repair looks."""
        sol, md = self.sol, self.md
        out: list[int] = []
        for r, route in enumerate(sol.routes):
            if sol.pen[r] > 0:
                for x in route[1:-1]:
                    out.append(x)
                    out.extend(md.neigh[x][:4])
        if sol.order_bad or md.k is not None or md.groups:
            out.extend(x for x in range(md.m) if md.order_of[x] or md.optional[x])
        return out

    def _adapt(self) -> bool:
        """Raise weights of rules often broken at local optima, lower the others; True if changed."""
        sol = self.sol
        counts = self.infeasible_counts
        self.infeasible_counts = {}
        w = sol.w
        new = Weights(**{f: getattr(w, f) for f in Weights.__dataclass_fields__})
        changed = False
        for name in Weights.__dataclass_fields__:
            broken = counts.get(name, 0) / ADAPT_EVERY
            old = getattr(w, name)
            base = getattr(self.base, name)
            if broken > 0.5:
                value = min(old * 1.6, base * 1e6)
            elif broken < 0.2:
                value = max(old * 0.85, base * 0.05)
            else:
                continue
            if value != old:
                setattr(new, name, value)
                changed = True
        if changed:
            sol.reweigh(new)
        return changed

    def _note_local_optimum(self) -> None:
        for name, amount in self.sol.violations().items():
            if amount > 0:
                self.infeasible_counts[name] = self.infeasible_counts.get(name, 0) + 1
