"""Whole requests to specs: the shape of the problem (depots, route count, ends, constraints, objective)
must be the one the request describes. Cases from tests/data/nl are checked against their ground truth."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from app.interpret.builtin import interpret
from app.problem.spec import Metric, Objective, ProblemSpec

CASES = Path(__file__).resolve().parents[1] / "data" / "nl" / "cases.jsonl"


def _cases() -> list[dict]:
    return [json.loads(line) for line in CASES.read_text().splitlines() if line.strip()]


def _shape(spec: ProblemSpec) -> dict:
    """The spec in the ground truth's terms."""
    slots = spec.route_slots()
    starts = [spec.routes.ends(i).start for i in range(slots)]
    ends = [spec.routes.ends(i).end for i in range(slots)]
    kinds = {c.kind: c for c in spec.constraints}
    return {
        "depots": {d.casefold() for d in spec.depot_labels()},
        "num_routes": spec.routes.count,
        "starts": [s.casefold() for s in starts],
        "ends": [e.casefold() if e else None for e in ends],
        "stops": {s.casefold() for s in spec.stop_labels()},
        "max_route_length": getattr(kinds.get("max_route_length"), "limit", None),
        "capacity": getattr(kinds.get("capacity"), "capacity", None),
        "objective": "max_route_length" if spec.objective is Objective.longest_route else spec.objective.value,
    }


@pytest.mark.parametrize(
    "case", [c for c in _cases() if c["expect"].get("outcome") in (None, "solve_anyway")], ids=lambda c: c["id"]
)
def test_dev_cases_read_as_their_ground_truth(case: dict) -> None:
    result = interpret(case.get("turns") or [case["text"]])
    assert result.spec is not None, result.question or result.error
    shape, want = _shape(result.spec), case["expect"]
    assert shape["depots"] == {d.casefold() for d in want["depots"]}
    assert shape["stops"] == {s.casefold() for s in want["stops"]}
    assert shape["max_route_length"] == want["max_route_length"]
    assert shape["capacity"] == want["capacity"]
    assert shape["objective"] == want["objective"]
    if want["num_routes"] is not None and want["route_order_matters"]:
        assert shape["starts"] == [s.casefold() for s in want["route_starts"]]


@pytest.mark.parametrize(
    "case", [c for c in _cases() if c["expect"].get("outcome") in ("error", "clarify")], ids=lambda c: c["id"]
)
def test_dev_bad_inputs_get_the_expected_outcome(case: dict) -> None:
    result = interpret(case.get("turns") or [case["text"]])
    got = "error" if result.error else "clarify" if result.question or result.spec is None else "solved"
    assert got in [case["expect"]["outcome"], *case["expect"].get("also_accept", [])]


def test_a_plain_tsp() -> None:
    result = interpret(["Shortest loop from Home: Home (0,0), A (1,1), B (2,0), C (1,-1)."])
    assert result.spec is not None and result.spec.routes.start == "Home" and result.spec.routes.count == 1
    assert result.interpreter == "builtin" and result.pathway in ("matched", "formulated")


def test_real_places_use_great_circle_km_and_say_which_place() -> None:
    result = interpret(["Start in Madrid, visit Valencia and Seville, and finish in Barcelona."])
    assert result.spec is not None and result.spec.metric is Metric.haversine_km
    assert result.spec.routes.start == "Madrid" and result.spec.routes.end == "Barcelona"
    assert any("Valencia" in note and "Spain" in note for note in result.notes)


def test_capacity_without_a_count_means_as_many_vehicles_as_needed() -> None:
    result = interpret(["Vehicles carry 10 each, all from Depot.\nDepot (0,0)\nA (1,1) demand 6\nB (2,2) demand 6"])
    assert result.spec is not None and result.spec.routes.count is None


def test_group_and_k_tsp() -> None:
    groups = interpret(
        [
            "Tour from Depot visiting one city from each group.\nDepot (0,0)\nA (1,1)\nB (2,2)\nC (3,3)\n"
            "Group 1: [A, B]\nGroup 2: [C]"
        ]
    )
    assert groups.spec is not None and [c.kind for c in groups.spec.constraints] == ["one_per_group"]
    k = interpret(["Tour from Depot visiting exactly 2 of them.\nDepot (0,0)\nA (1,1)\nB (2,2)\nC (3,3)"])
    assert k.spec is not None and [c.kind for c in k.spec.constraints] == ["visit_exactly"]


def test_other_language_common_words() -> None:
    result = interpret(["Dos días desde Almacén.\nAlmacén (0, 0)\nA (1, 1)\nB (5, 5)\nC (2, 8)"])
    assert result.spec is not None and result.spec.routes.count == 2 and result.spec.routes.start == "Almacén"


@pytest.mark.parametrize(
    ("sentence", "kept"),
    [
        ("Tour from Depot through all except W.", ["Depot", "X", "Y"]),
        ("From Depot, only visit X and Y.", ["Depot", "X", "Y"]),
        ("Tour from Depot. Don't visit Y before X.", ["Depot", "X", "Y", "W"]),
    ],
)
def test_excluded_and_only_places(sentence: str, kept: list[str]) -> None:
    result = interpret(["Depot (0,0)\nX (1,1)\nY (2,2)\nW (3,3)\n" + sentence])
    assert result.spec is not None and [loc.label for loc in result.spec.locations] == kept


def test_up_to_n_days_with_empty_days_allowed_is_n_days() -> None:
    result = interpret(["Up to 2 days out of Camp; an empty day is allowed.\nCamp (0,0)\nA (1,1)\nB (2,2)"])
    assert result.spec is not None and result.spec.routes.count == 2 and result.spec.routes.empty_allowed


def test_a_pasted_tsplib_file_is_read_by_the_instance_parser() -> None:
    pytest.importorskip("app.problem.instances", reason="the instance parser is not installed")
    text = "NAME : tiny\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n"
    text += "1 0 0\n2 3 0\n3 0 4\nEOF\n"
    result = interpret(["Please solve this:\n" + text])
    assert result.spec is not None and len(result.spec.locations) == 3 and result.spec.metric is Metric.euc_2d


def test_a_day_column_sets_bases_and_fixed_days() -> None:
    table = (
        "Two-day trip, at least one sight per day.\n| Name | Type | Day | X | Y |\n|---|---|---|---|---|\n"
        "| Hotel Nord | hotel | 1 | 0 | 0 |\n| Hotel Sud | hotel | 2 | 10 | 0 |\n| Museum | sight | | 1 | 1 |\n"
        "| Park | sight | 2 | 9 | 1 |"
    )
    result = interpret([table])
    assert result.spec is not None and result.spec.routes.each is not None
    assert [e.start for e in result.spec.routes.each] == ["Hotel Nord", "Hotel Sud"]
    assert [c.kind for c in result.spec.constraints] == ["assignment"]


def test_a_place_called_by_name() -> None:
    result = interpret(["Our depot, called Central, is at (3,3). Stops: A (1,1), B (5,5). Round trip from Central."])
    assert result.spec is not None and result.spec.routes.start == "Central"
