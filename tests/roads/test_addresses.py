"""Addresses and place names inside the Helsinki extract, resolved offline from the index built with the
tiles: the point taken, and what it was taken to be, in words."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from app.roads.addresses import INDEX_NAME, find, normalise
from app.roads.embedded import great_circle_km
from tests.roads.conftest import HELSINKI

ROOT = Path(__file__).resolve().parents[2]


def test_the_index_is_built_with_the_tiles(helsinki_tiles: Path) -> None:
    assert (helsinki_tiles / INDEX_NAME).stat().st_size > 10_000


def test_a_street_address_is_found_and_said(helsinki_tiles: Path) -> None:
    found = find("Mannerheimintie 5", helsinki_tiles)
    assert found is not None and "the address 'Mannerheimintie 5'" in found.taken
    assert great_circle_km((found.lat, found.lon), HELSINKI["Railway station"]) < 0.3  # across from the station
    assert find("mannerheimintie, 5", helsinki_tiles) == found  # case and punctuation do not matter


def test_a_house_number_is_found_in_the_range_that_holds_it(helsinki_tiles: Path) -> None:
    found = find("Bulevardi 2", helsinki_tiles)  # the map has only "Bulevardi 2-4"
    assert found is not None and "'Bulevardi 2-4'" in found.taken


def test_a_place_is_found_by_its_name_in_any_language_the_map_has(helsinki_tiles: Path) -> None:
    english = find("the central railway station", helsinki_tiles)
    assert english is not None and "railway=station" in english.taken
    finnish = find("Helsingin rautatieasema", helsinki_tiles)
    assert finnish is not None and "railway=station" in finnish.taken
    for found in (english, finnish):
        assert great_circle_km((found.lat, found.lon), HELSINKI["Railway station"]) < 0.3


def test_a_name_nothing_in_the_area_has_is_none(helsinki_tiles: Path, tmp_path: Path) -> None:
    assert find("Tampere cathedral", helsinki_tiles) is None
    assert find("Mannerheimintie 5", tmp_path) is None  # no index: nothing is made up
    assert normalise("  The  Ateneum!  ") == "ateneum"


def test_the_command_prints_the_point_or_says_there_is_none(helsinki_tiles: Path) -> None:
    run = [sys.executable, "-m", "app", "roads", "find"]
    done = subprocess.run([*run, "Ateneum", "--tiles", str(helsinki_tiles)], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    answer = json.loads(done.stdout)
    assert "tourism=museum" in answer["taken"] and 60.16 < answer["lat"] < 60.18
    missing = subprocess.run([*run, "Nowhere 99", "--tiles", str(helsinki_tiles)], capture_output=True, text=True)
    assert missing.returncode == 1 and "is called 'Nowhere 99'" in missing.stderr
