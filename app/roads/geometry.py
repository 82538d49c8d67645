"""Each route of an answer drawn along the roads: the engine's shape through its stops as [lon, lat] points
(GeoJSON's order), for the run document, the GeoJSON download and the page's map. Valhalla sends shapes as
polylines of precision 6; a route of many stops is asked for in pieces the engine's location limit allows."""

from __future__ import annotations

from collections.abc import Sequence

from app.problem.spec import ProblemSpec
from app.roads.engine import DEFAULT_COSTING, Point, RoadEngine, RoadsUnavailable, costing_of

MAX_LOCATIONS = 20  # Valhalla's default service limit on locations per car route


def decode_polyline(text: str, precision: int = 6) -> list[Point]:
    """The (lat, lon) points of an encoded polyline (Google's format, as Valhalla and OSRM write it)."""
    points: list[Point] = []
    lat = lon = 0
    index = 0
    scale = 10.0**precision
    while index < len(text):
        deltas = []
        for _ in range(2):
            shift = result = 0
            while True:
                byte = ord(text[index]) - 63
                index += 1
                result |= (byte & 0x1F) << shift
                shift += 5
                if byte < 0x20:
                    break
            deltas.append(~(result >> 1) if result & 1 else result >> 1)
        lat += deltas[0]
        lon += deltas[1]
        points.append((lat / scale, lon / scale))
    return points


def pieces(points: Sequence[Point], limit: int = MAX_LOCATIONS) -> list[list[Point]]:
    """`points` cut into runs of at most `limit` that share their ends, so the shapes join up."""
    if len(points) <= limit:
        return [list(points)]
    out = []
    start = 0
    while start < len(points) - 1:
        out.append(list(points[start : start + limit]))
        start += limit - 1
    return out


def road_line(engine: RoadEngine, points: Sequence[Point], costing: str = DEFAULT_COSTING) -> list[list[float]]:
    """The road from the first point through the others, [lon, lat] per point, the joins not repeated."""
    line: list[list[float]] = []
    for piece in pieces(points):
        for lat, lon in engine.shape(piece, costing):
            if not line or line[-1] != [lon, lat]:
                line.append([lon, lat])
    return line


def road_lines(spec: ProblemSpec, routes: Sequence[Sequence[str]]) -> tuple[list[list[list[float]] | None], list[str]]:
    """Each route's road line (None for a route with no leg), or none at all with a note saying the routes
    are drawn straight because the configured engine gave no shapes."""
    from app.config import get_settings
    from app.roads.resolve import configured_engine

    try:
        engine = configured_engine(get_settings())
        if engine is None:
            return [None] * len(routes), ["The routes are drawn straight: no road engine is configured to draw them."]
        where = {loc.label: (float(loc.lat or 0.0), float(loc.lon or 0.0)) for loc in spec.locations}
        costing = costing_of(spec.profile)  # drawn as the distances were measured: by car, bicycle or on foot
        lines = [road_line(engine, [where[s] for s in stops], costing) if len(stops) > 1 else None for stops in routes]
    except RoadsUnavailable as exc:
        return [None] * len(routes), [f"The routes are drawn straight: the road engine gave no shapes ({exc})."]
    return lines, []
