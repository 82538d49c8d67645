"""Every file in ../shared/benchmarks parses, matches the README table, and its BKS verifies at its cost.

The shared folder sits next to the repo, not in it; these tests skip (saying where they looked) without it.
"""

from __future__ import annotations

import math

import pytest

from app.problem.constraints import Capacity, TimeWindows
from app.problem.instances import parse_instance, parse_instance_file, parse_solution
from app.problem.spec import Metric
from app.verify import verify
from tests.problem.helpers import optima, shared_dir

TSPLIB = {  # name: (nodes, optimum) from the benchmarks README
    "eil51": (51, 426),
    "berlin52": (52, 7542),
    "st70": (70, 675),
    "eil76": (76, 538),
    "kroA100": (100, 21282),
    "ch150": (150, 6528),
    "a280": (280, 2579),
    "pcb442": (442, 50778),
    "pr1002": (1002, 259045),
}
CVRP = {  # name: (nodes, capacity, BKS)
    "A-n32-k5": (32, 100, 784),
    "X-n101-k25": (101, 206, 27591),
    "X-n157-k13": (157, 12, 16876),
    "X-n200-k36": (200, 402, 58578),
    "X-n303-k21": (303, 794, 21736),
    "X-n502-k39": (502, 13, 69226),
    "X-n1001-k43": (1001, 131, 72355),
}
VRPTW = {"C101": (827.3, 10), "R101": (1637.7, 20), "RC101": (1619.8, 15)}  # name: (BKS, routes)


@pytest.mark.parametrize("kind", ["tsplib", "cvrp", "vrptw"])
def test_every_shared_instance_file_parses(kind: str) -> None:
    folder = shared_dir(kind)
    files = sorted(p for p in folder.iterdir() if p.suffix in (".tsp", ".vrp", ".txt") and p.stem != "solutions")
    assert files
    for path in files:
        assert parse_instance_file(path).name == path.stem


@pytest.mark.parametrize("name", TSPLIB)
def test_tsplib_files_match_the_table_and_solutions_list(name: str) -> None:
    folder = shared_dir("tsplib")
    nodes, optimum = TSPLIB[name]
    spec = parse_instance("tsplib", (folder / f"{name}.tsp").read_text())
    assert len(spec.locations) == nodes and spec.metric is Metric.euc_2d
    assert optima((folder / "solutions.txt").read_text())[name] == optimum


@pytest.mark.parametrize("name", CVRP)
def test_cvrp_bks_verifies_at_its_cost(name: str) -> None:
    folder = shared_dir("cvrp")
    nodes, capacity, bks = CVRP[name]
    spec = parse_instance("vrplib", (folder / f"{name}.vrp").read_text())
    k = int(name.rsplit("-k", 1)[1])
    assert len(spec.locations) == nodes and spec.constraints == [Capacity(capacity=capacity)]
    assert spec.depot_labels() == ["1"]
    assert spec.routes.max_count == k + max(2, math.ceil(0.1 * k)) and spec.routes.count is None
    sol = parse_solution("vrplib", (folder / f"{name}.sol").read_text(), spec)
    verdict = verify(spec, sol.routes)
    assert verdict.feasible, verdict.messages()[:3]
    assert verdict.cost == sol.cost == bks


@pytest.mark.parametrize("name", VRPTW)
def test_solomon_bks_verifies_at_its_cost(name: str) -> None:
    folder = shared_dir("vrptw")
    bks, route_count = VRPTW[name]
    spec = parse_instance("solomon", (folder / f"{name}.txt").read_text())
    assert len(spec.locations) == 101 and spec.routes.max_count == 25
    assert spec.constraints[0] == Capacity(capacity=200) and isinstance(spec.constraints[1], TimeWindows)
    sol = parse_solution("solomon", (folder / f"{name}.sol").read_text(), spec)
    verdict = verify(spec, sol.routes)
    assert verdict.feasible, verdict.messages()[:3]
    assert len(sol.routes) == route_count
    assert abs(verdict.cost - bks) <= 1e-6 and sol.cost == bks
