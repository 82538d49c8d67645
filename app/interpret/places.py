"""Place: one location as read from the text, before it becomes a ProblemSpec Location.

Readers fill what they find (coordinates, demand, service, window, prize, a role such as "depot" from a
type column); later readers only fill what is still empty, so the first, most explicit layout wins.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

FIELDS = ("x", "y", "lat", "lon", "demand", "service", "window", "prize", "role", "group", "day")


@dataclass
class Place:
    """A named location and what the text says about it."""

    label: str
    x: float | None = None
    y: float | None = None
    lat: float | None = None
    lon: float | None = None
    demand: float | None = None
    service: float | None = None
    window: tuple[float, float] | None = None
    prize: float | None = None
    role: str | None = None
    group: str | None = None
    day: int | None = None
    aliases: set[str] = field(default_factory=set)
    note: str | None = None

    @property
    def located(self) -> bool:
        return (self.x is not None and self.y is not None) or (self.lat is not None and self.lon is not None)

    def absorb(self, other: Place) -> None:
        """Take what `other` knows and this place does not (aliases are merged)."""
        for name in FIELDS:
            if getattr(self, name) is None and getattr(other, name) is not None:
                setattr(self, name, getattr(other, name))
        self.aliases |= other.aliases | {other.label}


def _position(place: Place) -> tuple[float | None, ...]:
    return (place.x, place.y) if place.x is not None else (place.lat, place.lon)


def key(label: str) -> str:
    """How labels are compared: case and white space ignored, as the user would."""
    return " ".join(label.split()).casefold()


class PlaceBook:
    """Places in first-seen order, found by label or alias regardless of case and spacing."""

    def __init__(self, places: list[Place] | None = None) -> None:
        self.places: list[Place] = []
        # positions read and deliberately not planned: a place removed as asked ("all except W"), or where a
        # place was before a correction moved it ("sorry, I mean: B is at (4, 4)")
        self.set_aside: list[tuple[float, float]] = []
        self._index: dict[str, Place] = {}
        # a label given two different positions: (label, first, second). A reading that lost or merged words
        # of a name ("New York" read as "York") shows up here, and is asked about rather than merged
        self.clashes: list[tuple[str, tuple[float | None, ...], tuple[float | None, ...]]] = []
        for place in places or []:
            self.add(place)

    def __len__(self) -> int:
        return len(self.places)

    def __iter__(self) -> Iterator[Place]:
        return iter(self.places)

    def find(self, name: str) -> Place | None:
        return self._index.get(key(name))

    def add(self, place: Place) -> Place:
        """Add a place, or merge it into the one already known by that label."""
        known = self.find(place.label)
        if known is not None:
            first, second = _position(known), _position(place)
            if known.located and place.located and first != second:
                self.clashes.append((known.label, first, second))
            known.absorb(place)
            self._reindex(known)
            return known
        self.places.append(place)
        self._reindex(place)
        return place

    def remove(self, label: str) -> Place | None:
        place = self.find(label)
        if place is None:
            return None
        self.places.remove(place)
        for a, b in ((place.x, place.y), (place.lat, place.lon)):
            if a is not None and b is not None:
                self.set_aside.append((a, b))
        self._index = {}
        for other in self.places:
            self._reindex(other)
        return place

    def alias(self, place: Place, name: str) -> None:
        place.aliases.add(name)
        self._index.setdefault(key(name), place)

    def names(self) -> list[tuple[str, Place]]:
        """Every (name, place), longest names first, for finding mentions in prose."""
        pairs = [(name, p) for p in self.places for name in {p.label, *p.aliases}]
        return sorted(pairs, key=lambda pair: -len(pair[0]))

    def _reindex(self, place: Place) -> None:
        for name in {place.label, *place.aliases}:
            self._index.setdefault(key(name), place)
