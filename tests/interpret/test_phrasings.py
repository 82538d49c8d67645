"""The phrasings behind the library examples, in other words: each fix reads a pattern, not one sentence."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.problem.spec import Metric, Objective, ProblemSpec
from tests.interpret.reading import spec_of as _spec

STOPS = "Visit A (3, 4), B (6, 0), C (-2, 5) and E (-4, -1)."


def _kinds(spec: ProblemSpec) -> dict[str, object]:
    return {c.kind: c for c in spec.constraints}


@pytest.mark.parametrize(
    ("text", "depot"),
    [
        ("Our depot is at (0, 0). " + STOPS, "depot"),
        ("My office at (0, 0) is where I start. " + STOPS, "office"),
        ("Start and end at the warehouse W at (0, 0). " + STOPS, "W"),
        ("Two vans leave the depot D at (0, 0). " + STOPS, "D"),
    ],
)
def test_a_possessive_or_a_noun_before_a_code_is_not_part_of_the_label(text: str, depot: str) -> None:
    """'our depot' is called depot; 'the warehouse W' is W (later sentences and answers say W)."""
    spec = _spec(text)
    assert spec.routes.start == depot
    assert depot in [loc.label for loc in spec.locations]


def test_the_described_name_still_finds_the_place() -> None:
    spec = _spec("Start at the store S1 (0, 0) and finish at the yard Y (9, 9). Drop-offs: A (3, 4), B (6, 0).")
    assert (spec.routes.start, spec.routes.end) == ("S1", "Y")


def test_a_capacity_after_the_depot_is_not_the_depots_demand() -> None:
    spec = _spec(
        "The yard is at (0, 0) and every truck holds up to 12 pallets. A (1, 1), 3 pallets; B (2, 2), 4 pallets."
    )
    demand = {loc.label: loc.demand for loc in spec.locations}
    assert demand == {"yard": 0.0, "A": 3.0, "B": 4.0}
    assert _kinds(spec)["capacity"].capacity == 12


def test_pairs_that_point_at_the_named_towns_are_latitude_longitude() -> None:
    result = interpret(
        ["Start in Paris (48.8566, 2.3522) and visit Lyon (45.764, 4.8357) and Lille (50.6292, 3.0573)."]
    )
    assert result.spec is not None and result.spec.metric is Metric.haversine_km
    paris = result.spec.locations[0]
    assert (paris.lat, paris.lon) == (48.8566, 2.3522)
    assert any("latitude, longitude" in note for note in result.notes)


def test_pairs_in_longitude_latitude_order_are_turned_round() -> None:
    spec = _spec("Start in Paris (2.3522, 48.8566) and visit Lyon (4.8357, 45.764) and Lille (3.0573, 50.6292).")
    assert spec.metric is Metric.haversine_km and (spec.locations[0].lat, spec.locations[0].lon) == (48.8566, 2.3522)


def test_decimal_pairs_of_made_up_names_stay_planar() -> None:
    spec = _spec("Start at Alpha (43.77, 11.25) and visit Beta (43.32, 11.33) and Gamma (43.88, 11.10).")
    assert spec.metric is Metric.euclidean


@pytest.mark.parametrize(
    "sentence",
    [
        "No day's hike may be longer than 40 km.",
        "No day's drive may be longer than 40 km.",
        "I don't want to drive more than 40 km on any day.",
        "We never walk more than 40 km a day.",
    ],
)
def test_length_limits_with_possessives_and_wishes(sentence: str) -> None:
    spec = _spec(f"Three days from the camp at (0, 0). {STOPS} {sentence}")
    assert _kinds(spec)["max_route_length"].limit == 40
    assert spec.routes.count == 3


def test_on_any_day_is_not_a_free_number_of_routes() -> None:
    spec = _spec(f"From the camp at (0, 0). {STOPS} I don't want to walk more than 40 km on any day.")
    assert spec.routes.count is None  # free, because of the limit, but not from the words "any day"


@pytest.mark.parametrize(
    "sentence",
    [
        "Share the work so that the longer of the two rounds is as short as possible.",
        "Make the longest of the 2 runs as short as possible.",
        "Keep the longest inspector's walk as short as possible.",
    ],
)
def test_the_longest_route_objective_with_other_nouns(sentence: str) -> None:
    spec = _spec(f"Two inspectors start and end at the office at (0, 0). {STOPS} {sentence}")
    assert spec.objective is Objective.longest_route


@pytest.mark.parametrize(
    ("request_text", "rules"),
    [
        (
            "Start and end at the depot (0, 0). Pick up a sofa at P (2, 8) and deliver it to Q (9, 9); also call at "
            "X (5, 5).",
            [("P", "Q")],
        ),
        (
            "From the depot (0, 0): collect the keys at K (1, 5), then drop them off at L (6, 2). Also visit M (3, 3).",
            [("K", "L")],
        ),
        (
            "Round trip from the depot (0, 0). Carry a parcel from A (3, 4) to B (6, 0), and visit C (-2, 5).",
            [("A", "B")],
        ),
        ("Round trip from the depot (0, 0). Pick up at A (1, 1), deliver to B (2, 2) and to C (3, 3).", [("A", "B")]),
    ],
)
def test_pickups_come_before_their_deliveries(request_text: str, rules: list[tuple[str, str]]) -> None:
    spec = _spec(request_text)
    assert [(c.before, c.after) for c in spec.constraints if c.kind == "precedence"] == rules


def test_driving_from_one_place_to_another_is_not_a_pickup() -> None:
    spec = _spec("Drive from A (0, 0) to B (9, 9), visiting C (3, 3) and E (5, 1) on the way.")
    assert not [c for c in spec.constraints if c.kind == "precedence"]
    assert spec.routes.start == "A"


def test_a_legend_naming_windows_makes_the_ranges_windows() -> None:
    spec = _spec(
        "Vans leave the depot at (0, 0) at minute 30 and drive 1 km per minute; back by minute 200. "
        "Stops (x, y, time window in minutes): A (10, 0), 40 to 60; B (5, 5), 50 to 90; C (0, 8), 30 to 120."
    )
    windows = {loc.label: loc.window for loc in spec.locations}
    assert windows == {"depot": None, "A": (40, 60), "B": (50, 90), "C": (30, 120)}
    tw = _kinds(spec)["time_windows"]
    assert (tw.start_time, tw.end_by, tw.speed) == (30, 200, 1)


def test_ranges_without_a_window_word_are_not_windows() -> None:
    spec = _spec("From the depot (0, 0) visit A (10, 0), 10 to 30; B (5, 5), 20 to 60.")
    assert all(loc.window is None for loc in spec.locations)
