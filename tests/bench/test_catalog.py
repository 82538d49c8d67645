"""The instance catalogue and the convention checks, on the shared benchmark data."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.bench.catalog import DONE, QUICK, CatalogError, discover, fleet_limit, select
from app.bench.cli import load_spec
from app.bench.convention import ConventionError, prepare
from app.problem.metrics import distance_matrix
from app.problem.spec import Metric
from tests.bench.vrplib_specs import vrplib_spec


def test_every_instance_has_a_best_known_cost(data_dir: Path) -> None:
    instances = discover(data_dir)
    names = {i.name for i in instances}
    assert set(QUICK) | set(DONE) <= names
    eil51 = next(i for i in instances if i.name == "eil51")
    assert (eil51.bks, eil51.optimal, eil51.family) == (426, True, "tsp")
    assert next(i for i in instances if i.name == "X-n1001-k43").optimal is False


def test_fleet_rule(data_dir: Path) -> None:
    by_name = {i.name: i for i in discover(data_dir)}
    assert fleet_limit(by_name["X-n101-k25"]) == 28  # 25 + max(2, ceil(2.5))
    assert fleet_limit(by_name["A-n32-k5"]) == 7  # 5 + max(2, 1)
    assert fleet_limit(by_name["R101"]) == 25
    assert fleet_limit(by_name["eil51"]) is None


def test_select_rejects_unknown_names(data_dir: Path) -> None:
    with pytest.raises(CatalogError, match="nope"):
        select(discover(data_dir), "eil51,nope")


@pytest.mark.parametrize("instance", ["A-n32-k5", "R101"], indirect=True)
def test_best_known_routes_verify_at_the_best_known_cost(instance) -> None:  # type: ignore[no-untyped-def]
    prepared = prepare(instance, load_spec(instance))
    assert any("verify feasible at exactly the BKS" in n for n in prepared.notes)
    assert prepared.spec.routes.upper_count == fleet_limit(instance)


@pytest.mark.parametrize("instance", ["R101"], indirect=True)
def test_a_different_distance_convention_is_refused(instance) -> None:  # type: ignore[no-untyped-def]
    spec = load_spec(instance).model_copy(update={"metric": Metric.euclidean})
    with pytest.raises(ConventionError, match="metric"):
        prepare(instance, spec)


@pytest.mark.parametrize("instance", ["eil51", "A-n32-k5", "R101"], indirect=True)
def test_the_app_reader_agrees_with_vrplib(instance) -> None:  # type: ignore[no-untyped-def]
    ours, theirs = load_spec(instance), vrplib_spec(instance)
    assert [loc.label for loc in ours.locations] == [loc.label for loc in theirs.locations]
    assert (distance_matrix(ours) == distance_matrix(theirs)).all()
    assert prepare(instance, ours).spec.routes.upper_count == prepare(instance, theirs).spec.routes.upper_count
