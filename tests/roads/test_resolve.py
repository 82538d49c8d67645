"""metric 'road' end to end in the pipeline: the engine's numbers in the spec, the optimum under them, the
notes saying where they came from, and great-circle km with a note when no engine answers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.config import Settings, get_settings
from app.pipeline import RunInput, execute
from app.problem.metrics import distance_matrix
from app.problem.spec import Metric, ProblemSpec
from app.result import RunStatus
from app.roads.resolve import RoadsError, resolve_roads
from app.solve.types import SolveCallbacks
from tests.roads.conftest import CUT_OFF, FAR_FROM_ROADS, HELSINKI, road_spec


@pytest.fixture
def roads_env(monkeypatch: pytest.MonkeyPatch, helsinki_tiles: Path) -> Path:
    """The pipeline reads its settings from the environment, as the worker does."""
    monkeypatch.setenv("ROUTEWRIGHT_ROADS_TILES", str(helsinki_tiles))
    get_settings.cache_clear()
    yield helsinki_tiles
    get_settings.cache_clear()


def test_resolving_puts_the_engines_km_and_seconds_in_the_spec(helsinki_tiles: Path) -> None:
    spec = ProblemSpec.model_validate(road_spec(HELSINKI))
    resolved, notes = resolve_roads(spec, Settings(roads_tiles=str(helsinki_tiles)))
    assert resolved.metric is Metric.road
    assert resolved.matrix is not None and resolved.durations is not None
    km = np.array(resolved.matrix)
    assert km.shape == (10, 10) and km[0, 1] > 0 and np.array(resolved.durations)[0, 1] > 0
    assert "road kilometres" in notes[0] and "Valhalla 3.9" in notes[0] and str(helsinki_tiles) in notes[0]
    assert resolve_roads(resolved, Settings()) == (resolved, [])  # resolved once: the stored numbers stay


def test_ten_places_by_road_answer_the_optimum_of_the_road_matrix(roads_env: Path) -> None:
    outcome = execute(
        RunInput(problem=ProblemSpec.model_validate(road_spec(HELSINKI))), None, SolveCallbacks(), lambda: False
    )
    assert outcome.status is RunStatus.succeeded and outcome.best is not None
    assert outcome.best.optimal
    assert outcome.problem is not None and outcome.problem.matrix is not None
    km = np.array(outcome.problem.matrix)
    index = {loc.label: i for i, loc in enumerate(outcome.problem.locations)}
    stops = outcome.best.routes[0].stops
    legs = sum(km[index[a], index[b]] for a, b in zip(stops, stops[1:], strict=False))
    assert outcome.best.total_cost == pytest.approx(legs, rel=0.005)
    # the optimum of every tour through the nine, by brute force over the same matrix
    from itertools import permutations

    others = list(range(1, 10))
    best = min(km[0, p[0]] + sum(km[p[k], p[k + 1]] for k in range(8)) + km[p[-1], 0] for p in permutations(others))
    assert outcome.best.total_cost == pytest.approx(best, rel=1e-9)
    assert any("road kilometres" in note for note in outcome.notes)
    assert "road kilometres" in (outcome.reply or "")


def test_no_engine_falls_back_to_the_great_circle_and_says_so(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROUTEWRIGHT_ROADS_TILES", raising=False)
    get_settings.cache_clear()
    try:
        outcome = execute(
            RunInput(problem=ProblemSpec.model_validate(road_spec(HELSINKI))), None, SolveCallbacks(), lambda: False
        )
    finally:
        get_settings.cache_clear()
    assert outcome.status is RunStatus.succeeded
    assert outcome.problem is not None and outcome.problem.metric is Metric.haversine_km
    assert any("no road engine is configured" in note and "great-circle" in note for note in outcome.notes)


def test_tiles_that_are_gone_fall_back_with_the_reason(tmp_path: Path) -> None:
    spec = ProblemSpec.model_validate(road_spec(HELSINKI))
    resolved, notes = resolve_roads(spec, Settings(roads_tiles=str(tmp_path / "gone")))
    assert resolved.metric is Metric.haversine_km and resolved.matrix is None
    assert "no routing tiles at" in notes[0] and "great-circle kilometres" in notes[0]


def test_a_fleet_falls_back_with_times_at_the_stated_speed(tmp_path: Path) -> None:
    places = dict(list(HELSINKI.items())[:4])
    spec = ProblemSpec.model_validate(
        {
            **road_spec(places),
            "routes": {"vehicles": [{"name": "van", "start": "Railway station", "end": "Railway station"}]},
        }
    )
    resolved, notes = resolve_roads(spec, Settings(roads_tiles=str(tmp_path / "gone"), roads_fallback_kmh=36))
    assert resolved.durations is not None and resolved.matrix is None
    km = distance_matrix(resolved)
    assert km[0, 1] > 0.2
    assert resolved.durations[0][1] == pytest.approx(km[0, 1] * 100, abs=0.001)  # 36 km/h: 100 s a km
    assert "36 km/h" in notes[0]


def test_a_place_off_the_roads_fails_the_run_naming_it(roads_env: Path) -> None:
    places = {**dict(list(HELSINKI.items())[:3]), "Eira shore": FAR_FROM_ROADS}
    outcome = execute(
        RunInput(problem=ProblemSpec.model_validate(road_spec(places))), None, SolveCallbacks(), lambda: False
    )
    assert outcome.status is RunStatus.failed
    assert outcome.error is not None and "'Eira shore'" in outcome.error and "road" in outcome.error


def test_resolving_raises_for_a_cut_off_place(helsinki_tiles: Path) -> None:
    places = {**dict(list(HELSINKI.items())[:3]), "railway yard": CUT_OFF}
    with pytest.raises(RoadsError, match="'railway yard'"):
        resolve_roads(ProblemSpec.model_validate(road_spec(places)), Settings(roads_tiles=str(helsinki_tiles)))


def test_a_fleet_by_road_travels_by_the_engines_seconds(helsinki_tiles: Path) -> None:
    """A vehicle's max_travel_time is judged on road seconds, not on the road km (a few km, far below it)."""
    from app.verify import verify

    places = dict(list(HELSINKI.items())[:4])
    depot = "Railway station"
    tour = [label for label in places if label != depot]

    def judged(limit: float) -> tuple[bool, float]:
        vehicle = {"name": "van", "start": depot, "end": depot, "max_travel_time": limit}
        spec = ProblemSpec.model_validate({**road_spec(places), "routes": {"vehicles": [vehicle]}})
        resolved, _ = resolve_roads(spec, Settings(roads_tiles=str(helsinki_tiles)))
        assert resolved.durations is not None
        seconds = np.array(resolved.durations)
        index = {label: i for i, label in enumerate(places)}
        stops = [depot, *tour, depot]
        legs = list(zip(stops, stops[1:], strict=False))
        needed = float(sum(seconds[index[a], index[b]] for a, b in legs))
        assert needed > 100 * sum(np.array(resolved.matrix)[index[a], index[b]] for a, b in legs)
        return verify(resolved, [tour]).feasible, needed

    feasible, needed = judged(1e6)
    assert feasible
    assert judged(needed + 1)[0] and not judged(needed - 1)[0]
