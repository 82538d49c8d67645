"""The data behind a run's figures and its answer card, as one JSON view the page's scripts draw (a fleet
run's vehicle timelines too: app/web/timelines.py).

The server computes it (legs, arrivals and loads need the spec's metric and constraints); the browser only
lays it out with Plotly, so the figures and the downloads cannot disagree.
"""

from __future__ import annotations

from typing import Any

from app.api.serialize import document_of
from app.config import get_settings
from app.problem.spec import ProblemSpec
from app.result import BestAnswer
from app.store.repository import CandidatePoint, CandidateRecord, RunRecord
from app.web.geometry import coords_of, parse_spec, position, route_points
from app.web.summary import summarise
from app.web.timelines import fleet_layer, names_of

LARGE = 1_000  # from this many points on, the figures switch to WebGL and drop per-stop text


def locations_layer(spec: ProblemSpec) -> list[dict[str, Any]]:
    """Every location where it is drawn: the map before any answer exists, and the stops left out after."""
    coords = coords_of(spec)
    depots = set(spec.depot_labels())
    out = []
    for loc in spec.locations:
        px, py = position(loc, coords)
        out.append({"label": loc.label, "px": px, "py": py, "depot": loc.label in depots})
    return out


def routes_layer(spec: ProblemSpec, best: BestAnswer | None) -> list[dict[str, Any]]:
    """The best answer's routes, stop by stop, with each route's cost and, by road, its line along the roads."""
    if best is None:
        return []
    stops = [route.stops for route in best.routes]
    geo = coords_of(spec) == "geo"
    names = names_of(spec)  # a fleet's routes are its vehicles, named as the request names them
    return [
        {
            "number": n,
            "vehicle": names[n - 1] if n <= len(names) else None,
            "cost": route.cost,
            "points": [p.as_dict() for p in points],
            "road": route.road if geo else None,  # metric 'road': [lon, lat] along the roads, drawn as the route
        }
        for n, (route, points) in enumerate(zip(best.routes, route_points(spec, stops), strict=True), start=1)
    ]


def generator_histories(run: RunRecord, candidates: list[CandidatePoint]) -> list[dict[str, Any]]:
    """Each generator's own best feasible cost over time (a point wherever it beat itself), in the order the
    generators first proposed, so the page draws one line per generator in its own colour beside the run's
    best: where the model's routes led, and where the solvers took over."""
    order: list[str] = []
    points: dict[str, list[dict[str, Any]]] = {}
    counts: dict[str, int] = {}
    for c in candidates:
        if c.generator not in counts:
            order.append(c.generator)
            counts[c.generator], points[c.generator] = 0, []
        counts[c.generator] += 1
        own = points[c.generator]
        if c.feasible and (not own or c.cost < own[-1]["cost"]):
            own.append({"t": c.elapsed_s, "cost": c.cost, "seq": c.seq, "iteration": c.iteration})
    end = max([run.elapsed_s, *(c.elapsed_s for c in candidates)])
    histories = []
    for name in order:
        own = points[name]
        if own and end > own[-1]["t"]:  # the line goes on to the end of the search at the cost it reached
            own = [*own, {"t": end, "cost": own[-1]["cost"], "seq": None, "iteration": None}]
        histories.append({"generator": name, "candidates": counts[name], "points": own})
    return histories


def history_layer(run: RunRecord, candidates: list[CandidatePoint]) -> dict[str, Any]:
    """Best feasible cost over time, each generator's own best over time, every candidate as a point, and the
    final answer."""
    best = run.best
    final = None
    if best is not None and best.feasible:
        times = [c.elapsed_s for c in candidates if c.feasible and abs(c.cost - best.total_cost) <= 1e-9]
        final = {"t": min(times) if times else run.elapsed_s, "cost": best.total_cost}
    return {
        "best": [
            {"t": p.get("t"), "iteration": p.get("iteration"), "cost": p.get("best_cost")} for p in run.cost_history
        ],
        "candidates": [
            {
                "seq": c.seq,
                "t": c.elapsed_s,
                "cost": c.cost,
                "feasible": c.feasible,
                "generator": c.generator,
                "iteration": c.iteration,
            }
            for c in candidates
        ],
        "generators": generator_histories(run, candidates),
        "final": final,
    }


def answer_stops(spec: ProblemSpec, routes: list[list[str]]) -> list[list[str]]:
    """A candidate's routes (stops only, as generators propose them) with each route's own depots at its
    ends, as the best answer lists them (app/pipeline.py best_answer)."""
    full = []
    for number, stops in enumerate(routes):
        ends = spec.routes.ends(min(number, spec.route_slots() - 1))
        full.append([ends.start, *stops] + ([ends.end] if ends.end is not None else []))
    return full


def improved(first_cost: float, final_cost: float) -> bool:
    """The final answer is cheaper than the first feasible one by more than rounding."""
    return first_cost - final_cost > 1e-9 * max(1.0, abs(first_cost))


def may_have_improved(run: RunRecord, candidates: list[CandidatePoint]) -> bool:
    """Whether the first feasible candidate is worth reading (with its routes) for the before/after figure:
    the answer is feasible, and the first feasible point in `candidates` (if the cap reached it) costs more."""
    best = run.best
    if best is None or not best.feasible:
        return False
    first = next((c for c in candidates if c.feasible), None)
    return first is None or improved(first.cost, best.total_cost)


def before_after_layer(
    spec: ProblemSpec, run: RunRecord, first: CandidateRecord | None, routes: list[dict[str, Any]]
) -> dict[str, Any] | None:
    """The paper's before/after figure: the run's first feasible answer beside its final one, each with its
    verified cost; None unless the run's answer improved on its first feasible one. `routes` is the final
    answer's routes layer (already laid out for the map)."""
    best = run.best
    if first is None or best is None or not best.feasible or not improved(first.cost, best.total_cost):
        return None
    laid = route_points(spec, answer_stops(spec, first.routes))
    return {
        "first": {
            "cost": first.cost,
            "generator": first.generator,
            "iteration": first.iteration,
            "t": first.elapsed_s,
            "seq": first.seq,
            "routes": [
                {"number": n, "cost": None, "points": [p.as_dict() for p in points], "road": None}
                for n, points in enumerate(laid, start=1)
            ],
        },
        "final": {"cost": best.total_cost, "generator": best.generator, "routes": routes},
        "reduction_pct": 100.0 * (first.cost - best.total_cost) / abs(first.cost) if first.cost else None,
    }


def run_view(
    run: RunRecord, candidates: list[CandidatePoint], reply: str | None, first: CandidateRecord | None = None
) -> dict[str, Any]:
    """Everything the chat's run card and the run page draw: the document, the spec in words, the figures;
    `first` is the run's first feasible candidate, for the before/after figure."""
    spec = parse_spec(run.problem)
    view: dict[str, Any] = {
        "run": document_of(run).as_json(),
        "request": run.request_text,
        "reply": reply,
        "summary": summarise(spec) if spec is not None else None,
        "coords": coords_of(spec) if spec is not None else "none",
        "locations": locations_layer(spec) if spec is not None else [],
        "routes": routes_layer(spec, run.best) if spec is not None else [],
        "history": history_layer(run, candidates),
    }
    view["before_after"] = before_after_layer(spec, run, first, view["routes"]) if spec is not None else None
    view["fleet"] = fleet_layer(spec, run.best) if spec is not None else None
    view["large"] = len(view["locations"]) >= LARGE
    view["streets"] = _streets(view["routes"])
    return view


def _streets(routes: list[dict[str, Any]]) -> list[list[list[float]]]:
    """By road, the area's streets around the routes from the extract the tiles were built from, drawn under
    them (app/roads/streets.py); none for other runs, or when no tiles are configured."""
    points = [q for route in routes for q in route.get("road") or []]
    tiles = get_settings().roads_tiles
    if not points or not tiles:
        return []
    from pathlib import Path

    from app.roads.streets import streets_in

    lons, lats = [q[0] for q in points], [q[1] for q in points]
    margin = 0.004  # a few hundred metres around the roads driven, as the map frames them
    box = (min(lons) - margin, min(lats) - margin, max(lons) + margin, max(lats) + margin)
    return streets_in(Path(tiles).expanduser(), box)
