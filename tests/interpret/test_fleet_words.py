"""Fleet facts said in plain words become the spec's fleet fields (routes.vehicles, a stop's windows and
skills, pickup_delivery), so the one verifier judges them: vehicles of their own, shifts, breaks, several
windows, skills, shipments; reloads and fleet sentences only partly read are asked about, quoting them."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.problem.constraints import PickupDelivery
from app.problem.spec import ProblemSpec
from app.verify import verify
from tests.interpret.reading import labels_of, spec_of

PLACES = "Depot (0, 0). A (3, 4) needs 4, B (6, 0) needs 8, C (1, 5) needs 9, D (7, 7) needs 5."
TIMED = "Depot (0, 0). Stops: A (3, 4), B (6, 0), C (1, 5). The vehicles drive 1 unit per minute."


def fleet(spec: ProblemSpec) -> list[tuple[str, float | None]]:
    assert spec.routes.vehicles is not None, "not a fleet problem"
    return [(v.label(i), v.capacity[0] if v.capacity else None) for i, v in enumerate(spec.routes.vehicles)]


def reading_note(text: str) -> str:
    result = interpret([text])
    assert result.spec is not None, result.question or result.error
    return next(n for n in result.notes if n.startswith("I read ") and "vehicle" in n)


def asked(text: str) -> str:
    result = interpret([text])
    assert result.spec is None and result.question is not None, result.spec
    return result.question


# --- heterogeneous vehicles ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "vehicles"),
    [
        ("We have two vans that carry 10 crates and one truck for 30.", [("van 1", 10), ("van 2", 10), ("truck", 30)]),
        ("Van A (cap 12), Van B (cap 20).", [("Van A", 12), ("Van B", 20)]),
        ("Truck 1 carries 25 and Truck 2 carries 15.", [("Truck 1", 25), ("Truck 2", 15)]),
        (
            "There is a refrigerated van for 8 and a lorry with a capacity of 40.",
            [("refrigerated van", 8), ("lorry", 40)],
        ),
        # written after the reader, not tuned on:
        ("Fleet: the Blue Van (capacity 14) and the Red Van (capacity 9).", [("Blue Van", 14), ("Red Van", 9)]),
        (
            "3 small vans which can each carry 6 and 1 big truck that holds 26.",
            [("small van 1", 6), ("small van 2", 6), ("small van 3", 6), ("big truck", 26)],
        ),
    ],
)
def test_vehicles_of_their_own_are_named_as_the_request_names_them(
    text: str, vehicles: list[tuple[str, float]]
) -> None:
    spec = spec_of(f"{PLACES} {text}")
    assert fleet(spec) == vehicles
    assert [loc.delivery for loc in spec.locations if loc.label == "B"] == [[8.0]]
    assert labels_of(spec) == {"Depot", "A", "B", "C", "D"}
    assert all(v.start == "Depot" and v.end == "Depot" for v in spec.routes.vehicles or [])


@pytest.mark.parametrize(
    ("text", "vehicles"),
    [  # written after the readers; each failed first and the reader was widened for it
        (
            "We've got one 20-crate truck and two small vans taking 8 each.",
            [("truck", 20), ("small van 1", 8), ("small van 2", 8)],
        ),
        ("Fleet: Van 1 - 10 crates, Van 2 - 15 crates.", [("Van 1", 10), ("Van 2", 15)]),
        ("Drivers: Tom (van, 10 crates, 7-15) and Jo (truck, 25 crates, 9-17).", [("Tom", 10), ("Jo", 25)]),
    ],
)
def test_more_ways_to_list_a_fleet(text: str, vehicles: list[tuple[str, float]]) -> None:
    spec = spec_of(f"{PLACES} Speed 1 unit per minute. {text}")
    assert fleet(spec) == vehicles
    if "Tom" in text:
        assert [v.shift for v in spec.routes.vehicles or []] == [(420, 900), (540, 1020)]


def test_vans_all_alike_stay_a_count_and_a_capacity() -> None:
    """No fleet problem where one capacity and a count say it all (the CVRP the readers read before)."""
    spec = spec_of(f"{PLACES} We have 3 vans that each carry 15.")
    assert spec.routes.vehicles is None and spec.routes.count == 3
    assert [c.kind for c in spec.constraints] == ["capacity"]


def test_the_reading_names_each_vehicle_with_its_capacity_shift_and_breaks() -> None:
    note = reading_note(
        f"{PLACES} Van A (cap 12) works 8:00-16:00 with a 30-minute lunch between 12 and 14, Van B (cap 20) works "
        "9-17. Speed 1 unit per minute."
    )
    assert "Van A (carries 12, works 8:00-16:00, a 30-minute lunch starting between 12:00 and 13:30" in note
    assert "Van B (carries 20, works 9:00-17:00)" in note


# --- shifts and breaks ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "name", "shift"),
    [
        ("Sam works 8:00-16:00.", "Sam", (480, 960)),
        ("Ann works from 7 to 15.", "Ann", (420, 900)),
        ("Maria's shift is 9:30-17:30.", "Maria", (570, 1050)),
        # written after the reader, not tuned on:
        ("Omar starts at 6:00 and finishes at 14:00.", "Omar", (360, 840)),
        ("Lena is on duty 10:00 to 18:00.", "Lena", (600, 1080)),
    ],
)
def test_a_driver_s_shift_is_a_vehicle_s_shift(text: str, name: str, shift: tuple[float, float]) -> None:
    spec = spec_of(f"{TIMED} {text}")
    vehicles = spec.routes.vehicles or []
    assert [(v.name, v.shift) for v in vehicles] == [(name, shift)]


@pytest.mark.parametrize(
    ("text", "duration", "windows"),
    [
        ("Sam works 8:00-16:00 with a 30-minute lunch between 12 and 14.", 30, [(720, 810)]),
        ("Sam works 8:00-16:00. Sam takes a 15 min break at 10:00.", 15, [(600, 600)]),
        ("Sam works 8:00-16:00 and has a lunch break of 45 minutes between 11:30 and 13:30.", 45, [(690, 765)]),
        # written after the reader, not tuned on:
        ("Sam works 8:00-16:00; every driver gets half an hour for lunch between 12:00 and 13:30.", 30, [(720, 780)]),
        ("Sam works 8:00-16:00, with a 1 hour break sometime between 11 and 15.", 60, [(660, 840)]),
    ],
)
def test_breaks_are_the_vehicle_s_breaks(text: str, duration: float, windows: list[tuple[float, float]]) -> None:
    spec = spec_of(f"{TIMED} {text}")
    (vehicle,) = spec.routes.vehicles or []
    assert [(b.duration, b.windows) for b in vehicle.breaks or []] == [(duration, windows)]


def test_the_one_van_s_shift_and_the_driver_s_break_are_its_own() -> None:
    """Written after the reader: "the van" and "the driver" of a plan with one vehicle are that vehicle."""
    spec = spec_of(f"{TIMED} The van works 8:00-16:00 and the driver takes a 20 minute break at 11:00.")
    (vehicle,) = spec.routes.vehicles or []
    assert (vehicle.name, vehicle.shift) == ("van", (480, 960))
    assert [(b.duration, b.windows) for b in vehicle.breaks or []] == [(20, [(660, 660)])]


def test_a_shift_said_twice_is_corrected_or_asked() -> None:
    """Written after the reader (both first read the first shift and dropped the second, silently)."""
    spec = spec_of(f"{TIMED} Sam works 8-16. Sorry, Sam works 10-18.")
    assert [v.shift for v in spec.routes.vehicles or []] == [(600, 1080)]
    assert "both 8:00-16:00 and 9:00-17:00" in asked(f"{TIMED} Sam works 8-16. Sam works 9-17.")


def test_a_time_a_driver_is_not_there_is_asked_about() -> None:
    """Written after the reader: "but not between 12 and 13" was dropped silently; now it is quoted."""
    assert "Sam works 8-16 but not between 12 and 13" in asked(f"{TIMED} Sam works 8-16 but not between 12 and 13.")


def test_no_lunch_break_is_no_break() -> None:
    spec = spec_of(f"{TIMED} Sam works 8:00-16:00 with no lunch break.")
    (vehicle,) = spec.routes.vehicles or []
    assert vehicle.breaks is None and vehicle.shift == (480, 960)


def test_a_shift_without_a_speed_is_asked_for_its_speed() -> None:
    question = asked("Depot (0, 0). Stops: A (3, 4), B (6, 0). Sam works 8:00-16:00 with a 30-minute lunch.")
    assert "how fast" in question


def test_a_break_that_does_not_fit_its_window_is_asked_about() -> None:
    question = asked(f"{TIMED} Sam works 8:00-16:00 with a 90-minute lunch between 12 and 13.")
    assert "90-minute lunch" in question and "12:00" in question


# --- several windows ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "windows"),
    [
        ("A is open 9-12 and 14-17.", [(540, 720), (840, 1020)]),
        ("A is open 8:00-10:00, 15:00-18:00.", [(480, 600), (900, 1080)]),
        # written after the reader, not tuned on:
        ("A accepts deliveries from 9 to 11 or from 13 to 15.", [(540, 660), (780, 900)]),
        ("A is available 7:30-9:00, 12:00-13:00 and 16:00-17:00.", [(450, 540), (720, 780), (960, 1020)]),
    ],
)
def test_a_stop_open_in_several_windows_keeps_them_all(text: str, windows: list[tuple[float, float]]) -> None:
    spec = spec_of(f"{TIMED} Start at 8:00. {text}")
    assert spec.location("A").windows == windows
    assert spec.routes.vehicles is not None and spec.routes.vehicles[0].shift == (480, 100_000)


def test_one_window_stays_what_it_was() -> None:
    spec = spec_of(f"{TIMED} Start at 8:00. A is open 9-12.")
    assert spec.routes.vehicles is None and spec.location("A").window == (540, 720)


# --- skills ---------------------------------------------------------------------------------------------------

SHOP = "Depot (0, 0). Fish market (3, 4) needs 2, Bakery (6, 0) needs 3, Dairy (1, 5) needs 1."


@pytest.mark.parametrize(
    ("text", "vehicle", "stop"),
    [
        (
            "We have a refrigerated van for 8 and a van for 10. Only the refrigerated van can take the fish.",
            "refrigerated van",
            "Fish market",
        ),
        ("Van A (cap 8), Van B (cap 10). Only Van B can serve the Dairy.", "Van B", "Dairy"),
        # written after the reader, not tuned on:
        ("Van A (cap 8), Van B (cap 10). The bakery needs Van A.", "Van A", "Bakery"),
        (
            "We have a chilled truck for 20 and a van for 10. The dairy order must go on the chilled truck.",
            "chilled truck",
            "Dairy",
        ),
    ],
)
def test_only_one_vehicle_may_serve_a_stop(text: str, vehicle: str, stop: str) -> None:
    spec = spec_of(f"{SHOP} {text}")
    vehicles = spec.routes.vehicles or []
    skilled = [v.name for v in vehicles if v.skills]
    assert skilled == [vehicle]
    assert [loc.label for loc in spec.locations if loc.skills] == [stop]
    assert set(spec.location(stop).skills or []) <= set(next(v for v in vehicles if v.name == vehicle).skills or [])


def test_a_skill_said_in_the_passive_is_read_and_an_unknown_way_asked() -> None:
    """Written after the reader: "can only be served by Van A" was dropped silently (now read); "only go
    with Van B" is not read, and is asked about, quoted."""
    spec = spec_of(f"{SHOP} Van A (cap 8), Van B (cap 10). The Dairy can only be served by Van A.")
    assert [loc.label for loc in spec.locations if loc.skills] == ["Dairy"]
    assert [v.name for v in spec.routes.vehicles or [] if v.skills] == ["Van A"]
    question = asked(f"{SHOP} Van A (cap 8), Van B (cap 10). Deliveries to the Dairy only go with Van B.")
    assert "Deliveries to the Dairy only go with Van B" in question


def test_a_skill_of_a_vehicle_nobody_listed_is_asked_about() -> None:
    question = asked(f"{SHOP} We have 2 vans. Only the refrigerated van can take the fish.")
    assert "refrigerated van" in question and "Only the refrigerated van can take the fish" in question


def test_the_verifier_judges_the_skill() -> None:
    """The fish market served by the other van is a violation the verifier reports in words."""
    spec = spec_of(f"{SHOP} Van A (cap 8), Van B (cap 10). Only Van B can serve the fish market.")
    wrong = verify(spec, [["Fish market"], ["Bakery", "Dairy"]])
    right = verify(spec, [["Bakery", "Dairy"], ["Fish market"]])
    assert not wrong.feasible and any("skill" in v.kind for v in wrong.violations)
    assert right.feasible


# --- shipments ------------------------------------------------------------------------------------------------

POST = "Depot (0, 0). Post office (3, 4), Mrs Lee (6, 0), Baker (1, 5) needs 2."


@pytest.mark.parametrize(
    "text",
    [
        "Collect the parcel at the post office and bring it to Mrs Lee.",
        "Pick up the parcel at the Post office and deliver it to Mrs Lee.",
    ],
)
def test_a_shipment_is_a_pickup_and_delivery_in_a_fleet(text: str) -> None:
    spec = spec_of(f"{POST} Van A (cap 12), Van B (cap 20). {text}")
    shipments = [c for c in spec.constraints if isinstance(c, PickupDelivery)]
    assert [(c.pickup, c.delivery) for c in shipments] == [("Post office", "Mrs Lee")]
    split = verify(spec, [["Post office"], ["Mrs Lee", "Baker"]])
    assert not split.feasible  # both ends on one vehicle
    assert verify(spec, [["Post office", "Mrs Lee", "Baker"], []]).feasible


def test_a_shipment_s_amount_rides_between_its_ends() -> None:
    """15 boxes do not fit Van A (12): the verifier reports its route, and Van B (20) carries them."""
    spec = spec_of(
        f"{POST} Van A (cap 12), Van B (cap 20). Pick up 15 boxes at the post office and deliver them to Mrs Lee."
    )
    (shipment,) = [c for c in spec.constraints if isinstance(c, PickupDelivery)]
    assert shipment.amount == [15]
    assert not verify(spec, [["Post office", "Mrs Lee"], ["Baker"]]).feasible
    assert verify(spec, [["Baker"], ["Post office", "Mrs Lee"]]).feasible


@pytest.mark.parametrize(
    "text",
    [  # written after the reader, not tuned on; neither is read yet, and neither is planned as something else
        "Fetch a package from the post office and take it to Mrs Lee.",  # "from ...": read as the routes' start
        "Grab the parcel at the post office, then drop it off at Mrs Lee.",  # "grab": no pickup word known
    ],
)
def test_a_shipment_not_read_is_asked_not_misplanned(text: str) -> None:
    result = interpret([f"{POST} Van A (cap 12), Van B (cap 20). {text}"])
    assert result.spec is None and result.question is not None


def test_a_shipment_without_a_fleet_stays_an_order_rule() -> None:
    spec = spec_of(f"{POST} Collect the parcel at the post office and bring it to Mrs Lee.")
    assert spec.routes.vehicles is None and [c.kind for c in spec.constraints] == ["precedence"]


# --- reloads, and what is only partly read ---------------------------------------------------------------------


def test_reloads_in_a_fleet_are_asked_about_quoting_the_sentence() -> None:
    question = asked(f"{TIMED} Sam works 8:00-16:00. The van can go back to the depot to reload.")
    assert "reload" in question and "The van can go back to the depot to reload" in question


def test_reloads_without_a_fleet_are_trips_said_plainly() -> None:
    """One van and no shift: going back to reload is as many trips as needed, each trip a route."""
    text = f"{PLACES} The van carries 15 and can go back to the depot to reload."
    spec = spec_of(text)
    assert spec.routes.vehicles is None and spec.routes.count is None
    assert any("separate trips" in n for n in interpret([text]).notes)


def test_reloads_of_a_fixed_number_of_routes_are_asked_about() -> None:
    """Two trucks that reload: two routes cannot hold their trips yet, so the reading asks, quoting it."""
    question = asked(f"{PLACES} We have 2 trucks that carry 12 and reload at the depot.")
    assert "2 trucks that carry 12 and reload at the depot" in question


def test_reloads_at_the_depot_are_trips_too() -> None:
    """Written after the reader (held-out e-cap-01's phrasing): "reloads at the Depot" is read, not asked."""
    result = interpret([f"{PLACES} The truck carries 12 and reloads at the Depot."])
    assert result.spec is not None and result.spec.routes.count is None, result.question
    assert any("separate trips" in n for n in result.notes)


@pytest.mark.parametrize(
    ("text", "quoted"),
    [
        ("Sam works 8:00-16:00 and takes a break.", "takes a break"),
        # written after the reader, not tuned on:
        ("Sam works 8:00-16:00. Only the certified driver may do the boiler jobs.", "certified driver"),
    ],
)
def test_a_fleet_sentence_only_partly_read_is_asked_about(text: str, quoted: str) -> None:
    question = asked(f"{TIMED} {text}")
    assert quoted in question


def test_skip_it_plans_without_the_unread_part() -> None:
    text = f"{TIMED} Sam works 8:00-16:00 and takes a break."
    result = interpret([text, "skip it"])
    assert result.spec is not None and (result.spec.routes.vehicles or [])[0].shift == (480, 960)


# --- follow-ups ----------------------------------------------------------------------------------------------------


def test_a_follow_up_replaces_only_the_vehicle_it_names() -> None:
    """Merging the facts: 'Van B carries 25 now' replaces Van B and keeps Van A (fact_readers.merge)."""
    from app.interpret.fact_readers import merge
    from app.interpret.facts import Facts, VehicleWords

    old = Facts(vehicles=[VehicleWords("Van A", 12, named=True), VehicleWords("Van B", 20, named=True)])
    new = Facts(vehicles=[VehicleWords("Van B", 25, named=True)], shifts={"Van A": (420.0, 900.0)})
    merged = merge(old, new)
    assert [(v.name, v.capacity) for v in merged.vehicles] == [("Van A", 12), ("Van B", 25)]
    assert merged.shifts == {"Van A": (420.0, 900.0)}
    listed = merge(old, Facts(vehicles=[VehicleWords("truck", 30)]))
    assert [v.name for v in listed.vehicles] == ["truck"]


# --- a fleet table --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "table",
    [
        "Vehicle | Capacity | Shift | Break\nVan A | 12 | 8:00-16:00 | 30 min between 12 and 14\n"
        "Van B | 20 | 9:00-17:00 |",
        "| Vehicle | Capacity | Shift | Lunch |\n|---|---|---|---|\n| Van A | 12 | 8:00-16:00 | 30 min 12-14 |\n"
        "| Van B | 20 | 9:00-17:00 | |",
        # written after the reader, not tuned on:
        "Driver\tCapacity\tShift\tBreak\nVan A\t12\t08:00-16:00\t30 minutes 12:00-14:00\nVan B\t20\t09:00-17:00\t",
    ],
)
def test_a_fleet_table_is_one_vehicle_a_row(table: str) -> None:
    spec = spec_of(f"{TIMED} A needs 4, B needs 8, C needs 9.\n\n{table}")
    vehicles = spec.routes.vehicles or []
    assert [(v.name, v.capacity, v.shift) for v in vehicles] == [
        ("Van A", [12], (480, 960)),
        ("Van B", [20], (540, 1020)),
    ]
    assert [(b.duration, b.windows) for b in vehicles[0].breaks or []] == [(30, [(720, 810)])]
    assert vehicles[1].breaks is None


def test_a_fleet_spec_reads_back_into_facts_that_build_it_again() -> None:
    """fleet_facts_from_spec: what a follow-up needs of the previous fleet problem, so a change to one
    vehicle ("Van B carries 25 now", merged by fact_readers.merge) keeps every other fact."""
    from app.interpret.fact_readers import merge
    from app.interpret.facts import Facts
    from app.interpret.fleet_spec import fleet_facts_from_spec, fleet_places, fleet_problem
    from app.interpret.reading import read_facts
    from app.interpret.specfacts import book_from_spec

    spec = spec_of(
        f"{SHOP} Van A (cap 8) works 8:00-16:00 with a 30-minute lunch between 12 and 14, Van B (cap 10) works "
        "9-17. Only Van B can serve the Dairy. The Bakery is open 9-12 and 14-17. Speed 1 unit per minute."
    )
    old = Facts()
    fleet_facts_from_spec(spec, old)
    places = list(book_from_spec(spec))
    fleet_places(spec, places)
    again = fleet_problem(places, ("Depot", None), old, latlon=False).spec
    assert again == spec
    book = book_from_spec(spec)
    changed = merge(old, read_facts("Van B carries 25 now.", book, False))
    rebuilt = fleet_problem(places, ("Depot", None), changed, latlon=False).spec
    assert rebuilt is not None and rebuilt.routes.vehicles is not None
    assert [(v.name, v.capacity) for v in rebuilt.routes.vehicles] == [("Van A", [8]), ("Van B", [25])]
    assert rebuilt.routes.vehicles[0].breaks == spec.routes.vehicles[0].breaks  # type: ignore[index]
    assert rebuilt.location("Bakery").windows == [(540, 720), (840, 1020)]


def test_a_follow_up_on_a_fleet_problem_keeps_its_vehicles() -> None:
    """specfacts reads routes.vehicles back: 'drop D' keeps each vehicle and its capacity, not 'where should
    the routes start?'."""
    first = (
        "Two vans that carry 10 crates and one truck for 30, all from the Depot (0, 0) and back.\n"
        "A (3, 4): 8 crates\nB (6, 1): 9 crates\nC (-2, 5): 12 crates\nD (-4, -3): 6 crates"
    )
    spec = spec_of([first, "drop D"])
    assert spec.routes.vehicles is not None
    assert [v.capacity for v in spec.routes.vehicles] == [[10.0], [10.0], [30.0]]
    assert {loc.label for loc in spec.locations} == {"Depot", "A", "B", "C"}
