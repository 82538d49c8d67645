"""Street addresses and named places in the chat, with road tiles configured: read offline from the index
built with the tiles, said with the point taken, asked about when the index lacks one or has it twice; and
nothing of this without tiles. Through the interpreter and through a real `python -m app serve`."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from app.config import get_settings
from app.interpret.builtin import interpret
from app.interpret.street_addresses import NOTE
from app.problem.spec import Metric
from app.roads.addresses import look_up
from tests.api.conftest import serving, wait_for

ADDRESSES = ["Mannerheimintie 5", "Aleksanterinkatu 52", "Pohjoisesplanadi 33", "Kaivokatu 1", "Bulevardi 2"]
NAMED = ["the central railway station", "Ateneum", "Kluuvi shopping centre"]
REQUEST = (
    "Our van starts at Mannerheimintie 5 and delivers to Aleksanterinkatu 52, Pohjoisesplanadi 33, Kaivokatu 1, "
    "Bulevardi 2, the central railway station, Ateneum and Kluuvi shopping centre. Shortest round trip please."
)


@pytest.fixture
def tiles_configured(monkeypatch: pytest.MonkeyPatch, helsinki_tiles: Path) -> Iterator[Path]:
    monkeypatch.setenv("ROUTEWRIGHT_ROADS_TILES", str(helsinki_tiles))
    get_settings.cache_clear()
    yield helsinki_tiles
    monkeypatch.delenv("ROUTEWRIGHT_ROADS_TILES", raising=False)
    get_settings.cache_clear()


def _label(written: str) -> str:
    bare = re.sub(r"^the\s+", "", written)
    return bare[0].upper() + bare[1:]


def test_addresses_and_named_places_are_read_at_the_index_points(tiles_configured: Path) -> None:
    result = interpret([REQUEST])
    assert result.question is None and result.spec is not None, result.question
    spec = result.spec
    assert spec.metric is Metric.road  # real places inside the tiles' area go by road by default
    assert spec.routes.start == "Mannerheimintie 5"
    by_label = {loc.label: loc for loc in spec.locations}
    assert set(by_label) == {_label(w) for w in ADDRESSES + NAMED}
    for written in ADDRESSES + NAMED:
        (point,) = look_up(written, tiles_configured)
        location = by_label[_label(written)]
        assert (location.lat, location.lon) == (point.lat, point.lon)
        said = f"{_label(written)} taken as {point.describe()} ({point.lat:.4f}, {point.lon:.4f})."
        assert said in result.notes
    assert "Mannerheimintie 5 taken as Mannerheimintie 5, 00100 Helsinki (60.1694, 24.9400)." in result.notes
    assert any("Bulevardi 2 taken as Bulevardi 2-4, 00120 Helsinki" in n for n in result.notes)
    assert any("taken as Kauppakeskus Kluuvi (mall)" in n for n in result.notes)
    assert not any("geonameid" in n or "population" in n for n in result.notes)  # no town taken from them


def test_the_town_the_addresses_are_in_is_no_stop(tiles_configured: Path) -> None:
    result = interpret(["Deliveries in Helsinki: from Mannerheimintie 5, 00100 Helsinki to Kaivokatu 1 and Ateneum."])
    assert result.spec is not None, result.question
    assert [loc.label for loc in result.spec.locations] == ["Mannerheimintie 5", "Kaivokatu 1", "Ateneum"]


def test_an_address_the_map_does_not_have_is_asked_about_quoting_it(tiles_configured: Path) -> None:
    for text, quoted in (
        ("Start at Mannerheimintie 5, then Kamppi shopping centre and Ateneum.", '"Kamppi shopping centre"'),
        ("Start at Mannerheimintie 5, then Mannerheimintie 999 and Ateneum.", '"Mannerheimintie 999"'),
        ("Start at Mannerheimintie 5, then Nowherekatu 7 and Ateneum.", '"Nowherekatu 7"'),
    ):
        result = interpret([text])
        assert result.spec is None and result.question is not None
        assert quoted in result.question and "could not find" in result.question
        assert "Mannerheimintie 5 taken as" in " ".join(result.notes)  # what was found is still said


def test_a_request_about_elsewhere_is_read_as_without_tiles(
    tiles_configured: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    said = "From the yard (0, 0)... no: visit Greenway School, the Green Man pub and Grand Palm Hotel tomorrow."
    with_tiles = interpret([said])
    assert with_tiles.question is not None and "road map" not in with_tiles.question  # nothing of the map in it
    monkeypatch.delenv("ROUTEWRIGHT_ROADS_TILES")
    get_settings.cache_clear()
    assert interpret([said]) == with_tiles


@pytest.mark.parametrize(
    ("reply", "kept"),
    [
        ("skip it", []),
        ("Kamppi shopping centre: lat 60.1688, lon 24.9320", ["Kamppi shopping centre"]),
        ("sorry, I meant Kluuvi shopping centre", ["Kluuvi shopping centre"]),
    ],
)
def test_the_reply_to_the_question_is_read(tiles_configured: Path, reply: str, kept: list[str]) -> None:
    asked = "Start at Mannerheimintie 5, then Kamppi shopping centre, Kaivokatu 1 and Ateneum."
    result = interpret([asked, reply])
    assert result.question is None and result.spec is not None, result.question
    labels = [loc.label for loc in result.spec.locations]
    assert sorted(labels) == sorted(["Mannerheimintie 5", "Kaivokatu 1", "Ateneum", *kept])
    left_out = 'I left out "Kamppi shopping centre", as the road map does not say which place it is.'
    assert (left_out in result.notes) == ("Kamppi shopping centre" not in kept)
    if kept == ["Kamppi shopping centre"]:  # where the user put it, not a point of the map
        (kamppi,) = [loc for loc in result.spec.locations if loc.label == "Kamppi shopping centre"]
        assert (kamppi.lat, kamppi.lon) == (60.1688, 24.9320)


def test_an_address_at_two_places_is_asked_about_with_both(tiles_configured: Path) -> None:
    points = look_up("Keskuskatu 5", tiles_configured)
    assert len(points) == 2  # two buildings 180 m apart carry that number on the map
    result = interpret(["Start at Mannerheimintie 5 and visit Keskuskatu 5 and Ateneum."])
    assert result.spec is None and result.question is not None
    assert '"Keskuskatu 5" is at 2 different places' in result.question
    for point in points:
        assert f"({point.lat:.4f}, {point.lon:.4f})" in result.question
    (seven,) = look_up("Keskuskatu 7", tiles_configured)
    answered = interpret(["Start at Mannerheimintie 5 and visit Keskuskatu 5 and Ateneum.", "I meant Keskuskatu 7"])
    assert answered.spec is not None, answered.question
    where = {loc.label: (loc.lat, loc.lon) for loc in answered.spec.locations}
    assert set(where) == {"Mannerheimintie 5", "Ateneum", "Keskuskatu 7"} and where["Keskuskatu 7"] == (
        seven.lat,
        seven.lon,
    )


def test_town_names_still_go_through_the_gazetteer(tiles_configured: Path) -> None:
    result = interpret(["Plan a trip from Helsinki through Espoo, Vantaa and Tampere and back."])
    assert result.spec is not None
    assert [loc.label for loc in result.spec.locations] == ["Helsinki", "Espoo", "Vantaa", "Tampere"]
    assert all("Finland (population" in n for n in result.notes if "taken as" in n)
    assert result.spec.metric is Metric.haversine_km  # towns outside the tiles' area keep great circles


def test_ordinary_words_and_peoples_names_are_no_places_of_the_map(tiles_configured: Path) -> None:
    # the index has shops named 'Olivia' and 'Happy', and 'City center' for the neighbourhood Keskusta
    said = "Olivia and Happy want to see the city center on day 2: start at Kaivokatu 1, then Ateneum and Stockmann."
    result = interpret([said])
    labels = [loc.label for loc in result.spec.locations] if result.spec else []
    assert labels == ["Kaivokatu 1", "Ateneum", "Stockmann"], result.question


def test_without_tiles_addresses_are_not_read(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROUTEWRIGHT_ROADS_TILES", raising=False)
    get_settings.cache_clear()
    result = interpret([REQUEST])
    assert not any("taken as" in n and "Helsinki (" in n for n in result.notes)
    assert result.spec is None or all(loc.label not in {_label(w) for w in ADDRESSES} for loc in result.spec.locations)
    assert result.question is not None  # as before: where are these places?


def test_a_chat_of_helsinki_addresses_through_the_server(tmp_path: Path, helsinki_tiles: Path) -> None:
    env = {"ROUTEWRIGHT_ROADS_TILES": str(helsinki_tiles)}
    with serving(tmp_path / "rw.db", env=env) as server, httpx.Client(base_url=server.url, timeout=60) as client:
        posted = client.post("/api/v1/runs", json={"message": REQUEST, "options": {"time_limit_s": 3}})
        assert posted.status_code == 202, posted.text
        run = wait_for(client, posted.json()["id"], timeout=120)
        reply = client.get(f"/api/v1/conversations/{run['conversation_id']}").json()["messages"][-1]["text"]
        unknown = client.post("/api/v1/runs", json={"message": "From Mannerheimintie 5 to Kamppi shopping centre."})
        asked = wait_for(client, unknown.json()["id"])
    assert run["status"] == "succeeded", run
    assert run["problem"]["metric"] == "road"
    (route,) = run["best"]["routes"]
    assert route["stops"][0] == route["stops"][-1] == "Mannerheimintie 5"
    assert sorted(route["stops"][1:-1]) == sorted(_label(w) for w in ADDRESSES[1:] + NAMED)
    where = {loc["label"]: (loc["lat"], loc["lon"]) for loc in run["problem"]["locations"]}
    for written in ADDRESSES + NAMED:
        (point,) = look_up(written, helsinki_tiles)
        assert where[_label(written)] == (point.lat, point.lon)  # the stops sit at the index's points
        said = f"{_label(written)} taken as {point.describe()} ({point.lat:.4f}, {point.lon:.4f})."
        assert said in run["notes"] and said in reply  # the stored reading and the answer's text
    assert asked["status"] == "needs_input"
    assert '"Kamppi shopping centre"' in asked["question"] and "could not find" in asked["question"]


def test_a_place_taken_from_the_index_is_marked_so() -> None:
    assert NOTE and not NOTE.startswith("geonameid")  # fresh.py tells gazetteer-only requests by that prefix


def test_a_follow_up_adds_a_place_of_the_map(tiles_configured: Path) -> None:
    first = "Start at Mannerheimintie 5, then Kaivokatu 1 and Ateneum."
    planned = interpret([first])
    assert planned.spec is not None
    added = interpret([first, "also visit Stockmann"], previous=planned.spec)
    assert added.spec is not None, added.question
    (point,) = look_up("Stockmann", tiles_configured)
    where = {loc.label: (loc.lat, loc.lon) for loc in added.spec.locations}
    assert where == {
        **{loc.label: (loc.lat, loc.lon) for loc in planned.spec.locations},
        "Stockmann": (point.lat, point.lon),
    }
    assert any(n.startswith("Stockmann taken as Stockmann (department store)") for n in added.notes)


@pytest.mark.parametrize(
    "request_text",
    [
        "| customer | address |\n|---|---|\n| depot | Mannerheimintie 5 |\n| Anna | Kaivokatu 1 |\n"
        "| Ben | Bulevardi 2 |",
        "Start at the depot.\n- depot: Mannerheimintie 5\n- Anna: Kaivokatu 1\n- Ben (Bulevardi 2, 00120 Helsinki)",
    ],
    ids=["table", "list"],
)
def test_a_row_names_its_address(tiles_configured: Path, request_text: str) -> None:
    result = interpret([request_text])
    assert result.spec is not None, result.question
    where = {loc.label: (loc.lat, loc.lon) for loc in result.spec.locations}
    assert set(where) == {"depot", "Anna", "Ben"} and result.spec.routes.start == "depot"
    for label, written in (("depot", "Mannerheimintie 5"), ("Anna", "Kaivokatu 1"), ("Ben", "Bulevardi 2")):
        (point,) = look_up(written, tiles_configured)
        assert where[label] == (point.lat, point.lon)  # Anna is a customer here, not the town in Russia
        assert f"{label}: {written} taken as {point.describe()}" in " ".join(result.notes)


def test_a_base_named_before_its_address_is_that_address(tiles_configured: Path) -> None:
    said = "Deliveries from our shop at Mannerheimintie 5:\n- Kaivokatu 1\n- Bulevardi 2\nBack to the shop at the end."
    result = interpret([said])
    assert result.spec is not None, result.question
    assert result.spec.routes.start == "Mannerheimintie 5"
    assert sorted(loc.label for loc in result.spec.locations) == ["Bulevardi 2", "Kaivokatu 1", "Mannerheimintie 5"]


def test_a_models_reading_gets_the_index_points(tiles_configured: Path) -> None:
    """The model guesses where the addresses are (a few hundred metres off); its places that the built-in
    reading took from the index are put at the index's points, and the answer says what was taken."""
    import json
    from typing import Any

    from app.interpret.llm import interpret_with_llm
    from app.llm.client import ChatClient
    from tests.llm.scripted import Reply, ScriptedServer, purpose_of

    request = ["Start at Mannerheimintie 5, then Kaivokatu 1 and Ateneum, and back."]
    builtin = interpret(request)
    assert builtin.spec is not None
    guessed = [
        {"label": loc.label, "lat": round(loc.lat + 0.003, 4), "lon": round(loc.lon - 0.004, 4)}  # type: ignore[operator]
        for loc in builtin.spec.locations
    ]
    spec = {"metric": "haversine_km", "locations": guessed, "routes": {"count": 1, "start": "Mannerheimintie 5"}}

    def script(body: dict[str, Any], number: int) -> Reply:
        if purpose_of(body) == "match":
            return Reply(json.dumps({"template": "none", "reason": "scripted"}))
        return Reply(json.dumps(spec))

    with ScriptedServer(script) as server, ChatClient(server.url, "scripted", timeout_s=5.0, max_retries=0) as chat:
        reading = interpret_with_llm(request, None, chat, builtin)
    assert reading.interpreter == "llm" and reading.spec is not None, reading.notes
    where = {loc.label: (loc.lat, loc.lon) for loc in reading.spec.locations}
    assert where == {loc.label: (loc.lat, loc.lon) for loc in builtin.spec.locations}
    for note in builtin.notes:
        if " taken as " in note:
            assert note in reading.notes
    assert not any("disagree on where" in n for n in reading.notes)


@pytest.mark.parametrize(
    "request_text",
    [
        "The van carries 8 boxes and starts at Mannerheimintie 5.\n- Kaivokatu 1: 4 boxes\n- Bulevardi 2: 3 boxes",
        "Start at the depot. The van carries 8 boxes.\n- depot: Mannerheimintie 5\n- Kaivokatu 1, 4 boxes\n"
        "- Bulevardi 2 (3 boxes)",
    ],
    ids=["address-first", "with-a-depot-row"],
)
def test_a_list_rows_amount_is_its_addresss(tiles_configured: Path, request_text: str) -> None:
    result = interpret([request_text])
    assert result.spec is not None, result.question
    demand = {loc.label: loc.demand for loc in result.spec.locations}
    assert demand["Kaivokatu 1"] == 4 and demand["Bulevardi 2"] == 3
    assert [c.kind for c in result.spec.constraints] == ["capacity"]
