"""Classes set_f's asked cases showed, with variants: a row that says what a place needs before its
position ("Village Ada - needs 3500 L - at 6,8", "shop3 needs 2 boxes, at (8, 25)"); weekday and month
abbreviations are no towns ("Mon + Tue"); "those two days" refers to some days and counts none; "we change
to Casa Azul" names a base; "launch pad = Pad" names the place Pad; "where every trip starts" after a place
makes it the depot; tankers are vehicles."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret


@pytest.mark.parametrize(
    "rows",
    [
        "Borehole - 0,0\nVillage Ada - needs 3500 L - at 6,8\nVillage Bo - needs 4000 L - at -5,9\n"
        "Village Cy - needs 2500 L - at 10,-2",
        "Borehole (0, 0)\n- Village Ada needs 3500 litres, at (6, 8)\n- Village Bo needs 4000 litres, at (-5, 9)\n"
        "- Village Cy needs 2500 litres, at (10, -2)",
    ],
)
def test_a_row_that_says_what_it_needs_before_its_position(rows: str) -> None:
    text = (
        "At most three tankers today, one trip each. A tanker carries 10 000 litres and fills up at the Borehole, "
        f"where every trip starts and ends.\n\n{rows}\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.start == "Borehole" and result.spec.routes.max_count == 3
    demand = {loc.label: loc.demand for loc in result.spec.locations if loc.label != "Borehole"}
    assert demand == {"Village Ada": 3500, "Village Bo": 4000, "Village Cy": 2500}


@pytest.mark.parametrize("days", ["(Mon + Tue)", "on Sat and Sun", "in May and June, one day each"])
def test_calendar_words_are_no_towns(days: str) -> None:
    text = (
        f"I'm based in Orlando and will do two day trips {days}, back in Orlando each night. Customers in: "
        "Miami, Tampa, Jacksonville, Gainesville - one visit each."
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert {loc.label for loc in result.spec.locations} == {"Orlando", "Miami", "Tampa", "Jacksonville", "Gainesville"}


@pytest.mark.parametrize(
    "days",
    [
        "Thursday we start and finish at Hostal Mar. Friday and Saturday we change to Casa Azul, so those two days "
        "we go out from Casa Azul and back.",
        "Day 1 at Hostal Mar. Days 2 and 3 we switch to Casa Azul; these 2 days start and end at Casa Azul.",
    ],
)
def test_some_of_the_days_are_not_their_count(days: str) -> None:
    text = (
        f"Three days in the city. {days} Every place once, every day at least one.\n\n"
        "Hostal Mar 2 3\nCasa Azul 9 8\nMercado 4 6\nCatedral 6 4\nMuseo 1 1\nPlaya 3 12\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.each is not None
    assert [ends.start for ends in result.spec.routes.each] == ["Hostal Mar", "Casa Azul", "Casa Azul"]


@pytest.mark.parametrize("row", ["* launch pad = Pad, at (50, 50)", "* take-off point: Pad (50, 50)"])
def test_a_described_base_named_after_an_equals_sign(row: str) -> None:
    text = f"drone notes\n{row}\n* one sortie can fly 60 units max\ntargets:\nT1 (58, 66)   T2 (70, 55)   T3 (66, 38)\n"
    result = interpret([text])
    assert result.spec is not None, result.question
    assert result.spec.routes.start == "Pad"


def test_a_plan_for_a_weekday_is_no_rule_about_a_place() -> None:
    text = (
        "Hi all, food bank collections for Friday.\n\nOur van fits 12 crates. It starts at the Food Bank and "
        "comes back to unload, as many trips as it takes.\n\n| point | crates | where |\n|---|---|---|\n"
        "| Church | 4 | (3, 9) |\n| School | 3 | (11, 6) |\n| Mosque | 4 | (5, 13) |\n| Food Bank | - | (6, 6) |\n"
    )
    result = interpret([text])
    assert result.spec is not None, result.question
