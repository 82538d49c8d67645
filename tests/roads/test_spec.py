"""metric 'road' in the vocabulary: places by lat/lon, the engine's numbers held in matrix and durations,
and nothing computed from coordinates before the engine has answered."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from app.problem.metrics import distance_matrix
from app.problem.spec import Metric, ProblemSpec
from app.verify import compile_spec, verify

PLACES = [{"label": "D", "lat": 60.17, "lon": 24.94}, {"label": "A", "lat": 60.16, "lon": 24.93}]


def test_road_needs_latitude_and_longitude() -> None:
    with pytest.raises(ValidationError, match="metric 'road' needs lat/lon for 'A'"):
        ProblemSpec.model_validate(
            {"metric": "road", "locations": [PLACES[0], {"label": "A", "x": 1, "y": 2}], "routes": {"start": "D"}}
        )


def test_unresolved_road_has_no_distances_to_make_up() -> None:
    spec = ProblemSpec.model_validate({"metric": "road", "locations": PLACES, "routes": {"start": "D"}})
    with pytest.raises(ValueError, match="no distances until the road engine answers"):
        distance_matrix(spec)


def test_resolved_road_is_judged_on_its_own_asymmetric_numbers() -> None:
    spec = ProblemSpec.model_validate(
        {
            "metric": "road",
            "locations": PLACES,
            "routes": {"start": "D"},
            "matrix": [[0, 1.5], [2.25, 0]],
            "durations": [[0, 200], [310, 0]],
        }
    )
    assert spec.metric.tabled and not spec.metric.geometric
    compiled = compile_spec(spec)
    assert not compiled.symmetric
    assert verify(compiled, [["A"]]).cost == pytest.approx(3.75)


@pytest.mark.parametrize("field", ["matrix", "durations"])
def test_road_numbers_of_the_wrong_shape_or_sign_are_refused(field: str) -> None:
    base = {"metric": "road", "locations": PLACES, "routes": {"start": "D"}}
    with pytest.raises(ValidationError, match=f"{field}: metric 'road' has an 2 x 2"):
        ProblemSpec.model_validate({**base, field: [[0, 1]]})
    with pytest.raises(ValidationError, match=rf"{field}\[0\]\[1\]"):
        ProblemSpec.model_validate({**base, field: [[0, -1], [1, 0]]})


def test_durations_still_need_a_fleet_under_other_metrics() -> None:
    with pytest.raises(ValidationError, match="durations: a durations matrix needs routes.vehicles"):
        ProblemSpec.model_validate(
            {"metric": "haversine_km", "locations": PLACES, "routes": {"start": "D"}, "durations": [[0, 1], [1, 0]]}
        )
    assert Metric.road.value == "road"
