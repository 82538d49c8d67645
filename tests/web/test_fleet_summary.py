"""A fleet problem in words (app/web/summary.py): its vehicles by name with their ends, loads, shifts and
breaks, the rules its data implies, VROOM's goal, and the stops' windows and amounts in the table."""

from __future__ import annotations

from app.problem.fleet_rules import fleet_rules
from app.problem.spec import ProblemSpec
from app.web.summary import FLEET_GOAL, location_rows, summarise
from tests.web.fleet_problem import VANS, two_vans_with_lunch


def _spec() -> ProblemSpec:
    data = two_vans_with_lunch()
    data["routes"]["vehicles"][1].update({"end": None, "capacity": [2], "skills": ["cold"]})
    data["locations"][1]["windows"] = [[9, 12], [14, 17]]
    return ProblemSpec.model_validate(data)


def test_a_fleet_in_words_names_each_vehicle() -> None:
    words = summarise(_spec())
    assert words["routes"] == [
        "2 vehicles, each used or not as the answer needs.",
        f"{VANS[0]}: from Depot back to Depot; carries 2; works 8-17; lunch 0.5 starting 11-13.",
        f"{VANS[1]}: from Depot, ending at its last stop; carries 2; works 8-17; lunch 0.5 starting 11-13; "
        "skills cold.",
    ]
    assert words["objective"] == FLEET_GOAL
    assert "left out, with its reason" in words["rules"][0]
    kinds = [c["kind"] for c in words["constraints"]]
    assert kinds == [r.kind for r in fleet_rules(_spec())]
    assert {"vehicle_capacity", "stop_windows", "shift", "skills", "breaks"} <= set(kinds)


def test_the_table_shows_several_windows_and_the_amounts() -> None:
    rows = {r["label"]: r for r in location_rows(_spec())}
    assert rows["Bakery"]["windows"] == [(9.0, 12.0), (14.0, 17.0)]
    assert rows["Florist"]["windows"] == [(14.0, 15.0)]
    assert rows["Bakery"]["amounts"] == "delivers 1" and rows["Depot"]["amounts"] is None
