"""Road profiles: a spec names car, bicycle or foot (by VROOM's, OSRM's or Valhalla's names) and the road
engine measures and draws with that costing, embedded on central Helsinki's tiles and through a real
valhalla_service on loopback."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from app.config import Settings, get_settings
from app.problem.spec import Metric, ProblemSpec, Profile
from app.roads.embedded import EmbeddedEngine
from app.roads.geometry import road_lines
from app.roads.resolve import resolve_roads
from app.roads.server import ValhallaServer
from tests.roads.conftest import HELSINKI, road_spec

POINTS = list(HELSINKI.values())


@pytest.mark.parametrize(
    ("name", "profile"),
    [
        ("car", Profile.car),
        ("auto", Profile.car),
        ("Bike", Profile.bicycle),
        ("cycling", Profile.bicycle),
        ("foot", Profile.foot),
        ("pedestrian", Profile.foot),
        ("walking", Profile.foot),
    ],
)
def test_a_profile_is_read_by_any_of_its_names(name: str, profile: Profile) -> None:
    spec = ProblemSpec.model_validate(road_spec(HELSINKI, profile=name))
    assert spec.profile is profile and spec.model_dump(mode="json")["profile"] == profile.value


def test_an_unknown_profile_or_one_off_the_roads_is_refused_naming_the_field() -> None:
    with pytest.raises(ValidationError, match="profile"):
        ProblemSpec.model_validate(road_spec(HELSINKI, profile="hovercraft"))
    data = {**road_spec(HELSINKI, profile="foot"), "metric": "haversine_km"}
    with pytest.raises(ValidationError, match="profile: 'foot' says how the road engine travels, which needs"):
        ProblemSpec.model_validate(data)


def test_each_profile_is_measured_with_its_own_costing(helsinki_tiles: Path, helsinki_engine: EmbeddedEngine) -> None:
    """The resolved numbers are the engine's for that costing (not the car's), and the notes say which."""
    settings = Settings(roads_tiles=str(helsinki_tiles))
    found = {}
    for profile, costing, words in (
        (None, "auto", "by car ('auto')"),
        ("bike", "bicycle", "by bicycle ('bicycle')"),
        ("foot", "pedestrian", "on foot ('pedestrian')"),
    ):
        out, notes = resolve_roads(ProblemSpec.model_validate(road_spec(HELSINKI, profile=profile)), settings)
        own = helsinki_engine.matrix(POINTS, costing)
        assert np.allclose(out.matrix, own.km) and np.allclose(out.durations, own.seconds)  # type: ignore[arg-type]
        assert words in notes[0]
        km, seconds = np.array(out.matrix), np.array(out.durations)
        found[costing] = km.sum() / seconds.sum() * 3600  # mean km/h over the pairs
    assert found["pedestrian"] < 7 < found["bicycle"] < found["auto"]  # walking pace, cycling, driving
    walking = helsinki_engine.matrix(POINTS, "pedestrian")
    assert np.allclose(walking.km, walking.km.T, atol=0.05)  # no one-way streets on foot
    driving = helsinki_engine.matrix(POINTS, "auto")
    assert np.abs(driving.km - driving.km.T).max() > 0.2  # the car's one-way streets


def test_the_answer_is_drawn_along_the_profiles_roads(
    monkeypatch: pytest.MonkeyPatch, helsinki_tiles: Path, helsinki_engine: EmbeddedEngine
) -> None:
    monkeypatch.setenv("ROUTEWRIGHT_ROADS_TILES", str(helsinki_tiles))
    get_settings.cache_clear()
    try:
        stops = list(HELSINKI)[:4]
        for profile, costing in (("foot", "pedestrian"), ("car", "auto")):
            spec = ProblemSpec.model_validate(road_spec(HELSINKI, profile=profile))
            lines, notes = road_lines(spec, [stops])
            expected = [[lon, lat] for lat, lon in helsinki_engine.shape([HELSINKI[s] for s in stops], costing)]
            assert notes == [] and lines[0] is not None
            assert lines[0] == [p for k, p in enumerate(expected) if k == 0 or p != expected[k - 1]]
        walked = road_lines(ProblemSpec.model_validate(road_spec(HELSINKI, profile="foot")), [stops])[0][0]
        driven = road_lines(ProblemSpec.model_validate(road_spec(HELSINKI, profile="car")), [stops])[0][0]
        assert walked != driven
    finally:
        get_settings.cache_clear()


def test_the_fallback_drops_the_profile_and_walks_at_walking_pace(tmp_path: Path) -> None:
    places = dict(list(HELSINKI.items())[:4])
    spec = ProblemSpec.model_validate(
        {**road_spec(places, profile="foot"), "routes": {"vehicles": [{"start": "Railway station"}]}}
    )
    out, notes = resolve_roads(spec, Settings(roads_tiles=str(tmp_path / "gone")))
    assert out.metric is Metric.haversine_km and out.profile is None
    assert "on foot at 5 km/h" in notes[0]
    assert out.durations is not None
    from app.problem.metrics import distance_matrix

    assert out.durations[0][1] == pytest.approx(distance_matrix(out)[0, 1] / 5 * 3600, abs=0.001)


def test_the_service_measures_each_profile_as_the_embedded_engine(
    valhalla_service: str, helsinki_engine: EmbeddedEngine
) -> None:
    server = ValhallaServer(valhalla_service)
    try:
        for costing in ("bicycle", "pedestrian"):
            table = server.matrix(POINTS, costing)
            own = helsinki_engine.matrix(POINTS, costing)
            assert np.allclose(table.km, own.km) and np.allclose(table.seconds, own.seconds)
        assert not np.allclose(server.matrix(POINTS, "pedestrian").seconds, server.matrix(POINTS, "auto").seconds)
        out, notes = resolve_roads(ProblemSpec.model_validate(road_spec(HELSINKI, profile="bicycle")), engine=server)
        assert np.allclose(out.durations, helsinki_engine.matrix(POINTS, "bicycle").seconds)  # type: ignore[arg-type]
        assert f"Valhalla at {valhalla_service}" in notes[0] and "by bicycle" in notes[0]
    finally:
        server.http.close()
