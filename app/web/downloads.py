"""A run's result as files: the run document (JSON), one row per visit (CSV) and the routes (GeoJSON)."""

from __future__ import annotations

import csv
import io
import json
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import Response

from app.api.deps import sessions_of
from app.api.errors import ApiProblem
from app.api.serialize import document_of
from app.store.repository import RunRecord
from app.web import data
from app.web.geometry import coords_of, parse_spec, route_points

router = APIRouter(include_in_schema=False)

CSV_COLUMNS = ["route", "order", "label", "depot", "x", "y", "lat", "lon", "leg", "arrival", "load", "route_cost"]


def _load(request: Request, run_id: str) -> RunRecord:
    run = data.get_run(sessions_of(request), run_id)
    if run is None:
        raise ApiProblem(404, "Not found", f"no run {run_id!r}", field="id")
    return run


def _attachment(body: str, run_id: str, ext: str, media_type: str) -> Response:
    headers = {"Content-Disposition": f'attachment; filename="routewright-{run_id[:12]}.{ext}"'}
    return Response(body, media_type=media_type, headers=headers)


def result_csv(run: RunRecord) -> str:
    """One row per visit, from each route's start depot to its end depot."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    spec = parse_spec(run.problem)
    if spec is None or run.best is None:
        return out.getvalue()
    index = {loc.label: loc for loc in spec.locations}
    costs = [route.cost for route in run.best.routes]
    for points in route_points(spec, [route.stops for route in run.best.routes]):
        for p in points:
            loc = index[p.label]
            writer.writerow(
                [
                    p.route,
                    p.order,
                    _cell(p.label),
                    int(p.depot),
                    loc.x,
                    loc.y,
                    loc.lat,
                    loc.lon,
                    p.leg,
                    p.arrival,
                    p.load,
                    costs[p.route - 1],
                ]
            )
    return out.getvalue()


def _cell(text: str) -> str:
    """A label a spreadsheet will not run as a formula (OWASP's advice for CSV exports)."""
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def result_geojson(run: RunRecord) -> dict[str, Any]:
    """A FeatureCollection: each route a LineString, each visit a Point. On x/y problems the coordinates are
    planar (x, y), which the collection's `coordinates` member says."""
    spec = parse_spec(run.problem)
    features: list[dict[str, Any]] = []
    coords = coords_of(spec) if spec is not None else "none"
    if spec is not None and run.best is not None and coords != "none":
        routes = run.best.routes
        for points in route_points(spec, [route.stops for route in routes]):
            number = points[0].route if points else 0
            cost = routes[number - 1].cost if points else None
            road = routes[number - 1].road if points and coords == "geo" else None  # metric 'road': along the roads
            line: list[Any] = road or [[p.px, p.py] for p in points]
            features.append(
                _feature("LineString", line, route=number, cost=cost, stops=[p.label for p in points], road=bool(road))
            )
            features += [
                _feature(
                    "Point",
                    [p.px, p.py],
                    label=p.label,
                    route=p.route,
                    order=p.order,
                    depot=p.depot,
                    leg=p.leg,
                    arrival=p.arrival,
                    load=p.load,
                )
                for p in points
            ]
    return {
        "type": "FeatureCollection",
        "coordinates": "lon/lat (WGS84)" if coords == "geo" else "planar x/y",
        "properties": {
            "run": run.id,
            "status": run.status,
            "total_cost": run.best.total_cost if run.best is not None else None,
        },
        "features": features,
    }


def _feature(kind: str, coordinates: Any, **properties: Any) -> dict[str, Any]:
    return {"type": "Feature", "geometry": {"type": kind, "coordinates": coordinates}, "properties": properties}


@router.get("/runs/{run_id}/download.json")
def download_json(run_id: str, request: Request) -> Response:
    run = _load(request, run_id)
    return _attachment(json.dumps(document_of(run).as_json(), indent=2), run.id, "json", "application/json")


@router.get("/runs/{run_id}/download.csv")
def download_csv(run_id: str, request: Request) -> Response:
    run = _load(request, run_id)
    return _attachment(result_csv(run), run.id, "csv", "text/csv; charset=utf-8")


@router.get("/runs/{run_id}/download.geojson")
def download_geojson(run_id: str, request: Request) -> Response:
    run = _load(request, run_id)
    return _attachment(json.dumps(result_geojson(run)), run.id, "geojson", "application/geo+json")
