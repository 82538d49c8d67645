"""The answer stop by stop: legs under each metric, arrival times under time windows, loads with demands."""

from __future__ import annotations

import pytest

from app.problem.spec import ProblemSpec
from app.web.geometry import coords_of, route_points
from app.web.summary import routes_in_words, summarise


def _spec(**extra: object) -> ProblemSpec:
    base: dict[str, object] = {
        "locations": [
            {"label": "D", "x": 0, "y": 0},
            {"label": "A", "x": 3, "y": 4, "window": [10, 20], "service_time": 2, "demand": 4},
            {"label": "B", "x": 3, "y": 0, "demand": 1},
        ],
        "routes": {"count": 1, "start": "D"},
    }
    base.update(extra)
    return ProblemSpec.model_validate(base)


def test_time_windows_give_arrivals_with_waiting_and_service() -> None:
    """Speed 1 from time 0: A is reached at 5, served from 10 to 12; B at 16; back at D at 19."""
    spec = _spec(constraints=[{"kind": "time_windows", "speed": 1.0}])
    points = route_points(spec, [["D", "A", "B", "D"]])[0]
    assert [p.arrival for p in points] == [0.0, 5.0, 16.0, 19.0]
    assert [p.load for p in points] == [0.0, 4.0, 5.0, 5.0]
    assert [p.depot for p in points] == [True, False, False, True]


@pytest.mark.parametrize(("metric", "leg"), [("euclidean", 5.0), ("euc_2d", 5.0), ("euclidean_trunc1", 5.0)])
def test_legs_follow_the_metric(metric: str, leg: float) -> None:
    points = route_points(_spec(metric=metric), [["D", "A", "B", "D"]])[0]
    assert points[1].leg == leg and points[0].leg is None and points[0].arrival is None


def test_haversine_legs_and_geo_coordinates() -> None:
    spec = ProblemSpec.model_validate(
        {
            "locations": [{"label": "P", "lat": 0.0, "lon": 0.0}, {"label": "Q", "lat": 0.0, "lon": 1.0}],
            "metric": "haversine_km",
            "routes": {"count": 1, "start": "P"},
        }
    )
    assert coords_of(spec) == "geo"
    points = route_points(spec, [["P", "Q", "P"]])[0]
    assert points[1].leg == pytest.approx(111.195, abs=0.01)
    assert (points[1].px, points[1].py) == (1.0, 0.0)


def test_the_spec_in_words() -> None:
    spec = _spec(routes={"count": None, "each": [{"start": "D", "end": "B"}, {"start": "D", "end": None}]})
    assert routes_in_words(spec) == ["Route 1: from D to B.", "Route 2: from D ending at its last stop."]
    words = summarise(_spec(constraints=[{"kind": "max_stops_per_route", "limit": 3}]))
    assert words["constraints"] == [
        {"kind": "max_stops_per_route", "sentence": "No route may visit more than 3 stops."}
    ]
    assert words["routes"] == ["1 route, from D back to D."] and words["depots"] == ["D"]
