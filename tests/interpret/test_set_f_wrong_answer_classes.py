"""The four wrong answers of set_f's first run, each as a class with variants: a day that "can stay free",
a record's "mins" as its service time, a stop put on a van after a colon ("Van 2 has the tail-lift: Builders
Yard has to go on van 2") and every stop of a list put on the route ("the Hospital and the Fishmonger MUST
be on van 1"), and "the last drone to land should land as soon as it can" as the makespan."""

from __future__ import annotations

import json

import pytest

from app.interpret.builtin import interpret

GARDENS = "\n\nIvy Cottage 0, 5\nAbbot 4, 11\nGrange 12, 14\nFairview 15, 6\nHolly 9, 0\nMarsh 3, 1\n"


@pytest.mark.parametrize(
    "sentence",
    [
        "if it works out shorter to do the lot on Saturday, that's fine, Sunday can stay free.",
        "Sunday can be a day off if that is shorter.",
        "If it's shorter to do them all in one day, the second day may stay empty.",
    ],
)
def test_a_day_that_may_stay_free_allows_an_empty_route(sentence: str) -> None:
    text = f"Gardens over Saturday and Sunday, out from Ivy Cottage and home each day; {sentence} Each once." + GARDENS
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.empty_allowed


@pytest.mark.parametrize("key", ["mins", "minutes", "job time"])
def test_a_records_minutes_are_its_service_time(key: str) -> None:
    jobs = [{"job": f"J{i}", "x": i * 3, "y": 10 - i, "open": "09:00", "close": "15:00", key: 20 + i} for i in range(4)]
    text = "Start from the Workshop (x 5, y 2) at 08:15, back by 16:00, 25 km/h.\n" + json.dumps(jobs)
    result = interpret([text])
    assert result.spec is not None, result.question
    assert {loc.label: loc.service_time for loc in result.spec.locations if loc.label != "Workshop"} == {
        f"J{i}": 20 + i for i in range(4)
    }


VANS = (
    "Two vans out of the Depot today, both come back to the Depot. {rules} Each drop once, both vans do at least "
    "one.\n\nDepot (20, 20)\nHospital (32, 28)\nFishmonger (8, 30)\nBuilders Yard (30, 6)\nGym (12, 12)\n"
    "Post Office (18, 35)\n"
)


@pytest.mark.parametrize(
    "rules",
    [
        "Van 1 is the refrigerated one, so the Hospital and the Fishmonger MUST be on van 1. "
        "Van 2 has the tail-lift: Builders Yard has to go on van 2.",
        "The Hospital, the Fishmonger must go on van 1; Builders Yard must be on van 2.",
        "Van 2 carries the ladder: Builders Yard is to go on van 2. Hospital and Fishmonger have to be on van 1.",
    ],
)
def test_stops_put_on_a_van_are_assigned_not_taken_for_its_base(rules: str) -> None:
    result = interpret([VANS.format(rules=rules)])
    assert result.spec is not None, result.question
    assert result.spec.routes.start == "Depot" and result.spec.routes.each is None
    assigned = {c.stop: c.route for c in result.spec.constraints if c.kind == "assignment"}
    assert assigned == {"Hospital": 1, "Fishmonger": 1, "Builders Yard": 2}


@pytest.mark.parametrize(
    "wish",
    [
        "the last drone to land should land as soon as it can.",
        "I want the whole inspection finished as early as possible.",
        "the last walker to get back should be back as soon as possible.",
    ],
)
def test_the_last_to_come_back_as_early_as_possible_is_the_makespan(wish: str) -> None:
    text = f"3 drones take off from the Pad and land back on it; {wish}\n\nPad @ 0,0\nM1 @ 4,9\nM2 @ -3,8\nM3 @ 9,2\n"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.objective.value == "longest_route"
