"""What a table column means, from its header, and how one cell of it is read.

Shared by every tabular layout (markdown tables, CSV, semicolon or tab separated, JSON/YAML records), so
"pallets", "Demand" and "qty" mean the same thing wherever they appear.
"""

from __future__ import annotations

import re

from app.interpret.numbers import parse_number
from app.interpret.places import Place
from app.interpret.units import CLOCK, CLOCK_RE, time_value

ROLE_WORDS: dict[str, tuple[str, ...]] = {
    "label": (
        "name",
        "label",
        "id",
        "node",
        "stop",
        "place",
        "site",
        "customer",
        "client",
        "city",
        "location",
        "job",
        "retailer",
        "shop",
        "store",
        "town",
        "village",
        "point",
        "poi",
        "address",
        "destination",
        "station",
        "branch",
        "venue",
        "house",
        "sight",
        "attraction",
        "task",
        "order",
        "cust no",
        "no",
        "nr",
        "number",
        "#",
        "key",
        "code",
        "where",
        "spot",
        "target",
        "waypoint",
        "facility",
        "patient",
        "who",
        "title",
        "ticket",
        "ref",
        "reference",
    ),
    "x": ("x", "x coord", "xcoord", "x_coord", "coord x", "east", "easting", "x (km)", "xc"),
    "y": ("y", "y coord", "ycoord", "y_coord", "coord y", "north", "northing", "y (km)", "yc"),
    "lat": ("lat", "latitude", "breite"),
    "lon": ("lon", "lng", "long", "longitude", "länge"),
    "demand": (
        "demand",
        "demands",
        "load",
        "pallets",
        "qty",
        "quantity",
        "weight",
        "size",
        "units",
        "volume",
        "boxes",
        "parcels",
        "packages",
        "items",
        "amount",
        "cases",
        "crates",
        "kg",
        "tons",
        "pieces",
        "bags",
        "deliveries",
        "delivery",
        "need",
        "needs",
        "pickup",
        "supply",
        "litres",
        "liters",
        "gallons",
        "tonnes",
        "passengers",
        "pupils",
        "children",
        "kids",
        "people",
        "persons",
        "seats",
    ),
    "service": (
        "service",
        "service time",
        "service_time",
        "service min",
        "service_min",
        "service minutes",
        "service_minutes",
        "duration",
        "dwell",
        "stop time",
        "handling",
        "time on site",
        "unload",
        "service duration",
        "minutes on site",
        "st",
        "visit time",
        "visit duration",
        "work time",
        "durée",
        "duree",
        "dauer",
        "duración",
        "duracion",
        "durata",
        "time needed",
        "mins",
        "minutes",
        "min",
        "job time",
        "job minutes",
        "time on job",
        "time at stop",
        "takes",
        "length of visit",
    ),
    "earliest": (
        "earliest",
        "window_from",
        "window from",
        "time_from",
        "time from",
        "open_from",
        "tw_from",
        "ready",
        "ready time",
        "ready_time",
        "open",
        "opens",
        "from",
        "start",
        "tw start",
        "tw_start",
        "window start",
        "earliest start",
        "a",
        "e",
        "begin",
        "window open",
        "open time",
        "earliest_start",
        "tw_open",
        "ready time (min)",
        "e_i",
        "a_i",
        "e i",
        "a i",
    ),
    "latest": (
        "latest",
        "window_to",
        "window to",
        "time_to",
        "time to",
        "open_to",
        "tw_to",
        "arrive_by",
        "arrive by",
        "due",
        "due date",
        "due time",
        "due_date",
        "close",
        "closes",
        "to",
        "end",
        "tw end",
        "tw_end",
        "window end",
        "latest start",
        "deadline",
        "b",
        "l",
        "until",
        "window close",
        "close time",
        "latest_start",
        "tw_close",
        "l_i",
        "b_i",
        "l i",
        "b i",
    ),
    "window": (
        "window",
        "time window",
        "tw",
        "hours",
        "opening hours",
        "slot",
        "time slot",
        "timewindow",
        "time_window",
        "delivery window",
        "available",
        "availability",
        "when",
        "fenêtre",
        "fenetre",
        "créneau",
        "creneau",
        "ventana",
        "horario",
        "zeitfenster",
        "finestra",
    ),
    "prize": ("prize", "penalty", "reward", "profit", "value", "skip penalty", "skip cost", "penalty if skipped"),
    "role": ("type", "kind", "role", "category", "class"),
    "coords": (
        "coordinates",
        "coords",
        "coordinate",
        "position",
        "xy",
        "(x, y)",
        "x, y",
        "x,y",
        "x/y",
        "point",
        "location (x, y)",
        "coordinates (x, y)",
        "pos",
    ),
    "latlon": ("lat, lon", "lat/lon", "lat,lon", "latitude, longitude", "lat, lng", "lat/lng", "gps", "lat lon"),
    "day": ("day", "date"),
    "group": ("group", "cluster", "set", "zone"),
}
DEPOT_ROLE_WORDS = (
    "depot",
    "hotel",
    "base",
    "start",
    "home",
    "warehouse",
    "hub",
    "origin",
    "hq",
    "lodging",
    "accommodation",
    "inn",
    "dc",
    "start/end",
    "garage",
)
_WINDOW = re.compile(
    rf"\[?\s*({CLOCK}|-?\d+(?:\.\d+)?h?)\s*(?:-|–|—|〜|~|\.\.|to|until|till|and|,|,?\s*(?:but\s+|and\s+)?(?:until|till|"
    rf"before|by))\s*({CLOCK}|-?\d+(?:\.\d+)?h?)\s*\]?",
    re.IGNORECASE,
)

# the text speaks of loads: a number after a place's coordinates with no word of its own is its demand
LOADS_MENTIONED = re.compile(
    r"capacit|demand|\b(?:carr(?:y|ies)|loads?|holds?)\b|\btakes?\s+(?:up\s+to|at\s+most)\b", re.IGNORECASE
)


# label columns from most to least name-like: beside a "Customer" column, a "#", "ID" or "Ticket" column is an
# index or a code (an attribute), and an "Address" beside a "Who" is where that person lives
_ADDRESS_WORDS = {"address", "location", "where", "point", "spot", "destination", "waypoint", "node", "poi"}
_INDEX_WORDS = {"id", "no", "nr", "number", "#", "key", "code", "ticket", "ref", "reference", "job", "task", "order"}
_INDEX_WORDS |= {"cust no"}


def label_rank(header: str) -> int | None:
    """0 for a name column ('Name', 'Customer', 'Who'), 1 for an address-like one, 2 for an index or code
    ('#', 'ID', 'Ticket'); None when the header is no label at all."""
    if column_role(header) != "label":
        return None
    low = re.sub(r"\s+", " ", header.strip().strip("*_`").lower())
    bare = re.sub(r"\s*[(\[].*?[)\]]\s*", " ", low).strip().replace("-", " ").replace("_", " ")
    if low in _INDEX_WORDS or bare in _INDEX_WORDS:
        return 2
    return 1 if low in _ADDRESS_WORDS or bare in _ADDRESS_WORDS else 0


_DEFINED = re.compile(
    r"(?<![\w.])(?P<head>[A-Za-z][\w.]{0,19})\s*(?:=|:=|\bis\b|\bare\b|\bmeans\b|\bstands\s+for\b)\s*"
    r"(?:the\s+|an?\s+)?(?P<word>[A-Za-z][\w-]{0,19}(?:\s+[A-Za-z][\w-]{0,19})?)"
)
# "grid is x, y": the header is both coordinates, not x ("e = x, n = y" defines two headers)
_PAIRED = re.compile(r"\s*[,/]\s*[A-Za-z]\b(?!\s*(?:=|is\b|are\b|means\b))")


_POSITION_WORDS = {"pos", "position", "coord", "coords", "coordinate", "grid", "map", "loc", "location", "plan", "gps"}
_AXES = {"x", "y", "lat", "lon", "lng", "latitude", "longitude", "east", "north", "easting", "northing"}
_UNIT_SUFFIXES = {"km", "m", "mi", "miles", "min", "mins", "minutes", "h", "hrs", "hours", "kg", "t", "deg", "units"}
_DEFINABLE = ("x", "y", "lat", "lon", "demand", "service", "prize")


_DEFINED_PAIR = re.compile(
    r"(?<![\w.])(?P<a>[A-Za-z]\w{0,9})\s*/\s*(?P<b>[A-Za-z]\w{0,9})\s+(?:are|=|is|mean|means|stand\s+for)\s+"
    r"(?:the\s+)?(?:grid\s+|map\s+)?(?P<wa>[A-Za-z]+)\s*/\s*(?P<wb>[A-Za-z]+)"
)
_COMPASS_HEADER = {
    axis: re.compile(
        rf"(?:^|[|,;\t{{])\s*[\"']?{axis}[\"']?\s*(?:\((?:km|m|mi|miles|metres|meters)\)\s*)?(?:[|,;\t]|[\"']?\s*:(?!\w))",
        re.IGNORECASE | re.MULTILINE,
    )
    for axis in "en"
}  # a header cell or a JSON/YAML key that is the single letter E or N
IGNORED = "ignored"  # a column the text says to ignore: "the hours column is just for us, ignore it"
_IGNORED_COLUMN = re.compile(
    r"\b(?:ignore|disregard|skip)\s+(?:the\s+)?[\"'`*]?(?P<a>[\w ]{1,25}?)[\"'`*]?\s+column\b|"
    r"\b(?:the\s+)?[\"'`*]?(?P<b>[\w ]{1,25}?)[\"'`*]?\s+column\s+(?:is|are)\s+(?:just\s+|only\s+|purely\s+)?"
    r"(?:for\s+(?:us|me|reference|info\w*|our\s+\w+)|informational|irrelevant|not\s+(?:used|needed|relevant)|"
    r"to\s+be\s+ignored|ignored)\b",
    re.IGNORECASE,
)


def defined_roles(text: str) -> dict[str, str]:
    """Headers the text defines: "e = x, n = y", "Easting = x and Northing = y", "q_i is the demand of
    customer i" -> {"e": "x", "n": "y", "easting": "x", "northing": "y", "q_i": "demand"}; a header the
    text says to ignore maps to IGNORED."""
    found: dict[str, str] = {}
    for match in _DEFINED_PAIR.finditer(text):  # "e/n are grid east/north": two headers at once
        for head, word in ((match.group("a"), match.group("wa")), (match.group("b"), match.group("wb"))):
            role = next((r for r in _DEFINABLE if word.lower() in ROLE_WORDS[r]), None)
            if role is not None:
                found.setdefault(head.lower(), role)
    if all(_COMPASS_HEADER[axis].search(text) for axis in "en"):
        found.setdefault("e", "x")  # headers or keys "E (km)" and "N (km)", {"e": 31, "n": 12}: east, north
        found.setdefault("n", "y")
    for match in _IGNORED_COLUMN.finditer(text):
        header = (match.group("a") or match.group("b")).strip().lower()
        found[re.sub(r"^(?:the|this|that)\s+", "", header)] = IGNORED
    for match in _DEFINED.finditer(text):
        if _PAIRED.match(text, match.end()):
            continue
        head = match.group("head").lower()
        if column_role(head) is not None and len(head) > 2:
            continue  # "the window is when ..." describes a known column; "e = x" renames a letter
        words = match.group("word").lower().split()
        for word in (" ".join(words), words[0]):
            role = next((r for r in _DEFINABLE if word in ROLE_WORDS[r]), None)
            if role is not None:
                found.setdefault(head, role)
                break
    return found


def column_role(header: str, defined: dict[str, str] | None = None) -> str | None:
    """'Pallets' -> 'demand', 'Service (min)' -> 'service', 'Y' -> 'y'; None for an unknown header. A header
    the text defines ('e = x') means what it says."""
    if defined:
        key = header.strip().strip("*_`\"'").lower()
        for name in (key, re.sub(r"\s*[(\[][^)\]]*[)\]]\s*$", "", key)):  # "E (km)" as defined "E"
            if (meant := defined.get(name)) is not None:
                return None if meant == IGNORED else meant
    low = re.sub(r"\s+", " ", header.strip().strip("*_`").lower())
    bare = re.sub(r"\s*[(\[].*?[)\]]\s*", " ", low).strip().replace("-", " ")
    for text in (low, bare, bare.replace("_", " ")):
        for role, words in ROLE_WORDS.items():
            if text in words:
                return role
    parts = re.split(r"[\s_]+", bare)
    if len(parts) == 2 and parts[1] in _UNIT_SUFFIXES and parts[0] != bare:
        return column_role(parts[0], defined)  # "x_km", "demand kg", "service_min": a column and its unit
    if len(parts) == 2 and (parts[0] in _POSITION_WORDS) != (parts[1] in _POSITION_WORDS):
        axis = parts[1] if parts[0] in _POSITION_WORDS else parts[0]
        if axis in _AXES:
            return column_role(axis)  # "Pos X", "grid_y", "x position", "coord lat"
    for role in ("window", "service", "demand", "prize", "earliest", "latest"):  # "pickup window" is a window
        if any(len(w) > 3 and w in bare for w in ROLE_WORDS[role]):
            return role
    if re.search(r"\blat", bare):
        return "lat"
    if re.search(r"\blo?ng", bare):
        return "lon"
    return None


_HHMM = re.compile(r"(?:[01]\d|2[0-3])[0-5]\d")  # four digits of a 24-hour clock: two 0700-0800 are a window


def parse_window(text: str) -> tuple[float, float] | None:
    """'9:00-10:00' -> (540, 600), '[30, 60]' -> (30, 60), 'between 9am and 11am' -> (540, 660)."""
    cleaned = re.sub(
        r"\b(?:between|from|after|not\s+before|no\s+earlier\s+than)\b|(?<=\d)\s*\((?=\s*(?:till|until|to|but)\b)",
        " ",
        text,
        flags=re.IGNORECASE,
    ).strip()  # "after 3pm, till 5pm" and "from 15:00 (till 16:30 at the latest)" are windows
    match = _WINDOW.search(cleaned)
    if match is None:
        return None
    first, second = match.group(1).strip(), match.group(2).strip()
    suffix = re.search(r"([ap])\.?m\.?$", second, re.IGNORECASE)
    if suffix and re.fullmatch(r"\d{1,2}(?::\d\d)?", first):
        first = f"{first} {suffix.group(1)}m"  # "9-11am": the suffix belongs to both
    tail = cleaned[match.end() : match.end() + 6]
    if re.fullmatch(r"\d{1,2}", first) and re.fullmatch(r"\d{1,2}", second) and re.match(r"\s*[ap]\.?m", tail, re.I):
        meridian = re.match(r"\s*([ap])", tail, re.I).group(1)  # type: ignore[union-attr]
        first, second = f"{first} {meridian}m", f"{second} {meridian}m"
    if _HHMM.fullmatch(first) and _HHMM.fullmatch(second):
        first, second = f"{first[:2]}:{first[2:]}", f"{second[:2]}:{second[2:]}"  # "0700-0800": 24-hour clock
    clock_first, clock_second = bool(CLOCK_RE.fullmatch(first)), bool(CLOCK_RE.fullmatch(second))
    if clock_first != clock_second:  # "between 10:30 and 12", "9 to 11:30": the bare side is an hour too
        if not clock_first and re.fullmatch(r"\d{1,2}", first) and int(first) <= 24:
            first = f"{first}:00"
        if not clock_second and re.fullmatch(r"\d{1,2}", second) and int(second) <= 24:
            second = f"{second}:00"
    early, late = time_value(first), time_value(second)
    if early is None or late is None:
        return None
    return (early, late) if early <= late else None


def fill_cell(place: Place, role: str, cell: str) -> None:
    """Set what one cell says about a place; empty or '-' cells say nothing."""
    text = cell.strip().strip("\"'`")
    if not text or text in ("-", "–", "—", "n/a", "na", "none", "null"):
        return
    if role in ("x", "y", "lat", "lon", "demand", "prize"):
        if role in ("demand", "prize") and re.search(r"\d[:h.]\d\d\s*[-–—]|\d\s*[ap]\.?m\b", text, re.IGNORECASE):
            return  # "07:40-08:00" under an amount's column is a time: left for the unread-cell question
        value = parse_number(text)
        if value is not None:
            setattr(place, role, value)
    elif role == "service":
        value = time_value(text)
        if value is not None:
            place.service = value
    elif role == "window":
        place.window = parse_window(text)
    elif role in ("earliest", "latest"):
        value = time_value(text)
        if value is None:
            return
        early, late = place.window if place.window is not None else (None, None)
        early, late = (value, late) if role == "earliest" else (early, value)
        place.window = (early if early is not None else 0.0, late if late is not None else float("inf"))
    elif role in ("coords", "latlon"):
        numbers = re.findall(r"[-+]?\d+(?:\.\d+)?", text)
        if len(numbers) == 2:
            a, b = float(numbers[0]), float(numbers[1])
            if role == "latlon":
                place.lat, place.lon = a, b
            else:
                place.x, place.y = a, b
    elif role == "role":
        low = text.lower()
        place.role = "depot" if any(w in low for w in DEPOT_ROLE_WORDS) else "stop"
    elif role == "day":
        value = parse_number(text)
        place.day = int(value) if value is not None else None
    elif role == "group":
        place.group = text
