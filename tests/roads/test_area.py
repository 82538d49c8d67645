"""Whether places lie inside the configured tiles' area: the box around the extract's streets, which the
chat reads as "plan these real places by road unless told otherwise"."""

from __future__ import annotations

from pathlib import Path

from app.config import Settings
from app.roads.resolve import inside_tiles
from app.roads.streets import area_of
from tests.roads.conftest import HELSINKI


def test_central_helsinki_is_inside_its_tiles_and_elsewhere_is_not(helsinki_tiles: Path) -> None:
    box = area_of(helsinki_tiles)
    assert box is not None
    lon_min, lat_min, lon_max, lat_max = box
    assert 24.90 < lon_min < 24.94 < 24.95 < lon_max < 24.98 and 60.15 < lat_min < 60.165 < 60.172 < lat_max < 60.19
    settings = Settings(roads_tiles=str(helsinki_tiles))
    assert inside_tiles(list(HELSINKI.values()), settings)
    assert not inside_tiles([*HELSINKI.values(), (60.4518, 22.2666)], settings)  # Turku, 150 km west
    assert not inside_tiles([(lat_min - 0.01, lon_min)], settings)


def test_no_tiles_or_only_a_server_is_no_known_area(tmp_path: Path) -> None:
    points = list(HELSINKI.values())
    assert not inside_tiles(points, Settings())
    assert not inside_tiles(points, Settings(roads_url="http://127.0.0.1:9"))
    (tmp_path / "0").mkdir()  # tiles without the streets file our build writes
    assert area_of(tmp_path) is None and not inside_tiles(points, Settings(roads_tiles=str(tmp_path)))
