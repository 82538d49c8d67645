"""`python -m app roads build`: tiles from a real extract, a line per stage, and a clear failure."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from tests.roads.conftest import EXTRACT

ROOT = Path(__file__).resolve().parents[2]


def test_the_command_builds_tiles_into_a_folder_it_creates(tmp_path: Path) -> None:
    out = tmp_path / "made" / "here"
    done = subprocess.run(
        [sys.executable, "-m", "app", "roads", "build", str(EXTRACT), "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    tiles = sorted(out.rglob("*.gph"))
    assert tiles and {t.relative_to(out).parts[0] for t in tiles} <= {"0", "1", "2"}
    stages = [line for line in done.stderr.splitlines() if line.startswith("roads build: ")]
    assert any("parsing ways" in line for line in stages), done.stderr[-2000:]
    assert any("indexing addresses" in line for line in stages) and (out / "addresses.sqlite").is_file()
    assert any("writing the streets" in line for line in stages) and (out / "streets.json").is_file()
    assert f"built {len(tiles)} routing tiles" in done.stdout
    assert f"ROUTEWRIGHT_ROADS_TILES={out}" in done.stdout


def test_a_missing_extract_is_an_error_naming_it(tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.osm.pbf"
    done = subprocess.run(
        [sys.executable, "-m", "app", "roads", "build", str(missing), "--out", str(tmp_path / "t")],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert done.returncode == 1
    assert f"no OpenStreetMap extract at {missing}" in done.stderr


def test_a_file_that_is_no_extract_fails_with_the_builders_words(tmp_path: Path) -> None:
    bogus = tmp_path / "bogus.osm.pbf"
    bogus.write_bytes(b"this is not a protocol buffer" * 100)
    done = subprocess.run(
        [sys.executable, "-m", "app", "roads", "build", str(bogus), "--out", str(tmp_path / "t")],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert done.returncode == 1
    assert "roads build:" in done.stderr and str(bogus) in done.stderr
