"""An aligned table whose name column holds a number ("J-101   Holloway Rd 88   1200   5400" among rows of
two coordinates) read the 88 as x and 1200 as y; a job column names each row by its job; "(Service Centre =
0, 0)" under the table is the Service Centre, and "based at the Service Centre. Each one ..." names it."""

from __future__ import annotations

import random

import pytest

from tests.interpret.reading import spec_of

_SITES = ["Holloway Rd 88", "Unit 4B Brent Pk", "St. Ann's Clinic", "Gate 12 Freight", "Marsh Farm", "Cedar Lodge"]


@pytest.mark.parametrize("seed", range(4))
def test_a_number_in_the_name_column_is_the_name(seed: int) -> None:
    rng = random.Random(seed)
    rows = [
        (f"J-{101 + i}", site, rng.randint(-60, 60) * 100, rng.randint(-60, 60) * 100) for i, site in enumerate(_SITES)
    ]
    table = "\n".join(f"{job:<8}{site:<22}{x:>6}    {y:>6}" for job, site, x, y in rows)
    text = (
        "Three technicians, all based at the Service Centre. Each one drives a loop from the Service Centre and back. "
        f"Positions in metres:\n\njob     site                  E (m)     N (m)\n{table}\n(Service Centre = 0, 0)\n"
    )
    spec = spec_of(text)
    at = {loc.label: (loc.x, loc.y) for loc in spec.locations}
    assert at == {"Service Centre": (0, 0), **{job: (x, y) for job, _, x, y in rows}}
    assert spec.routes.start == "Service Centre"


def test_rows_of_x_y_and_an_amount_keep_their_amount() -> None:
    text = "Depot 0 0\nAdams 12 68 3\nBaker 40 22 5\nCole 31 7 2\nOne van carries 10, from the Depot and back."
    spec = spec_of(text)
    assert {loc.label: loc.demand for loc in spec.locations if loc.label != "Depot"} == {
        "Adams": 3,
        "Baker": 5,
        "Cole": 2,
    }
