"""How a request says it travels (app/interpret/travel.py): "by road" and "driving distance" ask for the
road metric on real places, with a profile for "by bike" and "on foot"; "as the crow flies" keeps great
circles; a grid cannot go by road and the reading says so; a follow-up keeps the roads."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.problem.spec import Metric, Profile
from tests.interpret.reading import spec_of as _spec

TOWNS = "Round trip from Helsinki visiting Espoo, Vantaa and Porvoo"


@pytest.mark.parametrize("said", ["by road", "driving distance please", "real road distances", "on the roads"])
def test_road_words_ask_for_the_road_metric(said: str) -> None:
    spec = _spec([f"{TOWNS}, {said}."])
    assert spec.metric is Metric.road and spec.profile is None


@pytest.mark.parametrize(
    "said,profile", [("by bike on the roads", Profile.bicycle), ("on foot, by road", Profile.foot)]
)
def test_a_profile_with_the_roads(said: str, profile: Profile) -> None:
    assert _spec([f"{TOWNS} {said}."]).profile is profile


@pytest.mark.parametrize("said", ["as the crow flies", "straight-line km", "great circle is fine", ""])
def test_straight_lines_stay_great_circles(said: str) -> None:
    assert _spec([f"{TOWNS}, {said}."]).metric is Metric.haversine_km


def test_a_grid_cannot_go_by_road_and_the_reading_says_so() -> None:
    result = interpret(["Depot (0,0). A (3,4), B (5,1). Shortest loop by road from Depot."])
    assert result.spec is not None and result.spec.metric is Metric.euclidean
    assert any("Road distances need real places" in note for note in result.notes)


def test_time_windows_by_road_count_the_engines_minutes() -> None:
    text = (
        f"{TOWNS} by road. We leave Helsinki at 8:00 and drive at 60 km/h. Espoo is open 9:00-10:00 and Porvoo is "
        "open 10:00-12:00."
    )
    spec = _spec([text])
    windows = [c for c in spec.constraints if c.kind == "time_windows"]
    assert spec.metric is Metric.road and windows and windows[0].time_unit_s == 60


def test_a_follow_up_keeps_the_roads() -> None:
    spec = _spec([f"{TOWNS} by bike on the roads.", "Also add Lahti please."])
    assert spec.metric is Metric.road and spec.profile is Profile.bicycle
    assert "Lahti" in {loc.label for loc in spec.locations}
