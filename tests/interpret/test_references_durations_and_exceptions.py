"""Classes set_f's asked cases showed, with variants: order rules about "those three" or "both of them";
"10 000 litres" as one number; a route's limit said in minutes of travel, made a distance by the speed (or
asked about when the time at the stops would count); "each visit 25 min, except the two insulin ones which
are 15 min"; windows after a row's note ("Mr Kowalski - insulin, needs to be seen before 10:00"); and a
bracket that names a place ("from the Gatehouse (gatehouse = 0,0)")."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret

CLINICS = "Start and end at the Office (0, 0). Clinic North (3, 4), Clinic Oak (6, 1), GP Hensley (2, 7), Lab (9, 9). "


@pytest.mark.parametrize(
    "rule",
    [
        "The samples from Clinic North, Clinic Oak and GP Hensley go to the Lab, so those three come BEFORE the Lab.",
        "I collect at Clinic North, Clinic Oak and GP Hensley; all three must come before the Lab.",
        "Clinic North, Clinic Oak and GP Hensley: the Lab only after all of them.",
    ],
)
def test_a_rule_about_those_three(rule: str) -> None:
    result = interpret([CLINICS + rule])
    assert result.spec is not None, result.question
    found = {(c.before, c.after) for c in result.spec.constraints if c.kind == "precedence"}
    assert found == {("Clinic North", "Lab"), ("Clinic Oak", "Lab"), ("GP Hensley", "Lab")}


def test_a_rule_about_both_of_them_in_a_follow_up() -> None:
    first = "Home visits, start and end at the Surgery.\nSurgery 5 5\nMr Lee 9 12\nMrs Adams 1 10\nPharmacy 5 12\n"
    second = (
        "I pick up prescriptions at the Pharmacy for Mr Lee and for Mrs Adams, so the Pharmacy must come before "
        "both of them."
    )
    result = interpret([first, second])
    assert result.spec is not None, result.question
    found = {(c.before, c.after) for c in result.spec.constraints if c.kind == "precedence"}
    assert found == {("Pharmacy", "Mr Lee"), ("Pharmacy", "Mrs Adams")}


@pytest.mark.parametrize("amount", ["10 000 litres", "10\u202f000 litres", "10,000 litres"])
def test_a_thousands_separator_keeps_one_number(amount: str) -> None:
    text = (
        f"At most three tankers. A tanker carries {amount} and starts and ends at the Borehole (0, 0).\n"
        "- Ada: 6, 8 - 3500 litres\n- Bo: -5, 9 - 4000 litres\n- Cy: 10, -2 - 2500 litres\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert [c.capacity for c in result.spec.constraints if c.kind == "capacity"] == [10000]


PATROL = (
    "3 rounds, each starting and ending at the Gatehouse. {rule}\n\nPositions in metres from the Gatehouse "
    "(gatehouse = 0,0):\nCP-A (340, 120)\nCP-B (610, -80)\nCP-C (450, 520)\nCP-D (-150, 430)\nCP-E (120, 700)\n"
)


@pytest.mark.parametrize(
    ("rule", "metres"),
    [
        ("Guards walk at 5 km/h and a round may take at most 30 minutes of walking.", 2500.0),
        ("We walk at 6 km/h; no round may take longer than 20 minutes.", 2000.0),
        ("At 4 km/h, at most 45 minutes of walking per round.", 3000.0),
    ],
)
def test_a_limit_in_minutes_of_travel_is_a_distance_at_the_speed(rule: str, metres: float) -> None:
    result = interpret([PATROL.format(rule=rule)])
    assert result.spec is not None, result.question
    assert [c.limit for c in result.spec.constraints if c.kind == "max_route_length"] == [pytest.approx(metres)]
    assert "gatehouse" in {loc.label.lower() for loc in result.spec.locations}


def test_a_limit_in_minutes_with_time_at_the_stops_is_asked_about() -> None:
    rule = "Guards walk at 5 km/h, each checkpoint takes 2 minutes, and a round may take at most 30 minutes."
    result = interpret([PATROL.format(rule=rule)])
    assert result.spec is None and result.question is not None and "30" in result.question


NURSING = (
    "leaving the clinic 08:30, back no later than 17:00, 20 km/h average\n"
    "each visit 25 min, except the {count} insulin ones which are 15 min\n\n"
    "Mr Kowalski - insulin, needs to be seen before 10:00\nMrs Begum - dressing change, between 11:00 and 12:00\n"
    "Mr Achterberg - insulin, after 13:00\nMrs O'Hara - dressing, any time\n\n"
    "map refs (km): clinic 5,5 | Mr Kowalski 9,7 | Mrs Begum 2,11 | Mr Achterberg 10,1 | Mrs O'Hara 1,3\n"
)


def test_a_service_time_with_exceptions_named_by_a_word_of_their_rows() -> None:
    result = interpret([NURSING.format(count="two")])
    assert result.spec is not None, result.question
    by_label = {loc.label: loc for loc in result.spec.locations}
    assert {k: v.service_time for k, v in by_label.items() if k != "clinic"} == {
        "Mr Kowalski": 15,
        "Mrs Begum": 25,
        "Mr Achterberg": 15,
        "Mrs O'Hara": 25,
    }
    assert by_label["Mr Kowalski"].window == (0, 600) and by_label["Mrs Begum"].window == (660, 720)
    assert by_label["Mr Achterberg"].window is not None and by_label["Mr Achterberg"].window[0] == 780


def test_exceptions_that_do_not_match_their_count_are_not_applied() -> None:
    result = interpret([NURSING.format(count="three")])
    assert result.spec is None  # three insulin visits said, two found: asked, never guessed
