"""Writers who use decimal commas ("max. 3,8 km", "(-4 ; -0,5)"), abbreviate ("max. 12 kegs"), align an
amount column before the coordinates ("Kiosk am See   2 kegs  (-3|-4)") or end a day where they "reach" the
next hotel. Each was a wrong answer in set_m's first run; each is checked here on generated variants."""

from __future__ import annotations

import random

import pytest

from tests.interpret.reading import spec_of


def _limit(spec: object) -> float | None:
    for constraint in spec.constraints:  # type: ignore[attr-defined]
        if constraint.kind == "max_route_length":
            return float(constraint.limit)
    return None


@pytest.mark.parametrize("seed", range(6))
def test_a_limit_with_a_decimal_comma_is_read_whole(seed: int) -> None:
    rng = random.Random(seed)
    whole, tenth = rng.randint(2, 9), rng.randint(1, 9)
    said = rng.choice(["max. {w},{t} km", "höchstens {w},{t} km", "at most {w},{t} km", "no more than {w},{t} km"])
    said = said.format(w=whole, t=tenth)
    text = (
        f"Tours from the Vereinsheim (0, 0) and back, every tour {said} long, as many tours as needed.\n"
        "Bank 1 (0.4, 0.6)\nBank 2 (0.9, 0.2)\nBank 3 (1.1, -0.5)\nBank 4 (-0.6, -0.7)"
    )
    assert _limit(spec_of(text)) == pytest.approx(whole + tenth / 10)


@pytest.mark.parametrize("seed", range(5))
def test_pairs_with_semicolons_and_decimal_commas(seed: int) -> None:
    rng = random.Random(seed)
    points = [(rng.randint(-40, 40) / 2, rng.randint(-40, 40) / 2) for _ in range(5)]

    def said(v: float) -> str:
        return f"{v:g}".replace(".", ",")

    rows = "\n".join(f"Sitio {chr(65 + i)}   ({said(x)} ; {said(y)})" for i, (x, y) in enumerate(points))
    spec = spec_of(f"Round trip from the hotel at (0 ; 0), minimum km.\n{rows}")
    at = {loc.label: (loc.x, loc.y) for loc in spec.locations}
    for i, point in enumerate(points):
        assert at[f"Sitio {chr(65 + i)}"] == point


@pytest.mark.parametrize("seed", range(5))
def test_an_aligned_amount_column_before_the_pair(seed: int) -> None:
    rng = random.Random(seed)
    names = rng.sample(["Gasthaus Krone", "Kiosk am See", "Hotel Post", "Weinstube", "Sportheim", "Bierbar Hopfen"], 4)
    unit = rng.choice(["kegs", "crates", "boxes"])
    rows = [(n, rng.randint(1, 6), rng.randint(-9, 9), rng.randint(-9, 9)) for n in names]
    table = "\n".join(f"#{4470 + i}  {n:<16} {q} {unit}  ({x}|{y})" for i, (n, q, x, y) in enumerate(rows))
    text = (
        f"Our Transporter takes max. 12 {unit} per trip, every trip starts and ends at the Brauerei (0|0). "
        f"Orders (order no. / customer / {unit} / position in km):\n\n{table}\n\nAs many trips as needed."
    )
    spec = spec_of(text)
    at = {loc.label: loc for loc in spec.locations}
    assert set(at) == {"Brauerei", *names}
    for name, quantity, x, y in rows:
        assert (at[name].x, at[name].y, at[name].demand) == (x, y, quantity)
    assert any(c.kind == "capacity" and c.capacity == 12 for c in spec.constraints)


@pytest.mark.parametrize("verb", ["has to reach", "will reach", "should arrive at", "gets to", "ends up at"])
def test_a_day_ends_where_it_reaches_the_next_base(verb: str) -> None:
    text = (
        "Plan 2 days for our engineer.\n"
        f"On day 1 he will start from Guest House K and in the evening he {verb} Guest House W, where he stays. "
        "On day 2 he will start from Guest House W and come back to Guest House W at the end of the day.\n"
        "Guest House K - (0, 0)\nGuest House W - (15, 6)\nSite A - (3, 2)\nSite B - (6, -3)\nSite C - (18, 2)"
    )
    spec = spec_of(text)
    each = spec.routes.each
    assert each is not None
    assert [(e.start, e.end) for e in each] == [("Guest House K", "Guest House W"), ("Guest House W", "Guest House W")]
