"""Medians, the best peer and the ratio, on hand-made run records."""

from __future__ import annotations

import math

from app.bench.harness import RunRecord
from app.bench.report import Cell, comparison


def rec(system: str, gap: float | None, status: str = "feasible", seed: int = 1) -> RunRecord:
    return RunRecord(
        instance="x",
        system=system,
        limit=1.0,
        seed=seed,
        status=status,
        gap=gap,
        first_feasible_s=0.1 if gap is not None else None,
        wall_s=1.0,
    )


def test_an_infeasible_seed_counts_as_infinite() -> None:
    cell = Cell([rec("a", 1.0), rec("a", None, "infeasible", 2), rec("a", None, "timeout", 3)])
    assert math.isinf(cell.median_gap)
    assert "infeasible" in cell.text(1.0) and "timeout" in cell.text(1.0)
    two_of_three = Cell([rec("a", 1.0), rec("a", 3.0, seed=2), rec("a", None, "infeasible", 3)])
    assert two_of_three.median_gap == 3.0 and "(2/3 feasible)" in two_of_three.text(1.0)


def test_ratio_against_the_best_peer() -> None:
    best, ratio, ok = comparison(
        Cell([rec("routewright", 1.0)]), [("p", Cell([rec("p", 2.0)])), ("q", Cell([rec("q", 4.0)]))], 1.0
    )
    assert (best, ratio, ok) == ("p 2.00 %", "0.50", True)
    assert comparison(Cell([rec("routewright", 0.0)]), [("p", Cell([rec("p", 0.0)]))], 1.0)[1:] == ("tie at 0", True)
    assert comparison(Cell([rec("routewright", 0.5)]), [("p", Cell([rec("p", 0.0)]))], 1.0)[1:] == ("∞", False)
    assert comparison(Cell([rec("routewright", None, "infeasible")]), [("p", Cell([rec("p", 1.0)]))], 1.0)[2] is False
    assert comparison(Cell([rec("routewright", 1.0)]), [("p", Cell([rec("p", None, "error")]))], 1.0)[2] is None


def test_a_late_peer_is_named_but_does_not_set_the_bar() -> None:
    late = RunRecord(instance="x", system="lkh", limit=1.0, seed=1, status="feasible", gap=0.0, wall_s=7.0)
    best, ratio, ok = comparison(
        Cell([rec("routewright", 1.0)]), [("lkh", Cell([late])), ("p", Cell([rec("p", 2.0)]))], 1.0
    )
    assert best == "p 2.00 % (lkh 0.00 % †)" and ok is True
    slow_ours = RunRecord(instance="x", system="routewright", limit=1.0, seed=1, status="feasible", gap=1.0, wall_s=3.0)
    assert comparison(Cell([slow_ours]), [("p", Cell([rec("p", 2.0)]))], 1.0)[1:] == ("0.50 (late †)", False)


def test_over_the_limit_is_marked() -> None:
    slow = RunRecord(instance="x", system="lkh", limit=1.0, seed=1, status="feasible", gap=0.0, wall_s=2.0)
    assert Cell([slow]).text(1.0).endswith("†")


def test_the_bound_gap_is_the_median_of_cost_minus_stated_bound_over_cost() -> None:
    def bounded(cost: float, bound: float | None, seed: int, status: str = "feasible") -> RunRecord:
        r = rec("routewright", 0.0, status, seed)
        r.cost, r.notes = cost, {"lower_bound": bound}
        return r

    cell = Cell([bounded(100.0, 90.0, 1), bounded(100.0, 98.0, 2), bounded(200.0, 190.0, 3)])
    assert cell.bound_gaps == [10.0, 2.0, 5.0]
    assert cell.bound_text() == "5.00 %"
    partial = Cell([bounded(100.0, 99.0, 1), bounded(100.0, None, 2), bounded(50.0, 10.0, 3, "infeasible")])
    assert partial.bound_text() == "1.00 % (1/3 stated)"
    assert Cell([bounded(100.0, None, 1)]).bound_text() == "—"
