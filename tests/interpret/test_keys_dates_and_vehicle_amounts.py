"""Classes set_d and set_f asked about, with variants: a date under a key that names a count ("run date:
2024-11-07"), "15 minutes of unloading at every stop", and a follow-up "the trucks are actually 15 pallets,
not 12"."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret

BASE = "One van from the Depot (0, 0) and back. A (3, 4), B (6, 1), C (2, 7)."


@pytest.mark.parametrize("key", ["run date: 2024-11-07", "trip id: 2024-0611", "route no: 12-B"])
def test_a_date_or_code_under_a_count_key_is_no_count(key: str) -> None:
    result = interpret([f"{key}\n{BASE}"])
    assert result.spec is not None, result.question


@pytest.mark.parametrize(
    "service",
    ["15 minutes of unloading at every stop", "10 min of handling per stop", "20 minutes service at each stop"],
)
def test_minutes_of_work_at_every_stop(service: str) -> None:
    text = f"I leave the Depot at 8:00 and must be back by 12:00. Average speed 40 km/h, and {service}. " + BASE[22:]
    text = "Depot (0, 0). " + text
    result = interpret([text])
    assert result.spec is not None, result.question
    assert all(loc.service_time > 0 for loc in result.spec.locations if loc.label != "Depot")


@pytest.mark.parametrize("said", ["the trucks are actually 15 pallets, not 12", "our vans are only 15 pallets"])
def test_a_follow_up_saying_what_the_vehicles_are(said: str) -> None:
    first = "Trucks carry 12 pallets, as many as needed, from the Depot (0, 0) and back. "
    first += "A (3, 4) 5 pallets; B (6, 1) 7 pallets; C (2, 7) 4 pallets"
    result = interpret([first, f"One change: {said}."])
    assert result.spec is not None, result.question
    assert [c.capacity for c in result.spec.constraints if c.kind == "capacity"] == [15]
