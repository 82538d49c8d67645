"""A spec's `"metric": "road"` made into numbers before anything is solved: the configured engine's road km
into `matrix` and its seconds into `durations`, so the verifier and every solver read them as they read an
explicit matrix, and the stored run keeps the numbers its answer rests on. An engine that cannot answer
gives great-circle km instead (seconds at a stated speed), said in the notes; a place off the roads is
named in an error, never planned with a made-up distance."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.config import Settings, get_settings
from app.problem.constraints import TimeWindows
from app.problem.metrics import distance_matrix
from app.problem.spec import Metric, ProblemSpec
from app.roads.engine import DEFAULT_COSTING, OffRoad, RoadEngine, RoadsUnavailable


class RoadsError(ValueError):
    """Places the road engine cannot reach: the run fails with this message, naming them."""


def configured_engine(settings: Settings) -> RoadEngine | None:
    """The road engine the settings name, or None when none is configured; RoadsUnavailable when it is
    configured but cannot be loaded."""
    if settings.roads_url:
        from app.roads.server import server_engine

        s = settings
        return server_engine(s.roads_url or "", s.roads_engine, s.roads_timeout_s, s.roads_retries)
    if settings.roads_tiles:
        from app.roads.embedded import embedded_engine

        return embedded_engine(str(Path(settings.roads_tiles).expanduser().resolve()))
    return None


def resolve_roads(
    spec: ProblemSpec, settings: Settings | None = None, engine: RoadEngine | None = None
) -> tuple[ProblemSpec, list[str]]:
    """The spec with the road engine's numbers in it, and the notes saying where they came from; a spec
    that is not metric 'road', or already has its numbers, comes back as it is."""
    if spec.metric is not Metric.road or spec.matrix is not None:
        return spec, []
    settings = settings or get_settings()
    points = [(float(loc.lat), float(loc.lon)) for loc in spec.locations if loc.lat is not None and loc.lon is not None]
    try:
        engine = engine or configured_engine(settings)
        if engine is None:
            unset = "no road engine is configured (ROUTEWRIGHT_ROADS_TILES or ROUTEWRIGHT_ROADS_URL)"
            return _fallback(spec, settings, unset)
        table = engine.matrix(points, DEFAULT_COSTING)
    except RoadsUnavailable as exc:
        name = getattr(engine, "name", None) if engine is not None else None
        return _fallback(spec, settings, f"the road engine{f' {name}' if name else ''} did not answer: {exc}")
    except OffRoad as exc:
        labels = [spec.locations[i].label for i in exc.where]
        more = f" and {len(labels) - 5} more" if len(labels) > 5 else ""
        shown = ", ".join(repr(label) for label in labels[:5]) + more
        raise RoadsError(
            f"By road, {shown} cannot be planned: {exc.why}. Move {'it' if len(labels) == 1 else 'them'} onto a "
            f"road inside the area of the road engine ({engine.name if engine else 'none'}), or plan with "
            "great-circle distances (metric 'haversine_km')."
        ) from exc
    resolved = ProblemSpec.model_validate(
        {**spec.model_dump(mode="json"), "matrix": table.km.tolist(), "durations": table.seconds.tolist()}
    )
    notes = [
        f"Distances are road kilometres and travel times road seconds from {engine.name}, along its fastest "
        f"route by car ('{DEFAULT_COSTING}')."
    ]
    if spec.routes.vehicles is None and any(isinstance(c, TimeWindows) for c in spec.constraints):
        notes.append(
            "The time windows count travel as road kilometres at their constraint's speed; the road seconds "
            "are kept in the problem's durations (fleet problems, with routes.vehicles, travel by them)."
        )
    return resolved, notes


def _fallback(spec: ProblemSpec, settings: Settings, why: str) -> tuple[ProblemSpec, list[str]]:
    """Great-circle km in place of road km, and for fleet problems seconds at the stated speed."""
    kmh = settings.roads_fallback_kmh
    data = {**spec.model_dump(mode="json"), "metric": Metric.haversine_km.value, "matrix": None, "durations": None}
    great_circle = ProblemSpec.model_validate(data)
    timed = ""
    if spec.routes.vehicles is not None:
        seconds = np.round(distance_matrix(great_circle) / kmh * 3600.0, 3)
        great_circle = ProblemSpec.model_validate({**data, "durations": seconds.tolist()})
        timed = f", and travel times are those distances driven at {kmh:g} km/h"
    note = (
        f"Road distances were asked for, but {why}. Distances are great-circle kilometres instead "
        f"(metric haversine_km){timed}: shorter than by road."
    )
    return great_circle, [note]
