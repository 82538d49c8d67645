"""A small fleet day for the timeline tests and screenshot: two named vans with a lunch break each, a florist
whose window opens after any van could get there (someone waits), and a crane yard no van can serve.

Each van carries 2 and there are 4 servable deliveries, so both vans are used and both take their lunch.
Coordinates are in hours of driving; the clock is in hours.
"""

from __future__ import annotations

from typing import Any

VANS = ("Ada's van", "Bo's van")
UNSERVABLE = "Crane yard"


def two_vans_with_lunch() -> dict[str, Any]:
    """The fleet ProblemSpec (see the module docstring)."""

    def stop(label: str, x: float, y: float, **extra: Any) -> dict[str, Any]:
        return {"label": label, "x": x, "y": y, "delivery": [1], "service_time": 0.5, **extra}

    lunch = {"name": "lunch", "duration": 0.5, "windows": [[11, 13]]}
    return {
        "name": "Two vans with lunch",
        "locations": [
            {"label": "Depot", "x": 0, "y": 0},
            stop("Bakery", 0.5, 0.5),
            stop("Florist", 1, 0, windows=[[14, 15]]),
            stop("School", -0.5, 0.5),
            stop("Library", -1, -0.5),
            stop(UNSERVABLE, 0, -1, skills=["crane"]),
        ],
        "routes": {
            "vehicles": [
                {"name": name, "start": "Depot", "end": "Depot", "capacity": [2], "shift": [8, 17], "breaks": [lunch]}
                for name in VANS
            ]
        },
    }


def vroom_day() -> dict[str, Any]:
    """The same kind of day in VROOM's input format, seconds on the clock: two vehicles named by their
    description, one with a break, a job whose window opens late, one job needing a skill nobody has."""
    hour = 3600
    durations = [[0, 1200, 1500, 900], [1200, 0, 600, 1500], [1500, 600, 0, 1800], [900, 1500, 1800, 0]]
    vehicles = [
        {
            "id": 7,
            "description": "North van",
            "start_index": 0,
            "end_index": 0,
            "capacity": [2],
            "time_window": [8 * hour, 17 * hour],
            "breaks": [{"id": 1, "service": 1800, "time_windows": [[11 * hour, 13 * hour]]}],
        },
        {"id": 9, "description": "South van", "start_index": 0, "end_index": 0, "capacity": [2]},
    ]
    jobs = [
        {"id": 1, "location_index": 1, "delivery": [1], "service": 600, "time_windows": [[14 * hour, 15 * hour]]},
        {"id": 2, "location_index": 2, "delivery": [1], "service": 600},
        {"id": 3, "location_index": 3, "delivery": [1], "service": 600},
        {"id": 4, "location_index": 3, "delivery": [1], "service": 600},
        {"id": 5, "location_index": 2, "delivery": [1], "service": 600, "skills": [4]},
    ]
    return {"vehicles": vehicles, "jobs": jobs, "matrices": {"car": {"durations": durations}}}
