"""ProblemSpecs read with the `vrplib` package, independent of the app's own reader.

A second reading of the benchmark files, to check that the app's reader gives every system the distances
and labels the convention says; labels follow the files' node numbers (1-based in TSPLIB and CVRPLIB,
CUST NO. in Solomon).
"""

from __future__ import annotations

import vrplib

from app.bench.catalog import Instance
from app.problem.spec import ProblemSpec


def vrplib_spec(instance: Instance) -> ProblemSpec:
    if instance.family == "vrptw":
        data = vrplib.read_instance(instance.path, instance_format="solomon")
        return _solomon(instance.name, data)
    data = vrplib.read_instance(instance.path)
    coords = data["node_coord"]
    locations = [{"label": str(i + 1), "x": float(x), "y": float(y)} for i, (x, y) in enumerate(coords)]
    if instance.family == "tsp":
        return ProblemSpec(name=instance.name, metric="euc_2d", locations=locations, routes={"count": 1, "start": "1"})
    for loc, demand in zip(locations, data["demand"], strict=True):
        loc["demand"] = float(demand)
    depot = str(int(data["depot"][0]) + 1)
    return ProblemSpec(
        name=instance.name,
        metric="euc_2d",
        locations=locations,
        routes={"count": None, "start": depot},
        constraints=[{"kind": "capacity", "capacity": float(data["capacity"])}],
    )


def _solomon(name: str, data: dict) -> ProblemSpec:  # type: ignore[type-arg]
    locations = []
    for i, ((x, y), demand, (early, late), service) in enumerate(
        zip(data["node_coord"], data["demand"], data["time_window"], data["service_time"], strict=True)
    ):
        locations.append(
            {
                "label": str(i),
                "x": float(x),
                "y": float(y),
                "demand": float(demand),
                "service_time": float(service),
                "window": (float(early), float(late)),
            }
        )
    due = float(data["time_window"][0][1])
    return ProblemSpec(
        name=name,
        metric="euclidean_trunc1",
        locations=locations,
        routes={"count": None, "max_count": int(data["vehicles"]), "start": "0"},
        constraints=[
            {"kind": "capacity", "capacity": float(data["capacity"])},
            {"kind": "time_windows", "end_by": due},
        ],
    )
