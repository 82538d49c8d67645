"""Damaged texts either read or raise InstanceError, never IndexError, KeyError or a ValidationError.

The readers are called directly, without parse_instance's last-resort guard, so a bug shows here.
"""

from __future__ import annotations

from collections.abc import Callable

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.problem.instances import InstanceError
from app.problem.instances.solomon import parse_solomon
from app.problem.instances.tsplib import parse_tsplib
from app.problem.instances.vrplib import parse_vrplib
from app.problem.spec import ProblemSpec
from tests.problem.helpers import data

READERS: dict[str, tuple[Callable[[str], ProblemSpec], list[str]]] = {
    "tsplib": (parse_tsplib, ["tiny.tsp", "tiny_upper_row.tsp", "gr17.tsp", "ulysses16.tsp"]),
    "vrplib": (parse_vrplib, ["tiny_multi_depot.vrp", "A-n32-k5.vrp"]),
    "solomon": (parse_solomon, ["tiny.txt"]),
}
TOKENS = st.sampled_from(
    [
        "",
        "-1",
        "0",
        "1",
        "-3",
        "2.5",
        "1e400",
        "nan",
        "abc",
        ":",
        "EOF",
        "DIMENSION : 2",
        "NODE_COORD_SECTION",
        "DEPOT_SECTION",
        "EDGE_WEIGHT_SECTION",
        "VEHICLE",
        "CUSTOMER",
        "EDGE_WEIGHT_TYPE : GEO",
        "EDGE_WEIGHT_FORMAT : FULL_MATRIX",
        "TYPE : ATSP",
        "9" * 30,
        "9" * 250,
    ]
)


@st.composite
def damaged(draw: st.DrawFn, lines: list[str]) -> str:
    """The lines with a few deleted, duplicated, swapped, cut or overwritten."""
    out = list(lines)
    for _ in range(draw(st.integers(1, 4))):
        if not out:
            break
        at = draw(st.integers(0, len(out) - 1))
        action = draw(st.sampled_from(["delete", "duplicate", "swap", "cut", "token", "insert"]))
        if action == "delete":
            del out[at]
        elif action == "duplicate":
            out.insert(at, out[at])
        elif action == "swap":
            other = draw(st.integers(0, len(out) - 1))
            out[at], out[other] = out[other], out[at]
        elif action == "cut":
            out = out[:at] + [out[at][: draw(st.integers(0, len(out[at])))]]
        elif action == "token":
            words = out[at].split() or [""]
            words[draw(st.integers(0, len(words) - 1))] = draw(TOKENS)
            out[at] = " ".join(words)
        else:
            out.insert(at, draw(TOKENS))
    return "\n".join(out)


def _reads_or_explains(reader: Callable[[str], ProblemSpec], text: str) -> None:
    try:
        reader(text)
    except InstanceError as exc:
        assert exc.line is None or exc.line >= 1
        assert str(exc)


@pytest.mark.parametrize("fmt", READERS)
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.data())
def test_damaged_files_raise_only_instance_errors(fmt: str, seed: st.DataObject) -> None:
    reader, names = READERS[fmt]
    lines = data(seed.draw(st.sampled_from(names))).splitlines()
    _reads_or_explains(reader, seed.draw(damaged(lines)))


@pytest.mark.parametrize("fmt", READERS)
@settings(max_examples=100, deadline=None)
@given(text=st.text(max_size=300))
def test_arbitrary_text_raises_only_instance_errors(fmt: str, text: str) -> None:
    _reads_or_explains(READERS[fmt][0], text)
