"""A comma-separated fleet table ("vehicle,capacity / Van A,12 / Van B,20") no reader takes: the stops'
amounts were read and the capacities dropped without a word, so one route carried everything. Until such a
table is read, the request is asked about; never planned as if no vehicle had a limit."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret

_STOPS = "A (3, 4): 8 crates\nB (6, 1): 9 crates\nC (-2, 5): 12 crates\nD (-4, -3): 6 crates"


@pytest.mark.parametrize(
    "table",
    [
        "vehicle,capacity\nVan A,12\nVan B,20",
        "van,crates\nVan A,12\nVan B,20",
        "name,capacity,shift\nVan A,12,8-16\nVan B,20,9-17",
    ],
)
def test_an_unread_fleet_table_is_asked_about(table: str) -> None:
    result = interpret([f"Deliveries from the Depot (0, 0) and back.\n{table}\n\n{_STOPS}"])
    assert (
        result.spec is None or any(c.kind == "capacity" for c in result.spec.constraints) or result.spec.routes.vehicles
    )
    if result.spec is None:
        assert result.question and "capacity" in result.question
