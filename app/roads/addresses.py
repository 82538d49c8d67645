"""Street addresses and named places inside the tiles' area, resolved offline: an index built with the
tiles from the same extract's `addr:*` and `name*` tags (pyosmium reads the extract; `addresses.sqlite`
beside the tiles), looked up by normalised text, with what was taken said in words.

`find` answers one point (the command line's `roads find`); `look_up` answers every distinct point a text
could name, so that the chat asks instead of guessing when there are two."""

from __future__ import annotations

import math
import re
import sqlite3
import unicodedata
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

INDEX_NAME = "addresses.sqlite"
NAME_TAGS = ("name", "name:en", "name:fi", "name:sv")
KIND_TAGS = ("railway", "public_transport", "place", "amenity", "tourism", "shop", "building", "leisure", "historic")
# a place people go to, before a shop that borrows its name ("Aseman grilli")
RANK = {"railway": 0, "public_transport": 1, "place": 1, "tourism": 2, "historic": 2, "amenity": 3, "leisure": 3}
RANK["shop"] = 5
SAME_POINT_M = 150.0  # the entrances and outline of one building; farther apart, two different places
COLUMNS = ("key", "text", "rank", "kind", "lat", "lon", "postcode", "city", "address")

# English nouns for a kind of place, and the tags that kind has on the map ("Kluuvi shopping centre" is the
# mall named Kauppakeskus Kluuvi, "the Ateneum museum" the museum named Ateneum)
GENERIC: dict[str, tuple[str, ...]] = {
    "shopping centre": ("shop=mall",),
    "shopping center": ("shop=mall",),
    "shopping mall": ("shop=mall",),
    "mall": ("shop=mall",),
    "department store": ("shop=department_store",),
    "railway station": ("railway=station", "public_transport=station"),
    "train station": ("railway=station", "public_transport=station"),
    "station": ("railway=station", "public_transport=station"),
    "museum": ("tourism=museum",),
    "gallery": ("tourism=gallery", "tourism=museum"),
    "hotel": ("tourism=hotel",),
    "hostel": ("tourism=hostel",),
    "church": ("amenity=place_of_worship",),
    "cathedral": ("amenity=place_of_worship",),
    "chapel": ("amenity=place_of_worship",),
    "theatre": ("amenity=theatre",),
    "theater": ("amenity=theatre",),
    "library": ("amenity=library",),
    "university": ("amenity=university",),
    "school": ("amenity=school",),
    "hospital": ("amenity=hospital",),
    "pharmacy": ("amenity=pharmacy",),
    "restaurant": ("amenity=restaurant",),
    "cafe": ("amenity=cafe",),
    "café": ("amenity=cafe",),
    "pub": ("amenity=pub", "amenity=bar"),
    "bar": ("amenity=bar", "amenity=pub"),
    "cinema": ("amenity=cinema",),
    "market": ("amenity=marketplace",),
    "square": ("place=square", "highway=pedestrian"),
    "park": ("leisure=park",),
}


@dataclass(frozen=True)
class Found:
    """What a text was taken to be: the index's own words for it and its point."""

    taken: str
    lat: float
    lon: float


@dataclass(frozen=True)
class Point:
    """One place a text can name: the map's name or address for it, its kind, its point, and the postcode,
    town and street address the map gives it (None when the map does not)."""

    text: str
    kind: str
    lat: float
    lon: float
    postcode: str | None = None
    city: str | None = None
    address: str | None = None

    def describe(self) -> str:
        """'Mannerheimintie 5, 00100 Helsinki', 'Ateneum (museum), Kaivokatu 2, 00100 Helsinki'."""
        if self.kind == "address":
            head = self.text
        else:
            what = self.kind.split("=", 1)[-1].replace("_", " ") if self.kind else ""
            what = "railway station" if self.kind == "railway=station" else what
            head = f"{self.text} ({what})" if what and what.casefold() not in self.text.casefold() else self.text
            head = f"{head}, {self.address}" if self.address and self.address != self.text else head
        town = " ".join(p for p in (self.postcode, self.city) if p)
        return f"{head}, {town}" if town else head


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
    named place that is not a road, with the postcode and town the map gives them; the count indexed."""
    import osmium

    rows: list[tuple[str, str, int, str, float, float, str | None, str | None, str | None]] = []

    def add(tags: Any, lat: float, lon: float) -> None:
        rank, kind = _kind(tags)
        postcode, city = tags.get("addr:postcode"), tags.get("addr:city")
        address = None
        if "addr:street" in tags and "addr:housenumber" in tags:
            address = f"{tags['addr:street']} {tags['addr:housenumber']}"
            rows.append((normalise(address), address, 0, "address", lat, lon, postcode, city, None))
        if "highway" not in tags or tags.get("area") == "yes" or "place" in tags:  # streets no, squares yes
            if "highway" in tags and not kind:
                kind = f"highway={tags['highway']}"
            for key in NAME_TAGS:
                if key in tags:
                    rows.append((normalise(tags[key]), tags[key], 1 + rank, kind, lat, lon, postcode, city, address))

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
        db.execute(
            "CREATE TABLE places (key TEXT, text TEXT, rank INTEGER, kind TEXT, lat REAL, lon REAL, "
            "postcode TEXT, city TEXT, address TEXT)"
        )
        db.execute("CREATE INDEX places_key ON places (key)")
        db.executemany("INSERT INTO places VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)", rows)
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


def _metres(a: Point, b: Point) -> float:
    north = (a.lat - b.lat) * 111_195.0
    east = (a.lon - b.lon) * 111_195.0 * math.cos(math.radians((a.lat + b.lat) / 2))
    return math.hypot(north, east)


def _distinct(points: list[Point]) -> list[Point]:
    """Points of one name grouped by place (within SAME_POINT_M of a group's first): each group's first
    point, with the group's middle as its position."""
    groups: list[list[Point]] = []
    for point in points:
        group = next((g for g in groups if _metres(g[0], point) <= SAME_POINT_M), None)
        if group is None:
            groups.append([point])
        else:
            group.append(point)
    out = []
    for group in groups:
        first = group[0]
        lat, lon = sum(p.lat for p in group) / len(group), sum(p.lon for p in group) / len(group)
        fill = {
            name: next((getattr(p, name) for p in group if getattr(p, name)), None) for name in ("postcode", "city")
        }
        out.append(Point(first.text, first.kind, lat, lon, fill["postcode"], fill["city"], first.address))
    return out


@lru_cache(maxsize=8)
def _read(path: str, stamp: float) -> tuple[dict[str, list[Point]], frozenset[str], frozenset[str]]:
    """The whole index in memory (a few thousand rows): points by key, the streets that have house numbers,
    the towns the addresses are in. `stamp` (the file's mtime) reads a rebuilt index afresh."""
    by_key: dict[str, list[tuple[int, Point]]] = {}
    streets: set[str] = set()
    towns: set[str] = set()
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        have = {row[1] for row in db.execute("PRAGMA table_info(places)")}
        columns = ", ".join(c if c in have else "NULL" for c in COLUMNS)  # an index built before postcodes
        for key, text, rank, kind, lat, lon, postcode, city, address in db.execute(f"SELECT {columns} FROM places"):
            by_key.setdefault(key, []).append((rank, Point(text, kind, lat, lon, postcode, city, address)))
            if rank == 0:
                number = re.search(r"\s\d", key)
                if number:
                    streets.add(key[: number.start()])
            if city:
                towns.add(city)
    best = {}
    for key, ranked in by_key.items():
        top = min(rank for rank, _ in ranked)
        best[key] = [p for rank, p in ranked if rank == top]  # the station, not the kiosk named after it
    return best, frozenset(streets), frozenset(towns)


def index_of(tiles: Path) -> tuple[dict[str, list[Point]], frozenset[str], frozenset[str]] | None:
    """The tiles' index as (points by key, streets, towns), or None when the tiles have none."""
    path = tiles / INDEX_NAME
    if not path.is_file():
        return None
    return _read(str(path), path.stat().st_mtime)


def look_up(text: str, tiles: Path) -> list[Point]:
    """Every distinct point `text` names in the tiles' area, best reading first: an exact address or name
    ("Mannerheimintie 5", "the central railway station"), then the house numbers that begin with it
    ("Bulevardi 2" -> "Bulevardi 2-4"), then a kind of place said in English beside its name ("Kluuvi
    shopping centre"). Empty when nothing in the index fits; two or more when the text names two places."""
    index = index_of(tiles)
    key = normalise(text)
    if index is None or not key:
        return []
    points, _, _ = index
    if key in points:
        return _distinct(points[key])
    if re.search(r"\d$", key):
        ranges = [k for k in points if k.startswith(key + " ") or k.startswith(key + "-")]
        ranges = [k for k in ranges if points[k][0].kind == "address" and re.fullmatch(r"[\s\-–\d]*", k[len(key) :])]
        if ranges:
            return _distinct([p for k in sorted(ranges) for p in points[k]])
    for noun, kinds in sorted(GENERIC.items(), key=lambda item: -len(item[0])):
        if key.endswith(" " + noun) or key.startswith(noun + " "):
            name = key[: -len(noun) - 1] if key.endswith(" " + noun) else key[len(noun) + 1 :]
            words = name.split()
            fits = [
                p
                for k, found in points.items()
                if all(w in k.split() or any(part.startswith(w) for part in k.split()) for w in words)
                for p in found
                if p.kind in kinds
            ]
            if fits:
                return _distinct(fits)
            break
    return []
