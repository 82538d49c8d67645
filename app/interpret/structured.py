"""JSON or YAML pasted from another system: records with coordinates become places; every other scalar
("vehicles": 2, "capacity": 10, "depot": "HQ") becomes a "key: value" line that the prose readers read
like any sentence, so a structured paste and a typed request meet the same constraint readers.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from typing import Any

import yaml

from app.interpret.columns import DEPOT_ROLE_WORDS, LOADS_MENTIONED, column_role, fill_cell
from app.interpret.places import Place

_FENCE = re.compile(r"```[ \t]*(?P<lang>\w*)[ \t]*\n(?P<body>.*?)```", re.DOTALL)
_COORD_KEYS = {"x", "y", "lat", "lon"}


@dataclass
class StructuredReading:
    """Places found in a structured paste, the rest as prose lines, and the text left around it."""

    places: list[Place] = field(default_factory=list)
    prose: list[str] = field(default_factory=list)
    remaining_text: str = ""
    coordinates: str | None = None


_COORD_KEY_LINE = re.compile(
    r"(?:^|[{,])[ \t]*(?:-[ \t]+)?[\"']?(?:x|y|lat|lon|lng|latitude|longitude)[\"']?[ \t]*:", re.M | re.I
)  # "x: 3" on its line or inside a flow map "{name: A, x: 3, y: 4}"
_YAML_LINE = re.compile(r"[ \t]*(?:-[ \t]+\S.*|[\w\"' -]+:(?:[ \t]+\S.*)?|[ \t]+\S.*)")


def _yaml_blocks(text: str) -> list[tuple[str, int, int]]:
    """Runs of three or more lines shaped as YAML (list items, "key: value", indented continuations) between
    prose lines: a block pasted into a sentence-by-sentence request."""
    found: list[tuple[str, int, int]] = []
    start: int | None = None
    count = 0
    offset = 0
    for line in text.splitlines(keepends=True):
        if _YAML_LINE.fullmatch(line.rstrip("\r\n")) and not line.rstrip().endswith((".", "?", "!")):
            if start is None:
                start, count = offset, 0
            count += 1
        else:
            if start is not None and count >= 3:
                found.append((text[start:offset], start, offset))
            start = None
        offset += len(line)
    if start is not None and count >= 3:
        found.append((text[start:offset], start, offset))
    # a run inside prose is a place list only when it names coordinates by key ("x: 3"); "Group 1: [2, 3]"
    # lists members, not a position
    return [block for block in found if _COORD_KEY_LINE.search(block[0])]


def _candidates(text: str) -> list[tuple[str, int, int]]:
    """(body, start, end) of fenced blocks, then of the whole text, then of its outermost brackets, then of
    YAML-shaped runs of lines."""
    found = [(m.group("body"), m.start(), m.end()) for m in _FENCE.finditer(text)]
    found.append((text, 0, len(text)))
    for opener, closer in (("{", "}"), ("[", "]")):
        start, end = text.find(opener), text.rfind(closer)
        if 0 <= start < end:
            found.append((text[start : end + 1], start, end + 1))
    return [*found, *_yaml_blocks(text)]


def _load(body: str) -> Any:
    try:
        return json.loads(body)
    except ValueError:
        pass
    if not re.search(r"^\s*[\w\"' -]+:\s*(?:\S|$)", body, re.MULTILINE) and not body.lstrip().startswith("- "):
        return None
    try:
        return yaml.safe_load(body)
    except yaml.YAMLError:
        return None


def _record(label: str | None, data: Any, role: str | None, row_roles: tuple[str, ...] = ()) -> Place | None:
    """A place from a dict with coordinates, or from a [x, y] pair under a name."""
    if isinstance(data, list | tuple) and len(data) == 2 and all(isinstance(v, int | float) for v in data) and label:
        return Place(label=label, x=float(data[0]), y=float(data[1]), role=role)
    if (  # a row ["p1", 4, 9]: a name and its coordinates; a fourth number only when the text names it
        isinstance(data, list | tuple)
        and len(data) in (3, 3 + len(row_roles))
        and isinstance(data[0], str)
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in data[1:])
    ):
        place = Place(label=data[0].strip(), x=float(data[1]), y=float(data[2]), role=role)
        for extra, value in zip(row_roles, data[3:], strict=False):
            fill_cell(place, extra, str(value))
        return place
    if not isinstance(data, dict):
        return None
    roles = {k: column_role(str(k)) for k in data}
    for k, v in data.items():
        if (
            str(k).lower() in ("coords", "coordinates", "position", "pos", "location", "xy", "point")
            and isinstance(v, list | tuple)
            and len(v) == 2
        ):
            data = {**data, "x": v[0], "y": v[1]}
            roles.update({"x": "x", "y": "y"})
    if not (_COORD_KEYS & {r for r in roles.values() if r}):
        return None
    name = next((str(data[k]) for k, r in roles.items() if r == "label" and data[k] is not None), label)
    if not name:
        return None
    place = Place(label=name, role=role)
    for k, r in roles.items():
        if r is not None and r != "label" and data.get(k) is not None:
            fill_cell(place, r, str(data[k]) if not isinstance(data[k], list) else "-".join(map(str, data[k])))
    return place if place.located else None


def _depot_path(path: list[str]) -> bool:
    """True when the container the record sits in is called depot, hotel, start, ..."""
    return any(re.search(rf"\b{w}", p.lower()) for p in path[-1:] for w in DEPOT_ROLE_WORDS)


def _walk(data: Any, out: StructuredReading, path: list[str], row_roles: tuple[str, ...] = ()) -> None:
    label = path[-1] if path else None
    place = _record(label, data, None, row_roles)
    if place is not None:
        container = path[:-1] if path and place.label == path[-1] else path
        place.role = place.role or ("depot" if _depot_path(container) else None)
        out.places.append(place)
        return
    if isinstance(data, dict):
        for k, v in data.items():
            _walk(v, out, [*path, str(k)], row_roles)
    elif isinstance(data, list):
        if all(not isinstance(v, dict | list) for v in data) and path:
            out.prose.append(f"{path[-1]}: {', '.join(str(v) for v in data)}")
            return
        for v in data:
            _walk(v, out, path, row_roles)
    elif data is not None and path:
        out.prose.append(f"{path[-1].replace('_', ' ')}: {data}")


def read_structured(text: str) -> StructuredReading | None:
    """The first JSON or YAML paste in the text that holds at least two located places. Rows ["A", 3, 4, 2]
    carry a demand as their fourth number only when the text speaks of loads (as an unnamed number after
    coordinates does, app/interpret/locations.py)."""
    row_roles = ("demand",) if LOADS_MENTIONED.search(text) else ()
    for body, start, end in _candidates(text):
        data = _load(body)
        if not isinstance(data, dict | list):
            continue
        out = StructuredReading()
        _walk(data, out, [], row_roles)
        if len(out.places) >= 2:
            out.remaining_text = (text[:start] + "\n" + text[end:]).strip()
            out.coordinates = "latlon" if any(p.lat is not None for p in out.places) else "xy"
            return out
    return None
