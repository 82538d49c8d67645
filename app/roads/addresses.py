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
from collections.abc import Iterable, Sequence
from contextlib import closing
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
        db.execute("CREATE INDEX places_kind ON places (kind)")
        db.executemany("INSERT INTO places VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)", rows)
        db.execute("CREATE TABLE towns AS SELECT DISTINCT city FROM places WHERE city IS NOT NULL")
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


class AddressIndex:
    """The index beside the tiles, asked in SQL: a country's extract indexes millions of rows, so none is
    read whole (only the towns, once)."""

    def __init__(self, path: Path) -> None:
        self.path = path
        with closing(self._connect()) as db:
            have = {row[1] for row in db.execute("PRAGMA table_info(places)")}
        self._columns = ", ".join(c if c in have else "NULL" for c in COLUMNS)  # an index built before postcodes
        self._has_city = "city" in have
        self._towns: frozenset[str] | None = None

    def _connect(self) -> sqlite3.Connection:
        return sqlite3.connect(f"file:{self.path}?mode=ro", uri=True, check_same_thread=False)

    def _rows(self, where: str, params: Sequence[object]) -> list[tuple[str, int, Point]]:
        with closing(self._connect()) as db:
            rows = db.execute(f"SELECT {self._columns} FROM places WHERE {where}", params).fetchall()
        return [
            (key, rank, Point(text, kind, lat, lon, pc, city, addr))
            for key, text, rank, kind, lat, lon, pc, city, addr in rows
        ]

    @staticmethod
    def _best(rows: list[tuple[str, int, Point]]) -> dict[str, list[Point]]:
        """Per key, the points of its best rank: the station, not the kiosk named after it."""
        top: dict[str, int] = {}
        for key, rank, _ in rows:
            top[key] = min(rank, top.get(key, rank))
        out: dict[str, list[Point]] = {}
        for key, rank, point in rows:
            if rank == top[key]:
                out.setdefault(key, []).append(point)
        return out

    def named(self, keys: Iterable[str]) -> dict[str, list[Point]]:
        """The keys the index holds, each with the points of its best rank."""
        wanted = list(dict.fromkeys(keys))
        out: dict[str, list[Point]] = {}
        for i in range(0, len(wanted), 500):
            chunk = wanted[i : i + 500]
            out.update(self._best(self._rows(f"key IN ({', '.join('?' * len(chunk))})", chunk)))
        return out

    def is_street(self, key: str) -> bool:
        """A street with house numbers on the map ('mannerheimintie')."""
        with closing(self._connect()) as db:
            row = db.execute(
                "SELECT 1 FROM places WHERE rank = 0 AND key >= ? AND key < ? "
                "AND substr(key, ?, 1) BETWEEN '0' AND '9' LIMIT 1",
                (key + " ", key + "!", len(key) + 2),
            ).fetchone()
        return row is not None

    def towns(self) -> frozenset[str]:
        """The towns the map's addresses are in ('Helsinki', 'Helsingfors'): the build's list of them, or
        (an index built before it) the addresses' own, read once."""
        if self._towns is None:
            with closing(self._connect()) as db:
                tables = {row[0] for row in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
                if "towns" in tables:
                    rows = db.execute("SELECT city FROM towns").fetchall()
                elif self._has_city:
                    rows = db.execute("SELECT DISTINCT city FROM places").fetchall()
                else:
                    rows = []
            self._towns = frozenset(r[0] for r in rows if r[0] and re.search(r"[^\W\d_]{3}", r[0]))  # not "7"
        return self._towns

    def look_up(self, text: str) -> list[Point]:
        """Every distinct point `text` names in the tiles' area, best reading first: an exact address or name
        ("Mannerheimintie 5", "the central railway station"), then the house numbers that begin with it
        ("Bulevardi 2" -> "Bulevardi 2-4"), then a kind of place said in English beside its name ("Kluuvi
        shopping centre"). Empty when nothing in the index fits; two or more when the text names two places."""
        key = normalise(text)
        if not key:
            return []
        exact = self.named([key])
        if key in exact:
            return _distinct(exact[key])
        if re.search(r"\d$", key):
            ranges = self._rows("rank = 0 AND key >= ? AND key < ?", (key + " ", key + "!"))
            points = [p for k, _, p in sorted(ranges, key=lambda r: r[0]) if re.fullmatch(r"[\s\d]*", k[len(key) :])]
            if points:
                return _distinct(points)
        for noun, kinds in sorted(GENERIC.items(), key=lambda item: -len(item[0])):
            if key.endswith(" " + noun) or key.startswith(noun + " "):
                words = (key[: -len(noun) - 1] if key.endswith(" " + noun) else key[len(noun) + 1 :]).split()
                rows = self._rows(f"kind IN ({', '.join('?' * len(kinds))})", kinds)
                fits = [p for k, _, p in rows if all(any(part.startswith(w) for part in k.split()) for w in words)]
                return _distinct(fits)
        return []


@lru_cache(maxsize=8)
def _open(path: str, stamp: float) -> AddressIndex:
    return AddressIndex(Path(path))


def index_of(tiles: Path) -> AddressIndex | None:
    """The tiles' address index, or None when the tiles have none (`stamp`, the file's mtime, opens a rebuilt
    index afresh)."""
    path = tiles / INDEX_NAME
    if not path.is_file():
        return None
    return _open(str(path), path.stat().st_mtime)


def look_up(text: str, tiles: Path) -> list[Point]:
    """AddressIndex.look_up on the tiles' index; empty when the tiles have none."""
    index = index_of(tiles)
    return index.look_up(text) if index is not None else []
