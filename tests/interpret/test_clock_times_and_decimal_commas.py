"""Every clock time of a timed plan is in the spec, or the request is asked about; decimal commas in
bracketed pairs and in semicolon or tab sheets are read as decimals, never as two coordinates."""

from __future__ import annotations

import itertools

import pytest

from app.interpret.accounting import unplaced_pairs
from app.interpret.builtin import interpret
from app.interpret.locations import read_locations
from app.problem.spec import ProblemSpec

PLACES = "\n\nHQ 10,10\nMill 14,20\nFarm 3,16\nDock 18,8\nSchool 6,4\n"
TIMED = "I leave HQ at 8:30 and drive at 30 km/h; each stop takes 10 minutes. I must be back at HQ by 13:00. "
UNREAD_WINDOWS = [
    "The Mill people usually head off around 9:45, I think.",
    "Farm: come round sometime 10:30 to 11:15am if you can, that's when they're in.",
    "Dock closes its gate at 10am, so I have to be there earlier.",
    "School wants me after lunch, around 1:15pm or so.",
]


@pytest.mark.parametrize("sentence", UNREAD_WINDOWS)
def test_a_clock_time_no_reader_took_is_asked_about_not_dropped(sentence: str) -> None:
    result = interpret([TIMED + sentence + PLACES])
    assert result.spec is None, "a window said in words no reader took must not be planned without"
    assert result.question is not None and sentence.split()[0] in result.question


def test_clock_times_the_spec_holds_are_not_asked_about() -> None:
    text = TIMED + "Mill is open 9:00-9:45. Farm is open 10:30-11:15." + PLACES
    result = interpret([text])
    assert result.spec is not None, result.question
    windows = {loc.label: loc.window for loc in result.spec.locations if loc.window is not None}
    assert windows["Mill"] == (540.0, 585.0) and windows["Farm"] == (630.0, 675.0)


def test_without_a_speed_a_clock_time_is_context() -> None:
    text = "Tour from HQ, back to HQ; I have a meeting there at 14:00, so any order is fine." + PLACES
    result = interpret([text])
    assert result.spec is not None, result.question


@pytest.mark.parametrize(
    ("opening", "sep", "closing"), list(itertools.product(["(", "("], ["; ", " | ", ";"], [")"]))[:4]
)
def test_decimal_comma_pairs_in_brackets(opening: str, sep: str, closing: str) -> None:
    points = {"O": (5.0, 6.5), "P1": (5.5, 9.0), "P2": (8.25, 1.5), "P3": (1.0, 7.75)}
    lines = [
        f"{label} = {opening}{str(x).replace('.', ',')}{sep}{str(y).replace('.', ',')}{closing}"
        for label, (x, y) in points.items()
    ]
    book = read_locations("Start at O, visit the rest.\n" + "\n".join(lines)).book
    assert {p.label: (p.x, p.y) for p in book} == points


@pytest.mark.parametrize("delimiter", [";", "\t"])
def test_decimal_commas_in_a_semicolon_or_tab_sheet(delimiter: str) -> None:
    rows = [["Name", "Phone", "X", "Y"], ["Depot", "0711 22", "41,5", "22"], ["Baker", "0711 23", "18", "35,25"]]
    rows += [["Smith & Sons", "0711 24", "63", "12"], ["Chemist", "0711 25", "30,75", "58"]]
    text = "Round trip from Depot.\n\n" + "\n".join(delimiter.join(r) for r in rows)
    book = read_locations(text).book
    assert {p.label: (p.x, p.y) for p in book} == {
        "Depot": (41.5, 22.0),
        "Baker": (18.0, 35.25),
        "Smith & Sons": (63.0, 12.0),
        "Chemist": (30.75, 58.0),
    }


@pytest.mark.parametrize("separator", [" - ", " | ", " · ", ". "])
def test_records_run_together_on_one_line_are_each_read(separator: str) -> None:
    names = ["Standing Stones", "Old Priory", "Hill Fort", "Tithe Barn"]
    pairs = ["9.0, 9.5", "2.0, 10.0", "3.0, 7.0", "8.5, 1.0"]
    line = "The Plough is at grid 6.0, 6.0 (km). " + separator.join(
        f"{n} {p}" for n, p in zip(names, pairs, strict=True)
    )
    book = read_locations(line).book
    assert [p.label for p in book] == ["Plough", *names]


def test_a_pair_no_place_holds_is_reported_by_the_safety_net() -> None:
    text = "Loop from Base (0, 0).\nNorth (0, 9) Standing Stones 9.0, 9.5\nGroup 1: [2, 3]\nEast (7, 1) [10, 30]"
    spec = ProblemSpec.model_validate(
        {
            "locations": [
                {"label": "Base", "x": 0, "y": 0},
                {"label": "North", "x": 0, "y": 9},
                {"label": "East", "x": 7, "y": 1, "window": [10, 30]},
            ],
            "routes": {"count": 1, "start": "Base"},
        }
    )
    assert unplaced_pairs(text, spec, []) == [("9.0, 9.5", "North (0, 9) Standing Stones 9.0, 9.5")]
    assert unplaced_pairs(text, spec, [(9.0, 9.5)]) == []  # set aside: left out as asked, or corrected


@pytest.mark.parametrize("header", ["client,x_km,y_km,window,service_min", "name,x km,y km,window,service mins"])
def test_headers_with_a_unit_after_the_column_name(header: str) -> None:
    rows = ["Depot,20,20,,", "Mueller,35,42,08h00-09h00,20", "Kaya,5,38,09h30-10h30,30", "Rossi,2,8,8:00-9:15,30"]
    book = read_locations("2 vans from Depot at 07h30, 50 km/h.\n\n" + "\n".join([header, *rows])).book
    rossi = book.find("Rossi")
    assert rossi is not None and (rossi.x, rossi.y, rossi.window, rossi.service) == (2.0, 8.0, (480.0, 555.0), 30.0)
    assert all(p.demand is None for p in book)


def test_a_sheet_without_a_header_reads_no_amount_from_a_time_cell() -> None:
    rows = ["Depot,20,20,,", "Mueller,35,42,08h00-09h00,20", "Kaya,5,38,09h30-10h30,30", "Rossi,2,8,08h00-09h15,30"]
    book = read_locations("Vans from Depot.\n\n" + "\n".join(rows)).book
    assert all(p.demand is None for p in book)
