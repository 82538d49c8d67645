"""Time windows by road: the engine's seconds, in the rule's unit, are what the verifier judges and what every
engine that models time windows searches with; the unit is said in the notes; the great-circle fallback
times travel at a stated speed. All on central Helsinki's real tiles through the embedded engine."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import ValidationError

from app.config import Settings, get_settings
from app.pipeline import RunInput, execute
from app.problem.constraints import TimeWindows
from app.problem.spec import Metric, ProblemSpec
from app.result import RunStatus
from app.roads.resolve import resolve_roads
from app.solve.registry import entry
from app.solve.types import Budget, SolveCallbacks
from app.verify import Compiled, compile_spec, find_conflict, travel_times, verify
from tests.api.conftest import serving
from tests.roads.conftest import HELSINKI, road_spec
from tests.roads.test_live import _solve

DEPOT = "Railway station"
ORDER = [label for label in HELSINKI if label != DEPOT]  # the order the tight windows below are cut around
SERVICE = 2.0  # minutes at each stop


def resolved(tiles: Path, rule: dict[str, Any], places: dict[str, tuple[float, float]] = HELSINKI) -> ProblemSpec:
    spec = ProblemSpec.model_validate(road_spec(places, constraints=[{"kind": "time_windows", **rule}]))
    out, _ = resolve_roads(spec, Settings(roads_tiles=str(tiles)))
    return out


def schedule(spec: ProblemSpec, stops: list[str], unit_s: float) -> list[float]:
    """Service starts along DEPOT -> stops -> DEPOT from the road seconds alone, computed here, not by the
    verifier: arrival = previous service end + seconds / unit_s, waiting for a window to open; the last
    entry is the return to the depot."""
    assert spec.durations is not None
    seconds = np.array(spec.durations)
    index = {loc.label: i for i, loc in enumerate(spec.locations)}
    clock, out = 0.0, []
    path = [DEPOT, *stops, DEPOT]
    for a, b in zip(path, path[1:], strict=False):
        arrival = clock + seconds[index[a], index[b]] / unit_s
        window = spec.location(b).window
        begin = max(arrival, window[0]) if window is not None and b != DEPOT else arrival
        out.append(begin)
        clock = begin + spec.location(b).service_time
    return out


def tight(spec: ProblemSpec, slack: float = 0.5) -> ProblemSpec:
    """The spec with every stop's window cut to [t - slack, t + slack] around ORDER's road schedule (in
    minutes): only orders that keep close to ORDER's road times fit."""
    with_service = spec.model_copy(
        update={"locations": [loc.model_copy(update={"service_time": SERVICE}) for loc in spec.locations]}
    )
    times = schedule(with_service, ORDER, 60.0)
    data = with_service.model_dump(mode="json")
    for loc in data["locations"]:
        if loc["label"] != DEPOT:
            t = times[ORDER.index(loc["label"])]
            loc["window"] = [round(t - slack, 3), round(t + slack, 3)]
    return ProblemSpec.model_validate(data)


def test_the_unit_is_read_off_the_speed_and_said(helsinki_tiles: Path) -> None:
    spec = ProblemSpec.model_validate(road_spec(HELSINKI, constraints=[{"kind": "time_windows", "speed": 0.5}]))
    out, notes = resolve_roads(spec, Settings(roads_tiles=str(helsinki_tiles)))
    rule = out.constraints[0]
    assert isinstance(rule, TimeWindows) and rule.time_unit_s == 60.0  # 0.5 km a minute is 30 km/h
    said = next(n for n in notes if "time windows" in n)
    assert "in minutes" in said and "30 km/h" in said and "engine's mean" in said
    in_hours = ProblemSpec.model_validate(road_spec(HELSINKI, constraints=[{"kind": "time_windows", "speed": 30}]))
    out, notes = resolve_roads(in_hours, Settings(roads_tiles=str(helsinki_tiles)))
    assert out.constraints[0].time_unit_s == 3600.0 and any("in hours" in n for n in notes)  # type: ignore[union-attr]
    given = resolved(helsinki_tiles, {"speed": 30, "time_unit_s": 60})  # given: kept, whatever the speed says
    assert given.constraints[0].time_unit_s == 60.0  # type: ignore[union-attr]


def test_the_verifier_times_road_windows_by_the_engines_seconds(helsinki_tiles: Path) -> None:
    """A deadline one second either side of the road time passes and fails; km at the rule's speed give a
    time far from it, so a verifier still reading km would judge both the same way."""
    places = dict(list(HELSINKI.items())[:5])
    stops = [label for label in places if label != DEPOT]
    base = resolved(helsinki_tiles, {"speed": 2.0}, places)  # 120 km/h: km times are far below road times
    back = schedule(base, stops, 60.0)[-1]
    km = np.array(base.matrix)
    index = {label: i for i, label in enumerate(places)}
    path = [DEPOT, *stops, DEPOT]
    by_km = sum(km[index[a], index[b]] for a, b in zip(path, path[1:], strict=False)) / 2.0
    assert back > by_km * 2  # city streets are slow: the road time is over twice the km time at 120 km/h

    def judged(end_by: float) -> bool:
        data = base.model_dump(mode="json")
        data["constraints"][0]["end_by"] = end_by
        return verify(ProblemSpec.model_validate(data), [stops]).feasible

    assert judged(back + 1 / 60) and not judged(back - 1 / 60)
    data = base.model_dump(mode="json")
    data["constraints"][0].update(end_by=back - 1 / 60)
    late = verify(ProblemSpec.model_validate(data), [stops]).violations
    assert len(late) == 1 and f"back at {DEPOT}" in late[0].message
    assert late[0].amount == pytest.approx(1 / 60, abs=1e-9)  # one second late, in minutes


def test_every_engine_that_takes_time_windows_meets_road_times(helsinki_tiles: Path) -> None:
    """Windows cut tight around one order's road schedule, with km at 12 km/h far slower than the roads:
    an engine timing by km would find every order late. Each one answers inside the windows, checked here
    from the road seconds and by the verifier."""
    spec = tight(resolved(helsinki_tiles, {"speed": 0.2}))
    assert spec.constraints[0].time_unit_s == 60.0  # type: ignore[union-attr]
    compiled = compile_spec(spec)
    slow = compile_spec(
        ProblemSpec.model_validate(
            {**spec.model_dump(mode="json"), "constraints": [{"kind": "time_windows", "speed": 0.2}]}
        )
    )
    assert not verify(slow, [ORDER]).feasible  # the same windows timed by km at the rule's speed: late
    assert verify(compiled, [ORDER]).feasible
    ran = []
    for name in ("exact", "pyvrp", "ortools", "local_search"):
        routes = proposals_of(name, compiled)
        if routes is None:
            continue
        assert verify(compiled, routes).feasible, (name, verify(compiled, routes).messages())
        stops = [s for r in routes for s in r]
        starts = schedule(spec, stops, 60.0)
        for label, begin in zip(stops, starts, strict=False):
            window = spec.location(label).window
            assert window is not None and begin <= window[1] + 1e-6, (name, label)
        ran.append(name)
    assert ran == ["exact", "pyvrp", "ortools", "local_search"]  # each takes a single route with windows


def proposals_of(name: str, compiled: Compiled) -> list[list[str]] | None:
    """The last proposal of one engine on its own (None when it does not take the spec)."""
    found = entry(name)
    assert found is not None
    made = found.make()
    if not made.supports(compiled):
        return None
    proposals = list(made.generate(compiled, Budget(2.0), []))
    assert proposals, name
    return proposals[-1].routes


def test_every_engine_takes_a_stop_first_when_its_road_window_says_so(helsinki_tiles: Path) -> None:
    """At 120 km/h by km every order meets a window that closes half a minute after the stop's direct road
    time from the depot, so an engine timing by km would keep the shortest tour, the stop in its middle; by
    road only the orders that go there first fit."""
    base = resolved(helsinki_tiles, {"speed": 2.0})
    free = compile_spec(ProblemSpec.model_validate({**base.model_dump(mode="json"), "constraints": []}))
    shortest = proposals_of("exact", free)
    assert shortest is not None
    middle = shortest[0][len(shortest[0]) // 2]
    index = {loc.label: i for i, loc in enumerate(base.locations)}
    direct = np.array(base.durations)[index[DEPOT], index[middle]] / 60
    data = base.model_dump(mode="json")
    next(loc for loc in data["locations"] if loc["label"] == middle)["window"] = [0, round(direct + 0.5, 3)]
    compiled = compile_spec(ProblemSpec.model_validate(data))
    assert not verify(compiled, shortest).feasible
    ran = []
    for name in ("exact", "pyvrp", "ortools", "local_search"):
        routes = proposals_of(name, compiled)
        if routes is None:
            continue
        assert verify(compiled, routes).feasible, (name, verify(compiled, routes).messages())
        assert routes[0][0] == middle, name
        ran.append(name)
    assert ran == ["exact", "pyvrp", "ortools", "local_search"]  # each takes a single route with windows


def test_the_prover_bounds_road_windows_by_road_seconds(helsinki_tiles: Path) -> None:
    """A window that closes before any road reaches it is named before the search; by km at 120 km/h it
    would look reachable."""
    places = dict(list(HELSINKI.items())[:4])
    base = resolved(helsinki_tiles, {"speed": 2.0}, places)
    far = "Esplanadi"
    seconds = np.array(base.durations)[0, list(places).index(far)]
    km = np.array(base.matrix)[0, list(places).index(far)]
    closes = (seconds / 60 + km / 2.0) / 2  # between the km time and the road time
    assert km / 2.0 < closes < seconds / 60
    data = base.model_dump(mode="json")
    next(loc for loc in data["locations"] if loc["label"] == far)["window"] = [0, round(closes, 3)]
    conflict = find_conflict(ProblemSpec.model_validate(data))
    assert conflict is not None and far in conflict and "cannot be met" in conflict
    compiled = compile_spec(ProblemSpec.model_validate(data))
    rule = compiled.spec.constraints[0]
    assert isinstance(rule, TimeWindows)
    assert travel_times(compiled, rule)[0, list(places).index(far)] == pytest.approx(seconds / 60)


@pytest.fixture
def roads_env(monkeypatch: pytest.MonkeyPatch, helsinki_tiles: Path) -> Path:
    monkeypatch.setenv("ROUTEWRIGHT_ROADS_TILES", str(helsinki_tiles))
    get_settings.cache_clear()
    yield helsinki_tiles
    get_settings.cache_clear()


def test_a_run_by_road_with_windows_answers_inside_them(roads_env: Path) -> None:
    """End to end: the run resolves the spec, writes the unit into its stored problem, and its answer meets
    the tight windows by road seconds, with the unit named in the notes and the reply."""
    plain = ProblemSpec.model_validate(road_spec(HELSINKI, constraints=[{"kind": "time_windows", "speed": 0.2}]))
    spec = tight(resolve_roads(plain, Settings(roads_tiles=str(roads_env)))[0])
    data = spec.model_dump(mode="json")
    data.update(matrix=None, durations=None)
    data["constraints"][0].pop("time_unit_s")  # as a client sends it: the run asks the engine itself
    outcome = execute(RunInput(problem=ProblemSpec.model_validate(data)), None, SolveCallbacks(), lambda: False)
    assert outcome.status is RunStatus.succeeded and outcome.best is not None, outcome.error
    assert outcome.problem is not None and outcome.problem.constraints[0].time_unit_s == 60.0  # type: ignore[union-attr]
    stops = outcome.best.routes[0].stops[1:-1]
    for label, begin in zip(stops, schedule(outcome.problem, stops, 60.0), strict=False):
        window = outcome.problem.location(label).window
        assert window is not None and window[0] - 1e-6 <= begin <= window[1] + 1e-6
    assert any("in minutes" in note for note in outcome.notes)


def test_the_fallback_times_windows_at_a_stated_speed(tmp_path: Path) -> None:
    gone = Settings(roads_tiles=str(tmp_path / "gone"), roads_fallback_kmh=36)
    own = ProblemSpec.model_validate(road_spec(HELSINKI, constraints=[{"kind": "time_windows", "speed": 0.5}]))
    out, notes = resolve_roads(own, gone)
    assert out.metric is Metric.haversine_km
    assert out.constraints[0].time_unit_s is None and out.constraints[0].speed == 0.5  # type: ignore[union-attr]
    assert "at their speed of 0.5 a unit" in notes[0] and "great-circle" in notes[0]
    unit_only = ProblemSpec.model_validate(
        road_spec(HELSINKI, constraints=[{"kind": "time_windows", "time_unit_s": 60}])
    )
    out, notes = resolve_roads(unit_only, gone)
    assert out.constraints[0].speed == pytest.approx(0.6)  # type: ignore[union-attr]  # 36 km/h, in minutes
    assert out.constraints[0].time_unit_s is None  # type: ignore[union-attr]
    assert "at 36 km/h (0.6 km a unit of 60 s)" in notes[0]


def test_road_seconds_need_a_road_spec_and_its_seconds() -> None:
    places = [{"label": "D", "lat": 60.17, "lon": 24.94}, {"label": "A", "lat": 60.16, "lon": 24.93}]
    rule = [{"kind": "time_windows", "time_unit_s": 60}]
    with pytest.raises(ValidationError, match=r"constraints\[0\]\.time_unit_s: .* needs metric 'road'"):
        ProblemSpec.model_validate(
            {"metric": "haversine_km", "locations": places, "routes": {"start": "D"}, "constraints": rule}
        )
    with pytest.raises(ValidationError, match=r"constraints\[0\]\.time_unit_s: the road engine's seconds"):
        ProblemSpec.model_validate(
            {
                "metric": "road",
                "locations": places,
                "routes": {"start": "D"},
                "matrix": [[0, 1], [1, 0]],
                "constraints": rule,
            }
        )
    with pytest.raises(ValidationError, match="time_unit_s"):
        ProblemSpec.model_validate(
            {
                "metric": "road",
                "locations": places,
                "routes": {"start": "D"},
                "constraints": [{"kind": "time_windows", "time_unit_s": 0}],
            }
        )


def test_windows_by_road_through_a_real_valhalla_service(
    tmp_path: Path, valhalla_service: str, helsinki_tiles: Path
) -> None:
    """The same tight windows posted to `python -m app serve` asking a real valhalla_service on loopback: the
    stored problem has the service's seconds and the unit, and the answer meets the windows by them."""
    spec = tight(resolved(helsinki_tiles, {"speed": 0.2}))
    data = spec.model_dump(mode="json")
    data.update(matrix=None, durations=None)
    data["constraints"][0].pop("time_unit_s")
    with serving(tmp_path / "rw.db", env={"ROUTEWRIGHT_ROADS_URL": valhalla_service}) as server:
        document = _solve(server.url, data)
    assert document["status"] == "succeeded", document.get("error")
    problem = ProblemSpec.model_validate(document["problem"])
    assert problem.constraints[0].time_unit_s == 60.0  # type: ignore[union-attr]
    assert np.allclose(np.array(problem.durations), np.array(spec.durations))  # the service's seconds: the tiles'
    best = document["best"]
    assert isinstance(best, dict)
    stops = best["routes"][0]["stops"][1:-1]
    for label, begin in zip(stops, schedule(problem, stops, 60.0), strict=False):
        window = problem.location(label).window
        assert window is not None and window[0] - 1e-6 <= begin <= window[1] + 1e-6
    notes = document["notes"]
    assert isinstance(notes, list)
    assert any(f"Valhalla at {valhalla_service}" in n for n in notes) and any("in minutes" in n for n in notes)


def test_a_road_spec_not_yet_resolved_is_checked_without_distances() -> None:
    """The interpreter asks the prover before the run asks the engine: rules that need no distances are
    still checked, the rest wait for the road numbers (no error for the numbers not being there yet)."""
    windows = [{"kind": "time_windows", "speed": 0.5, "end_by": 30}, {"kind": "max_route_length", "limit": 2}]
    spec = ProblemSpec.model_validate(road_spec(HELSINKI, constraints=windows))
    assert find_conflict(spec) is None
    data = road_spec(HELSINKI, constraints=[*windows, {"kind": "capacity", "capacity": 2}])
    data["locations"][1]["demand"] = 5  # type: ignore[index]
    conflict = find_conflict(ProblemSpec.model_validate(data))
    assert conflict is not None and "Kaivokatu needs 5, more than the capacity of 2" in conflict
