"""Small named fleet problems, laid out on a line so every time, load and cost can be read off by eye."""

from __future__ import annotations

from typing import Any

from app.problem.spec import ProblemSpec


def depot_line(**changes: Any) -> ProblemSpec:
    """Depot D at 0 and stops A, B, C at 1, 2, 3 on a line, served by vehicles from D back to D.

    Keyword arguments: `vehicles` (list of dicts; default one vehicle D -> D), `locations` (fields merged
    by label, new labels added), and any other top-level spec field.
    """
    vehicles = changes.pop("vehicles", [{"start": "D", "end": "D"}])
    data: dict[str, Any] = {
        "name": "depot line",
        "locations": [
            {"label": "D", "x": 0, "y": 0},
            {"label": "A", "x": 1, "y": 0},
            {"label": "B", "x": 2, "y": 0},
            {"label": "C", "x": 3, "y": 0},
        ],
        "routes": {"vehicles": vehicles, **changes.pop("routes", {})},
    }
    extra = changes.pop("locations", {})
    for loc in data["locations"]:
        loc.update(extra.get(loc["label"], {}))
    data["locations"] += [{"label": k, **v} for k, v in extra.items() if k not in {"D", "A", "B", "C"}]
    data.update(changes)
    return ProblemSpec.model_validate(data)


def van(**fields: Any) -> dict[str, Any]:
    """A vehicle from D back to D with the given fields."""
    return {"start": "D", "end": "D", **fields}
