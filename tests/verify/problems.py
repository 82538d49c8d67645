"""Small named problems for the verifier's tests, laid out so every length can be read off by eye."""

from __future__ import annotations

from typing import Any

from app.problem.spec import ProblemSpec


def line(**changes: Any) -> ProblemSpec:
    """Depot D at 0 and stops A, B, C at 1, 2, 3 on a line: D -> A -> B -> C -> D is 6 long.

    Keyword arguments replace top-level spec fields; `locations` entries are merged by label.
    """
    data: dict[str, Any] = {
        "name": "line",
        "locations": [
            {"label": "D", "x": 0, "y": 0},
            {"label": "A", "x": 1, "y": 0},
            {"label": "B", "x": 2, "y": 0},
            {"label": "C", "x": 3, "y": 0},
        ],
        "routes": {"count": 1, "start": "D"},
    }
    extra = changes.pop("locations", {})
    for loc in data["locations"]:
        loc.update(extra.get(loc["label"], {}))
    data["locations"] += [
        {"label": label, **fields} for label, fields in extra.items() if label not in {"D", "A", "B", "C"}
    ]
    data.update(changes)
    return ProblemSpec.model_validate(data)


def two_days(**changes: Any) -> ProblemSpec:
    """`line` over two days from the one depot D, no day left empty."""
    routes = {"count": 2, "start": "D", **changes.pop("routes", {})}
    return line(routes=routes, **changes)


def two_hotels(**changes: Any) -> ProblemSpec:
    """Two days, day 1 from hotel H1 at 0, day 2 from hotel H2 at 10; stops A, B at 1, 2 and C at 9."""
    data: dict[str, Any] = {
        "name": "two hotels",
        "locations": [
            {"label": "H1", "x": 0, "y": 0},
            {"label": "H2", "x": 10, "y": 0},
            {"label": "A", "x": 1, "y": 0},
            {"label": "B", "x": 2, "y": 0},
            {"label": "C", "x": 9, "y": 0},
        ],
        "routes": {"count": 2, "each": [{"start": "H1", "end": "H1"}, {"start": "H2", "end": "H2"}]},
    }
    data.update(changes)
    return ProblemSpec.model_validate(data)
