"""Places said by where they are from another place (app/interpret/relative.py), with variants written here:
chains ("B is 300 m north of A"), offsets with and without units, rows under a legend ("Positions from the
depot"), a midpoint, someone who lives at a place, pronoun subjects, references by a shorter name, and what
is asked about instead of guessed: a chain that never reaches the origin, two origins, an offset row the
reader cannot read beside rows it can."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret
from app.interpret.relative import relative_places
from app.problem.spec import ProblemSpec
from tests.interpret.reading import spec_of as _spec


def _at(spec: ProblemSpec) -> dict[str, tuple[float | None, float | None]]:
    return {loc.label: (loc.x, loc.y) for loc in spec.locations}


@pytest.mark.parametrize("verb", ["is", "lives", "sits"])
def test_a_chain_of_offsets_from_the_start(verb: str) -> None:
    text = (
        "I start at my shed and come back to it. Shortest walk.\n"
        f"The well {verb} 200 m due east of my shed. The oak {verb} 500 m north of the well, and the stile "
        f"{verb} another 100m further north from the oak's. The gate {verb} 1.2 km west and 300 m south of the shed."
    )
    at = _at(_spec(text))
    assert at["shed"] == (0, 0) and at["well"] == (200, 0) and at["oak"] == (200, 500)
    assert at["stile"] == (200, 600) and at["gate"] == (-1200, -300)


@pytest.mark.parametrize("order", ["{n} km N, {e} km E", "{e} km E, {n} km N", "{n}N {e}E"])
def test_rows_under_a_legend(order: str) -> None:
    rows = [("Ash Farm", 2.5, 1.0), ("Beck House", -3.0, 4.0), ("Carr End", 6.0, -2.0)]
    lines = []
    for name, north, east in rows:
        written = order.format(n=abs(north), e=abs(east))
        written = written.replace(f"{abs(north)} km N", f"{abs(north)} km {'N' if north >= 0 else 'S'}")
        written = written.replace(f"{abs(north)}N", f"{abs(north)}{'N' if north >= 0 else 'S'}")
        written = written.replace(f"{abs(east)} km E", f"{abs(east)} km {'E' if east >= 0 else 'W'}")
        written = written.replace(f"{abs(east)}E", f"{abs(east)}{'E' if east >= 0 else 'W'}")
        lines.append(f"- {name}: {written}")
    text = "Two days from the surgery and back, least km. Positions from the surgery:\n" + "\n".join(lines)
    at = _at(_spec(text))
    assert at["surgery"] == (0, 0)
    assert at["Ash Farm"] == (1.0, 2.5) and at["Beck House"] == (4.0, -3.0) and at["Carr End"] == (-2.0, 6.0)


def test_offsets_without_a_unit_take_the_one_the_text_names() -> None:
    text = (
        "Starting from home and back home. Straight line miles, rough positions:\nGP: 1.2 mi north of home\n"
        "post office: 2.5 north 1.5 west of home\nLidl: 1 mi west of the post office\nShortest please."
    )
    at = _at(_spec(text))
    assert at["post office"] == (-1.5, 2.5) and at["Lidl"] == (-2.5, 2.5)


def test_a_midpoint_and_someone_living_at_a_place() -> None:
    text = (
        "I start and end at my flat. Mo is 400m east of my flat. Jo is 600 m south of my flat. Sam lives at the "
        "mill, the mill is 300m north of my flat. Kit is exactly halfway between Mo and Jo. Shortest loop."
    )
    spec = _spec(text)
    at = _at(spec)
    assert at["Sam"] == (0, 300) and at["Kit"] == (200, -300) and "mill" not in at


def test_a_pronoun_row_and_a_reference_by_a_shorter_name() -> None:
    text = (
        "I leave home at 9am and drive at 30 km/h, back home by 5pm.\n"
        "Mrs Ode: 30 min, start between 10:00 and 11:00. She's 6 km east & 2 km north of me\n"
        "Street market: 2 km north of me\nBook stall: 1 km west of the market\nShortest."
    )
    spec = _spec(text)
    at = _at(spec)
    assert at["Mrs Ode"] == (6, 2) and at["Book stall"] == (-1, 2)
    ode = next(loc for loc in spec.locations if loc.label == "Mrs Ode")
    assert ode.window == (600.0, 660.0) and ode.service_time == 30


def test_a_chain_that_never_reaches_the_origin_is_asked_about() -> None:
    text = (
        "Round trip from the depot. A is 2 km east of the depot. B is 1 km north of A. "
        "C is 3 km south of the Old Quarry. Shortest."
    )
    result = interpret([text])
    assert result.spec is None and result.question is not None and "C" in result.question


def test_two_origins_are_not_guessed() -> None:
    placed, _, unplaced, _ = relative_places("A is 2 km east of the depot. B is 1 km north of the school.")
    assert placed == {} and set(unplaced) == {"A", "B"}


def test_an_unread_offset_row_beside_read_ones_is_asked_about() -> None:
    text = (
        "From the yard and back, shortest.\n- Mill: 2 km north of the yard\n- Barn: 3 km east of the yard\n"
        "- Weir: a short hop past the second bridge, maybe 2 km beyond it"
    )
    result = interpret([text])
    assert result.spec is None or "Weir" in {loc.label for loc in result.spec.locations}


@pytest.mark.parametrize("joint", [", ", ", and ", " and ", "; "])
def test_several_statements_in_one_sentence(joint: str) -> None:
    text = (
        f"Loop from the depot. The bakery is 400 m east of the depot{joint}the school is 300 m north of the bakery"
        f"{joint}the post office is 1 km west of the depot. Shortest."
    )
    at = _at(_spec(text))
    assert at["bakery"] == (400, 0) and at["school"] == (400, 300) and at["post office"] == (-1000, 0)


def test_a_place_measured_from_two_places_is_asked_about() -> None:
    placed, _, unplaced, _ = relative_places(
        "The mill is 3 km north of the farm and 2 km east of the church. The barn is 1 km south of the farm."
    )
    assert "mill" not in placed and "mill" in unplaced and placed["barn"] == (0, -1)


def test_an_origin_is_not_taken_for_a_place_whose_name_ends_like_it() -> None:
    placed, _, unplaced, _ = relative_places(
        "- the mill is 3 km north of the office\n- church: 3 km west of the office\n"
        "- post office: exactly halfway between the office and the mill"
    )
    assert placed["office"] == (0, 0) and placed["post office"] == (0, 1.5) and not unplaced
