"""The address index asked in SQL: distinct points, house-number ranges, kind nouns, the towns, and an index
written before postcodes and towns were kept (tiles built earlier still answer)."""

from __future__ import annotations

import sqlite3
from pathlib import Path

from app.roads.addresses import INDEX_NAME, index_of, look_up


def test_the_towns_are_the_addresses_towns(helsinki_tiles: Path) -> None:
    index = index_of(helsinki_tiles)
    assert index is not None and "Helsinki" in index.towns()
    assert all(any(c.isalpha() for c in town) for town in index.towns())  # the map's "7" is no town
    assert index.is_street("mannerheimintie") and not index.is_street("mannerheim")


def test_an_index_built_before_postcodes_still_answers(tmp_path: Path) -> None:
    with sqlite3.connect(tmp_path / INDEX_NAME) as db:
        db.execute("CREATE TABLE places (key TEXT, text TEXT, rank INTEGER, kind TEXT, lat REAL, lon REAL)")
        db.executemany(
            "INSERT INTO places VALUES (?, ?, ?, ?, ?, ?)",
            [
                ("mannerheimintie 5", "Mannerheimintie 5", 0, "address", 60.16944, 24.94002),
                ("mannerheimintie 5", "Mannerheimintie 5", 0, "address", 60.16950, 24.93960),  # 25 m away
                ("keskuskatu 5", "Keskuskatu 5", 0, "address", 60.16913, 24.94309),
                ("keskuskatu 5", "Keskuskatu 5", 0, "address", 60.16830, 24.94597),  # 180 m away
                ("bulevardi 2 4", "Bulevardi 2-4", 0, "address", 60.16624, 24.94298),
                ("kauppakeskus kluuvi", "Kauppakeskus Kluuvi", 6, "shop=mall", 60.16935, 24.94802),
            ],
        )
    db.close()
    (five,) = look_up("Mannerheimintie 5", tmp_path)
    assert five.describe() == "Mannerheimintie 5"  # no postcode or town on the map: none said
    assert abs(five.lat - (60.16944 + 60.16950) / 2) < 1e-9  # one building: its points' middle
    assert len(look_up("Keskuskatu 5", tmp_path)) == 2
    assert [p.text for p in look_up("Bulevardi 2", tmp_path)] == ["Bulevardi 2-4"]
    assert [p.text for p in look_up("Kluuvi shopping centre", tmp_path)] == ["Kauppakeskus Kluuvi"]
    assert look_up("Kamppi shopping centre", tmp_path) == [] and look_up("Bulevardi 24", tmp_path) == []
    index = index_of(tmp_path)
    assert index is not None and index.towns() == frozenset()
