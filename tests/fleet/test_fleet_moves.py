"""The compiled fleet search's moves (app/solve/_fleetc.c), one at a time: each finds the improvement it
exists for from a start that only it can mend, and leaves a route alone where the cheaper answer would break
a rule; every answer judged by the verifier. Then the annealing: a seed repeats itself, and a tiny mixed
problem ends where trying every answer does."""

from __future__ import annotations

import math
import time
from typing import Any

import pytest

from app.bench.fleet import generated
from app.problem.spec import ProblemSpec
from app.solve import fleet_search
from app.verify import compile_spec, verify
from app.vroom.input import VroomInput, read_vroom
from tests.fleet.brute import best_by_brute_force

native = fleet_search.native
pytestmark = pytest.mark.skipif(native is None, reason="app.solve._fleetc not built")  # test_built fails then


def test_built() -> None:
    assert native is not None, "the C extension app.solve._fleetc was not built (is gcc installed?)"


def spec(points: dict[str, tuple[float, float]], vehicles: list[dict[str, Any]], **extra: Any) -> ProblemSpec:
    """Labelled points (depots among them) with per-label location fields in `extra['at']`."""
    at: dict[str, dict[str, Any]] = extra.pop("at", {})
    locations = [{"label": k, "x": x, "y": y, **at.get(k, {})} for k, (x, y) in points.items()]
    return ProblemSpec.model_validate({"locations": locations, "routes": {"vehicles": vehicles}, **extra})


def van(depot: str, **fields: Any) -> dict[str, Any]:
    return {"start": depot, "end": depot, **fields}


def descend(problem: ProblemSpec, start: list[list[str]], move: str) -> tuple[list[list[str]], float, float]:
    """`start` loaded, then the local search with the one move: (routes, verifier's cost before, after)."""
    assert native is not None
    compiled = compile_spec(problem)
    before = verify(compiled, start)
    assert before.feasible, before.messages()
    search = fleet_search.NativeSearch(fleet_search.instance(compiled))
    index = compiled.index_of
    assert search.load([[index[s] for s in r] for r in start])
    saved = search.descend(getattr(native, f"MOVE_{move}"))
    routes = search.labels(best=False)
    after = verify(compiled, routes)
    assert after.feasible, after.messages()
    assert after.cost == pytest.approx(before.cost - saved)  # what it claims to save is what the verifier sees
    assert search.rank(best=False)[2] == pytest.approx(after.cost)
    return routes, before.cost, after.cost


def padded(routes: list[list[str]], count: int) -> list[list[str]]:
    return routes + [[] for _ in range(count - len(routes))]


# ---------------------------------------------------------------- 2-opt and Or-opt, within a route

SQUARE = {"D": (0.0, 0.0), "A": (0.0, 10.0), "B": (10.0, 10.0), "C": (10.0, 0.0)}


def test_two_opt_uncrosses_a_route() -> None:
    routes, before, after = descend(spec(SQUARE, [van("D")]), [["A", "C", "B"]], "TWO_OPT")
    assert routes == [["A", "B", "C"]] and after == pytest.approx(40.0) and before > after


def test_two_opt_keeps_the_crossing_a_window_needs() -> None:
    """C closes at 25: reached third (at 30) it is late, so the crossing stays."""
    problem = spec(SQUARE, [van("D")], at={"C": {"windows": [[0, 25]]}})
    routes, before, after = descend(problem, [["A", "C", "B"]], "TWO_OPT")
    assert routes == [["A", "C", "B"]] and after == before


LINE = {"D": (0.0, 0.0), "A": (10.0, 0.0), "B": (20.0, 0.0), "C": (30.0, 0.0), "X": (0.0, 5.0)}


def test_or_opt_moves_a_stop_to_the_end() -> None:
    """X, beside the depot, is cheapest served last on the way home (or first: the same on this line)."""
    routes, before, after = descend(spec(LINE, [van("D")]), [["A", "X", "B", "C"]], "OR_OPT")
    assert routes == [["A", "B", "C", "X"]] and after == pytest.approx(35 + math.hypot(30, 5)) and after < before


def test_or_opt_keeps_a_pickup_before_its_delivery() -> None:
    """X is the pickup of a shipment delivered at A: served last X would be cheapest (as above), but after
    its own delivery; X stays first and the line is driven the other way, as cheap."""
    problem = spec(
        LINE,
        [van("D", capacity=[5])],
        constraints=[{"kind": "pickup_delivery", "pickup": "X", "delivery": "A", "amount": [1]}],
    )
    routes, before, after = descend(problem, [["X", "A", "B", "C"]], "OR_OPT")
    assert routes == [["X", "C", "B", "A"]] and after == pytest.approx(35 + math.hypot(30, 5)) and after < before


# ---------------------------------------------------------------- between routes

TWO_DEPOTS = {
    "D1": (0.0, 0.0),
    "D2": (100.0, 0.0),
    "A1": (1.0, 0.0),
    "A2": (2.0, 0.0),
    "A3": (3.0, 0.0),
    "B1": (101.0, 0.0),
    "B2": (102.0, 0.0),
    "B3": (103.0, 0.0),
}


def test_relocate_moves_a_shipment_as_one_chain() -> None:
    """B2 -> B3 is a shipment on the van from D1: only as a chain of two may it go to the van from D2."""
    problem = spec(
        TWO_DEPOTS,
        [van("D1", capacity=[5]), van("D2", capacity=[5])],
        constraints=[{"kind": "pickup_delivery", "pickup": "B2", "delivery": "B3", "amount": [2]}],
    )
    routes, before, after = descend(problem, [["A1", "B2", "B3"], ["B1"]], "RELOCATE")
    assert routes[0] == ["A1"] and sorted(routes[1]) == ["B1", "B2", "B3"]
    assert routes[1].index("B2") < routes[1].index("B3") and after == pytest.approx(2 + 6) and after < before


def test_relocate_leaves_a_stop_the_other_van_lacks_the_skill_for() -> None:
    """B2 needs the skill only the van from D1 has: it stays there (B1 joins it, saving a van's trip)."""
    problem = spec(TWO_DEPOTS, [van("D1", skills=["cold"]), van("D2")], at={"B2": {"skills": ["cold"]}})
    routes, before, after = descend(problem, [["A1", "B2"], ["B1"]], "RELOCATE")
    assert "B2" in routes[0] and after < before
    problem = spec(TWO_DEPOTS, [van("D1", skills=["cold"], max_tasks=2), van("D2")], at={"B2": {"skills": ["cold"]}})
    routes, before, after = descend(problem, [["A1", "B2"], ["B1"]], "RELOCATE")
    assert routes == [["A1", "B2"], ["B1"]] and after == before


def test_swap_exchanges_two_stops_where_neither_van_may_take_more() -> None:
    """Each van serves at most two stops, so only an exchange in place mends the two stray stops."""
    problem = spec(TWO_DEPOTS, [van("D1", max_tasks=2), van("D2", max_tasks=2)])
    routes, before, after = descend(problem, [["A1", "B2"], ["B1", "A2"]], "SWAP")
    assert routes == [["A1", "A2"], ["B1", "B2"]] and after == pytest.approx(8.0) and after < before


def test_swap_keeps_what_the_capacity_does_not_allow() -> None:
    """B2 weighs 4 and the van from D2 carries 3: B2 stays on the van from D1, and so does A2 beside it."""
    problem = spec(
        TWO_DEPOTS,
        [van("D1", max_tasks=2, capacity=[5]), van("D2", max_tasks=2, capacity=[3])],
        at={"B2": {"delivery": [4]}},
    )
    start = [["A1", "B2"], ["B1", "A2"]]
    routes, before, after = descend(problem, start, "SWAP")
    assert routes == start and after == before


def test_cross_exchange_swaps_chains_of_two() -> None:
    """Each van serves at most three stops and carries two stray neighbours of the other's: only the two
    chains exchanged together mend both (CROSS leaves one-for-one exchanges to SWAP)."""
    problem = spec(TWO_DEPOTS, [van("D1", max_tasks=3), van("D2", max_tasks=3)])
    start = [["A1", "B1", "B2"], ["A2", "A3", "B3"]]
    routes, before, after = descend(problem, start, "CROSS")
    assert routes == [["A1", "A2", "A3"], ["B1", "B2", "B3"]] and after == pytest.approx(12.0) and after < before


def test_cross_exchange_keeps_chains_the_capacity_does_not_allow() -> None:
    """A2 and A3 weigh 3 together and the van from D1 carries 2: the exchange that mends both routes is
    refused, and whatever else is done keeps every load within its van."""
    problem = spec(
        TWO_DEPOTS,
        [van("D1", max_tasks=3, capacity=[2]), van("D2", max_tasks=3, capacity=[5])],
        at={"A2": {"delivery": [2]}, "A3": {"delivery": [1]}},
    )
    start = [["A1", "B1", "B2"], ["A2", "A3", "B3"]]
    routes, before, after = descend(problem, start, "CROSS")
    assert routes[0] != ["A1", "A2", "A3"] and after <= before
    free = spec(
        TWO_DEPOTS,
        [van("D1", max_tasks=3, capacity=[3]), van("D2", max_tasks=3, capacity=[5])],
        at={"A2": {"delivery": [2]}, "A3": {"delivery": [1]}},
    )
    assert descend(free, start, "CROSS")[0][0] == ["A1", "A2", "A3"]  # with room for 3 it happens


CORNERS = {
    "D1": (0.0, 0.0),
    "D2": (0.0, 10.0),
    "P": (10.0, 0.0),
    "Q": (20.0, 10.0),
    "R": (10.0, 10.0),
    "S": (20.0, 0.0),
}


def test_two_opt_star_exchanges_the_tails_of_two_routes() -> None:
    """Two stops a van at most: P's route ends at S and R's at Q instead of crossing."""
    problem = spec(CORNERS, [van("D1", max_tasks=2), van("D2", max_tasks=2)])
    routes, before, after = descend(problem, [["P", "Q"], ["R", "S"]], "TWO_OPT_STAR")
    assert routes == [["P", "S"], ["R", "Q"]] and after == pytest.approx(80.0) and before > after


def test_two_opt_star_keeps_tails_the_capacity_does_not_allow() -> None:
    """Q weighs 3 and the van from D2 carries 2: no exchange of tails may give it Q, so none happens."""
    problem = spec(
        CORNERS,
        [van("D1", max_tasks=2, capacity=[5]), van("D2", max_tasks=2, capacity=[2])],
        at={"Q": {"delivery": [3]}},
    )
    routes, before, after = descend(problem, [["P", "Q"], ["R", "S"]], "TWO_OPT_STAR")
    assert routes == [["P", "Q"], ["R", "S"]] and after == before


def test_swap_star_puts_each_stop_where_it_fits_best() -> None:
    """The stray stops sit in the middle of the other's route; exchanged, each goes to its best place on the
    other route, not to the place the other left."""
    problem = spec(TWO_DEPOTS, [van("D1", max_tasks=3), van("D2", max_tasks=3)])
    start = [["A1", "B3", "A2"], ["B1", "A3", "B2"]]
    routes, before, after = descend(problem, start, "SWAP_STAR")
    assert sorted(routes[0]) == ["A1", "A2", "A3"] and sorted(routes[1]) == ["B1", "B2", "B3"]
    assert after == pytest.approx(12.0) and after < before


def test_swap_star_keeps_the_break_on_time() -> None:
    """The van from D1 takes a 50-unit break that must begin by 4, and the exchange still gives it a route
    that holds it; with a 100-unit break that must begin at once, A3 (which closes at 99) cannot move to the
    van from D1 at all, so the exchange that would mend both routes is refused."""
    breaks = [{"duration": 50, "windows": [[0, 4]]}]
    problem = spec(TWO_DEPOTS, [van("D1", max_tasks=3, breaks=breaks, shift=[0, 400]), van("D2", max_tasks=3)])
    start = [["A1", "B3", "A2"], ["B1", "A3", "B2"]]
    routes, before, after = descend(problem, start, "SWAP_STAR")
    assert sorted(routes[0]) == ["A1", "A2", "A3"] and after < before
    breaks = [{"duration": 100, "windows": [[0, 1]]}]
    problem = spec(
        TWO_DEPOTS,
        [van("D1", max_tasks=3, breaks=breaks, shift=[0, 400]), van("D2", max_tasks=3)],
        at={"A3": {"windows": [[0, 99]]}},
    )
    routes, before, after = descend(problem, start, "SWAP_STAR")
    assert "A3" in routes[1] and after <= before


# ---------------------------------------------------------------- the annealing


def mixed() -> ProblemSpec:
    """Two vans of different sizes and skills, windows, a shipment, a break: small enough to try every answer."""
    points = {"D": (0.0, 0.0), "A": (3.0, 1.0), "B": (-2.0, 4.0), "C": (5.0, -3.0), "E": (-4.0, -1.0), "F": (1.0, 6.0)}
    return spec(
        points,
        [
            van("D", capacity=[4], shift=[0, 40], breaks=[{"duration": 3, "windows": [[5, 12]]}]),
            van("D", capacity=[2], skills=["cold"], fixed_cost=5),
        ],
        at={
            "A": {"delivery": [2]},
            "B": {"delivery": [1], "windows": [[0, 8], [20, 30]]},
            "C": {"pickup": [1], "skills": ["cold"]},
            "F": {"priority": 10},
        },
        constraints=[{"kind": "pickup_delivery", "pickup": "E", "delivery": "F", "amount": [1]}],
    )


def test_a_seed_repeats_its_steps() -> None:
    compiled = compile_spec(mixed())
    found = []
    for _ in range(2):
        search = fleet_search.NativeSearch(fleet_search.instance(compiled), seed=3)
        search.construct()
        search.run(0.0, 5.0, 0.05, 400)
        found.append((search.labels(), search.rank()))
    assert found[0] == found[1]


def test_annealing_reaches_what_trying_every_answer_finds() -> None:
    compiled = compile_spec(mixed())
    routes, verdict = best_by_brute_force(compiled)
    search = fleet_search.NativeSearch(fleet_search.instance(compiled), seed=1)
    search.construct()
    search.run(0.0, 5.0, 0.05, 2000)
    mine = verify(compiled, search.labels())
    assert mine.feasible and mine.rank == pytest.approx(verdict.rank), (search.labels(), routes)


def test_annealing_serves_the_priority_when_not_every_stop_fits() -> None:
    """One van carries two of the four parcels: the far one has priority 50, so it is served, with the
    nearest other, though two near ones would cost less."""
    points = {"D": (0.0, 0.0), "A": (0.0, 1.0), "B": (0.0, 2.0), "C": (0.0, 3.0), "F": (40.0, 0.0)}
    problem = spec(
        points,
        [van("D", capacity=[2])],
        at={x: {"delivery": [1], **({"priority": 50} if x == "F" else {})} for x in "ABCF"},
    )
    compiled = compile_spec(problem)
    for seed in range(4):
        search = fleet_search.NativeSearch(fleet_search.instance(compiled), seed=seed)
        search.construct()
        search.run(0.0, 5.0, 0.05, 300)
        routes = search.labels()
        assert verify(compiled, routes).feasible and sorted(routes[0]) == ["A", "F"], routes


def test_an_earlier_answer_seeds_the_search_where_it_is_better() -> None:
    """Given no time, the search answers with the better of its construction and the answer it was handed:
    an annealed answer on 30 generated VROOM tasks (better than any construction), or nothing served
    (worse)."""
    compiled = compile_spec(read_vroom(VroomInput.model_validate(generated(1, 30))).spec)
    search = fleet_search.NativeSearch(fleet_search.instance(compiled), seed=2)
    search.construct()
    built = verify(compiled, search.labels()).rank
    search.run(0.0, 5.0, 0.05, 3000)
    annealed = search.labels()
    assert verify(compiled, annealed).rank < built
    seeded = list(fleet_search.improving(compiled, time.monotonic(), start=annealed))
    assert verify(compiled, seeded[-1]).rank == verify(compiled, annealed).rank
    plain = list(fleet_search.improving(compiled, time.monotonic(), start=[]))
    assert verify(compiled, plain[-1]).rank == built


def test_load_refuses_routes_that_break_a_rule() -> None:
    compiled = compile_spec(mixed())
    search = fleet_search.NativeSearch(fleet_search.instance(compiled))
    index = compiled.index_of
    assert not search.load([[index["C"]]])  # C needs the skill only the second van has
    assert not search.load([[], [index["F"], index["E"]]])  # the delivery before its pickup
    assert search.load([[], [index["C"]]])
    assert search.labels(best=False) == [[], ["C"]]


def test_python_search_still_answers_without_the_extension(monkeypatch: pytest.MonkeyPatch) -> None:
    """The fallback when the extension is not built: the Python search, judged feasible."""
    monkeypatch.setattr(fleet_search, "native", None)
    compiled = compile_spec(mixed())
    answers = list(fleet_search.improving(compiled, time.monotonic() + 0.3))
    assert answers and all(verify(compiled, a).feasible for a in answers)
