"""The area's streets for the page's map, drawn from the extract itself (no tile server): every way with a
`highway` tag as a polyline, written beside the tiles when they are built (`streets.json`), and read back
for the box around a run's routes."""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
from typing import Any

STREETS_NAME = "streets.json"
MAX_POINTS = 60_000  # a city centre is a few tens of thousands; a country's worth is not sent to a page


def build_streets(extract: Path, tiles: Path) -> int:
    """Write tiles/streets.json: each highway way as [[lon, lat], ...] to 5 decimals (about a metre); the
    count of ways written."""
    import osmium

    ways: list[list[list[float]]] = []

    class Reader(osmium.SimpleHandler):
        def way(self, way: Any) -> None:
            if "highway" not in way.tags:
                return
            line = [[round(n.lon, 5), round(n.lat, 5)] for n in way.nodes if n.location.valid()]
            if len(line) > 1:
                ways.append(line)

    Reader().apply_file(str(extract), locations=True)
    (tiles / STREETS_NAME).write_text(json.dumps({"ways": ways}, separators=(",", ":")), encoding="utf-8")
    return len(ways)


Box = tuple[float, float, float, float]  # lon_min, lat_min, lon_max, lat_max


def area_of(tiles: Path) -> Box | None:
    """The box (lon_min, lat_min, lon_max, lat_max) around every street of the extract the tiles were built
    from, read once per version of the file; None when the tiles have no streets file (built elsewhere)."""
    path = tiles / STREETS_NAME
    if not path.is_file():
        return None
    return _box(str(path.resolve()), path.stat().st_mtime_ns)


@lru_cache(maxsize=4)
def _box(path: str, version: int) -> Box | None:
    points = [point for way in json.loads(Path(path).read_text(encoding="utf-8"))["ways"] for point in way]
    if not points:
        return None
    lons, lats = [p[0] for p in points], [p[1] for p in points]
    return min(lons), min(lats), max(lons), max(lats)


def streets_in(tiles: Path, box: tuple[float, float, float, float]) -> list[list[list[float]]]:
    """The streets with a point inside box = (lon_min, lat_min, lon_max, lat_max), at most MAX_POINTS points
    in all (the rest left out); none when the tiles have no streets file."""
    path = tiles / STREETS_NAME
    if not path.is_file():
        return []
    lon_min, lat_min, lon_max, lat_max = box
    out: list[list[list[float]]] = []
    points = 0
    for way in json.loads(path.read_text(encoding="utf-8"))["ways"]:
        if any(lon_min <= lon <= lon_max and lat_min <= lat <= lat_max for lon, lat in way):
            points += len(way)
            if points > MAX_POINTS:
                break
            out.append(way)
    return out
