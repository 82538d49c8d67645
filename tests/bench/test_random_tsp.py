"""The generated 5,000-stop tour: the same seed gives the same cities, and the app reads it as TSPLIB."""

from __future__ import annotations

from pathlib import Path

from app.bench.catalog import Instance
from app.bench.convention import prepare
from app.bench.random_tsp import COORD_MAX, random_tsp_text, write_random_tsp
from app.problem.instances import parse_instance_file
from app.problem.spec import Metric


def test_the_same_seed_gives_the_same_instance() -> None:
    assert random_tsp_text(500, seed=7) == random_tsp_text(500, seed=7)
    assert random_tsp_text(500, seed=7) != random_tsp_text(500, seed=8)
    # a smaller n is not the first rows of a larger one's draw; each (n, seed) is its own instance
    assert random_tsp_text(400, seed=7).count("\n") == random_tsp_text(500, seed=7).count("\n") - 100


def test_it_parses_as_tsplib_euc_2d_within_the_square(tmp_path: Path) -> None:
    path = write_random_tsp(tmp_path, 5000, seed=5000)
    assert path.name == "rand5000.tsp"
    spec = parse_instance_file(path, "tsplib")
    assert spec.metric is Metric.euc_2d
    assert len(spec.locations) == 5000
    xs = [loc.x for loc in spec.locations]
    ys = [loc.y for loc in spec.locations]
    assert all(v is not None and 0 <= v <= COORD_MAX and v == int(v) for v in xs + ys)
    assert len(set(zip(xs, ys, strict=True))) > 4990  # uniform over 10^10 points: hardly any repeats
    assert spec.routes.count == 1
    prepared = prepare(Instance("rand5000", "tsp", path, float("nan"), None), spec)  # the bench's own check
    assert len(prepared.compiled.stops) == 4999
