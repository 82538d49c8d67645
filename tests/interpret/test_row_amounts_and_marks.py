"""Rows that say a place's amount before its position in the request's own unit ("Aunty Grace: 3 bouquets,
(2, 1.5)"), positions marked with arrows ("2.0→ 1.5↑"), positions measured from a place the legend names
("Positions are from the shop in km"), YAML records whose position is "grid: 14/3", and "separate address"
as a description rather than a rule. Each is checked on generated variants, not on one sentence."""

from __future__ import annotations

import random
import re

import pytest

from app.interpret.builtin import interpret
from app.problem.spec import Location, ProblemSpec
from tests.interpret.reading import labels_of, spec_of

_NAMES = ["Aunty Grace", "Mrs Lindqvist", "Rosa", "Priory Road flats", "Dr Bello", "The Old Forge", "Kiosk 4"]


def _by_label(spec: ProblemSpec) -> dict[str, Location]:
    """Places by label, a leading "the" not distinguishing them (as the scorer reads labels)."""
    return {re.sub(r"^the\s+", "", loc.label, flags=re.IGNORECASE): loc for loc in spec.locations}


def _bare(name: str) -> str:
    return re.sub(r"^the\s+", "", name, flags=re.IGNORECASE)


_UNITS = [("bouquets", "bouquet"), ("hampers", "hamper"), ("trays", "tray"), ("sacks", "sack")]
_VERBS = ["fits", "holds", "carries", "takes"]


def _rows(seed: int) -> tuple[list[tuple[str, int, float, float]], str, str, str]:
    rng = random.Random(seed)
    plural, single = rng.choice(_UNITS)
    names = rng.sample(_NAMES, 5)
    rows = [(n, rng.randint(1, 4), rng.randint(-40, 40) / 10, rng.randint(-40, 40) / 10) for n in names]
    return rows, plural, single, rng.choice(_VERBS)


@pytest.mark.parametrize("seed", range(6))
def test_an_amount_before_the_pair_in_the_texts_unit_is_the_demand(seed: int) -> None:
    rows, plural, single, verb = _rows(seed)
    lines = [f"{n}: {q} {single if q == 1 else plural}, ({x}, {y})" for n, q, x, y in rows]
    text = f"Two cars leave the shop (0,0) and come back to it. Each car {verb} 10 {plural}.\n\n" + "\n".join(lines)
    spec = spec_of(text)
    by_label = _by_label(spec)
    assert set(by_label) == {"shop", *(_bare(n) for n, *_ in rows)}
    for name, quantity, x, y in rows:
        assert (by_label[_bare(name)].x, by_label[_bare(name)].y, by_label[_bare(name)].demand) == (x, y, quantity)


@pytest.mark.parametrize("seed", range(4))
def test_arrow_marked_pairs_measured_from_the_named_shop(seed: int) -> None:
    rows, plural, single, verb = _rows(seed + 10)
    arrow = {True: ("→", "↑"), False: ("←", "↓")}
    lines = []
    for name, quantity, x, y in rows:
        east, north = arrow[x >= 0][0], arrow[y >= 0][1]
        lines.append(f"{name} (separate address!): {quantity} {plural}, {abs(x)}{east} {abs(y)}{north}")
    text = (
        f"Both vans leave the shop and come back to the shop. Each {verb} 12 {plural}. "
        "Positions are from the shop in km.\n\n" + "\n".join(lines)
    )
    spec = spec_of(text)
    by_label = _by_label(spec)
    assert (by_label["shop"].x, by_label["shop"].y) == (0.0, 0.0)
    for name, quantity, x, y in rows:
        assert (by_label[_bare(name)].x, by_label[_bare(name)].y, by_label[_bare(name)].demand) == (x, y, quantity)


def test_a_lone_arrow_is_an_order_not_a_position() -> None:
    text = "Depot (0, 0). A (3, 4), B (6, 1), C (2, 7). Route: Depot → A → B → C, back to the depot."
    assert labels_of(spec_of(text)) == {"Depot", "A", "B", "C"}


@pytest.mark.parametrize("key", ["grid", "position", "xy", "pos"])
def test_yaml_records_with_a_slash_pair_under_a_position_key(key: str) -> None:
    rng = random.Random(key)
    drops = [(f"Client {c}", rng.randint(0, 20), rng.randint(0, 20)) for c in "PQRS"]
    body = "\n".join(f"  - name: {n}\n    {key}: {x}/{y}\n    note: ring twice" for n, x, y in drops)
    text = (
        "Deliveries today, out of the shop and back to the shop, shortest total distance please.\n\n"
        f"shop:\n  {key}: 10/10\ndrops:\n{body}\n"
    )
    spec = spec_of(text)
    by_label = _by_label(spec)
    assert (by_label["shop"].x, by_label["shop"].y) == (10, 10)
    for name, x, y in drops:
        assert (by_label[_bare(name)].x, by_label[_bare(name)].y) == (x, y)


def test_a_slash_under_a_date_key_is_no_position() -> None:
    text = (
        "Round trip from the depot, please.\n\nstops:\n  - name: Alder\n    date: 10/12\n  - name: Birch\n"
        "    date: 11/12\n  - name: Cedar\n    date: 12/12\n"
    )
    result = interpret([text])
    assert result.spec is None  # no positions given: asked, never placed at (10, 12)
