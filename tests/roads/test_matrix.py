"""The embedded engine's matrix on real Helsinki tiles: road km and seconds, never shorter than the great
circle, not the same both ways on one-way streets, and places off the roads named."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.roads.embedded import MAX_SNAP_KM, EmbeddedEngine, great_circle_km
from app.roads.engine import OffRoad, RoadsUnavailable
from tests.roads.conftest import CUT_OFF, FAR_FROM_ROADS, HELSINKI


def test_road_km_and_seconds_for_every_pair(helsinki_engine: EmbeddedEngine) -> None:
    points = list(HELSINKI.values())
    table = helsinki_engine.matrix(points)
    n = len(points)
    assert table.km.shape == table.seconds.shape == (n, n)
    assert np.all(np.diag(table.km) == 0) and np.all(np.diag(table.seconds) == 0)
    off = ~np.eye(n, dtype=bool)
    assert np.all(table.km[off] > 0) and np.all(table.seconds[off] > 0)
    for i in range(n):
        for j in range(n):
            if i != j:  # each point may sit up to MAX_SNAP_KM from its road
                assert table.km[i, j] >= great_circle_km(points[i], points[j]) - 2 * MAX_SNAP_KM
    # central Helsinki's one-way streets: some pair is longer one way than the other
    assert np.abs(table.km - table.km.T).max() > 0.1
    # city driving: between 5 and 80 km/h on average over every leg
    speeds = table.km[off] / (table.seconds[off] / 3600)
    assert 5 < speeds.mean() < 80


def test_the_matrix_agrees_with_a_route_between_two_places(helsinki_engine: EmbeddedEngine) -> None:
    a, b = HELSINKI["Railway station"], HELSINKI["Kaartinkaupunki"]
    table = helsinki_engine.matrix([a, b])
    route = helsinki_engine._pair(a, b, "auto")
    assert route is not None
    assert table.km[0, 1] == pytest.approx(route[0], rel=0.02)


def test_a_place_far_from_any_road_is_named(helsinki_engine: EmbeddedEngine) -> None:
    points = [*list(HELSINKI.values())[:3], FAR_FROM_ROADS]
    with pytest.raises(OffRoad) as raised:
        helsinki_engine.matrix(points)
    assert raised.value.where == [3]


def test_a_place_no_road_leads_from_is_named(helsinki_engine: EmbeddedEngine) -> None:
    points = [*list(HELSINKI.values())[:4], CUT_OFF]
    with pytest.raises(OffRoad) as raised:
        helsinki_engine.matrix(points)
    assert raised.value.where == [4]


def test_a_place_outside_the_tiles_altogether_is_named(helsinki_engine: EmbeddedEngine) -> None:
    tampere = (61.4978, 23.7610)
    with pytest.raises(OffRoad) as raised:
        helsinki_engine.matrix([HELSINKI["Erottaja"], tampere, HELSINKI["Kluuvi"]])
    assert raised.value.where == [1]


def test_missing_or_empty_tiles_are_unavailable_not_a_crash(tmp_path: Path) -> None:
    with pytest.raises(RoadsUnavailable, match="no routing tiles at"):
        EmbeddedEngine(tmp_path / "none")
    (tmp_path / "empty").mkdir()
    with pytest.raises(RoadsUnavailable, match="holds no routing tiles"):
        EmbeddedEngine(tmp_path / "empty")
