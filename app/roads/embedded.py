"""Valhalla in this process (pyvalhalla's Actor) on routing tiles: road km and seconds for every pair of
points, with the pairs its many-to-many search leaves empty asked again one by one as routes, and the points
it cannot place on a road named."""

from __future__ import annotations

import json
import math
import threading
from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from app.roads.engine import DEFAULT_COSTING, OffRoad, Point, RoadMatrix, RoadsUnavailable
from app.roads.tiles import TilesError, engine_config

MAX_SNAP_KM = 0.25  # a point further than this from the road it was put on is not on the map's roads
EARTH_RADIUS_KM = 6371.0


def great_circle_km(a: Point, b: Point) -> float:
    """Kilometres on the sphere of app/problem/metrics.py, for how far a point was moved onto a road."""
    lat1, lon1, lat2, lon2 = map(math.radians, (*a, *b))
    h = math.sin((lat2 - lat1) / 2) ** 2 + math.cos(lat1) * math.cos(lat2) * math.sin((lon2 - lon1) / 2) ** 2
    return 2 * EARTH_RADIUS_KM * math.asin(math.sqrt(min(1.0, h)))


class EmbeddedEngine:
    """One Actor per tile set and process; calls are serialised (the Actor is not documented as
    thread-safe, and one run asks once)."""

    def __init__(self, tiles: Path) -> None:
        try:
            from valhalla import Actor, __version__
        except ImportError as exc:
            raise RoadsUnavailable(f"pyvalhalla is not installed ({exc})") from exc
        try:
            self._actor = Actor(engine_config(tiles))
        except (TilesError, FileNotFoundError, RuntimeError) as exc:
            raise RoadsUnavailable(str(exc)) from exc
        self.tiles = tiles
        self.version = __version__
        self._lock = threading.Lock()

    @property
    def name(self) -> str:
        return f"Valhalla {self.version} (embedded, tiles in {self.tiles})"

    def _call(self, action: str, request: dict[str, Any]) -> Any:
        from valhalla import ValhallaError

        with self._lock:
            try:
                answer = getattr(self._actor, action)(json.dumps(request))
            except ValhallaError as exc:
                raise _Refused(str(exc)) from exc
            except RuntimeError as exc:
                raise RoadsUnavailable(f"Valhalla failed: {exc}") from exc
        try:
            return json.loads(answer)
        except ValueError as exc:
            raise RoadsUnavailable(f"Valhalla answered something that is not JSON: {answer[:80]!r}") from exc

    def matrix(self, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> RoadMatrix:
        locations = [{"lat": lat, "lon": lon} for lat, lon in points]
        try:
            answer = self._call("matrix", {"sources": locations, "targets": locations, "costing": costing})
        except _Refused as exc:
            raise OffRoad(*self._placement(points, costing, str(exc))) from exc
        if not isinstance(answer, dict):
            raise RoadsUnavailable(f"Valhalla's matrix is a {type(answer).__name__}, not an object")
        return matrix_from_answer(answer, points, lambda i, j: self._pair(points[i], points[j], costing))

    def shape(self, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> list[Point]:
        from app.roads.geometry import decode_polyline

        request = {
            "locations": [{"lat": lat, "lon": lon} for lat, lon in points],
            "costing": costing,
            "directions_type": "none",
        }
        try:
            legs = self._call("route", request)["trip"]["legs"]
            return [point for leg in legs for point in decode_polyline(leg["shape"])]
        except _Refused as exc:
            raise RoadsUnavailable(f"Valhalla found no route through the stops: {exc}") from exc
        except (KeyError, TypeError, IndexError) as exc:
            raise RoadsUnavailable(f"Valhalla's route has no shape ({exc!r})") from exc

    def _pair(self, a: Point, b: Point, costing: str) -> tuple[float, float] | None:
        """One pair as a route (the many-to-many search gives up on some pairs a route finds, such as those
        that need a U-turn); None when there is no road from a to b."""
        request = {"locations": [{"lat": a[0], "lon": a[1]}, {"lat": b[0], "lon": b[1]}], "costing": costing}
        try:
            summary = self._call("route", {**request, "units": "kilometers"})["trip"]["summary"]
        except _Refused:
            return None
        except (KeyError, TypeError) as exc:
            raise RoadsUnavailable(f"Valhalla's route has no trip summary ({exc})") from exc
        return float(summary["length"]), float(summary["time"])

    def _placement(self, points: Sequence[Point], costing: str, why: str) -> tuple[list[int], str]:
        """Which points no road in the tiles comes within MAX_SNAP_KM of, when a whole request was refused."""
        locations = [{"lat": lat, "lon": lon} for lat, lon in points]
        try:
            found = self._call("locate", {"locations": locations, "costing": costing})
        except _Refused as exc:
            raise RoadsUnavailable(f"Valhalla refused the matrix ({why}) and the lookup of its points ({exc})") from exc
        if not isinstance(found, list) or len(found) != len(points):
            raise RoadsUnavailable(f"Valhalla refused the matrix ({why}); its lookup answered no list of points")
        far = far_from_roads(points, found)
        if not far:
            raise RoadsUnavailable(f"Valhalla refused the matrix: {why}")
        return far, "no road near it in the tiles' area"


def far_from_roads(points: Sequence[Point], found: list[Any]) -> list[int]:
    """The indexes of the points Valhalla's /locate answer puts on no road within MAX_SNAP_KM (for the embedded
    engine and a routing server alike)."""
    far = []
    for i, (point, spot) in enumerate(zip(points, found, strict=False)):
        edges = spot.get("edges") if isinstance(spot, dict) else None
        near = [
            great_circle_km(point, (e["correlated_lat"], e["correlated_lon"]))
            for e in edges or []
            if isinstance(e, dict) and "correlated_lat" in e and "correlated_lon" in e
        ]
        if not near or min(near) > MAX_SNAP_KM:
            far.append(i)
    return far


class _Refused(Exception):
    """Valhalla's own error for this request (no road near a point, unconnected regions)."""


def matrix_from_answer(answer: dict[str, Any], points: Sequence[Point], pair: Any) -> RoadMatrix:
    """Valhalla's sources_to_targets as two n x n arrays; empty cells asked again through `pair(i, j)`, and
    points that stay cut off, or were moved too far to reach a road, raised as OffRoad."""
    n = len(points)
    rows = answer.get("sources_to_targets")
    if not isinstance(rows, list) or len(rows) != n or any(not isinstance(r, list) or len(r) != n for r in rows):
        raise RoadsUnavailable(f"Valhalla's matrix is not {n} x {n}")
    far = _moved_too_far(answer.get("sources"), points)
    if far:
        raise OffRoad(far, f"more than {MAX_SNAP_KM:g} km from the nearest road in the tiles' area")
    km = np.zeros((n, n))
    seconds = np.zeros((n, n))
    missing: list[tuple[int, int]] = []
    for i, row in enumerate(rows):
        for j, cell in enumerate(row):
            if i == j:
                continue
            d, t = (cell.get("distance"), cell.get("time")) if isinstance(cell, dict) else (None, None)
            if isinstance(d, int | float) and isinstance(t, int | float) and d >= 0 and t >= 0:
                km[i, j], seconds[i, j] = d, t
            else:
                missing.append((i, j))
    cut: dict[int, int] = {}
    for i, j in missing:
        found = pair(i, j)
        if found is None:
            cut[i] = cut.get(i, 0) + 1
            cut[j] = cut.get(j, 0) + 1
            continue
        km[i, j], seconds[i, j] = found
    if cut:
        worst = max(cut.values())
        where = sorted(i for i, count in cut.items() if count == worst)
        raise OffRoad(where, "no road leads to or from it to the other places (one-way streets, or the tiles' edge)")
    return RoadMatrix(km=km, seconds=seconds)


def _moved_too_far(placed: Any, points: Sequence[Point]) -> list[int]:
    """Points Valhalla put on a road more than MAX_SNAP_KM away."""
    if not isinstance(placed, list) or len(placed) != len(points):
        return []
    far = []
    for i, (spot, point) in enumerate(zip(placed, points, strict=True)):
        if isinstance(spot, dict) and isinstance(spot.get("lat"), float) and isinstance(spot.get("lon"), float):
            if great_circle_km(point, (spot["lat"], spot["lon"])) > MAX_SNAP_KM:
                far.append(i)
    return far


@lru_cache(maxsize=4)
def embedded_engine(tiles: str) -> EmbeddedEngine:
    """The process's engine on these tiles, loaded once."""
    return EmbeddedEngine(Path(tiles))
