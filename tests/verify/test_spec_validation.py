"""A spec the verifier could misread is refused when it is built, with a message naming what is wrong."""

from __future__ import annotations

import math
from typing import Any

import pytest
from pydantic import ValidationError

from app.problem.spec import ProblemSpec


def base() -> dict[str, Any]:
    return {
        "locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 1, "y": 0}, {"label": "B", "x": 2, "y": 0}],
        "routes": {"start": "D"},
    }


def refused(data: dict[str, Any]) -> str:
    with pytest.raises(ValidationError) as caught:
        ProblemSpec.model_validate(data)
    return str(caught.value)


def test_duplicate_labels() -> None:
    """Two locations called A: the message names the field and the label."""
    data = base()
    data["locations"].append({"label": "A", "x": 5, "y": 5})
    message = refused(data)
    assert "locations" in message and "'A'" in message and "more than once" in message


def test_route_end_not_a_location() -> None:
    """A route ending at a place that is not listed names the route, which end and the label."""
    data = base()
    data["routes"] = {"start": "D", "end": "Home"}
    message = refused(data)
    assert "route 1 end 'Home' is not a location" in message


def test_per_route_start_not_a_location() -> None:
    """Same for one route's start in `each`."""
    data = base()
    data["routes"] = {"count": 2, "each": [{"start": "D", "end": "D"}, {"start": "Inn", "end": None}]}
    assert "route 2 start 'Inn' is not a location" in refused(data)


@pytest.mark.parametrize(
    "constraint",
    [
        {"kind": "precedence", "before": "A", "after": "Zed"},
        {"kind": "assignment", "stop": "Zed", "route": 1},
        {"kind": "one_per_group", "groups": [["A", "Zed"]]},
    ],
    ids=["precedence", "assignment", "one_per_group"],
)
def test_constraint_names_unknown_label(constraint: dict[str, Any]) -> None:
    """A constraint naming a label that is not a location names the kind and the label."""
    data = base()
    data["constraints"] = [constraint]
    message = refused(data)
    assert "constraints" in message and constraint["kind"] in message and "'Zed'" in message


@pytest.mark.parametrize(
    "matrix", [[[0, 1], [1, 0]], [[0, 1, 2], [1, 0, 2], [2, 2]], None], ids=["2x2", "ragged", "missing"]
)
def test_matrix_of_the_wrong_size(matrix: list[list[float]] | None) -> None:
    """Metric 'matrix' needs an n x n matrix in location order; the message says the size."""
    data = base()
    data["metric"] = "matrix"
    data["matrix"] = matrix
    message = refused(data)
    assert "matrix" in message and "3 x 3" in message


def test_matrix_with_negative_distance() -> None:
    """Distances are finite and not negative."""
    data = base()
    data["metric"] = "matrix"
    data["matrix"] = [[0, 1, 2], [1, 0, -2], [2, 2, 0]]
    assert "matrix" in refused(data)


@pytest.mark.parametrize("field", ["x", "y"])
def test_nan_coordinates(field: str) -> None:
    """A NaN coordinate names the location and the coordinate."""
    data = base()
    data["locations"][1][field] = math.nan
    message = refused(data)
    assert "'A'" in message and f"{field} must be a finite number" in message


def test_infinite_latitude() -> None:
    """Latitude is bounded; an infinite one is refused and the field is named."""
    data = base()
    data["locations"][1] = {"label": "A", "lat": math.inf, "lon": 0}
    assert "lat" in refused(data)


def test_missing_coordinates_for_metric() -> None:
    """A euclidean spec with a location that has only lat/lon names that location."""
    data = base()
    data["locations"][2] = {"label": "B", "lat": 1, "lon": 1}
    assert "needs x/y for 'B'" in refused(data)


def test_window_earliest_after_latest() -> None:
    """A window [9, 5] names the location and says which way round it must be."""
    data = base()
    data["locations"][1]["window"] = [9, 5]
    message = refused(data)
    assert "'A'" in message and "window" in message and "earliest <= latest" in message


def test_window_must_be_finite() -> None:
    """A window that never closes is written as no window, not as infinity."""
    data = base()
    data["locations"][1]["window"] = [0, math.inf]
    assert "window" in refused(data)


def test_unknown_constraint_kind() -> None:
    """A kind outside the vocabulary is refused and the allowed kinds are listed."""
    data = base()
    data["constraints"] = [{"kind": "teleport"}]
    message = refused(data)
    assert "teleport" in message and "max_route_length" in message


def test_unknown_field_is_refused() -> None:
    """A misspelt field is an error, not silently ignored."""
    data = base()
    data["routes"]["cuont"] = 2
    assert "cuont" in refused(data)


def test_min_count_over_max_count() -> None:
    """A free count from 3 to 2 routes names both fields."""
    data = base()
    data["routes"] = {"count": None, "min_count": 3, "max_count": 2, "start": "D"}
    message = refused(data)
    assert "min_count" in message and "max_count" in message


def test_each_and_count_disagree() -> None:
    """count 3 with two routes in `each` names both."""
    data = base()
    data["routes"] = {"count": 3, "each": [{"start": "D", "end": "D"}, {"start": "A", "end": "A"}]}
    assert "routes.count is 3 but routes.each lists 2" in refused(data)
