"""A spec's `"metric": "road"` made into numbers before anything is solved: the configured engine's road km
into `matrix` and its seconds into `durations`, so the verifier and every solver read them as they read an
explicit matrix, and the stored run keeps the numbers its answer rests on. Time windows travel by those
seconds too: each rule's `time_unit_s` (seconds in a unit of its clock) is written into the spec, as given
or read off its speed, and said in the notes. An engine that cannot answer gives great-circle km instead
(times at a stated speed), said in the notes; a place off the roads is named in an error, never planned
with a made-up distance."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from app.config import Settings, get_settings
from app.problem.constraints import TimeWindows
from app.problem.metrics import distance_matrix
from app.problem.spec import Metric, ProblemSpec, Profile
from app.roads.engine import TRAVEL, OffRoad, RoadEngine, RoadMatrix, RoadsUnavailable, costing_of

CLOCK_UNITS = {1.0: "second", 60.0: "minute", 3600.0: "hour"}  # what a rule's clock may count, in seconds
FALLBACK_KMH = {Profile.bicycle: 15.0, Profile.foot: 5.0}  # a car's is ROUTEWRIGHT_ROADS_FALLBACK_KMH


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


def inside_tiles(points: list[tuple[float, float]], settings: Settings | None = None) -> bool:
    """Every (lat, lon) point lies inside the area of the configured tiles (the box around their extract's
    streets): where the chat plans real places by road unless told otherwise. False with no tiles, tiles
    without their streets file, or only a routing server configured (its area is not known here)."""
    settings = settings or get_settings()
    if not settings.roads_tiles or not points:
        return False
    from app.roads.streets import area_of

    box = area_of(Path(settings.roads_tiles).expanduser())
    if box is None:
        return False
    lon_min, lat_min, lon_max, lat_max = box
    return all(lat_min <= lat <= lat_max and lon_min <= lon <= lon_max for lat, lon in points)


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
        table = engine.matrix(points, costing_of(spec.profile))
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
    data = {**spec.model_dump(mode="json"), "matrix": table.km.tolist(), "durations": table.seconds.tolist()}
    profile = spec.profile or Profile.car
    notes = [
        f"Distances are road kilometres and travel times road seconds from {engine.name}, along its fastest "
        f"route {TRAVEL[profile]} ('{costing_of(profile)}')."
    ]
    for k, tw in enumerate(spec.constraints):
        if isinstance(tw, TimeWindows):
            unit, said = clock_unit(tw, table)
            data["constraints"][k]["time_unit_s"] = unit
            notes.append(said)
    return ProblemSpec.model_validate(data), notes


def mean_road_kmh(table: RoadMatrix) -> float | None:
    """The engine's mean speed over every pair of different points (total km over total hours)."""
    off = ~np.eye(len(table.km), dtype=bool)
    seconds = float(table.seconds[off].sum())
    return float(table.km[off].sum()) / seconds * 3600.0 if seconds > 0 else None


def clock_unit(tw: TimeWindows, table: RoadMatrix) -> tuple[float, str]:
    """Seconds in one unit of a time-window rule's clock, and the note saying so: its own `time_unit_s`, else
    the second, minute or hour at which its speed (distance per unit) comes nearest the engine's mean road
    speed (a minute when the engine gives no mean: the chat's clock)."""
    travel = "The time windows count travel by the road engine's seconds"
    if tw.time_unit_s is not None:
        return tw.time_unit_s, f"{travel}, {tw.time_unit_s:g} to a unit of their clock (time_unit_s)."
    road = mean_road_kmh(table)
    if road is None:
        unit = 60.0
        why = "the engine gave no mean speed to read the rule's speed against"
    else:
        unit = min(CLOCK_UNITS, key=lambda u: abs(math.log(tw.speed * 3600.0 / u / road)))
        why = (
            f"its speed of {tw.speed:g} a unit is {tw.speed * 3600.0 / unit:.3g} km/h in {CLOCK_UNITS[unit]}s, "
            f"the nearest to the engine's mean of {road:.3g} km/h"
        )
    return unit, (
        f"{travel}, in {CLOCK_UNITS[unit]}s ({why}); its speed is not used. Give time_unit_s (seconds in a unit "
        "of the clock) to say otherwise."
    )


def _fallback(spec: ProblemSpec, settings: Settings, why: str) -> tuple[ProblemSpec, list[str]]:
    """Great-circle km in place of road km; for fleet problems seconds at the stated speed, and time windows
    timed at their own speed (or, when they count road seconds in a given unit, at the stated speed)."""
    profile = spec.profile or Profile.car
    kmh = FALLBACK_KMH.get(profile, settings.roads_fallback_kmh)
    data = {**spec.model_dump(mode="json"), "metric": Metric.haversine_km.value, "matrix": None, "durations": None}
    data["profile"] = None  # a profile is how the road engine travels; great circles have none
    timed = ""
    clocks = _fallback_clocks(spec, data, kmh)
    great_circle = ProblemSpec.model_validate(data)
    if spec.routes.vehicles is not None:
        seconds = np.round(distance_matrix(great_circle) / kmh * 3600.0, 3)
        great_circle = ProblemSpec.model_validate({**data, "durations": seconds.tolist()})
        timed = f", and travel times are those distances {TRAVEL[profile]} at {kmh:g} km/h"
    note = (
        f"Road distances were asked for, but {why}. Distances are great-circle kilometres instead "
        f"(metric haversine_km){timed}: shorter than by road.{clocks}"
    )
    return great_circle, [note]


def _fallback_clocks(spec: ProblemSpec, data: dict[str, Any], kmh: float) -> str:
    """Time windows without road seconds: each rule's travel is great-circle km at its own speed, or at `kmh`
    in its unit when it gave time_unit_s and no speed of its own; what was done, in words (or nothing)."""
    said = []
    for k, tw in enumerate(spec.constraints):
        if not isinstance(tw, TimeWindows):
            continue
        rule = data["constraints"][k]
        rule["time_unit_s"] = None
        if tw.time_unit_s is not None and "speed" not in tw.model_fields_set:
            rule["speed"] = kmh * tw.time_unit_s / 3600.0
            said.append(f"at {kmh:g} km/h ({rule['speed']:g} km a unit of {tw.time_unit_s:g} s)")
        else:
            said.append(f"at their speed of {tw.speed:g} a unit")
    if not said:
        return ""
    return f" The time windows count travel as those kilometres {', '.join(dict.fromkeys(said))}."
