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

from app.interpret.columns import DEPOT_ROLE_WORDS, LOADS_MENTIONED, column_role, defined_roles, fill_cell, label_rank
from app.interpret.places import Place

_FENCE = re.compile(r"```[ \t]*(?P<lang>\w*)[ \t]*\n(?P<body>.*?)```", re.DOTALL)


@dataclass
class StructuredReading:
    """Places found in a structured paste, the rest as prose lines, and the text left around it."""

    places: list[Place] = field(default_factory=list)
    prose: list[str] = field(default_factory=list)
    remaining_text: str = ""
    coordinates: str | None = None


_COORD_KEY_LINE = re.compile(
    r"(?:^|[{,])[ \t]*(?:-[ \t]+)?[\"']?(?:x|y|lat|lon|lng|latitude|longitude|east|north|easting|northing)[\"']?"
    r"[ \t]*:|"
    r"(?:^|[{,])[ \t]*(?:-[ \t]+)?[\"']?(?:\w+[_ ])?(?:pos|position|at|xy|coords?|coordinates|location|point|grid|gps)"
    r"[\"']?[ \t]*:[ \t]*(?:\[[ \t]*[-+]?\d|\(?[ \t]*[-+]?\d+(?:\.\d+)?[ \t]*[,;/][ \t]*[-+]?\d)",
    re.M | re.I,
)  # "x: 3" on its line or inside a flow map "{name: A, x: 3, y: 4}", "pos: [50, 50]" or "grid: 14/3"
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


_PAIR_IN_COMMENT = re.compile(
    r"^(?P<lead>[ \t]*(?:-[ \t]+)?)(?P<key>[\w\"' -]+):[ \t]+(?P<name>[^#\n\[\]{}]*[^\s#\[\]{}])[ \t]+#[ \t]*"
    r"(?:at|@|=|located\s+at|coords?:?|position:?)?[ \t]*[\[(][ \t]*(?P<a>-?\d+(?:\.\d+)?)[ \t]*,[ \t]*"
    r"(?P<b>-?\d+(?:\.\d+)?)[ \t]*[\])][ \t]*$",
    re.MULTILINE,
)  # "base: Depot Hill   # at [40, 40]": the comment says where the place is


def _load(body: str) -> Any:
    try:
        return json.loads(body)
    except ValueError:
        pass
    body = _PAIR_IN_COMMENT.sub(
        lambda m: (
            f'{m.group("lead")}{m.group("key")}: {{name: "{m.group("name")}", at: [{m.group("a")}, {m.group("b")}]}}'
        ),
        body,
    )
    if not re.search(r"^\s*[\w\"' -]+:\s*(?:\S|$)", body, re.MULTILINE) and not body.lstrip().startswith("- "):
        return None
    try:
        return yaml.safe_load(body)
    except yaml.YAMLError:
        return None


_PAIR_WORDS = {"coords", "coord", "coordinates", "position", "pos", "location", "loc", "xy", "point", "at", "where"}
_PAIR_WORDS |= {"grid", "latlon", "latlng", "lonlat", "gps", "geo"}
_LATLON_PAIR = re.compile(r"lat|gps|geo", re.IGNORECASE)
# a record's fields that say something the prose readers should read or ask about, as "<name>: <text>"
_NOTE_WORDS = {"note", "notes", "comment", "comments", "remark", "remarks", "info", "instructions", "instruction"}
_NOTE_WORDS |= {"constraint", "constraints", "requirement", "requirements", "restriction", "restrictions"}
# fields that only describe who or where a place is: never places, never constraints
_ATTRIBUTE_WORDS = {"phone", "tel", "telephone", "mobile", "cell", "email", "mail", "contact", "fax", "postcode"}
_ATTRIBUTE_WORDS |= {"zip", "street", "account", "invoice", "vat", "url", "web", "website", "contract", "person"}
_VISIT_WORDS = {"visits", "stops", "jobs", "customers", "deliveries", "calls", "orders", "drops", "clients", "tasks"}
_NUMBER = (int, float)
_COUNT_WORDS = {"count", "number", "num", "n", "total", "qty", "quantity", "amount", "how many"}
_UNIT_WORDS = {"units", "unit", "km", "kms", "kilometres", "kilometers", "miles", "mi", "metres", "meters", "m"}
_UNIT_WORDS |= {"minutes", "mins", "min", "hours", "hrs", "h", "kmh", "kph", "mph", "kg", "seconds", "secs", "s"}


_LEG_FROM = {"from", "start", "starts", "start at", "depart", "departure", "origin", "leave", "leave from", "begin"}
_LEG_TO = {"to", "end", "ends", "end at", "finish", "arrive", "arrival", "destination", "dest", "sleep", "overnight"}


def prose_line(key: str, value: Any) -> str:
    """The sentence a "key: value" field says: "speed_units_per_hour: 50" -> "speed: 50 units per hour" (a unit
    in the key belongs after the number), "max_shift_distance: 70" -> "max shift distance: 70"."""
    tokens = _tokens(key)
    unit = next((i for i, t in enumerate(tokens) if i and t in _UNIT_WORDS), None)
    if unit is not None and (_is_number(value) or isinstance(value, str) and re.fullmatch(r"[\d.:]+", value)):
        return f"{' '.join(tokens[:unit])}: {value} {' '.join(tokens[unit:])}"
    return f"{key.replace('_', ' ')}: {value}"


def _tokens(key: str) -> list[str]:
    return [t for t in re.split(r"[\s_\-/.]+", key.strip().lower()) if t]


def _is_number(value: Any) -> bool:
    return isinstance(value, _NUMBER) and not isinstance(value, bool)


def _pair(value: Any, defined: dict[str, str] | None = None, key: Any = None) -> tuple[float, float, bool] | None:
    """(a, b, is_latlon) when the value is one coordinate pair: [50, 50], "50, 50", {"x": 28, "y": 54} or
    {"lat": .., "lon": ..}; "14/3" only under a key that says it is a position ("grid: 14/3"), since a slash
    elsewhere is as likely a date."""
    if isinstance(value, list | tuple) and len(value) == 2 and all(_is_number(v) for v in value):
        return float(value[0]), float(value[1]), False
    if isinstance(value, str):
        separators = "[,;/]" if key is not None and _pair_key(str(key)) else "[,;]"
        match = re.fullmatch(
            rf"\s*[(\[]?\s*([-+]?\d+(?:\.\d+)?)\s*{separators}\s*([-+]?\d+(?:\.\d+)?)\s*[)\]]?\s*", value
        )
        return (float(match.group(1)), float(match.group(2)), False) if match else None
    if isinstance(value, dict) and len(value) == 2 and all(_is_number(v) for v in value.values()):
        roles = {column_role(str(k), defined): v for k, v in value.items()}
        if set(roles) == {"x", "y"}:
            return float(roles["x"]), float(roles["y"]), False
        if set(roles) == {"lat", "lon"}:
            return float(roles["lat"]), float(roles["lon"]), True
    return None


_UNIT_TOKENS = {"km", "m", "mi", "miles", "metres", "meters", "deg", "units"}


def _core_tokens(key: str) -> list[str]:
    """A key's words without a unit at its end: 'base_xy_km' -> ['base', 'xy']."""
    tokens = _tokens(key)
    return tokens[:-1] if len(tokens) > 1 and tokens[-1] in _UNIT_TOKENS else tokens


def _pair_key(key: str) -> bool:
    """'pos', 'at', 'xy', 'coords', 'base_xy', 'home location', 'base_xy_km': a key whose value is where a place
    is."""
    tokens = _core_tokens(key)
    return bool(tokens) and (key.strip().lower() in _PAIR_WORDS or tokens[-1] in _PAIR_WORDS)


def _depot_key(key: str | None) -> bool:
    """'depot', 'base', 'bases', 'home', 'start_point', 'start/end': the key of a depot, not of visits."""
    if not key:
        return False
    tokens = _tokens(key)
    if not tokens or tokens[-1] in _VISIT_WORDS:
        return False
    words = set(DEPOT_ROLE_WORDS)
    return any(t in words or (t.endswith("s") and t[:-1] in words) for t in tokens[:1] + tokens[-1:])


def _position(
    data: dict[Any, Any], defined: dict[str, str] | None = None
) -> tuple[float, float, bool, set[Any]] | None:
    """Where a record is and the keys that said so: x/y-like or lat/lon keys, or the one coordinate pair it
    holds under any key (with a name beside it, or under a key such as 'pos', 'at', 'xy')."""
    roles = {k: column_role(str(k), defined) for k in data}
    for first, second in (("x", "y"), ("lat", "lon")):
        a = [k for k, r in roles.items() if r == first and _is_number(data[k])]
        b = [k for k, r in roles.items() if r == second and _is_number(data[k])]
        if len(a) == 1 and len(b) == 1:
            return float(data[a[0]]), float(data[b[0]]), first == "lat", {a[0], b[0]}
    pairs = [(k, p) for k, v in data.items() if (p := _pair(v, defined, k)) is not None]
    if len(pairs) != 1:
        return None
    key, (a_, b_, latlon) = pairs[0]
    named = _name_fields(data)
    if not (_pair_key(str(key)) or (named and named[0][0] < 2)):
        return None
    return a_, b_, latlon or bool(_LATLON_PAIR.search(str(key))), {key}


_RECIPIENT_KEYS = {"to", "recipient", "deliver to", "deliver_to", "addressee", "for", "consignee", "ship to", "ship_to"}


def _name_fields(data: dict[Any, Any]) -> list[tuple[int, str, Any]]:
    """(rank, value, key) of the fields that could name the record, most name-like first."""
    found = []
    for index, (k, v) in enumerate(data.items()):
        rank = label_rank(str(k))
        if (
            rank is None
            and str(k).strip().lower() in _RECIPIENT_KEYS
            and isinstance(v, str)
            and not re.search(r"\d:\d", v)
        ):
            rank = 1  # {"to": "Apt 1A", "pos": "20,20"}: a drop named by whom it goes to
        if rank is not None and (isinstance(v, str) and v.strip() or _is_number(v)):
            found.append((rank, index, str(v).strip(), k))
    return [(rank, value, k) for rank, _, value, k in sorted(found)]


def _is_record(data: Any, defined: dict[str, str] | None = None) -> bool:
    return (
        isinstance(data, dict)
        and _position(data, defined) is not None
        and not any(_holds_places(v, defined) for v in data.values())
    )


def _holds_places(data: Any, defined: dict[str, str] | None = None) -> bool:
    """A list or mapping with two or more records or coordinate pairs in it."""
    items = list(data.values()) if isinstance(data, dict) else data if isinstance(data, list) else []
    return sum(1 for v in items if _is_record(v, defined) or _pair(v, defined) is not None or _is_row(v)) >= 2


def _is_row(data: Any) -> bool:
    """A row ["p1", 4, 9]: a name and its coordinates, maybe one number more."""
    return (
        isinstance(data, list | tuple)
        and len(data) in (3, 4)
        and isinstance(data[0], str)
        and all(_is_number(v) for v in data[1:])
    )


class _Walker:
    """Turns parsed JSON/YAML into places and prose lines."""

    def __init__(self, out: StructuredReading, row_roles: tuple[str, ...], defined: dict[str, str]) -> None:
        self.out = out
        self.defined = defined  # headers the text defines: "e = x, n = y"
        self.row_roles = row_roles
        self.numbers: dict[int, dict[str, float]] = {}  # unnamed numeric fields per place, by id(place)

    def walk(self, data: Any, key: str | None, depot: bool) -> None:
        if isinstance(data, dict):
            if _is_record(data, self.defined):  # an item of a list: the list's key names it only when nothing else does
                self.record(data, [(4, key)] if key else [], depot)
                return
            self.mapping(data, key, depot)
        elif isinstance(data, list):
            if all(not isinstance(v, dict | list) for v in data) and key:
                if any(isinstance(v, str) and len(v.split()) >= 3 for v in data):  # a list of rules: one a line
                    self.out.prose += [str(v) for v in data if v is not None]
                else:
                    self.out.prose.append(f"{key}: {', '.join(str(v) for v in data)}")
                return
            if self.days(data):
                return
            records = sum(1 for v in data if _is_record(v, self.defined))
            for v in data:
                if records and isinstance(v, dict) and not _is_record(v, self.defined) and self.unplaced(v):
                    continue
                if _is_row(v) and len(v) in (3, 3 + len(self.row_roles)):
                    self.row(v, depot)
                elif _pair(v, self.defined) is not None and not isinstance(v, str) and key:
                    self.pair(key, v, depot)
                else:
                    self.walk(v, key, depot)
        elif data is not None and key:
            self.out.prose.append(prose_line(key, data))

    def alike(self, item: dict[Any, Any], siblings: dict[Any, Any]) -> bool:
        """True when a mapping among records is one of them that lost its position: it has a position key, or a
        key its sibling records have."""
        keys = {str(k).lower() for v in siblings.values() if _is_record(v, self.defined) for k in v}
        return any(_pair_key(str(k)) or str(k).lower() in keys for k in item)

    def unplaced(self, data: dict[Any, Any]) -> bool:
        """An item among records that names a place but gives no position it can be read at ("pos": [5]):
        a place without coordinates, which is asked about, never dropped."""
        if any(isinstance(v, dict | list) and _holds_places(v, self.defined) for v in data.values()):
            return False
        names = _name_fields(data)
        if not names:
            return False
        self.out.places.append(Place(label=names[0][1]))
        return True

    def days(self, data: list[Any]) -> bool:
        """A schedule: a list of two or more mappings, each with a day or date and no position, is one day per
        item, in order ("{date: 2024-05-06, base: Harbour Hotel}" -> "day 1 (2024-05-06): base: Harbour Hotel")."""
        if len(data) < 2 or not all(isinstance(v, dict) and not _is_record(v, self.defined) for v in data):
            return False
        day_keys = [
            [k for k in v if column_role(str(k), self.defined) == "day" and not isinstance(v[k], dict | list)]
            for v in data
        ]
        if not all(len(keys) == 1 for keys in day_keys):
            return False
        for number, (item, (day_key,)) in enumerate(zip(data, day_keys, strict=True), start=1):
            value = item[day_key]
            if _is_number(value) and float(value).is_integer():
                head = f"day {int(value)}"
            else:
                head = f"day {number} ({value})" if value is not None else f"day {number}"
            leg = self.leg(item)
            if leg is not None:  # {"day": "Thu", "from": "Home", "to": "Hotel"}: one sentence, as a day is said
                self.out.prose.append(f"{head}: from {leg[0]} to {leg[1]}")
            for k, v in item.items():
                if (
                    k != day_key
                    and v is not None
                    and not isinstance(v, dict | list)
                    and (leg is None or k not in leg[2])
                ):
                    self.out.prose.append(f"{head}: {prose_line(str(k), v)}")
        return True

    @staticmethod
    def leg(item: dict[Any, Any]) -> tuple[str, str, set[Any]] | None:
        """(from, to, their keys) of a day that names where it starts and where it ends in two fields."""
        starts = [k for k, v in item.items() if isinstance(v, str) and str(k).strip().lower() in _LEG_FROM]
        ends = [k for k, v in item.items() if isinstance(v, str) and str(k).strip().lower() in _LEG_TO]
        if len(starts) != 1 or len(ends) != 1:
            return None
        return item[starts[0]], item[ends[0]], {starts[0], ends[0]}

    def mapping(self, data: dict[Any, Any], key: str | None, depot: bool) -> None:
        members = _holds_places(data, self.defined)  # a mapping of name -> record or name -> pair
        singles = [
            k
            for k, v in data.items()
            if _is_record(v, self.defined) or (_pair(v, self.defined) is not None and not isinstance(v, str))
        ]
        beside = len(singles) == 1 and not members and any(_holds_places(v, self.defined) for v in data.values())
        scalars = {str(k).strip().lower(): v for k, v in data.items() if isinstance(v, str)}
        for k, v in data.items():
            name = str(k)
            if members:
                in_depot = depot or _depot_key(key) or name.strip().lower() in DEPOT_ROLE_WORDS
            else:
                in_depot = depot or _depot_key(name) or (beside and k in singles)
            tokens = _core_tokens(name)
            prefix = " ".join(tokens[:-1]) if len(tokens) > 1 and _pair_key(name) else None
            if prefix is not None and (_pair(v, self.defined) is not None or _is_record(v, self.defined)):
                # "base_xy: [40, 40]" or "base_position: {x: 50, y: 50}" beside "base: Launch Pad"
                sibling = scalars.get(prefix) or scalars.get(prefix.replace(" ", "_"))
                name = sibling.strip() if sibling else prefix
                in_depot = in_depot or _depot_key(prefix)
            if _is_record(v, self.defined):
                self.record(v, [(1 if members else 3, name)], in_depot)
            elif _pair(v, self.defined) is not None and not isinstance(v, str):
                self.pair(name, v, in_depot)
            elif isinstance(v, str) and (named := _NAMED_PAIR.fullmatch(v)) and not _is_number(named.group("name")):
                self.pair(named.group("name"), [float(named.group("a")), float(named.group("b"))], in_depot)
            elif key and set(_tokens(name)) <= _COUNT_WORDS and _is_number(v):
                self.out.prose.append(prose_line(key, v))  # "vehicles: {count: 2}" says "vehicles: 2"
            elif members and isinstance(v, dict) and self.alike(v, data) and self.unplaced({"name": name, **v}):
                continue  # "Quay: {at: tba}" among "Mill: {at: [1, 2]}": a place without its position
            else:
                self.walk(v, name, in_depot if isinstance(v, dict | list) else depot)

    def pair(self, name: str, value: Any, depot: bool) -> None:
        a, b, latlon = _pair(value, self.defined)  # type: ignore[misc]
        place = Place(label=name.strip(), role="depot" if depot else None)
        place.lat, place.lon = (a, b) if latlon else (None, None)
        place.x, place.y = (None, None) if latlon else (a, b)
        self.out.places.append(place)

    def row(self, data: Any, depot: bool) -> None:
        place = Place(label=data[0].strip(), x=float(data[1]), y=float(data[2]), role="depot" if depot else None)
        for extra, value in zip(self.row_roles, data[3:], strict=False):
            fill_cell(place, extra, str(value))
        self.out.places.append(place)

    def record(self, data: dict[Any, Any], keys: list[tuple[int, str]], depot: bool) -> None:
        """A mapping with one position. Its name: the most name-like field ('name', 'customer', 'who'), else
        the key it sits under in a mapping of places, else a code ('ticket', 'id'), else the key of a single
        record ('home'); other fields are what the place needs (demand, window) or attributes."""
        position = _position(data, self.defined)
        assert position is not None
        a, b, latlon, used = position
        names = [(rank if rank == 0 else rank + 1, value, k) for rank, value, k in _name_fields(data)]
        options = sorted([*names, *((rank, value, None) for rank, value in keys)], key=lambda o: o[0])
        if not options:
            return
        _, label, name_key = options[0]
        place = Place(label=label, role="depot" if depot else None)
        for _, key_name in keys:  # {"base": {"name": "Depot North", ..}}: "back to base" names Depot North
            if depot and key_name != label and key_name.strip().lower() in DEPOT_ROLE_WORDS:
                place.aliases.add(key_name)
        if latlon:
            place.lat, place.lon = a, b
        else:
            place.x, place.y = a, b
        numbers: dict[str, float] = {}
        for k, v in data.items():
            if k in used or k == name_key or v is None or isinstance(v, dict | list):
                continue
            self.field(place, str(k), v, numbers)
        self.numbers[id(place)] = numbers
        self.out.places.append(place)

    def field(self, place: Place, key: str, value: Any, numbers: dict[str, float]) -> None:
        role = column_role(key, self.defined)
        tokens = set(_tokens(key))
        if role == "label" or tokens & _ATTRIBUTE_WORDS or role in ("x", "y", "lat", "lon", "coords", "latlon"):
            return  # an address, a phone number, a code: who or where the place is
        if place.role == "depot" and role not in ("demand", "service", "prize", "role", "day", "group"):
            self.out.prose.append(prose_line(key, value))  # "departure: 08:00" is the routes' own
            return
        if role is not None:
            fill_cell(place, role, str(value))
        elif tokens & _NOTE_WORDS:
            self.out.prose.append(f"{place.label}: {value}")
        elif _is_number(value):
            numbers[key] = float(value)
        elif isinstance(value, str) and re.search(r"[^\W\d_]", value):
            self.out.prose.append(f"{place.label}, {key.replace('_', ' ')}: {value}")

    def loads(self, text: str) -> None:
        """An unnamed number every visit has ("trolleys: 2") is its demand when the text speaks of loads and
        names that field outside the records ("9 trolleys per cart")."""
        stops = [p for p in self.out.places if p.role != "depot" and id(p) in self.numbers]
        if not stops or not LOADS_MENTIONED.search(text.replace("_", " ")) or any(p.demand is not None for p in stops):
            return
        shared = set.intersection(*(set(self.numbers[id(p)]) for p in stops))
        named = [
            k
            for k in shared
            if re.search(rf"\b{re.escape(k.replace('_', ' '))}\b(?![\"']?\s*:)", text.replace("_", " "), re.I)
        ]
        if len(named) == 1:
            for p in stops:
                p.demand = self.numbers[id(p)][named[0]]


_NAMED_PAIR = re.compile(
    r"\s*(?P<name>[A-Za-z][^\d()\[\]{}:]{0,40}?)\s*[(\[]\s*(?P<a>-?\d+(?:\.\d+)?)\s*[,;/]\s*"
    r"(?P<b>-?\d+(?:\.\d+)?)\s*[)\]]\s*"
)  # "base: Pad (50, 50)": a string value that names a place and gives its position


def read_structured(text: str) -> StructuredReading | None:
    """The first JSON or YAML paste in the text that holds at least two located places. Rows ["A", 3, 4, 2]
    carry a demand as their fourth number only when the text speaks of loads (as an unnamed number after
    coordinates does, app/interpret/locations.py)."""
    row_roles = ("demand",) if LOADS_MENTIONED.search(text) else ()
    defined = defined_roles(text)
    for body, start, end in _candidates(text):
        data = _load(body)
        if not isinstance(data, dict | list):
            continue
        out = StructuredReading()
        walker = _Walker(out, row_roles, defined)
        walker.walk(data, None, False)
        walker.loads(text)
        if len(out.places) >= 2:
            out.remaining_text = (text[:start] + "\n" + text[end:]).strip()
            out.coordinates = "latlon" if any(p.lat is not None for p in out.places) else "xy"
            return out
    return None
