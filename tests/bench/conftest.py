"""Shared fixtures: the benchmark data directory (skip without it) and extra fake systems."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.bench.catalog import Instance, default_data_dir, discover, select
from app.bench.peers.base import SYSTEMS, System


@pytest.fixture(scope="session")
def data_dir() -> Path:
    path = default_data_dir()
    if not (path / "tsplib" / "eil51.tsp").is_file():
        pytest.skip(f"benchmark data not found at {path} (../shared/benchmarks next to the repo)")
    return path


@pytest.fixture
def instance(data_dir: Path, request: pytest.FixtureRequest) -> Instance:
    return select(discover(data_dir), request.param)[0]


@pytest.fixture
def fake_systems(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Register the misbehaving systems of fake_peers for one test."""
    families = frozenset({"tsp", "cvrp", "vrptw"})
    fakes = {
        name: System(name, f"tests.bench.fake_peers:{name}", families, False) for name in ("liar", "hang", "crash")
    }
    monkeypatch.setattr("app.bench.peers.base.SYSTEMS", {**SYSTEMS, **fakes})
    for module in ("app.bench.harness", "app.bench.cli"):
        monkeypatch.setattr(f"{module}.SYSTEMS", {**SYSTEMS, **fakes})
    return list(fakes)
