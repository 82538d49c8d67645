"""Routing tiles from an OpenStreetMap extract, built by Valhalla's own `valhalla_build_tiles` from the
pyvalhalla wheel (the same version that reads them), in a child process so its crash is an error here,
not ours, with the extract's address index beside them (app/roads/addresses.py); and the engine
configuration that points Valhalla at a tile folder or tar."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

STAGE = re.compile(r"\[INFO\]\S*\s+(.*\.\.\.)\s*$")  # Valhalla's stage lines end with "..."
ANSI = re.compile(r"\x1b\[[0-9;]*m")


class TilesError(RuntimeError):
    """The tiles could not be built or read; the message says which file and why."""


def valhalla_tool(name: str) -> Path:
    """A Valhalla executable shipped inside the wheel (its console scripts want it on the PATH as well)."""
    try:
        import valhalla
    except ImportError as exc:  # pragma: no cover - pyvalhalla is a dependency
        raise TilesError(f"pyvalhalla is not installed ({exc}); `make install` installs it") from exc
    return Path(valhalla.PYVALHALLA_DIR) / "bin" / name


def engine_config(tiles: Path) -> dict[str, Any]:
    """Valhalla's default configuration reading `tiles`: a tile folder as valhalla_build_tiles lays it out,
    or a tar of one (valhalla_build_extract's); logging off, so nothing is printed on our stdout."""
    from valhalla import get_config

    if not tiles.exists():
        raise TilesError(f"no routing tiles at {tiles} (build them: python -m app roads build FILE.osm.pbf --out DIR)")
    config: dict[str, Any]
    if tiles.is_file():
        config = get_config(tile_extract=tiles, tile_dir="")
    else:
        if not any((tiles / level).is_dir() for level in ("0", "1", "2")):
            raise TilesError(f"{tiles} holds no routing tiles (no level folders 0, 1 or 2)")
        config = get_config(tile_extract="", tile_dir=tiles)
    return config


def build(
    extract: Path, out: Path, progress: Callable[[str], None] = lambda line: None, threads: int | None = None
) -> list[Path]:
    """Build tiles from `extract` (.osm.pbf) into `out` (created); `progress` hears each stage. Returns the
    tile files written."""
    if not extract.is_file():
        raise TilesError(f"no OpenStreetMap extract at {extract}")
    out.mkdir(parents=True, exist_ok=True)
    config = engine_config_for_build(out, threads or min(4, os.cpu_count() or 1))
    with tempfile.TemporaryDirectory(prefix="routewright-tiles-") as scratch:
        path = Path(scratch) / "valhalla.json"
        path.write_text(json.dumps(config), encoding="utf-8")
        command = [str(valhalla_tool("valhalla_build_tiles")), "-c", str(path), str(extract.resolve())]
        with subprocess.Popen(
            command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors="replace", cwd=scratch
        ) as proc:
            assert proc.stdout is not None
            tail: list[str] = []
            for raw in proc.stdout:
                line = ANSI.sub("", raw.rstrip("\n"))
                tail = [*tail[-19:], line]
                if (stage := STAGE.search(line)) is not None:
                    progress(stage.group(1))
        if proc.returncode != 0:
            detail = "\n".join(tail[-5:])
            raise TilesError(f"valhalla_build_tiles failed on {extract} (exit {proc.returncode}):\n{detail}")
    tiles = sorted(out.rglob("*.gph"))
    if not tiles:
        raise TilesError(f"valhalla_build_tiles wrote no tiles from {extract}: does it hold any roads?")
    from app.roads.addresses import INDEX_NAME, build_index

    progress(f"Indexing addresses and named places into {INDEX_NAME}...")
    build_index(extract, out)
    from app.roads.streets import STREETS_NAME, build_streets

    progress(f"Writing the streets for the map into {STREETS_NAME}...")
    build_streets(extract, out)
    return tiles


def engine_config_for_build(out: Path, threads: int) -> dict[str, Any]:
    """The build's configuration: Valhalla's defaults, tiles into `out`, its log on stdout for the stages."""
    from valhalla import get_config

    config: dict[str, Any] = get_config(tile_extract="", tile_dir=out)
    config["mjolnir"]["concurrency"] = threads
    config["logging"]["type"] = "std_out"
    config["logging"]["color"] = False
    return config


def build_command(extract: Path, out: Path) -> int:
    """`python -m app roads build FILE --out DIR`: one progress line per stage on stderr, a summary on stdout."""
    started = time.monotonic()

    def say(stage: str) -> None:
        print(f"roads build: {stage[:1].lower()}{stage[1:]} ({time.monotonic() - started:.1f} s)", file=sys.stderr)

    try:
        tiles = build(extract, out, say)
    except TilesError as exc:
        print(f"roads build: {exc}", file=sys.stderr)
        return 1
    size = sum(tile.stat().st_size for tile in tiles)
    print(
        f"built {len(tiles)} routing tiles ({size / 1e6:.1f} MB) from {extract} into {out} in "
        f"{time.monotonic() - started:.1f} s; serve them with ROUTEWRIGHT_ROADS_TILES={out}"
    )
    return 0
