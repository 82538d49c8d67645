"""The one verifier on fleet problems: for each new kind a caught violation and a feasible answer that
honours it, the cost of vehicles, and VROOM's order of answers (priority, then stops served, then cost)."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from app.problem.fleet_rules import FLEET_RULE_KINDS, fleet_rules
from app.problem.spec import ProblemSpec
from app.verify import compile_spec, verify
from app.verify.prover import unserved_reason
from tests.fleet.problems import depot_line, van
from tests.verify.problems import line


def kinds(spec: ProblemSpec, routes: list[list[str]]) -> list[str]:
    return [v.kind for v in verify(spec, routes).violations]


def test_capacity_in_two_dimensions() -> None:
    """Deliveries are on board at the start, pickups come on at their stop; each dimension within capacity."""
    spec = depot_line(
        vehicles=[van(capacity=[3, 1])],
        locations={"A": {"delivery": [2, 0]}, "B": {"delivery": [1, 1]}, "C": {"pickup": [0, 1]}},
    )
    good = verify(spec, [["A", "B", "C"]])
    assert good.feasible, good.messages()
    bad = verify(spec, [["C", "A", "B"]])  # C's pickup comes on while B's delivery is still aboard
    assert [v.kind for v in bad.violations] == ["vehicle_capacity"]
    assert bad.violations[0].stop == "C" and bad.violations[0].amount == 1
    assert "dimension 2" in bad.violations[0].message


def test_capacity_at_the_start() -> None:
    """The start carries every delivery of the route: too much is caught before the first stop."""
    spec = depot_line(vehicles=[van(capacity=[2])], locations={"A": {"delivery": [2]}, "B": {"delivery": [1]}})
    bad = verify(spec, [["A", "B"]])
    assert [v.kind for v in bad.violations] == ["vehicle_capacity"]
    assert bad.violations[0].stop is None and "leaving its start" in bad.violations[0].message
    assert verify(spec, [["A"]]).feasible


def test_several_windows() -> None:
    """Service begins in the first window still open at arrival (waiting for it); none open is caught."""
    spec = depot_line(locations={"A": {"windows": [[0, 0.5], [5, 6]]}, "B": {"windows": [[0, 3]]}})
    good = verify(spec, [["B", "A"]])  # B at 2; A at 3, waits for its second window at 5
    assert good.feasible, good.messages()
    bad = verify(spec, [["A", "B"]])  # A waits until 5, so B is reached at 6, after [0, 3]
    assert [(v.kind, v.stop, v.amount) for v in bad.violations] == [("stop_windows", "B", 3.0)]


def test_window_ends_are_inclusive() -> None:
    """Arriving exactly at a window's end is in time (VROOM's windows are inclusive)."""
    spec = depot_line(locations={"B": {"windows": [[0, 2]]}})
    assert verify(spec, [["A", "B"]]).feasible
    assert kinds(depot_line(locations={"B": {"windows": [[0, 1.999]]}}), [["A", "B"]]) == ["stop_windows"]


def test_shift() -> None:
    """The vehicle leaves at its shift's start and must be back by its end (service counts)."""
    assert verify(depot_line(vehicles=[van(shift=[10, 16])]), [["A", "B", "C"]]).feasible
    bad = verify(depot_line(vehicles=[van(shift=[10, 16])], locations={"B": {"service_time": 0.5}}), [["A", "B", "C"]])
    assert [(v.kind, v.amount) for v in bad.violations] == [("shift", 0.5)]


def test_shift_of_an_open_route_ends_with_its_last_service() -> None:
    """An open route is done when its last service ends."""
    spec = depot_line(vehicles=[{"start": "D", "end": None, "shift": [0, 4]}], locations={"C": {"service_time": 1}})
    assert verify(spec, [["A", "B", "C"]]).feasible  # at C at 3, done at 4
    spec = depot_line(vehicles=[{"start": "D", "end": None, "shift": [0, 3.5]}], locations={"C": {"service_time": 1}})
    assert kinds(spec, [["A", "B", "C"]]) == ["shift"]


def test_skills() -> None:
    """A stop that needs a skill goes only on a vehicle that has it."""
    spec = depot_line(
        vehicles=[van(name="fridge van", skills=["fridge"]), van(name="bike")], locations={"A": {"skills": ["fridge"]}}
    )
    assert verify(spec, [["A"], ["B", "C"]]).feasible
    bad = verify(spec, [["B", "C"], ["A"]])
    assert [(v.kind, v.stop, v.route) for v in bad.violations] == [("skills", "A", 2)]
    assert "bike lacks" in bad.violations[0].message


def test_max_tasks() -> None:
    spec = depot_line(vehicles=[van(max_tasks=2), van()])
    assert verify(spec, [["A", "B"], ["C"]]).feasible
    assert kinds(spec, [["A", "B", "C"]]) == ["max_tasks"]


def test_max_travel_time_reads_durations_and_speed() -> None:
    """Travel time is the duration matrix (else the distance) divided by the speed factor."""
    fast = depot_line(vehicles=[van(speed_factor=2, max_travel_time=3)])
    assert verify(fast, [["A", "B", "C"]]).feasible  # 6 / 2
    assert kinds(depot_line(vehicles=[van(speed_factor=2, max_travel_time=2.9)]), [["A", "B", "C"]]) == [
        "max_travel_time"
    ]
    durations = [[10 * abs(i - j) for j in range(4)] for i in range(4)]
    slow = depot_line(vehicles=[van(max_travel_time=50)], durations=durations)
    assert kinds(slow, [["A", "B", "C"]]) == ["max_travel_time"]  # 60, though the distance is 6
    assert verify(slow, [["A", "B"]]).feasible  # 40


def test_max_distance() -> None:
    assert verify(depot_line(vehicles=[van(max_distance=6)]), [["A", "B", "C"]]).feasible
    assert kinds(depot_line(vehicles=[van(max_distance=5)]), [["A", "B", "C"]]) == ["max_distance"]


def test_pickup_and_delivery() -> None:
    """Same vehicle, pickup first, both or neither; the amount is aboard in between."""
    pair = [{"kind": "pickup_delivery", "pickup": "A", "delivery": "C", "amount": [2]}]
    spec = depot_line(vehicles=[van(capacity=[2]), van(capacity=[2])], constraints=pair)
    assert verify(spec, [["A", "B", "C"]]).feasible
    assert kinds(spec, [["C", "A"]]) == ["pickup_delivery"]
    assert kinds(spec, [["A"], ["C"]]) == ["pickup_delivery"]
    assert kinds(spec, [["A", "B"]]) == ["pickup_delivery"]  # C never delivered
    loaded = depot_line(vehicles=[van(capacity=[2])], constraints=pair, locations={"B": {"delivery": [1]}})
    bad = verify(loaded, [["A", "B", "C"]])  # B's delivery is aboard when A's shipment comes on
    assert [(v.kind, v.stop) for v in bad.violations] == [("vehicle_capacity", "A")]
    assert verify(loaded, [["B", "A", "C"]]).feasible


def test_stops_may_be_left_unassigned_by_default() -> None:
    """A fleet problem leaves stops out without a violation, unless the spec forbids it."""
    spec = depot_line()
    verdict = verify(spec, [["A"]])
    assert verdict.feasible and verdict.unassigned == ["B", "C"]
    strict = depot_line(routes={"allow_unassigned": False})
    assert kinds(strict, [["A"]]) == ["visit_once", "visit_once"]


def test_vroom_order_priority_then_count_then_cost() -> None:
    """Serving a priority stop beats serving more stops; more stops beat a lower cost."""
    spec = depot_line(locations={"C": {"priority": 10}})
    two_low = verify(spec, [["A", "B"]])
    one_high = verify(spec, [["C"]])
    assert one_high.better_than(two_low) and not two_low.better_than(one_high)
    assert verify(spec, [["A", "B", "C"]]).better_than(one_high)
    assert verify(spec, [["A", "B"]]).better_than(verify(spec, [["B"]]))  # more stops, though longer
    cheaper = verify(spec, [["A", "C"]])
    assert cheaper.rank[:2] == verify(spec, [["B", "C"]]).rank[:2]


def test_vehicle_costs() -> None:
    """Fixed cost once per used vehicle, plus per time and per distance; an unused vehicle costs nothing."""
    spec = depot_line(
        vehicles=[van(fixed_cost=100, cost_per_time=2, cost_per_distance=0.5, speed_factor=2), van(fixed_cost=7)]
    )
    verdict = verify(spec, [["A", "B", "C"], []])
    assert verdict.route_costs == [100 + 2 * 3 + 0.5 * 6, 0.0]
    assert verdict.cost == 109.0
    costs = [[1.0] * 4 for _ in range(4)]
    assert verify(depot_line(costs=costs), [["A", "B"]]).cost == 3.0  # three legs of the costs matrix


def test_open_end() -> None:
    spec = depot_line(vehicles=[{"start": "D", "end": None}])
    assert verify(spec, [["A", "B", "C"]]).cost == 3.0


def test_a_spec_without_vehicles_is_judged_as_before() -> None:
    """No penalty, rank is the cost alone, and no fleet rule applies."""
    verdict = verify(line(), [["A", "B", "C"]])
    assert verdict.penalty is None and verdict.rank == (6.0,)
    assert fleet_rules(line()) == []


def test_each_fleet_rule_applies_with_its_data_and_says_it() -> None:
    """Every kind is listed when the spec's data asks for it, and its sentence is one sentence in words."""
    spec = depot_line(
        vehicles=[
            van(
                capacity=[5],
                shift=[0, 100],
                max_tasks=3,
                max_travel_time=50,
                max_distance=50,
                breaks=[{"duration": 1, "windows": [[2, 3]]}],
            )
        ],
        locations={"A": {"windows": [[0, 5], [8, 9]], "skills": []}, "B": {"skills": ["x"]}},
    )
    rules = fleet_rules(spec)
    assert {type(r) for r in rules} == set(FLEET_RULE_KINDS)
    for rule in rules:
        text = rule.sentence()
        assert text.endswith(".") and "{" not in text
    assert fleet_rules(depot_line()) == []


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"vehicles": [van(capacity=[1, 2]), van(capacity=[1])]}, "routes.vehicles"),
        ({"vehicles": [van(capacity=[1])], "locations": {"A": {"delivery": [1, 1]}}}, "locations[1].delivery"),
        ({"locations": {"A": {"delivery": [1]}}}, "locations[1].delivery"),
        ({"locations": {"A": {"window": [0, 1], "windows": [[0, 1]]}}}, "window or windows"),
        ({"locations": {"A": {"demand": 1}}}, "locations[1].demand"),
        ({"constraints": [{"kind": "capacity", "capacity": 3}]}, "capacity is not combined"),
        ({"durations": [[0, 1], [1, 0]]}, "durations"),
        ({"routes": {"empty_allowed": False}}, "routes.empty_allowed"),
    ],
)
def test_fleet_validation_names_the_field(changes: dict[str, object], field: str) -> None:
    with pytest.raises(ValidationError, match=field.replace("[", r"\[").replace("]", r"\]")):
        depot_line(**changes)


@pytest.mark.parametrize(
    "changes",
    [
        {"locations": {"A": {"skills": ["x"]}}},
        {"locations": {"A": {"windows": [[0, 1]]}}},
        {"durations": [[0.0] * 4 for _ in range(4)]},
        {"constraints": [{"kind": "pickup_delivery", "pickup": "A", "delivery": "B"}]},
    ],
)
def test_fleet_fields_need_vehicles(changes: dict[str, object]) -> None:
    """The engines of other specs do not read fleet fields, so a spec without vehicles may not carry them."""
    with pytest.raises(ValidationError, match="needs routes.vehicles"):
        line(**changes)


def test_unassigned_reasons_name_the_cause() -> None:
    """Each reason says what excludes the stop: a skill, a window, a capacity, a shift."""
    spec = depot_line(
        vehicles=[van(name="van", capacity=[5], shift=[0, 20]), van(name="bike", capacity=[1], shift=[0, 20])],
        locations={
            "A": {"skills": ["crane"]},
            "B": {"windows": [[0, 1]]},
            "C": {"delivery": [9]},
            "F": {"x": 30, "y": 0},
        },
    )
    problem = compile_spec(spec)
    assert "skill crane" in unserved_reason(problem, "A") and "no vehicle has" in unserved_reason(problem, "A")
    assert "window" in unserved_reason(problem, "B")
    assert "capacity" in unserved_reason(problem, "C") and "van" in unserved_reason(problem, "C")
    assert "shift" in unserved_reason(problem, "F")
    fine = depot_line(vehicles=[van(name="van")])
    assert "could be served alone by van" in unserved_reason(compile_spec(fine), "A")


def test_a_fleet_spec_survives_the_stored_form() -> None:
    """Runs store their input without nulls: an open-ended vehicle and every fleet field come back the same."""
    spec = depot_line(
        vehicles=[{"start": "D", "capacity": [2], "shift": [0, 9], "skills": ["x"]}, van(max_tasks=1)],
        locations={"A": {"windows": [[0, 1], [3, 4]], "delivery": [1], "skills": ["x"], "priority": 2}},
        constraints=[{"kind": "pickup_delivery", "pickup": "B", "delivery": "C", "amount": [1]}],
    )
    again = ProblemSpec.model_validate(spec.model_dump(mode="json", exclude_none=True))
    assert again == spec and again.routes.vehicles is not None and again.routes.vehicles[0].end is None


def test_a_break_inside_a_leg_and_one_that_cannot_be_taken() -> None:
    """A 2-unit lunch that may start at 0.5-0.9 is taken half-way to A (the van drives 0.5, stops, drives on):
    A is reached at 3, B at 4, home at 6. With A open only until 2.5 the lunch fits nowhere: before A it is
    late for A's window, after A its own window has closed; caught as the break's violation."""
    lunch = {"name": "lunch", "duration": 2, "windows": [[0.5, 0.9]]}
    spec = depot_line(vehicles=[van(shift=[0, 10], breaks=[lunch])])
    good = verify(spec, [["A", "B"]])
    assert good.feasible, good.messages()
    timeline = compile_spec(spec).fleet.timeline(0, ["A", "B"])  # type: ignore[union-attr]
    (pause,) = timeline.breaks
    assert (pause.after, pause.arrival, pause.begin, pause.travel) == (0, 0.5, 0.5, 0.5)
    assert [s.arrival for s in timeline.stops] == [3, 4] and timeline.finish == 6
    assert good.cost == 4  # breaks cost time, not distance
    tight = depot_line(vehicles=[van(shift=[0, 10], breaks=[lunch])], locations={"A": {"windows": [[0, 2.5]]}})
    bad = verify(tight, [["A", "B"]])
    assert kinds(tight, [["A", "B"]]) == ["breaks"] and "lunch" in bad.violations[0].message
    assert verify(tight, []).feasible  # an unused vehicle takes no break


def test_a_break_waits_for_its_window_where_waiting_costs_nothing() -> None:
    """The verifier places breaks where they keep the route on time: B opens at 20, so the lunch (window
    5-30) goes after A, during the wait, not before A, which closes at 2."""
    lunch = {"duration": 10, "windows": [[5, 30]]}
    spec = depot_line(
        vehicles=[van(shift=[0, 40], breaks=[lunch])],
        locations={"A": {"windows": [[0, 2]]}, "B": {"windows": [[20, 25]]}},
    )
    verdict = verify(spec, [["A", "B"]])
    assert verdict.feasible, verdict.messages()
    timeline = compile_spec(spec).fleet.timeline(0, ["A", "B"])  # type: ignore[union-attr]
    assert timeline.breaks[0].after == 1 and timeline.breaks[0].begin == 5
    assert timeline.stops[1].begin == 20
