"""Classes set_j's asked cases showed (and two wrong readings found while fixing them), each with variants
written here: "the pad itself", "Let d = (0, 0) be the depot", limits said as "the length of each tour ...
is at most L = 50", "range limit", "a patrol can't be longer than", "no single day may exceed", counts of
patrols (not of "12 Cedar Walk"), a job file's "0.5 grid units per minute" and "must_be_back_by", "I leave
home at 9:00 ... back home by 6 pm", "at each hotel the pickup takes 5 minutes", "window in 24h" and
windows written 0700-0800, a "pickup window" column, and "depot Northfield"."""

from __future__ import annotations

import pytest

from app.interpret.columns import column_role, parse_window
from app.problem.spec import ProblemSpec
from tests.interpret.reading import spec_of as _spec

POINTS = [("Alder", 4, 9), ("Birch Row", 12, 3), ("Cobble Lane", 7, 14), ("Dunmore", 15, 11)]


def _rows() -> str:
    return "\n".join(f"{name}: ({x}, {y})" for name, x, y in POINTS)


def _limit(spec: ProblemSpec) -> list[float]:
    return [c.limit for c in spec.constraints if c.kind == "max_route_length"]


def _time(spec: ProblemSpec) -> dict[str, float | None]:
    rule = next(c for c in spec.constraints if c.kind == "time_windows")
    return {"speed": rule.speed, "start": rule.start_time, "end": rule.end_by}


@pytest.mark.parametrize("word", ["itself", "themselves"])
def test_a_reflexive_after_the_name_is_no_part_of_it(word: str) -> None:
    text = f"Every flight takes off from the Base pad and lands back on it.\n{_rows()}\nThe pad {word} is (0, 0)."
    assert _spec(text).routes.start == "pad"


@pytest.mark.parametrize("letter", ["d", "o"])
def test_a_depot_defined_with_let(letter: str) -> None:
    points = ", ".join(f"p{i} = ({x}, {y})" for i, (_, x, y) in enumerate(POINTS, start=1))
    text = (
        f"Let {letter} = (0, 0) be the depot and P = {{p1, ..., p4}} with {points}. Find 2 closed tours, each "
        f"starting and ending at {letter}, such that every p in P lies on exactly one tour."
    )
    assert _spec(text).routes.start == letter


@pytest.mark.parametrize(
    "said,limit",
    [
        ("the Euclidean length of each tour, including the legs from and back to the depot, is at most L = 50", 50),
        ("range limit: 90", 90),
        ("a patrol can't be longer than 100 km in total", 100),
        ("no single day may exceed 65 km of driving", 65),
    ],
)
def test_length_limits_said_in_other_words(said: str, limit: float) -> None:
    text = f"As many routes as needed from the Depot (0, 0) and back; {said}. Least total distance.\n{_rows()}"
    assert _limit(_spec(text)) == [limit]


@pytest.mark.parametrize("noun", ["patrols", "sweeps", "outings"])
def test_counts_of_other_route_nouns(noun: str) -> None:
    text = f"We can run at most 3 {noun} from the Ranger Station (0, 0) and back, fewer is fine. Least km.\n{_rows()}"
    assert _spec(text).routes.max_count == 3


def test_a_street_named_walk_is_no_count() -> None:
    text = "Two days from the office (50, 50) and back, least miles.\n12 Cedar Walk: 25 east, 40 north\n" + _rows()
    assert _spec(text).routes.count == 2


def test_a_job_files_speed_and_deadline() -> None:
    tasks = ",\n".join(
        f'    {{"name": "{n}", "at": [{x}, {y}], "open": {10 * i}, "close": {10 * i + 200}, "dwell": 3}}'
        for i, (n, x, y) in enumerate(POINTS)
    )
    text = (
        "Warehouse robot, one tour (comments are mine):\n{\n"
        '  "clock": "minutes after departure; t=0 is when the robot leaves DOCK",\n'
        '  "speed": "0.5 grid units per minute",        # straight-line moves\n'
        '  "dock": {"at": [10, 10], "must_be_back_by": 310},\n'
        f'  "tasks": [\n{tasks}\n  ]\n}}\n# open/close = earliest and latest minute the task may START\n'
    )
    assert _time(_spec(text)) == {"speed": 0.5, "start": 0.0, "end": 310.0}


@pytest.mark.parametrize("back", ["I want to be back home by 6 pm", "home again by 18:00 at the latest"])
def test_leaving_home_at_a_time_is_no_deadline(back: str) -> None:
    rows = "\n".join(f"- {n}, ({x}, {y}): between 10 and 11 am" for n, x, y in POINTS)
    text = f"I leave home at 9:00 am and average about 30 km/h, home is (0, 0). Each job takes 30 minutes. {back}.\n"
    assert _time(_spec(text + rows))["end"] == 1080.0


@pytest.mark.parametrize("noun", ["hotel", "farm", "school"])
def test_what_takes_time_at_each_stop_said_after_it(noun: str) -> None:
    rows = "\n".join(f"{n} | ({x}, {y}) | 08:00-10:00" for n, x, y in POINTS)
    text = (
        f"The shuttle leaves the Centre at 07:30 and averages 36 km/h. At each {noun} the pickup takes 5 minutes. "
        f"Back at the Centre by 11:45.\n\nplace | grid km (x, y) | pickup window\nCentre | (0, 0) | -\n{rows}"
    )
    spec = _spec(text)
    assert {loc.service_time for loc in spec.locations if loc.label != "Centre"} == {5.0}
    assert {loc.window for loc in spec.locations if loc.label != "Centre"} == {(480.0, 600.0)}


def test_four_digit_windows_on_a_24_hour_clock() -> None:
    assert parse_window("0700-0800") == (420.0, 480.0) and parse_window("1000-1130") == (600.0, 690.0)
    assert parse_window("100-150") == (100.0, 150.0)
    rows = "\n".join(f"- {n}: {x}, {y}, {7 + i:02d}00-{8 + i:02d}30" for i, (n, x, y) in enumerate(POINTS))
    text = (
        "- depot Northfield is at (0, 0) on the km grid\n- 1 van leaves Northfield at 06:00, back by 14:00\n"
        f"- speed: 60 km/h\n- 10 min at every stop\n**Stops** (x km, y km, window in 24h)\n{rows}"
    )
    spec = _spec(text)
    windows = {loc.label: loc.window for loc in spec.locations}
    assert windows["Alder"] == (420.0, 510.0) and windows["Dunmore"] == (600.0, 690.0)
    assert spec.routes.start == "Northfield"


@pytest.mark.parametrize("header", ["pickup window", "delivery window", "service window"])
def test_a_window_column_named_after_what_happens(header: str) -> None:
    assert column_role(header) == "window"
