"""Numbers in words and digits, and the units and times people write."""

from __future__ import annotations

import pytest

from app.interpret.numbers import digitize, parse_number, words_value
from app.interpret.units import clock_minutes, duration_minutes, time_value


@pytest.mark.parametrize(
    ("text", "expected"),
    [("eleven", 11), ("twenty-one", 21), ("one hundred and five", 105), ("fourteen", 14), ("zwei", 2)],
)
def test_words_value_reads_number_words(text: str, expected: int) -> None:
    assert words_value(text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("visit all fourteen of my clients", "visit all 14 of my clients"),
        ("Two-day trip", "2-day trip"),
        ("on the second day", "on the day 2"),
        ("the 3rd van", "the van 3"),
        ("both trucks get used", "2 trucks get used"),
        ("a one-way trip", "a one-way trip"),
        ("C first, then E", "C first, then E"),
        ("someone is done", "someone is done"),
    ],
)
def test_digitize_rewrites_numbers_and_ordinals_only(text: str, expected: str) -> None:
    assert digitize(text) == expected


def test_parse_number_takes_the_first_number() -> None:
    assert parse_number("about 12.5 km") == 12.5
    assert parse_number("no digits") is None


@pytest.mark.parametrize(
    ("text", "minutes"),
    [("9:30", 570), ("2 pm", 840), ("14h30", 870), ("noon", 720), ("12am", 0), ("9.30", 570), ("8:00", 480)],
)
def test_clock_minutes(text: str, minutes: float) -> None:
    assert clock_minutes(text) == minutes


@pytest.mark.parametrize(("text", "minutes"), [("10 min", 10), ("1.5 hours", 90), ("1h30", 90), ("45", 45)])
def test_duration_minutes(text: str, minutes: float) -> None:
    assert duration_minutes(text) == minutes


def test_time_value_reads_clock_or_minutes_after_departure() -> None:
    assert time_value("10:00") == 600
    assert time_value("30") == 30
