"""The verifier owns cost: each objective and each metric, on problems whose answer is known by hand."""

from __future__ import annotations

import pytest

from app.problem.spec import ProblemSpec
from app.verify import verify
from tests.verify.problems import line, two_days


def test_total_distance() -> None:
    """Total distance sums every leg of every route: (D A D) + (D B C D) = 2 + 6."""
    verdict = verify(two_days(), [["A"], ["B", "C"]])
    assert verdict.feasible and verdict.cost == pytest.approx(8.0)


def test_total_distance_adds_prizes_of_skipped_stops() -> None:
    """Leaving out an optional stop adds its prize; visiting it adds its legs instead."""
    spec = line(locations={"E": {"x": 0, "y": 4, "prize": 5}})
    assert verify(spec, [["A", "B", "C"]]).cost == pytest.approx(6 + 5)
    assert verify(spec, [["A", "B", "C", "E"]]).cost == pytest.approx(3 + 5 + 4)


def test_longest_route() -> None:
    """longest_route is the longest day: max(2, 6)."""
    spec = two_days(objective="longest_route")
    verdict = verify(spec, [["A"], ["B", "C"]])
    assert verdict.cost == pytest.approx(6.0)
    assert verdict.route_costs == [pytest.approx(2.0), pytest.approx(6.0)]


def test_longest_route_ignores_prizes() -> None:
    """Prizes are part of total distance only."""
    spec = line(locations={"E": {"x": 0, "y": 4, "prize": 50}}, objective="longest_route")
    assert verify(spec, [["A", "B", "C"]]).cost == pytest.approx(6.0)


def test_longest_leg() -> None:
    """longest_leg is the single longest leg: C back to D is 3."""
    spec = line(objective="longest_leg")
    assert verify(spec, [["A", "B", "C"]]).cost == pytest.approx(3.0)
    assert verify(spec, [["B", "A", "C"]]).cost == pytest.approx(3.0)


def test_no_routes_cost_nothing() -> None:
    """With every stop optional and no route, every objective is 0 (plus skipped prizes)."""
    for objective in ("total_distance", "longest_route", "longest_leg"):
        spec = line(
            routes={"count": None, "min_count": 0, "start": "D"},
            constraints=[{"kind": "visit_exactly", "k": 0}],
            objective=objective,
        )
        verdict = verify(spec, [])
        assert verdict.feasible and verdict.cost == 0.0


def _pair(metric: str, a: dict[str, float], b: dict[str, float]) -> ProblemSpec:
    return ProblemSpec.model_validate(
        {
            "locations": [{"label": "D", **a}, {"label": "A", **b}],
            "metric": metric,
            "routes": {"start": "D", "open_end": True},
        }
    )


@pytest.mark.parametrize(
    ("metric", "b", "expected"),
    [
        ("euclidean", {"x": 1.5, "y": 2}, 2.5),
        ("euc_2d", {"x": 1.5, "y": 2}, 3.0),  # TSPLIB nint: floor(2.5 + 0.5), not round-half-even's 2
        ("euc_2d", {"x": 1.4, "y": 2}, 2.0),
        ("euclidean_trunc1", {"x": 1, "y": 1}, 1.4),  # floor(10 * 1.41421) / 10
        ("euclidean_trunc1", {"x": 0.3, "y": 0.4}, 0.5),  # exactly 0.5, not truncated to 0.4
    ],
)
def test_planar_metrics(metric: str, b: dict[str, float], expected: float) -> None:
    """Each planar convention, on one leg from the origin."""
    spec = _pair(metric, {"x": 0, "y": 0}, b)
    assert verify(spec, [["A"]]).cost == pytest.approx(expected, abs=1e-12)


def test_haversine_km() -> None:
    """One degree of latitude on a sphere of radius 6371 km is 6371 * pi / 180 = 111.195 km."""
    spec = _pair("haversine_km", {"lat": 0, "lon": 0}, {"lat": 1, "lon": 0})
    assert verify(spec, [["A"]]).cost == pytest.approx(111.19492664455873, rel=1e-12)


def test_matrix_is_read_in_direction() -> None:
    """An asymmetric matrix is read from row to column: D->A is 1, A->D is 10."""
    spec = ProblemSpec.model_validate(
        {
            "locations": [{"label": "D"}, {"label": "A"}],
            "metric": "matrix",
            "matrix": [[0, 1], [10, 0]],
            "routes": {"start": "D"},
        }
    )
    assert verify(spec, [["A"]]).route_costs == [pytest.approx(11.0)]
