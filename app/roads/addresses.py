"""Street addresses and named places inside the tiles' area, resolved offline: an index built with the
tiles from the same extract's `addr:*` and `name*` tags (pyosmium reads the extract; `addresses.sqlite`
beside the tiles), looked up by normalised text, with what was taken said in words."""

from __future__ import annotations

import re
import sqlite3
import unicodedata
from dataclasses import dataclass
from pathlib import Path
from typing import Any

INDEX_NAME = "addresses.sqlite"
NAME_TAGS = ("name", "name:en", "name:fi", "name:sv")
KIND_TAGS = ("railway", "public_transport", "place", "amenity", "tourism", "shop", "building", "leisure", "historic")
# a place people go to, before a shop that borrows its name ("Aseman grilli")
RANK = {"railway": 0, "public_transport": 1, "place": 1, "tourism": 2, "historic": 2, "amenity": 3, "leisure": 3}
RANK["shop"] = 5


@dataclass(frozen=True)
class Found:
    """What a text was taken to be: the index's own words for it and its point."""

    taken: str
    lat: float
    lon: float


def normalise(text: str) -> str:
    """Case, accents kept (ä is not a), punctuation and a leading 'the' dropped, spaces collapsed."""
    text = unicodedata.normalize("NFC", text).casefold()
    text = re.sub(r"[^\w\s]", " ", text)
    text = re.sub(r"\s+", " ", text).strip()
    return re.sub(r"^the ", "", text)


def _kind(tags: Any) -> tuple[int, str]:
    for key in KIND_TAGS:
        if key in tags:
            return RANK.get(key, 4), f"{key}={tags[key]}"
    return 6, ""


def build_index(extract: Path, tiles: Path) -> int:
    """Write tiles/addresses.sqlite from the extract: every address (street and house number) and every
    named place that is not a road; the count indexed."""
    import osmium

    rows: list[tuple[str, str, int, str, float, float]] = []

    def add(tags: Any, lat: float, lon: float) -> None:
        rank, kind = _kind(tags)
        if "addr:street" in tags and "addr:housenumber" in tags:
            text = f"{tags['addr:street']} {tags['addr:housenumber']}"
            rows.append((normalise(text), text, 0, "address", lat, lon))
        if "highway" not in tags or tags.get("area") == "yes" or "place" in tags:  # streets no, squares yes
            for key in NAME_TAGS:
                if key in tags:
                    rows.append((normalise(tags[key]), tags[key], 1 + rank, kind, lat, lon))

    class Reader(osmium.SimpleHandler):
        def node(self, node: Any) -> None:
            if node.tags and node.location.valid():
                add(node.tags, node.location.lat, node.location.lon)

        def way(self, way: Any) -> None:
            if not way.tags or ("addr:street" not in way.tags and "name" not in way.tags):
                return
            points = [(n.lat, n.lon) for n in way.nodes if n.location.valid()]
            if points:  # the middle of its outline: a building's, a square's
                add(way.tags, sum(p[0] for p in points) / len(points), sum(p[1] for p in points) / len(points))

    Reader().apply_file(str(extract), locations=True)
    path = tiles / INDEX_NAME
    path.unlink(missing_ok=True)
    with sqlite3.connect(path) as db:
        db.execute("CREATE TABLE places (key TEXT, text TEXT, rank INTEGER, kind TEXT, lat REAL, lon REAL)")
        db.execute("CREATE INDEX places_key ON places (key)")
        db.executemany("INSERT INTO places VALUES (?, ?, ?, ?, ?, ?)", rows)
    return len(rows)


def find(text: str, tiles: Path) -> Found | None:
    """The point `text` names in the tiles' area: an exact address or name first, then the house numbers that
    begin with it ("Bulevardi 2" -> "Bulevardi 2-4"), then the shortest name holding every word of it."""
    path = tiles / INDEX_NAME
    key = normalise(text)
    if not key or not path.is_file():
        return None
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        row = db.execute(
            "SELECT text, kind, lat, lon FROM places WHERE key = ? ORDER BY rank, length(text) LIMIT 1", (key,)
        ).fetchone()
        if row is None and re.search(r"\d$", key):
            row = db.execute(
                "SELECT text, kind, lat, lon FROM places WHERE rank = 0 AND key LIKE ? ORDER BY key LIMIT 1",
                (key + " %",),
            ).fetchone()
        if row is None:
            words = key.split()
            where = " AND ".join("(' ' || key || ' ') LIKE ?" for _ in words)
            row = db.execute(
                f"SELECT text, kind, lat, lon FROM places WHERE {where} ORDER BY rank, length(key) LIMIT 1",
                [f"% {w} %" for w in words],
            ).fetchone()
    if row is None:
        return None
    taken, kind, lat, lon = row
    what = "the address" if kind == "address" else (f"the place named ({kind})" if kind else "the place named")
    return Found(taken=f"{what} {taken!r} at ({lat:.6f}, {lon:.6f})", lat=float(lat), lon=float(lon))
