"""The study set (app/eval/study/): its requests made from seeds, and the kept best known answers, each of
which must still verify at its cost on the request its seed makes."""

from __future__ import annotations

from app.eval.study.problems import SEEDS, SIZES, TYPES, days_for, digest, every_problem, make
from app.eval.study.reference import SET_FILE, best_known, problem_of, prove_one_depot, read_set
from app.problem.constraints import Capacity, Precedence
from app.solve.exact import solve_exact
from app.solve.types import Budget
from app.verify import compile_spec, infeasibility_reasons, verify


def test_a_seed_makes_the_same_request_and_another_seed_another() -> None:
    assert digest(make("tsp", 15, 1).spec) == digest(make("tsp", 15, 1).spec)
    assert digest(make("tsp", 15, 1).spec) != digest(make("tsp", 15, 2).spec)
    assert digest(make("tsp", 15, 1).spec) != digest(make("one_depot", 15, 1).spec)


def test_each_type_has_the_papers_shape() -> None:
    tsp, one, each, formulated = (make(kind, 30, 1).spec for kind in TYPES)
    assert tsp.routes.count == 1 and tsp.stop_labels() == [f"S{i}" for i in range(1, 31)]
    assert one.routes.count == days_for(30) == 4 and one.depot_labels() == ["D"] and not one.constraints
    assert one.routes.empty_allowed is False
    assert each.depot_labels() == ["H1", "H2", "H3", "H4"] and [e.start for e in each.routes.each or []] == [
        "H1",
        "H2",
        "H3",
        "H4",
    ]
    kinds = [type(c) for c in formulated.constraints]
    assert kinds == [Capacity, Precedence, Precedence]
    assert all(loc.demand >= 1 for loc in formulated.locations[1:])


def test_every_request_of_the_set_is_feasible_as_far_as_the_prover_sees() -> None:
    problems = every_problem()
    assert len(problems) == len(TYPES) * len(SIZES) * len(SEEDS) == 40
    assert [infeasibility_reasons(compile_spec(p.spec)) for p in problems] == [[]] * 40


def test_the_kept_set_covers_every_request_and_each_answer_verifies() -> None:
    references = read_set(SET_FILE)
    assert [r.id for r in references] == [p.id for p in every_problem()]
    for reference in references:
        problem_of(reference)  # raises when the digest or the routes' verified cost disagree
        if reference.lower_bound is not None:
            assert reference.lower_bound <= reference.best_cost + 1e-6, reference.id
    proven = {r.id for r in references if r.proven}
    assert {r.id for r in references if r.kind in ("tsp", "one_depot")} <= proven  # the MILP proves these
    assert all(r.how.startswith("best of") for r in references if not r.proven)


def test_a_kept_answer_that_no_longer_verifies_is_refused() -> None:
    reference = read_set(SET_FILE)[0]
    reference.best_cost -= 1.0
    try:
        problem_of(reference)
    except ValueError as error:
        assert "do not verify" in str(error)
    else:
        raise AssertionError("a wrong best known cost was accepted")


def test_the_depot_copies_milp_proves_what_the_exact_dp_proves() -> None:
    """Several days from one depot as one tour over the depot's copies: the same optimum as the DP's."""
    problem = compile_spec(make("one_depot", 9, 3).spec)
    assert problem.spec.routes.count == 3
    exact = solve_exact(problem)
    assert exact is not None and exact[2]  # proven by the DP
    start = [[s] for s in problem.stops[:2]] + [list(problem.stops[2:])]  # a poor but feasible start
    found = prove_one_depot(problem, start, 10.0)
    assert found is not None
    cost, routes, proven, bound = found
    assert proven and len(routes) == 3 and all(routes)
    assert verify(problem, routes).cost == cost
    assert abs(cost - exact[1]) < 1e-6 and bound <= cost + 1e-6


def test_best_known_is_proven_for_a_small_tour_and_stated_as_such() -> None:
    problem = make("tsp", 8, 1)
    reference = best_known(problem, 1.0)
    assert reference.proven and reference.how == "optimal, proven by the portfolio's exact DP"
    assert reference.lower_bound == reference.best_cost
    assert abs(verify(compile_spec(problem.spec), reference.routes).cost - reference.best_cost) < 1e-5


def test_the_depot_each_day_milp_proves_what_the_exact_dp_proves() -> None:
    """Its cuts forbid only what no day may do (a cycle of stops alone, a path between two depots): on small
    requests it reaches the DP's proven optimum from a poor start, a lone-stop day included."""
    from app.eval.study.depots_milp import _Model, prove_depot_each_day

    model = _Model(compile_spec(make("depot_each_day", 9, 1).spec))
    assert all(model.edge(int(a), int(b)) == c for c, (a, b) in enumerate(zip(model.ei, model.ej, strict=True)))
    for stops in (8, 11):
        problem = compile_spec(make("depot_each_day", stops, 1).spec)
        exact = solve_exact(problem)
        assert exact is not None and exact[2]
        start = [[s] for s in problem.stops[:2]] + [list(problem.stops[2:])]
        found = prove_depot_each_day(problem, start, Budget(time_limit_s=20.0))
        assert found.proven and found.routes is not None, stops
        assert verify(problem, found.routes).feasible
        assert abs(found.cost - exact[1]) < 1e-6 and abs(found.lower_bound - exact[1]) < 1e-6
    assert any(len(route) == 1 for route in solve_exact(compile_spec(make("depot_each_day", 8, 1).spec))[0])
