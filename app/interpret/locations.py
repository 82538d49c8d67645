"""All the places a message names, whatever the layout: pasted instances, JSON/YAML, tables, prose, value
lists, and real place names from the gazetteer when no coordinates are given.

The readers run from the most structured to the least; a later reader only adds what the earlier ones did
not find, so a table row and a sentence about the same place merge into one Place.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

from app.interpret.columns import LOADS_MENTIONED, fill_cell
from app.interpret.gazetteer import City, candidates, is_near, resolve
from app.interpret.inline import V, attributes, load_units, read_inline
from app.interpret.lists import read_groups, read_value_lists
from app.interpret.numbers import words_value
from app.interpret.places import Place, PlaceBook
from app.interpret.realplaces import find_places, unknown_names, without_sign_off
from app.interpret.relative import OFFSET, Row, placed_from_known, relative_places
from app.interpret.structured import read_structured
from app.interpret.tables import hint_roles, read_tables
from app.interpret.units import duration_minutes
from app.interpret.unplaced import unplaced_in_list, unplaced_in_prose
from app.problem.spec import ProblemSpec

if TYPE_CHECKING:
    from app.interpret.street_addresses import AddressReading

_INSTANCE = re.compile(
    r"NODE_COORD_SECTION|EDGE_WEIGHT_SECTION|^\s*CUST(?:OMER)?\s+NO\.|^\s*VEHICLE\s*$", re.MULTILINE | re.IGNORECASE
)
_INDEXED = re.compile(
    r"^(?P<depot>depot\s+)?(?:city|node|point|location|customer|vertex|place)\s*#?\s*(?P<n>\d+)$", re.IGNORECASE
)
_LATLON_WORDS = re.compile(r"\blat(?:itude)?s?\b|\blon(?:gitude)?\b|\bgps\b|°", re.IGNORECASE)
_EXAMPLE_SECTION = re.compile(
    r"^.*\b(?:format\s+requirements?|output\s+format|expected\s+output)\b.*$", re.IGNORECASE | re.MULTILINE
)


@dataclass
class LocationReading:
    """What the location readers found."""

    book: PlaceBook = field(default_factory=PlaceBook)
    coordinates: str | None = None  # "xy" or "latlon"
    unlocated: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    ambiguous: dict[str, list[City]] = field(default_factory=dict)
    groups: list[list[str]] = field(default_factory=list)
    extra_prose: list[str] = field(default_factory=list)
    instance: ProblemSpec | None = None
    instance_error: str | None = None
    unread_rows: list[str] = field(default_factory=list)  # place rows with a time said in words no reader took
    addresses: AddressReading | None = None  # with road tiles: their area's addresses (street_addresses.py)


def without_examples(text: str) -> str:
    """The text before an output-format section, whose sample answers are not places to visit."""
    match = _EXAMPLE_SECTION.search(text)
    return text[: match.start()] if match else text


def _read_instance(text: str, out: LocationReading) -> bool:
    """A pasted TSPLIB / VRPLIB / Solomon file, read by the instance parser."""
    if not _INSTANCE.search(text):
        return False
    fmt: Literal["tsplib", "vrplib", "solomon"] = (
        "solomon"
        if re.search(r"CUST(?:OMER)?\s+NO\.", text, re.IGNORECASE)
        else ("vrplib" if re.search(r"DEMAND_SECTION|CAPACITY\s*:", text) else "tsplib")
    )
    from app.problem.instances import parse_instance

    start = re.search(r"^\s*(?:NAME|[A-Z0-9]+\s*$)", text, re.MULTILINE)
    body = text[start.start() :] if start else text
    try:
        out.instance = parse_instance(fmt, body)
    except Exception as exc:  # the parser's own error, shown to the user  # noqa: BLE001
        out.instance_error = f"The pasted {fmt.upper()} text could not be read: {exc}"
    return True


def _apply_lists(text: str, out: LocationReading) -> None:
    for item in read_value_lists(text):
        place = out.book.find(item.name)
        if place is not None:
            fill_cell(place, item.role, item.value)


def _relabel_indexed(text: str, out: LocationReading) -> None:
    """'Depot city 0', 'City 1', ... become '0', '1', ... when the text asks for city indices."""
    places = list(out.book)
    matches = [_INDEXED.match(p.label) for p in places]
    if len(places) < 2 or not all(matches) or not re.search(r"\bind(?:ex|ices)\b|\bids?\b", text, re.IGNORECASE):
        return
    numbers = [m.group("n") for m in matches if m]
    if len(set(numbers)) != len(numbers):
        return
    fresh = PlaceBook()
    for place, match in zip(places, matches, strict=True):
        assert match is not None
        old = place.label
        place.label = match.group("n")
        place.aliases |= {old, f"city {place.label}", f"node {place.label}"}
        if match.group("depot"):
            place.role = "depot"
            place.aliases.add(f"depot {place.label}")
        fresh.add(place)
    out.book = fresh


def _alias_numbers(out: LocationReading) -> None:
    """A place labelled '3' is also 'city 3', 'node 3', 'stop 3', ... when prose names it."""
    for place in list(out.book):
        if place.label.isdigit():
            for noun in ("city", "node", "point", "stop", "location", "customer", "vertex", "site", "place"):
                out.book.alias(place, f"{noun} {place.label}")


_BRACKET_NOTE = re.compile(
    r"^(?P<name>\S.*?\S)\s*\(\s*(?:the\s+|aka\s+|a\s+)?"
    r"(?P<note>[a-zß-ÿąćęłńóśźżčďěňřšťůž][\wß-ÿąćęłńóśźżčďěňřšťůž'’&-]*(?:\s+[a-z][a-z'’&-]*)?)\s*\)$"
)


_ROLE_WORD = (
    r"(?:start(?:ing)?|end(?:ing)?|finish|return|depot|home\s+base|base|hq|home|origin|start\s+point|end\s+point)"
)
_ROLE_NOTE = re.compile(
    rf"^(?P<name>\S.*?\S)\s*\(\s*(?:the\s+|our\s+|my\s+)?{_ROLE_WORD}(?:\s*(?:/|&|\+|,|and|or)\s*{_ROLE_WORD})*"
    r"(?:\s+(?:point|here|of\s+(?:every|each)\s+(?:day|route|trip)))?\s*\)$",
    re.IGNORECASE,
)


def _split_bracket_notes(out: LocationReading) -> None:
    """'Rifugio Alpe (hut)' is Rifugio Alpe, also called the hut: prose says "based at Rifugio Alpe (the
    hut)" or "back at the hut". Kept whole when two places share the name before the brackets
    ('Store (north)', 'Store (south)')."""
    places = list(out.book)
    for place in places:  # "Office (start/end)", "Yard (depot)": the bracket says what the place is for
        role = _ROLE_NOTE.match(place.label)
        if role and out.book.find(role.group("name")) in (None, place):
            place.aliases.add(place.label)
            place.label = role.group("name")
            place.role = place.role or "depot"
    matches = {id(p): _BRACKET_NOTE.match(p.label) for p in places}
    names = [m.group("name").lower() for m in matches.values() if m]
    taken = {p.label.lower() for p in places if not matches[id(p)]}
    if not any(matches.values()):
        return
    fresh = PlaceBook()
    fresh.set_aside, fresh.clashes = out.book.set_aside, out.book.clashes
    for place in places:
        match = matches[id(place)]
        if match and names.count(match.group("name").lower()) == 1 and match.group("name").lower() not in taken:
            old = place.label
            place.label = match.group("name")
            place.aliases |= {old, match.group("note"), f"the {match.group('note')}"}
        fresh.add(place)
    out.book = fresh


_DWELLINGS = {"house", "flat", "apartment", "cottage", "bungalow", "place", "home", "digs", "farmhouse"}


def _alias_home(out: LocationReading) -> None:
    """'our house is at 20, 20' and 'we always sleep at home': one place, when it is the only dwelling."""
    dwellings = [p for p in out.book if re.sub(r"^(?:my|our|the)\s+", "", p.label.lower()) in _DWELLINGS]
    if len(dwellings) == 1 and out.book.find("home") in (None, dwellings[0]):
        out.book.alias(dwellings[0], "home")


_GENERIC_TAIL = {"campsite", "camp", "site", "hotel", "inn", "hostel", "shop", "store", "office", "depot", "yard"}


def _alias_without_generic_tail(out: LocationReading) -> None:
    """'Meadow View campsite' is also 'Meadow View', 'Station Rd shop' also 'Station Rd': prose drops the
    generic noun once the place is known. Only when the shorter name is no other place's."""
    shorter: dict[str, list[Place]] = {}
    for place in out.book:
        words = place.label.split()
        if len(words) >= 3 and words[-1].lower() in _GENERIC_TAIL and words[-2][:1].isupper():
            shorter.setdefault(" ".join(words[:-1]).lower(), []).append(place)
    for name, places in shorter.items():
        if len(places) == 1 and out.book.find(name) is None:
            out.book.alias(places[0], " ".join(places[0].label.split()[:-1]))


@dataclass(frozen=True)
class KnownFrame:
    """What a follow-up's places can be measured from: the problem's places on the plane and its metres per
    coordinate unit (None when the earlier messages never said)."""

    points: dict[str, tuple[float, float]]
    metres: float | None


def _relative(body: str, out: LocationReading, frame: KnownFrame | None = None) -> list[str]:
    """Places said by where they are from another ('Luna lives 300 m north of Biscuit'), when no list gave
    positions, or (in a follow-up) from a place the problem has; what else each row says (a window, a
    service time, an amount) is read from its row. Returns the names that could not be placed."""
    if frame is not None and frame.points:
        placed, rows, unplaced = placed_from_known(body, frame.points, frame.metres)
        _add_relative(body, out, placed, rows)
        if placed:
            out.notes.append(
                "I placed " + ", ".join(placed) + " by the distances given from places the plan already has."
            )
        return unplaced
    if sum(1 for p in out.book if p.located) >= 2:
        return []
    placed, rows, unplaced, unit = relative_places(body)
    if len(placed) < 2:
        return unplaced
    _add_relative(body, out, placed, rows)
    out.coordinates = out.coordinates or "xy"
    name = {"m": "metres", "km": "km", "mi": "miles"}[unit]
    origin = next(label for label, point in placed.items() if point == (0.0, 0.0))
    out.notes.append(f"I placed {origin} at (0, 0) and every other place by its distances from it, in {name}.")
    return unplaced


def _add_relative(
    body: str, out: LocationReading, placed: dict[str, tuple[float, float]], rows: dict[str, Row]
) -> None:
    units = frozenset(load_units(body))
    for label, (x, y) in placed.items():
        known = out.book.find(label)
        if known is not None and known.located:
            continue
        place = Place(label=label, x=x, y=y)
        row = rows.get(label)
        if row is not None:  # "Mrs Okoro: cut & blow dry, 45 min, start between 9:30 and 10:15. She's 6 km east"
            rest = OFFSET.sub(" ", row.line.split(row.name, 1)[-1])
            attributes(place, rest, [], None, units=units)
            said = re.search(r"(?<![\d:.])(\d+)\s*(?:min(?:ute)?s?|hrs?|hours?)\b", rest, re.IGNORECASE)
            if place.service is None and said is not None:  # "Mrs Okoro: cut & blow dry, 45 min, start ..."
                place.service = duration_minutes(said.group(0))
        out.book.add(place)


def _merge_same_place(out: LocationReading) -> None:
    """'Depot W (0,0)' in prose and 'W' in the table at (0,0) are one place, W, the depot."""
    by_point: dict[tuple[object, ...], list[Place]] = {}
    for place in out.book:
        if place.located:
            by_point.setdefault((place.x, place.y, place.lat, place.lon), []).append(place)
    for group in by_point.values():
        for long in sorted(group, key=lambda p: -len(p.label)):
            short = next(
                (
                    p
                    for p in group
                    if p is not long
                    and len(p.label) < len(long.label)
                    and long.label.lower().endswith(" " + p.label.lower())
                ),
                None,
            )
            if short is None or out.book.find(long.label) is not long:
                continue
            short.absorb(long)
            if re.search(r"\b(?:depot|base|home|hq|start|warehouse)\b", long.label, re.IGNORECASE):
                short.role = short.role or "depot"
            out.book.remove(long.label)
            out.book.alias(short, long.label)


def _towns_agree(places: list[Place]) -> str | None:
    """'latlon' or 'lonlat' when the pairs, read that way, point at the towns the places are named after
    ("Florence (43.7696, 11.2558)"): at least two of them, and most of the named towns the gazetteer knows.
    Only decimal pairs that fit latitude and longitude are looked up, so 'A (3, 4)' never loads the gazetteer."""
    pairs = [(p.label, p.x, p.y) for p in places if p.x is not None and p.y is not None]
    if len(pairs) < 2 or all(float(x).is_integer() and float(y).is_integer() for _, x, y in pairs):
        return None
    for order, swap in (("latlon", False), ("lonlat", True)):
        points = [(label, y, x) if swap else (label, x, y) for label, x, y in pairs]
        if not all(-90 <= lat <= 90 and -180 <= lon <= 180 for _, lat, lon in points):
            continue
        known = [(label, lat, lon) for label, lat, lon in points if candidates(label)]
        near = sum(1 for label, lat, lon in known if is_near(label, lat, lon))
        if near >= 2 and near * 2 > len(known):
            return order
    return None


def _orient(text: str, out: LocationReading, inline_places: list[Place]) -> None:
    """Pairs written as latitude, longitude (the text says so, or they point at the towns named) are stored
    as lat/lon."""
    if not inline_places:
        return
    roles = hint_roles(text)
    declared = roles is not None and "lat" in roles
    lon_first = roles is not None and "lon" in roles and roles.index("lon") < roles.index("lat")
    if not (declared or _LATLON_WORDS.search(text)):
        towns = _towns_agree(inline_places)
        if towns is None:
            return
        lon_first = towns == "lonlat"
        out.notes.append(
            f"I read the coordinates as {'longitude, latitude' if lon_first else 'latitude, longitude'} "
            "(great-circle km): they match where the named towns are."
        )
    for place in inline_places:
        if place.x is None or place.y is None:
            continue
        lat, lon = (place.y, place.x) if lon_first else (place.x, place.y)
        if -90 <= lat <= 90 and -180 <= lon <= 180:
            place.lat, place.lon, place.x, place.y = lat, lon, None, None
    out.coordinates = "latlon"


def _gazetteer(text: str, out: LocationReading, names: list[str] | None = None) -> None:
    """Real places for the names in the text (or the given names) that have no coordinates."""
    mentions = find_places(without_sign_off(text))  # "Kind regards, Gord & Linda": no town named Linda
    wanted = [(m.name, m.qualifier) for m in mentions if names is None or m.name in names]
    seen: dict[str, str | None] = {}
    for name, qualifier in wanted:
        if name not in seen or (qualifier and not seen[name]):
            seen[name] = qualifier
    if not seen:
        return
    resolution = resolve(list(seen.items()))
    for name in seen:
        city = resolution.chosen.get(name)
        if city is None:
            continue
        if name in resolution.ambiguous:
            out.ambiguous[name] = resolution.ambiguous[name]
        place = Place(label=name, lat=city.lat, lon=city.lon, note=f"geonameid {city.geonameid}")
        out.book.add(place)
    out.notes += resolution.notes
    out.coordinates = "latlon"


_ORIGIN = re.compile(
    r"(?:\b(?:relative\s+to|(?:east|north|west|south)\s+of|measured\s+from|counted\s+from)|\((?=[^()]*\b(?:km|kms|m|metres|meters|miles|mi|units|squares)\b[^()]*\))[^()]*?\bfrom|"
    r"\b(?:coordinates|positions|coords|offsets)\b[^.\n()]{0,25}?\b(?:(?:km|kms|metres|meters|miles|units)\s+)?from)"
    r"\s+(?:the\s+|my\s+|our\s+)?"
    r"(?P<name>[a-z][a-z-]{1,20}(?:\s+(?!in\b)[a-z][a-z-]{1,20})?)\b\s*"
    r"(?=[(,:;.)\n]|$|\s+(?:in|using)\s+(?:km|kms|kilomet\w+|metres|meters|miles|units)\b)",
    re.IGNORECASE,
)
_NOT_AN_ORIGIN = re.compile(
    r"^(?:it|them|here|there)$|\b(?:left|right|top|bottom|edge|corner|map|pdf|sheet|plan|excel|gis|app|file|table|"
    r"list|grid|chart|atlas|drawing|page|origin|centre|center|zero)\b",
    re.IGNORECASE,
)  # "relative to the left edge", "north of the map's origin": no place
_POSITIONS_LEGEND = re.compile(
    r"\b(?:positions?|coordinates|coords|points|waypoints|metres|meters|miles|km|units|grid|east|north)\b",
    re.IGNORECASE,
)


def _origin_place(body: str, out: LocationReading) -> None:
    """ "Waypoints, metres relative to the pad (E, N)", "miles east, miles north of the yard": the positions
    are measured from a place the list does not hold, so that place is at (0, 0)."""
    if out.coordinates != "xy" or any(p.x == 0 and p.y == 0 for p in out.book):
        return
    for line in body.splitlines():
        if not _POSITIONS_LEGEND.search(line):
            continue
        for match in _ORIGIN.finditer(line):
            name = match.group("name").strip()
            if out.book.find(name) is None and not _NOT_AN_ORIGIN.search(name):
                elsewhere = body.replace(match.group(0), " ")  # the legend's own words are no visit
                if not re.search(rf"{re.escape(name)}\b", elsewhere, re.I):
                    return  # "km north of the airport", never to be visited: only the frame of the positions
                based = re.search(
                    rf"\b(?:from|at|to|off)\s+(?:the\s+|my\s+|our\s+)?(?:\w+\s+)?\w*{re.escape(name)}\b",
                    elsewhere,
                    re.I,
                )
                # "takes off from and lands at the launch pad": where the routes go from, too
                out.book.add(Place(label=name, x=0.0, y=0.0, role="depot" if based else None))
                out.notes.append(f"The positions are measured from {name}, so I put {name} at (0, 0).")
                return


_NUMBER_WORD = (
    r"(?:zero|one|two|three|four|five|six|seven|eight|nine|ten|eleven|twelve|thirteen|fourteen|fifteen|sixteen|"
    r"seventeen|eighteen|nineteen|twenty|thirty|forty|fifty|sixty|seventy|eighty|ninety|hundred)"
)
_WORDS = rf"(?:minus\s+|negative\s+)?{_NUMBER_WORD}(?:[- ](?:and[- ])?{_NUMBER_WORD})*"
_AXIS_WORDS = re.compile(
    rf"\b(?P<axis>[xy])\s*(?:[=:]\s*|\s)(?P<w>{_WORDS})(?![\w-])|"
    rf"\b(?P<w2>{_WORDS})(?P<dir>\s+(?:east|west|north|south|across|up|along)\b)",
    re.IGNORECASE | re.MULTILINE,
)


def _coordinate_words(text: str) -> str:
    """'x five y five', 'two east two north': number words where a coordinate is, as digits; every other
    word (and so every label) stays as written."""

    def digits(match: re.Match[str]) -> str:
        words = match.group("w") or match.group("w2")
        sign = "-" if re.match(r"(?:minus|negative)\s", words, re.IGNORECASE) else ""
        value = words_value(re.sub(r"^(?:minus|negative)\s+", "", words, flags=re.IGNORECASE).lower())
        if value is None:
            return match.group(0)
        if match.group("axis"):
            return f"{match.group('axis')}={sign}{value}"
        return f"{sign}{value}{match.group('dir')}"

    return _AXIS_WORDS.sub(digits, text)


_ARROW_WORD = {"→": "east", "←": "west", "↑": "north", "↓": "south"}
_ARROW_PAIR = re.compile(rf"(?P<a>{V})\s*(?P<h>[→←])\s*[,;/]?\s*(?P<b>{V})\s*(?P<v>[↑↓])")


_SIGN_OFF = re.compile(
    r"^[ \t]*(?:thanks?(?:\s+(?:you|again|a\s+lot|in\s+advance))?|many\s+thanks|thx|ta|cheers|regards|kind\s+regards|"
    r"best(?:\s+(?:regards|wishes))?|br|warm\s+regards|yours(?:\s+(?:sincerely|truly|faithfully))?|sincerely|"
    r"grazie(?:\s+mille)?|merci(?:\s+beaucoup)?|danke(?:\s+schön)?|vielen\s+dank|mfg|mit\s+freundlichen\s+grüßen|"
    r"(?:muchas\s+)?gracias|saludos|obrigad[oa]|cordialement|bien\s+à\s+vous|groetjes|pozdrawiam|--)"
    r"[ \t]*[,.!]*[ \t]*$",
    re.IGNORECASE | re.MULTILINE,
)


def without_signature(text: str) -> str:
    """The message without its sign-off and the few lines of signature under it ("Grazie,\nGiulia Romano -
    Fiera Logistica srl - Via Tortona 31, 20144 Milano"): a name, a company and an address there are no
    places to visit. Line for line (blank lines stand in), and only when at most five lines follow, none
    holding a pair in brackets."""
    sign_offs = list(_SIGN_OFF.finditer(text))
    if not sign_offs:
        return text
    last = sign_offs[-1]
    after = text[last.end() :]
    lines = [line for line in after.splitlines() if line.strip()]
    if len(lines) > 5 or re.search(r"[(\[]\s*-?\d+(?:[.,]\d+)?\s*[,;]\s*-?\d", after):
        return text
    return text[: last.start()] + re.sub(r"[^\n]", "", text[last.start() :])


_LEADER = re.compile(
    r"(?m)^(?P<name>[ \t]*(?:[-*•][ \t]+)?\S[^\n]*?\S)(?:[ \t]+\.{2,}|\.{3,}|[ \t]*…+|[ \t]\.(?=[ \t]))[ \t]*"
    r"(?=[-+(\[]?\d[^\n]*$)"
)  # dots after a space, or three or more: "t=2..6" is a range, not a leader


def _dot_leaders(body: str) -> str:
    """'Abbey Farm Shop ........ 5, 6', 'Bell & Candle Antiques . 14, 8': a row of a dotted list, the dots
    leading from the name to its numbers, read as 'Abbey Farm Shop: 5, 6' when the name is a name, not a
    description. Same length, line for line."""

    def colon(match: re.Match[str]) -> str:
        name = match.group("name")
        if re.search(r"\s[-–—]\s|[()]", name) or name.count(",") > 1 or len(name.split()) > 6:
            return match.group(0)  # "Job 1  Mrs Okafor, 22 Linden Close - leaking cistern ....": left to ask
        return name + ":" + " " * (len(match.group(0)) - len(name) - 1)

    return _LEADER.sub(colon, body)


def _arrow_pairs(body: str) -> str:
    """'2.0→ 1.5↑', '3.5→ -0.5↑': a pair marked with arrows after its numbers is a grid reference, east then
    north ('40 east 22 north'). Only the pair of marks: an arrow alone is an order ('Depot → A → B')."""
    return _ARROW_PAIR.sub(
        lambda m: f"{m.group('a')} {_ARROW_WORD[m.group('h')]} {m.group('b')} {_ARROW_WORD[m.group('v')]}", body
    )


def _street_addresses(body: str, out: LocationReading) -> str:
    """With road tiles configured, their area's street addresses and named places (street_addresses.py);
    the text without them, so that neither the gazetteer nor the unknown-name reader reads them again."""
    from app.interpret.street_addresses import read_street_addresses

    found = read_street_addresses(body, lambda name: (p := out.book.find(name)) is not None and p.located)
    if found is None:
        return body
    for place in found.places:
        out.book.add(place)
    out.notes += found.notes
    out.addresses = found
    if found.places or found.unknown or found.ambiguous:
        out.coordinates = "latlon"
    return found.rest


def read_locations(text: str, frame: KnownFrame | None = None) -> LocationReading:
    """Every place in the message, with the coordinate kind and what could not be located; `frame`: in a
    follow-up, the places already known, which new places may be measured from."""
    out = LocationReading()
    if _read_instance(text, out):
        return out
    body = _dot_leaders(_arrow_pairs(_coordinate_words(without_signature(without_examples(text)))))
    structured = read_structured(body)
    if structured is not None:
        for place in structured.places:
            out.book.add(place)
        out.extra_prose = structured.prose
        out.coordinates = structured.coordinates
        body = structured.remaining_text
    tables = read_tables(body)
    out.extra_prose += tables.prose  # a notes column's "<name>: <note>" and a pickup table's pairs, as sentences
    for place in tables.places:
        out.book.add(place)
    out.coordinates = out.coordinates or tables.coordinates
    inline = read_inline(body, tables.used_lines, LOADS_MENTIONED.search(text) is not None)
    out.unread_rows = [*tables.unread, *inline.unread]
    _orient(body, out, inline.places)
    for place in inline.places:
        out.book.add(place)
    if inline.coordinates == "latlon":
        out.coordinates = "latlon"
    out.coordinates = out.coordinates or ("xy" if len(out.book) else None)
    _apply_lists(body, out)
    relative_unplaced = _relative(body, out, frame)
    _origin_place(body, out)
    _relabel_indexed(text, out)
    _alias_numbers(out)
    _split_bracket_notes(out)
    _alias_home(out)
    _alias_without_generic_tail(out)
    _merge_same_place(out)
    out.groups = read_groups(body)
    located = [p for p in out.book if p.located]
    if len(located) < 2 and not any(p.x is not None for p in located):
        # real place names only when no place was given on a plane: "Start from the Home at (26, 24)" with
        # an unread list made "Come" (Benin) a stop beside Home
        body = _street_addresses(body, out)
        _gazetteer(body, out)
    named = [
        *relative_unplaced,
        *tables.unlocated,
        *inline.unlocated,
        *unplaced_in_list(body.splitlines(), inline.record_lines, out.book),
    ]
    if out.coordinates == "xy":
        named += unplaced_in_prose(body, out.book)
    if out.coordinates == "latlon":
        named += unknown_names(body)  # "Glenvarrow Springs": a town the gazetteer does not know is asked about
    out.unlocated = [n for n in dict.fromkeys(named) if out.book.find(n) is None]
    if out.unlocated and out.coordinates == "latlon":
        _gazetteer(body, out, out.unlocated)
        out.unlocated = [n for n in out.unlocated if out.book.find(n) is None]
    return out
