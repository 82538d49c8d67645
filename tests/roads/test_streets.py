"""The streets drawn under a road run's map come from the extract the tiles were built from, cut to a box."""

from __future__ import annotations

from pathlib import Path

from app.roads.streets import streets_in
from tests.roads.conftest import HELSINKI


def test_the_streets_around_the_station_and_none_far_away(helsinki_tiles: Path, tmp_path: Path) -> None:
    lat, lon = HELSINKI["Railway station"]
    near = streets_in(helsinki_tiles, (lon - 0.003, lat - 0.002, lon + 0.003, lat + 0.002))
    assert len(near) > 20
    assert all(len(way) > 1 and all(len(q) == 2 for q in way) for way in near)
    every = streets_in(helsinki_tiles, (-180, -90, 180, 90))
    assert len(every) > len(near)
    assert all(any(24.9 < q[0] < 25.0 and 60.1 < q[1] < 60.2 for q in way) for way in every)  # [lon, lat]
    assert streets_in(helsinki_tiles, (23.7, 61.4, 23.8, 61.5)) == []  # Tampere: not in this extract
    assert streets_in(tmp_path, (-180, -90, 180, 90)) == []  # tiles without the file: nothing drawn
