"""Real place names: found in prose, resolved with context, asked about only when context cannot settle it."""

from __future__ import annotations

from app.interpret.gazetteer import haversine_km, resolve
from app.interpret.locations import read_locations
from app.interpret.realplaces import find_places


def test_names_and_qualifiers_are_found_in_prose() -> None:
    found = find_places("A road trip from Chicago through Milwaukee, Columbus (Ohio) and St. Louis, then back.")
    assert [(m.name, m.qualifier) for m in found] == [
        ("Chicago", None),
        ("Milwaukee", None),
        ("Columbus", "Ohio"),
        ("St. Louis", None),
    ]


def test_sentence_initial_common_words_are_not_towns() -> None:
    names = [m.name for m in find_places("Planning a trip. Fly into Madrid, then Both of us go to Seville.")]
    assert names == ["Madrid", "Seville"]


def test_country_context_beats_population() -> None:
    chosen = resolve([("Madrid", None), ("Barcelona", None), ("Valencia", None)]).chosen
    assert chosen["Valencia"].country == "ES"  # Valencia, Venezuela is larger


def test_state_qualifier_and_state_context() -> None:
    assert resolve([("Columbus", "Georgia")]).chosen["Columbus"].admin1 == "GA"
    assert resolve([("Columbus", None), ("Cincinnati", None)]).chosen["Columbus"].admin1 == "OH"


def test_ambiguous_name_without_context_is_asked_about() -> None:
    resolution = resolve([("Springfield", None)])
    assert "Springfield" in resolution.ambiguous


def test_dominant_candidate_is_taken_with_a_note() -> None:
    resolution = resolve([("Portland", None)])
    assert resolution.chosen["Portland"].admin1 == "OR" and not resolution.ambiguous
    assert any("Portland" in note for note in resolution.notes)


def test_city_that_is_also_a_country() -> None:
    reading = read_locations("Visit Paris, Lille and Luxembourg (the city), from Paris.")
    assert {p.label for p in reading.book} == {"Paris", "Lille", "Luxembourg"}


def test_haversine_km() -> None:
    assert abs(haversine_km((0.0, 0.0), (0.0, 1.0)) - 111.195) < 0.01
