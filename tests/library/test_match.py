"""Matching by structure: the exact structure of a template is matched, anything else is formulated with
its closest template named."""

from __future__ import annotations

from typing import Any

import pytest

from app.library.loader import get_template
from app.library.match import closest_template, match_template, template_signature
from app.problem.spec import ProblemSpec


@pytest.fixture(autouse=True)
def _builtin_only(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROUTEWRIGHT_TEMPLATE_DIR", raising=False)


def example(template_id: str, **changes: Any) -> dict[str, Any]:
    """A template's example spec as data, with top-level fields replaced."""
    data = get_template(template_id).example_spec.model_dump(mode="json")
    data.update(changes)
    return data


def spec_of(data: dict[str, Any]) -> ProblemSpec:
    return ProblemSpec.model_validate(data)


def test_numbers_are_parameters_not_structure() -> None:
    """Other coordinates, another capacity and another number of days still match the same template."""
    data = example("capacitated", constraints=[{"kind": "capacity", "capacity": 99}])
    data["locations"][1]["x"] = 1234
    assert match_template(spec_of(data)).id == "capacitated"  # type: ignore[union-attr]
    days = example("multi_day_one_depot")
    days["routes"]["count"] = 5
    assert match_template(spec_of(days)).id == "multi_day_one_depot"  # type: ignore[union-attr]


def test_extra_constraint_is_formulated_with_the_right_relative() -> None:
    """VRPTW plus precedence is no template; its closest is VRPTW, one constraint away."""
    data = example("time_windows")
    data["constraints"].append({"kind": "precedence", "before": "A", "after": "B"})
    spec = spec_of(data)
    assert match_template(spec) is None
    assert closest_template(spec).id == "time_windows"  # type: ignore[union-attr]


def test_missing_constraint_is_formulated() -> None:
    """Time windows without capacity is not the VRPTW template; its closest is still VRPTW."""
    data = example("time_windows")
    data["constraints"] = [c for c in data["constraints"] if c["kind"] == "time_windows"]
    spec = spec_of(data)
    assert match_template(spec) is None
    assert closest_template(spec).id == "time_windows"  # type: ignore[union-attr]


def test_design_example_is_formulated_next_to_depot_per_day() -> None:
    """DESIGN.md's example: two days from two hotels, a 40 km limit, balance the days. It is the
    'different depot each day' template plus one constraint and another objective."""
    spec = spec_of(
        {
            "locations": [
                {"label": "H1", "x": 0, "y": 0},
                {"label": "H2", "x": 30, "y": 5},
                {"label": "A", "x": 4, "y": 9},
                {"label": "B", "x": 25, "y": 1},
            ],
            "metric": "euclidean",
            "routes": {
                "count": 2,
                "empty_allowed": False,
                "each": [{"start": "H1", "end": "H1"}, {"start": "H2", "end": "H2"}],
            },
            "constraints": [{"kind": "max_route_length", "limit": 40}],
            "objective": "longest_route",
        }
    )
    assert match_template(spec) is None
    assert closest_template(spec).id == "multi_day_depot_per_day"  # type: ignore[union-attr]


def test_other_objective_is_formulated() -> None:
    """A TSP minimising its longest leg (bottleneck) is not the TSP template, but TSP is its closest."""
    spec = spec_of(example("tsp", objective="longest_leg"))
    assert match_template(spec) is None
    assert closest_template(spec).id == "tsp"  # type: ignore[union-attr]


def test_exact_match_is_its_own_closest() -> None:
    for template_id in ("tsp", "balanced_days", "open_path"):
        spec = get_template(template_id).example_spec
        assert closest_template(spec) == match_template(spec) == get_template(template_id)


def test_same_depot_written_per_day_is_one_depot() -> None:
    """`each` listing the same depot for every day is the one-depot problem, not a depot per day."""
    data = example("multi_day_one_depot")
    data["routes"] = {"count": 3, "each": [{"start": "Hotel", "end": "Hotel"}] * 3}
    assert match_template(spec_of(data)).id == "multi_day_one_depot"  # type: ignore[union-attr]


def test_free_count_is_not_fixed_count() -> None:
    """As many days as needed under a distance limit is not the fixed-days template."""
    data = example("max_route_length")
    data["routes"] = {"count": None, "min_count": 1, "start": "Campsite"}
    spec = spec_of(data)
    assert match_template(spec) is None
    assert closest_template(spec).id == "max_route_length"  # type: ignore[union-attr]


def test_route_ends_tell_the_path_templates_apart() -> None:
    """Back to the start, to a fixed end, or open: three different one-route problems."""
    base = example("open_path")
    signatures = {
        "return": template_signature(spec_of({**base, "routes": {"start": "W"}})),
        "fixed": template_signature(spec_of(base)),
        "open": template_signature(spec_of({**base, "routes": {"start": "W", "open_end": True}})),
    }
    assert "end:return" in signatures["return"] and "end:fixed" in signatures["fixed"]
    assert "end:open" in signatures["open"]
    assert match_template(spec_of({**base, "routes": {"start": "W", "open_end": True}})).id == "open_end"  # type: ignore[union-attr]


def test_signature_of_the_vrptw_example() -> None:
    """The facts are readable strings, one per aspect, one per constraint kind."""
    assert template_signature(get_template("time_windows").example_spec) == {
        "shape:multi",
        "count:free",
        "depots:shared",
        "end:return",
        "constraint:capacity",
        "constraint:time_windows",
        "objective:total_distance",
    }


def test_prizes_make_stops_optional() -> None:
    """A prize on a stop is structure (prize collecting); a prize on the depot is not."""
    assert "stops:optional" in template_signature(get_template("prize_collecting").example_spec)
    data = example("tsp")
    data["locations"][0]["prize"] = 3  # the depot
    assert match_template(spec_of(data)).id == "tsp"  # type: ignore[union-attr]


def test_empty_library() -> None:
    """With no templates at all nothing matches and nothing is closest."""
    spec = get_template("tsp").example_spec
    assert match_template(spec, templates=[]) is None
    assert closest_template(spec, templates=[]) is None
