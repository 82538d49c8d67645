"""Real-place requests from set_g's asked cases, with variants: a closing greeting and signature are who
wrote the message ("Cheers, Gareth", "Viele Grüße / Sabine Krüger, Marketing"), a flight number is a code,
and a sentence's end stops a name ("based in Manchester. Split the cities ...")."""

from __future__ import annotations

import pytest

from app.interpret.builtin import interpret

TRIP = "Start and end is Frankfurt. We must visit München, Stuttgart, Köln, Hamburg and Berlin, each once."


@pytest.mark.parametrize(
    "sign_off",
    [
        "\n\nViele Grüße\nSabine Krüger, Marketing",
        "\nCheers, Gareth",
        " Thank you, Maria Helena",
        "\n\nKind regards,\nTomasz Wróblewski\nLogistics Coordinator",
    ],
)
def test_a_signature_is_no_town(sign_off: str) -> None:
    result = interpret([TRIP + sign_off])
    assert result.spec is not None, result.question
    assert len(result.spec.locations) == 6


def test_flight_numbers_are_codes() -> None:
    text = TRIP + " Our flight numbers are EZY2511 and FR 9043 if that matters."
    result = interpret([text])
    assert result.spec is not None, result.question


def test_a_sentence_end_stops_a_name() -> None:
    text = (
        "I'm a sales rep based in Manchester. Split the cities over two days, each day from and back to "
        "Manchester: Leeds, Sheffield, Liverpool, York."
    )
    result = interpret([text])
    assert result.spec is not None, result.question
    assert "Split" not in {loc.label for loc in result.spec.locations}


def test_a_signature_that_names_a_town_is_not_visited() -> None:
    """ "Kind regards, Gord & Linda": Linda is also a town the gazetteer knows; a signature names no stop."""
    result = interpret([TRIP + "\n\nKind regards,\nGord & Linda"])
    assert result.spec is not None, result.question
    assert "Linda" not in {loc.label for loc in result.spec.locations}


@pytest.mark.parametrize("leave", ["our flight home leaves from Milan", "we fly home from Milan"])
def test_the_flight_home_ends_the_trip(leave: str) -> None:
    text = f"We land in Rome on 14 May and {leave} on the 28th. In between: Florence, Pisa, Bologna, Venice."
    result = interpret([text])
    assert result.spec is not None, result.question
    assert (result.spec.routes.start, result.spec.routes.end) == ("Rome", "Milan")


@pytest.mark.parametrize(
    "sign_off", ["\nDanke und Gruß, Florian (Tel. 0171 2233445)", "\nWarmly,\nBarbara", "\nPozdrawiam, Kasia"]
)
def test_more_sign_offs(sign_off: str) -> None:
    result = interpret([TRIP + sign_off])
    assert result.spec is not None, result.question
    assert len(result.spec.locations) == 6
