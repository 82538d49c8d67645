"""A routing server a team already runs, over HTTP: Valhalla (`/sources_to_targets`, `/route`) or OSRM
(`/table`, `/route`). Each question has one deadline with its retries inside it; a server that is down,
slow or answers nonsense is RoadsUnavailable (the run falls back and says so), a refusal naming points is
OffRoad. Matrices are cached per set of points for the life of the process."""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Sequence
from functools import lru_cache
from typing import Any

import httpx
import numpy as np

from app.roads.embedded import MAX_SNAP_KM, far_from_roads, matrix_from_answer
from app.roads.engine import DEFAULT_COSTING, OffRoad, Point, RoadMatrix, RoadsUnavailable
from app.roads.geometry import decode_polyline

CACHED_MATRICES = 64
OSRM_PROFILES = {"auto": "driving", "bicycle": "cycling", "pedestrian": "walking"}


class _Refused(Exception):
    """The server's own 4xx answer to this question (a point it cannot place, no route)."""

    def __init__(self, body: Any) -> None:
        super().__init__(str(body)[:200])
        self.body = body


class _Http:
    """Requests with a deadline for the whole question, retried on no answer or a 5xx."""

    def __init__(self, url: str, timeout_s: float, retries: int, transport: httpx.BaseTransport | None = None) -> None:
        self.url = url.rstrip("/")
        self.timeout_s = timeout_s
        self.retries = retries
        self.client = httpx.Client(base_url=self.url, transport=transport, follow_redirects=False)

    def close(self) -> None:
        self.client.close()

    def ask(self, method: str, path: str, body: Any = None, params: dict[str, str] | None = None) -> Any:
        deadline = time.monotonic() + self.timeout_s
        why = "no attempt"
        for attempt in range(self.retries + 1):
            left = deadline - time.monotonic()
            if left <= 0:
                break
            try:
                response = self.client.request(method, path, json=body, params=params, timeout=left)
            except httpx.HTTPError as exc:
                why = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
            else:
                if response.status_code >= 500:
                    why = f"HTTP {response.status_code}"
                else:
                    try:
                        parsed = response.json()
                    except (ValueError, UnicodeDecodeError):
                        raise RoadsUnavailable(
                            f"{self.url}{path} answered HTTP {response.status_code} that is not JSON: "
                            f"{response.text[:60]!r}"
                        ) from None
                    if response.status_code >= 400:
                        raise _Refused(parsed)
                    return parsed
            if attempt < self.retries:
                time.sleep(min(0.2 * 2**attempt, max(0.0, deadline - time.monotonic())))
        raise RoadsUnavailable(f"{self.url}{path} gave no answer within {self.timeout_s:g} s ({why})")


class _Cache:
    """The last CACHED_MATRICES matrices, keyed by the points (to 6 decimals, about 0.1 m) and costing."""

    def __init__(self) -> None:
        self.entries: OrderedDict[tuple[Any, ...], RoadMatrix] = OrderedDict()

    def key(self, points: Sequence[Point], costing: str) -> tuple[Any, ...]:
        return (costing, *((round(lat, 6), round(lon, 6)) for lat, lon in points))

    def get(self, key: tuple[Any, ...]) -> RoadMatrix | None:
        if key in self.entries:
            self.entries.move_to_end(key)
            return self.entries[key]
        return None

    def put(self, key: tuple[Any, ...], table: RoadMatrix) -> None:
        self.entries[key] = table
        while len(self.entries) > CACHED_MATRICES:
            self.entries.popitem(last=False)


class ValhallaServer:
    """Valhalla's HTTP API, as valhalla_service (in the pyvalhalla wheel) serves it."""

    def __init__(self, url: str, timeout_s: float = 10.0, retries: int = 2, transport: Any = None) -> None:
        self.http = _Http(url, timeout_s, retries, transport)
        self.cache = _Cache()

    @property
    def name(self) -> str:
        return f"Valhalla at {self.http.url}"

    def matrix(self, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> RoadMatrix:
        key = self.cache.key(points, costing)
        if (cached := self.cache.get(key)) is not None:
            return cached
        locations = [{"lat": lat, "lon": lon} for lat, lon in points]
        body = {"sources": locations, "targets": locations, "costing": costing}
        try:
            answer = self.http.ask("POST", "/sources_to_targets", body)
        except _Refused as exc:
            raise OffRoad(*self._placement(points, costing, exc)) from exc
        if not isinstance(answer, dict):
            raise RoadsUnavailable(f"{self.name} answered a {type(answer).__name__} for the matrix, not an object")
        try:
            table = matrix_from_answer(answer, points, lambda i, j: self._pair(points[i], points[j], costing))
        except RoadsUnavailable as exc:
            raise RoadsUnavailable(f"{self.name}: {exc}") if self.name not in str(exc) else exc from None
        self.cache.put(key, table)
        return table

    def _pair(self, a: Point, b: Point, costing: str) -> tuple[float, float] | None:
        body = {"locations": [{"lat": a[0], "lon": a[1]}, {"lat": b[0], "lon": b[1]}], "costing": costing}
        try:
            summary = self.http.ask("POST", "/route", {**body, "units": "kilometers", "directions_type": "none"})
            return float(summary["trip"]["summary"]["length"]), float(summary["trip"]["summary"]["time"])
        except _Refused:
            return None
        except (KeyError, TypeError, ValueError) as exc:
            raise RoadsUnavailable(f"{self.name}'s route has no trip summary ({exc!r})") from exc

    def _placement(self, points: Sequence[Point], costing: str, refusal: _Refused) -> tuple[list[int], str]:
        locations = [{"lat": lat, "lon": lon} for lat, lon in points]
        try:
            found = self.http.ask("POST", "/locate", {"locations": locations, "costing": costing})
        except _Refused as exc:
            raise RoadsUnavailable(f"{self.name} refused the matrix ({refusal}) and the lookup ({exc})") from exc
        far = far_from_roads(points, found if isinstance(found, list) else [])
        if not far:
            raise RoadsUnavailable(f"{self.name} refused the matrix: {refusal}")
        return far, "no road near it in the routing server's area"

    def shape(self, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> list[Point]:
        body = {"locations": [{"lat": lat, "lon": lon} for lat, lon in points], "costing": costing}
        try:
            legs = self.http.ask("POST", "/route", {**body, "directions_type": "none"})["trip"]["legs"]
            return [point for leg in legs for point in decode_polyline(leg["shape"])]
        except _Refused as exc:
            raise RoadsUnavailable(f"{self.name} found no route through the stops: {exc}") from exc
        except (KeyError, TypeError, IndexError, ValueError) as exc:
            raise RoadsUnavailable(f"{self.name}'s route has no shape ({exc!r})") from exc


class OsrmServer:
    """OSRM's HTTP API (osrm-routed): its table in metres and seconds, its routes as polylines of precision 6."""

    def __init__(self, url: str, timeout_s: float = 10.0, retries: int = 2, transport: Any = None) -> None:
        self.http = _Http(url, timeout_s, retries, transport)
        self.cache = _Cache()

    @property
    def name(self) -> str:
        return f"OSRM at {self.http.url}"

    def _path(self, service: str, points: Sequence[Point], costing: str) -> str:
        profile = OSRM_PROFILES.get(costing, "driving")
        return f"/{service}/v1/{profile}/" + ";".join(f"{lon:.6f},{lat:.6f}" for lat, lon in points)

    def matrix(self, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> RoadMatrix:
        key = self.cache.key(points, costing)
        if (cached := self.cache.get(key)) is not None:
            return cached
        try:
            answer = self.http.ask(
                "GET", self._path("table", points, costing), params={"annotations": "distance,duration"}
            )
        except _Refused as exc:
            raise RoadsUnavailable(f"{self.name} refused the table: {exc}") from exc
        n = len(points)
        try:
            metres = np.array(answer["distances"], dtype=float)
            seconds = np.array(answer["durations"], dtype=float)
            placed = answer["sources"]
        except (KeyError, TypeError, ValueError) as exc:
            raise RoadsUnavailable(f"{self.name}'s table has no distances and durations ({exc!r})") from exc
        if metres.shape != (n, n) or seconds.shape != (n, n) or not isinstance(placed, list) or len(placed) != n:
            raise RoadsUnavailable(f"{self.name}'s table is not {n} x {n}")
        moved = [spot.get("distance", 0) if isinstance(spot, dict) else 0 for spot in placed]  # metres
        far = [i for i, metres_off in enumerate(moved) if metres_off > MAX_SNAP_KM * 1e3]
        if far:
            raise OffRoad(far, f"more than {MAX_SNAP_KM:g} km from the nearest road in the routing server's area")
        cut = np.isnan(metres) | np.isnan(seconds)
        np.fill_diagonal(cut, False)
        if cut.any():
            counts = cut.sum(axis=0) + cut.sum(axis=1)
            raise OffRoad(
                [int(i) for i in np.flatnonzero(counts == counts.max())],
                "no road leads to or from it to the other places in the routing server's area",
            )
        table = RoadMatrix(km=np.where(np.eye(n, dtype=bool), 0.0, metres / 1000.0), seconds=seconds)
        self.cache.put(key, table)
        return table

    def shape(self, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> list[Point]:
        params = {"overview": "full", "geometries": "polyline6", "steps": "false"}
        try:
            answer = self.http.ask("GET", self._path("route", points, costing), params=params)
            return decode_polyline(answer["routes"][0]["geometry"])
        except _Refused as exc:
            raise RoadsUnavailable(f"{self.name} found no route through the stops: {exc}") from exc
        except (KeyError, TypeError, IndexError, ValueError) as exc:
            raise RoadsUnavailable(f"{self.name}'s route has no geometry ({exc!r})") from exc


@lru_cache(maxsize=4)
def server_engine(url: str, engine: str, timeout_s: float, retries: int) -> ValhallaServer | OsrmServer:
    """The process's client for this server (its matrix cache lives as long as the process)."""
    kind = OsrmServer if engine == "osrm" else ValhallaServer
    return kind(url, timeout_s, retries)
