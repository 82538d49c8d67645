"""Readings set_e showed wrong, each as a class with variants: a weekday and a slash date is a date, not a
place; "done once, by one van" is a count, not a deadline; a column the text says to ignore is ignored;
capitalised words before a noun belong to the name ("Old Town Hall"); "Tuesday (day 1)" is day 1 and "I move
to Camp Beta" names that day's base."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret

ROWS = "depot: Yard (50, 50)\njobs:\n  - Mill: 62, 81\n  - Forge: 18, 64\n  - Quay: 83, 33\n  - Barn: 35, 12\n"


@pytest.mark.parametrize(
    "subject", ["Subject: Thursday 6/6 - van plan", "Re: plan for Mon 3/11", "Wednesday 14/2 rounds", "March 4/5 list"]
)
def test_a_weekday_or_month_before_a_slash_pair_is_a_date(subject: str) -> None:
    result = interpret([f"{subject}\n\nTwo vans from the Yard and back, every job once.\n{ROWS}"])
    assert result.spec is not None, result.question
    assert {loc.label for loc in result.spec.locations} == {"Yard", "Mill", "Forge", "Quay", "Barn"}


@pytest.mark.parametrize(
    "sentence",
    [
        "Each job below is done once, by one van.",
        "Every stop is handled by 1 driver only.",
        "The whole round is done by 2 vans.",
    ],
)
def test_by_a_count_of_vans_is_no_deadline(sentence: str) -> None:
    result = interpret([f"Two vans leave from the Yard and come back. {sentence}\n{ROWS}"])
    assert result.spec is not None, result.question
    assert not any(c.kind == "time_windows" for c in result.spec.constraints)


TABLE = (
    "| # | place | x | y | {col} |\n|---|---|---|---|---|\n| 0 | Casa | 3.2 | 4.1 | - |\n"
    "| 1 | Light | 0.4 | 9.8 | 10-18 |\n| 2 | Harbour | 1.5 | 7.9 | all day |\n| 3 | Chapel | 6.8 | 8.6 | 9-12 |\n"
)


@pytest.mark.parametrize(
    ("col", "sentence"),
    [
        ("hours", "The hours column is just for us, ignore it."),
        ("opening", "Ignore the opening column."),
        ("times", "The 'times' column is for reference only and not used."),
        ("window", "Please disregard the window column."),
    ],
)
def test_a_column_the_text_says_to_ignore_is_not_read(col: str, sentence: str) -> None:
    text = f"Start and end at Casa, see every place once, shortest walk. {sentence}\n\n{TABLE.format(col=col)}"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert all(not loc.window for loc in result.spec.locations)
    assert not any(c.kind == "time_windows" for c in result.spec.constraints)


def test_a_column_not_said_to_be_ignored_is_still_read() -> None:
    text = "Start and end at Casa, see every place once. We walk 1 unit a minute.\n\n" + TABLE.format(col="hours")
    result = interpret([text])
    assert result.spec is None or any(c.kind == "time_windows" for c in result.spec.constraints)


@pytest.mark.parametrize("name", ["Old Town Hall", "Great North Site", "Little Shop", "Upper Village"])
def test_capitalised_words_before_a_noun_belong_to_the_name(name: str) -> None:
    text = f"Start and end at the Inn (0, 0). Visit Cathedral (30, 55), {name} (40, 35), Zoo (90, 12), Fort (5, 30)."
    result = interpret([text])
    assert result.spec is not None, result.question
    assert name in {loc.label for loc in result.spec.locations}


@pytest.mark.parametrize(
    "days",
    [
        "Tuesday (day 1) I'm based at the Field Station; Wednesday (day 2) I move to Camp Beta.",
        "Monday [day 1]: Field Station. Tuesday [day 2]: Camp Beta.",
        "Day 1 I stay at the Field Station, day 2 I'm moving to Camp Beta.",
    ],
)
def test_each_days_base_said_with_its_number_or_a_move(days: str) -> None:
    text = (
        f"Fieldwork. {days} Each day out from that day's base and back. All traps once, one per day at least.\n\n"
        "Field Station: 12, 40\nCamp Beta: 60, 35\nT1: 20, 55\nT2: 5, 22\nT3: 48, 50\nT4: 70, 15\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    routes = result.spec.routes
    assert routes.each is not None
    assert [ends.start for ends in routes.each] == ["Field Station", "Camp Beta"]


@pytest.mark.parametrize(
    "days",
    [
        "Saturday we're based at the Field Station. Saturday night we move to Camp Beta, and on Sunday we loop "
        "from Camp Beta and back.",
        "Day 1 from the Field Station and back. Day 1 evening we relocate to Camp Beta; day 2 starts there.",
    ],
)
def test_the_night_of_a_day_moves_the_base_of_the_next(days: str) -> None:
    text = (
        f"Two days. {days} All traps once, something each day.\n\n"
        "Field Station: 12, 40\nCamp Beta: 60, 35\nT1: 20, 55\nT2: 5, 22\nT3: 48, 50\nT4: 70, 15\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.each is not None
    assert [ends.start for ends in result.spec.routes.each] == ["Field Station", "Camp Beta"]


def test_two_bases_said_for_one_day_are_asked_about() -> None:
    text = (
        "Two days. Day 1 we're based at the Field Station. Day 1 we stay at Camp Beta. Day 2 from Camp Beta. "
        "All traps once.\n\nField Station: 12, 40\nCamp Beta: 60, 35\nT1: 20, 55\nT2: 5, 22\nT3: 48, 50\n"
    )
    result = interpret([text])
    assert result.spec is None
    assert result.question is not None and "Field Station" in result.question and "Camp Beta" in result.question
