"""Tabular layouts: markdown tables, CSV / semicolon / tab separated rows, and aligned "name x y" columns.

Each reader finds blocks of lines, decides what each column means (from a header row, a hint such as
"(columns are name, x, y)", or position), and turns each row into a Place. The line numbers a block used
are returned so the prose readers do not read the same numbers again.
"""

from __future__ import annotations

import csv
import functools
import re
from collections import Counter
from dataclasses import dataclass, field

from app.interpret.columns import column_role, defined_roles, fill_cell, label_rank
from app.interpret.labels import clean
from app.interpret.places import Place
from app.interpret.units import CLOCK

NUMERIC = re.compile(r"^\s*[-+]?(?:\d+(?:\.\d+)?|\.\d+)\s*$")
TIMEISH = re.compile(rf"^\s*(?:{CLOCK})(?:\s*[-–]\s*(?:{CLOCK}))?\s*$", re.IGNORECASE)
_HINT = re.compile(r"\(([^()]{3,80})\)|columns?\s*(?:are|:|=)\s*([^.\n]{3,80})", re.IGNORECASE)


@dataclass
class TableReading:
    """Places read from tables, and the line numbers the tables occupied."""

    places: list[Place] = field(default_factory=list)
    used_lines: set[int] = field(default_factory=set)
    coordinates: str | None = None  # "xy" or "latlon" when a header said so
    prose: list[str] = field(default_factory=list)  # what a notes column says, as "<name>: <note>"
    unread: list[str] = field(
        default_factory=list
    )  # "Fenwick Rd slot_a: 08:00": a cell its column's role could not read
    unlocated: list[str] = field(default_factory=list)  # a named row whose position is "tbc", "?" or blank


def hint_roles(text: str) -> list[str] | None:
    """Column meanings from a hint like '(x, y, demand)' or 'columns are name, x, y'."""
    for match in _HINT.finditer(text):
        body = match.group(1) or match.group(2)
        parts = [p for p in re.split(r"\s*(?:,|/|;|\band\b)\s*", body.strip()) if p]
        roles = _roles_of_all(parts)
        if roles is not None and ({"x", "y"} <= set(roles) or {"lat", "lon"} <= set(roles)):
            return roles
    return None


def _roles_of_all(parts: list[str]) -> list[str] | None:
    """Each part's role, or None at the first part that has none ('(3, 4)' is a coordinate, not a hint)."""
    roles = []
    for part in parts:
        role = column_role(part)
        if role is None:
            return None
        roles.append(role)
    return roles


def _is_number(cell: str) -> bool:
    return bool(NUMERIC.match(cell))


def _header_roles(cells: list[str], defined: dict[str, str] | None = None) -> list[str | None] | None:
    """Roles when `cells` is a header row (mostly words, at least a coordinate pair recognised)."""
    if any(_is_number(c) for c in cells):
        return None
    roles = [column_role(c, defined) for c in cells]
    letters = [re.sub(r"\s*\((?:km|m|mi|miles)\)$", "", c.strip().strip("*_`").lower()) for c in cells]
    if not {"x", "y"} & set(roles) and "e" in letters and "n" in letters:  # "| # | Spot | E | N |": east, north
        roles = ["x" if c == "e" else "y" if c == "n" else r for c, r in zip(letters, roles, strict=True)]
    found = set(roles)
    if {"x", "y"} <= found or {"lat", "lon"} <= found or found & {"coords", "latlon"}:
        if "label" not in found and roles and roles[0] is None:
            roles[0] = "label"
        return roles
    return None


def _one_label(header: list[str], roles: list[str | None], rows: list[list[str]]) -> list[str | None]:
    """The roles with one label column: the most name-like header whose cells tell the rows apart ("Customer"
    over "#" or "ID", a "Location" over a "Job" that repeats for a pickup and its drop); the other label
    columns are attributes of the place."""
    columns = [i for i, r in enumerate(roles) if r == "label"]
    if len(columns) == 1 and not _pairs_rows(roles, rows):
        named = _name_column(header, roles, rows, columns[0])
        if named is not None:
            return [("label" if i == named else None) if i in (named, columns[0]) else r for i, r in enumerate(roles)]
    if len(columns) < 2 or _pairs_rows(roles, rows):
        return roles

    def order(i: int) -> tuple[bool, int, int]:
        cells = [r[i].strip() for r in rows if i < len(r)]
        distinct = len(set(cells)) == len(cells) and not all(_is_number(c) for c in cells)
        rank = label_rank(header[i]) if i < len(header) else None
        return (not distinct, 2 if rank is None else rank, i)

    best = min(columns, key=order)
    return [r if r != "label" or i == best else None for i, r in enumerate(roles)]


_NOT_NAMES = re.compile(
    r"note|comment|remark|phone|tel|mobile|contact|access|info|instruction|descr|email|status|type|kind", re.I
)


def _name_column(header: list[str], roles: list[str | None], rows: list[list[str]], index: int) -> int | None:
    """Beside an index label column ("#", "Ref" of 1, 2, 3), the one unnamed column of distinct words, filled
    in every row ("Outlet"), is the name; notes, phones and types never are."""
    cells = [r[index] for r in rows if index < len(r)]
    if label_rank(header[index]) != 2 and not all(_is_number(c) for c in cells):
        return None
    found = []
    for i, role in enumerate(roles):
        column = [r[i].strip() for r in rows if i < len(r)]
        if role is not None or i >= len(header) or _NOT_NAMES.search(header[i]) or len(column) < len(rows):
            continue
        words = all(c and re.search(r"[^\W\d_]", c) for c in column)
        if words and len(set(column)) == len(column) and all(len(c) <= 60 for c in column):
            found.append(i)
    return found[0] if len(found) == 1 else None


_NOTE_HEADER = re.compile(r"^\W*(?:notes?|comments?|remarks?|access|instructions?|info|special|restrictions?)\b", re.I)


def _notes(header: list[str], roles: list[str | None], rows: list[list[str]], places: list[Place]) -> list[str]:
    """The cells of a notes column as sentences about their place ("Hollis Garage: closes at 5"), so the
    constraint readers read or ask about them without reading the row itself as a sentence."""
    label = next((i for i, r in enumerate(roles) if r == "label"), None)
    timed = [
        i
        for i, r in enumerate(roles)
        if r is None
        and sum(bool(TIMEISH.match(row[i].strip())) for row in rows if i < len(row)) >= max(1, len(rows) // 2)
    ]
    notes = (
        [i for i, h in enumerate(header) if roles[i] is None and (_NOTE_HEADER.search(h) or i in timed)]
        if label is not None
        else []
    )  # a column of clock times nobody read is said as "Name window_x: 08:00", so the readers take it or ask
    found = {p.label for p in places}
    lines = []
    for row in rows:
        name = clean(row[label]) if label is not None and label < len(row) else ""
        for i in notes:
            cell = row[i].strip() if i < len(row) else ""
            if name in found and cell and cell not in ("-", "–", "—"):
                lines.append(f"{name}: {cell}" if i not in timed else f"{name} {clean(header[i])}: {cell}")
    return lines


def without_tables(text: str) -> str:
    """The text with every line a table reader used left blank: a row is data, never a sentence
    ("141 Kings Road 34 70 07700 900141 tenant home after 2" states no order)."""
    used = read_tables(text).used_lines
    return "\n".join("" if i in used else line for i, line in enumerate(text.splitlines()))


_PICKUP_CELL = re.compile(r"\b(?:pick\s*-?\s*up|collect\w*|load\w*)\b", re.IGNORECASE)
_DROP_CELL = re.compile(r"\b(?:drop\w*|deliver\w*|unload\w*)\b", re.IGNORECASE)


# True once app/interpret/locations.py adds TableReading.prose to the prose the constraint readers read:
# then a pickup/drop table is named by its place column and its pairs reach them as sentences
PAIRS_HANDED_ON = True


def _pairs_rows(roles: list[str | None], rows: list[list[str]]) -> bool:
    """True when a type column pairs pickup rows with drop rows ("J1 | pickup | ...", "J1 | drop | ...") and
    the pairing cannot be handed on (PAIRS_HANDED_ON): the rows keep their first label column and the
    repeated "J1" is asked about rather than planned without the order."""
    return not PAIRS_HANDED_ON and _pickup_table(roles, rows)


def _pickup_table(roles: list[str | None], rows: list[list[str]]) -> bool:
    cells = [r[i] for r in rows for i, role in enumerate(roles) if role == "role" and i < len(r)]
    return any(_PICKUP_CELL.search(c) for c in cells) and any(_DROP_CELL.search(c) for c in cells)


def pickup_sentences(header: list[str], roles: list[str | None], rows: list[list[str]]) -> list[str]:
    """'pick up at A and deliver to B' for each value of a label column shared by one pickup row and one drop
    row ("J1 | pickup | Print Shop 4", "J1 | drop | Law Office Berger"), named by the chosen label column."""
    if not _pickup_table(roles, rows):
        return []
    kind = next(i for i, r in enumerate(roles) if r == "role")
    label = next((i for i, r in enumerate(roles) if r == "label"), None)
    keys = [i for i, h in enumerate(header) if i != label and label_rank(h) is not None]
    if label is None or not keys:
        return []
    sentences = []
    for key in keys:
        groups: dict[str, list[list[str]]] = {}
        for row in rows:
            groups.setdefault(row[key].strip(), []).append(row)
        for members in groups.values():
            picks = [clean(r[label]) for r in members if _PICKUP_CELL.search(r[kind])]
            drops = [clean(r[label]) for r in members if _DROP_CELL.search(r[kind])]
            if len(picks) == 1 and len(drops) == 1 and len(members) == 2:
                sentences.append(f"pick up at {picks[0]} and deliver to {drops[0]}")
        if sentences:
            return sentences
    return []


_PAIR_CELL = re.compile(
    r"\s*[(\[]?\s*(?:x\s*[:=]?\s*)?[-+]?\d+(?:\.\d+)?\s*(?:[,;/]\s*|\s+)(?:y\s*[:=]?\s*)?[-+]?\d+(?:\.\d+)?\s*[)\]]?\s*",
    re.IGNORECASE,
)  # "x:40 y:70", "(40, 70)", "40/70": one cell holding both coordinates


def _pair_column_roles(
    header: list[str], rows: list[list[str]], defined: dict[str, str] | None
) -> list[str | None] | None:
    """Roles for a header without x and y over one column whose every cell is a coordinate pair ("Location" of
    "x:40 y:70"); the other columns keep what their headers say."""
    width = len(header)
    pairs = [i for i in range(width) if all(i < len(r) and _PAIR_CELL.fullmatch(r[i]) for r in rows)]
    if len(pairs) != 1 or any(_is_number(c) for c in header):
        return None
    roles = [column_role(c, defined) if i != pairs[0] else "coords" for i, c in enumerate(header)]
    if "label" not in roles:
        first = next((i for i, r in enumerate(roles) if r is None), None)
        if first is None:
            return None
        roles[first] = "label"
    return roles


def _positional_roles(rows: list[list[str]], hint: list[str] | None) -> list[str | None]:
    """Roles for a table without a header: label column, then x, y, then what the hint says. A coordinate
    or an amount is never read from a cell with words in it ("12 portions", "08h00-09h00")."""
    width = len(rows[0])
    label_col = next((i for i in range(width) if not all(_is_number(r[i]) for r in rows)), None)
    numeric = [i for i in range(width) if i != label_col]
    if label_col is None and width >= 3:
        label_col, numeric = 0, list(range(1, width))
    roles: list[str | None] = [None] * width
    if label_col is not None:
        roles[label_col] = "label"
    wanted = [r for r in (hint or ["x", "y", "demand", "service"]) if r != "label"]
    for col, role in zip(numeric, wanted, strict=False):
        roles[col] = role
    numbers = [i for i, r in enumerate(roles) if r in ("x", "y", "lat", "lon", "demand", "prize", "service")]
    if any(not _is_number(r[i]) and r[i].strip() not in ("", "-") for r in rows for i in numbers if i < len(r)):
        return [None] * width  # "08h00-09h00" under no header is no demand: a guess would answer another problem
    return roles


_SAYS_NOTHING = re.compile(
    r"|[-–—]|n/?a|none|null|no|nil|any(?:\s*time)?|anytime|all\s+day|flexible|open|whenever|free",
    re.IGNORECASE,
)  # cells that give no value: no window, no amount


def rows_to_places(
    rows: list[list[str]],
    roles: list[str | None],
    start_number: int = 1,
    unread: list[str] | None = None,
    header: list[str] | None = None,
    unlocated: list[str] | None = None,
) -> list[Place]:
    """One Place per row; a row without a label column is named by its position ('1', '2', ...). A cell its
    column's role cannot read ("08:00" under a "window" column) goes to `unread`, to be asked about."""
    places = []
    for number, row in enumerate(rows, start=start_number):
        label_cells = [c for c, r in zip(row, roles, strict=False) if r == "label"]
        label = clean(label_cells[0]) if label_cells and clean(label_cells[0]) else str(number)
        place = Place(label=label)
        for index, (cell, role) in enumerate(zip(row, roles, strict=False)):
            if role is not None and role != "label":
                before = dict(vars(place))
                fill_cell(place, role, cell)
                said = not _SAYS_NOTHING.fullmatch(cell.strip().strip("\"'`"))
                if said and vars(place) == before and unread is not None and role not in ("x", "y", "lat", "lon"):
                    column = clean(header[index]) if header and index < len(header) else role
                    unread.append(f"{label} {column}: {cell.strip()}")
        if place.located:
            places.append(place)
        elif unlocated is not None and label_cells and clean(label_cells[0]):
            unlocated.append(label)  # "Elm Farm (new this term) | tbc | tbc": a stop whose place is not known yet
    return places


def _coordinates(roles: list[str | None]) -> str:
    return "latlon" if "lat" in roles or "latlon" in roles else "xy"


def read_markdown(lines: list[str], out: TableReading, defined: dict[str, str] | None = None) -> None:
    """Pipe tables: a header row, an optional |---| rule, then data rows."""
    i = 0
    while i < len(lines):
        if lines[i].count("|") < 2 or i in out.used_lines:
            i += 1
            continue
        block = []
        j = i
        while j < len(lines) and lines[j].count("|") >= 2:
            block.append(j)
            j += 1
        rows = [[c.strip() for c in lines[k].strip().strip("|").split("|")] for k in block]
        rows = [r for r in rows if not all(re.fullmatch(r":?-{2,}:?|", c) for c in r)]
        if len(rows) >= 2:
            roles = _header_roles(rows[0], defined) or _pair_column_roles(rows[0], rows[1:], defined)
            header = rows[0] if roles is not None else None
            data = rows[1:] if roles is not None else rows
            if roles is None:
                roles = _positional_roles(data, hint_roles(_around(lines, i, j)))
            else:
                roles = _one_label(rows[0], roles, data)
            width = len(roles)
            data = [r + [""] * (width - len(r)) for r in data]
            skipped: list[str] = []
            missing: list[str] = []
            header_row = rows[0] if len(data) < len(rows) else None
            places = rows_to_places(data, roles, unread=skipped, header=header_row, unlocated=missing)
            if places:
                out.unread += skipped  # only from a block taken as a table
                out.unlocated += missing
                out.places += places
                out.prose += _notes(rows[0], roles, data, places) if header is not None else []
                out.prose += pickup_sentences(rows[0], roles, data) if header is not None and PAIRS_HANDED_ON else []
                out.used_lines.update(block)
                out.coordinates = out.coordinates or _coordinates(roles)
        i = j


def _around(lines: list[str], start: int, end: int) -> str:
    """The lines just before and after a block, where people write what the columns mean."""
    return "\n".join(lines[max(0, start - 2) : start] + lines[end : end + 2])


def _split(line: str, delimiter: str) -> list[str]:
    if len(delimiter) > 1:  # " / ": no quoting to honour
        return [c.strip() for c in line.split(delimiter)]
    return [c.strip() for c in next(csv.reader([line], delimiter=delimiter, skipinitialspace=True))]


_DECIMAL_COMMA = re.compile(r"\s*[-+]?\d+,(?:\d{1,2}|\d{4,})\s*")


def _decimal_point(cell: str) -> str:
    """'41,5' in a semicolon or tab sheet is 41.5 (a comma cannot separate its cells); '1,200' stays, as it
    may be a thousand and two hundred."""
    return cell.replace(",", ".") if _DECIMAL_COMMA.fullmatch(cell) else cell


def _delimiter(line: str) -> str | None:
    """The separator of a CSV-like line: tab, semicolon, a spaced slash ("Oak Avenue / 5 / (2.0, 3.0)") or comma,
    with at least three fields."""
    for delimiter in ("\t", ";", " / ", " - ", " — ", " – ", ","):
        if line.count(delimiter) >= 2:
            return delimiter
    return None


_PLACING = ("label", "x", "y", "lat", "lon", "coords", "latlon")


_PLACEHOLDER = re.compile(r"(?i:tbc|tba|tbd|\?+|unknown|n/?a|-|–|—|pending|later|)")


def _placeholder_row(cells: list[str], roles: list[str | None] | None) -> bool:
    """A named row under a header whose position is not known yet: "Elm Farm (new this term) | tbc | tbc"."""
    if roles is None or "label" not in roles:
        return False
    placing = [c for c, r in zip(cells, roles, strict=False) if r in ("x", "y", "lat", "lon", "coords", "latlon")]
    named = [c for c, r in zip(cells, roles, strict=False) if r == "label" and c.strip()]
    return bool(placing) and bool(named) and all(_PLACEHOLDER.fullmatch(c.strip()) for c in placing)


def _clean_row(cells: list[str], roles: list[str | None] | None = None) -> bool:
    """A data row: at least two numbers, and no cell that looks like prose or an inline coordinate. Under a
    header, only the cells of known columns are judged: a phone "(555) 201-3341" is no coordinate."""
    pairs = [c for c, r in zip(cells, roles or [], strict=False) if r == "coords" and _PAIR_CELL.fullmatch(c)]
    numbers = sum(1 for c in cells if _is_number(c)) + 2 * len(pairs)  # "(2.0, 3.0)" under "position": both
    judged = cells if roles is None else [c for c, r in zip(cells, roles, strict=False) if r is not None]
    named = [] if roles is None else [c for c, r in zip(cells, roles, strict=False) if r == "label"]
    bad = any(  # under a header a name may hold brackets: "Kaur Family (no. 2)"
        re.search(r"[:=()\[\]]", c) and not TIMEISH.match(c) and c not in pairs and c not in named for c in judged
    )
    return numbers >= 2 and not bad and all(len(c) <= 60 for c in judged)


def _pairs_split(rows: list[list[str]]) -> list[list[str]]:
    """Rows without a header whose one column holds a coordinate pair in every row ("15,85", "(2, 3)"): that
    column as two, so a hint like "(units, x, y)" reads each number."""
    width = len(rows[0]) if rows else 0
    pairs = [
        i for i in range(width) if all(i < len(r) and _PAIR_CELL.fullmatch(r[i]) and not _is_number(r[i]) for r in rows)
    ]
    if len(pairs) != 1:
        return rows
    at = pairs[0]
    split = []
    for row in rows:
        numbers = re.findall(r"[-+]?\d+(?:\.\d+)?", row[at])
        split.append([*row[:at], *numbers[:2], *row[at + 1 :]])
    return split


def read_delimited(lines: list[str], out: TableReading, defined: dict[str, str] | None = None) -> None:
    """CSV-like blocks (comma, semicolon or tab) with or without a header row."""
    i = 0
    while i < len(lines):
        delimiter = _delimiter(lines[i]) if i not in out.used_lines else None
        if delimiter is None:
            i += 1
            continue
        width = len(_split(lines[i], delimiter))
        header = _header_roles(_split(lines[i], delimiter), defined)
        # under a header, a row may end early: a sheet drops the empty cells of its last columns
        shortest = width if header is None else 1 + max(k for k, r in enumerate(header) if r in _PLACING)
        j = i + 1
        while (
            j < len(lines)
            and j not in out.used_lines
            and lines[j].strip()
            and _delimiter(lines[j]) == delimiter
            and shortest <= len(_split(lines[j], delimiter)) <= width
        ):
            j += 1
        rows = [_split(lines[k], delimiter) for k in range(i, j)]
        rows = [r + [""] * (width - len(r)) for r in rows]
        if delimiter in (" / ", " - ", " — ", " – ") and _header_roles(rows[0], defined) is None:
            rows = _pairs_split(rows)  # "Abbott & Sons - 4 - 15,85": a pair, not a decimal comma
        if delimiter != ",":
            rows = [[_decimal_point(c) for c in r] for r in rows]
        roles = _header_roles(rows[0], defined) if rows else None
        header_like = rows and not any(_PAIR_CELL.fullmatch(c) or re.search(r"\d", c) for c in rows[0])
        if roles is None and len(rows) >= 3 and header_like:  # "Farm — litres — location (km)" over rows
            roles = _pair_column_roles(rows[0], rows[1:], defined)
        data = rows[1:] if roles is not None else rows
        if roles is None and len(rows) >= 3 and (second := _header_roles(rows[1], defined)) is not None:
            rows, roles = [rows[1], rows[0], *rows[2:]], second  # "depot,20,20,,," above "job,x_km,y_km,...": a row
            data = rows[1:]  # written before the header it belongs to
        rows_ok = all(_clean_row(r, roles) or _placeholder_row(r, roles) for r in data)
        if data and rows_ok and any(_clean_row(r, roles) for r in data) and (len(data) >= 2 or roles is not None):
            if roles is None:
                roles = _positional_roles(data, hint_roles(_around(lines, i, j)))
            else:
                roles = _one_label(rows[0], roles, data)
            skipped: list[str] = []
            missing: list[str] = []
            header_row = rows[0] if len(data) < len(rows) else None
            places = rows_to_places(data, roles, unread=skipped, header=header_row, unlocated=missing)
            if places:
                out.unread += skipped  # only from a block taken as a table
                out.unlocated += missing
                out.places += places
                out.prose += _notes(rows[0], roles, data, places) if len(data) < len(rows) else []
                handed = len(data) < len(rows) and PAIRS_HANDED_ON
                out.prose += pickup_sentences(rows[0], roles, data) if handed else []
                out.used_lines.update(range(i, j))
                out.coordinates = out.coordinates or _coordinates(roles)
                i = j
                continue
        i += 1


def _spaced_cells(line: str, width: int, named_first: bool) -> list[str] | None:
    """A spaced row's cells: as many as the header has, the first (a name under "name") taking the words
    beyond them ("Unit 3A 8 32" under "name x y")."""
    cells = line.split()
    if len(cells) == width:
        return cells
    extra = len(cells) - width
    if named_first and extra > 0 and not _is_number(cells[0]) and all(_is_number(c) for c in cells[extra + 1 :]):
        return [" ".join(cells[: extra + 1]), *cells[extra + 1 :]]
    return None


def read_spaced(lines: list[str], out: TableReading, defined: dict[str, str] | None = None) -> None:
    """A header of single words ("i x y q_i") over rows with as many space-separated cells ("0 74 27 -"): a
    table typed with spaces, whose labels may be numbers."""
    i = 0
    while i + 2 < len(lines):
        header = lines[i].split()
        roles = _header_roles(header, defined) if len(header) >= 3 and i not in out.used_lines else None
        if roles is None:
            i += 1
            continue
        placing = [k for k, r in enumerate(roles) if r in ("x", "y", "lat", "lon")]
        fit = functools.partial(_spaced_cells, width=len(header), named_first=roles[0] == "label")
        j = i + 1
        while (
            j < len(lines)
            and j not in out.used_lines
            and (cells := fit(lines[j])) is not None
            and all(_is_number(cells[k]) for k in placing)
        ):
            j += 1
        if j - i - 1 >= 2 and len(placing) >= 2:
            rows = [cells for k in range(i + 1, j) if (cells := fit(lines[k])) is not None]
            unread: list[str] = []
            places = rows_to_places(rows, _one_label(header, roles, rows), unread=unread, header=header)
            if len(places) == len(rows):
                out.places += places
                out.unread += unread
                out.used_lines.update(range(i, j))
                out.coordinates = out.coordinates or _coordinates(roles)
                i = j
                continue
        i += 1


_ALIGNED = re.compile(
    r"^\s*(?:[-*•]\s+)?(?P<label>[^\s\d(\[|,;:=\-][^()\[\]|,;:=]*?)\s+"
    r"(?P<values>[-+]?\d+(?:\.\d+)?(?:\s+(?:[-+]?\d+(?:\.\d+)?|\d{1,2}:\d{2}))+)\s*$"
)


_ID_HEADER = re.compile(r"(?:job|id|no\.?|nr|ref|code|#|stop|order|ticket|task)s?", re.IGNORECASE)
_CODE_FIRST = re.compile(r"(?P<code>[A-Z]{0,3}[-#]?\d{1,6}[A-Za-z]?)\s+(?P<name>[A-Za-z].*)")


def read_aligned(lines: list[str], out: TableReading, defined: dict[str, str] | None = None) -> None:
    """'Adams 12 68' rows: a name then numbers separated by spaces, two or more such rows in a block."""
    i = 0
    while i < len(lines):
        if i in out.used_lines or not _ALIGNED.match(lines[i]):
            i += 1
            continue
        j = i
        while j < len(lines) and j not in out.used_lines and _ALIGNED.match(lines[j]):
            j += 1
        if j - i >= 2:
            header = lines[i - 1].split() if i > 0 else []
            header_roles = [column_role(h, defined) for h in header]
            hint = hint_roles(_around(lines, i, j))
            named = set(header_roles)
            if header and all(header_roles) and ({"x", "y"} <= named or {"lat", "lon"} <= named):
                hint = [r for r in header_roles if r is not None]
                out.used_lines.add(i - 1)
            wanted = [r for r in (hint or ["x", "y", "demand", "service"]) if r != "label"]
            counts = Counter(len(m.group("values").split()) for k in range(i, j) if (m := _ALIGNED.match(lines[k])))
            usual = counts.most_common(1)[0][0]
            for k in range(i, j):
                match = _ALIGNED.match(lines[k])
                assert match is not None
                label, values = match.group("label"), match.group("values").split()
                if len(values) > usual and counts[usual] >= 2:  # "Holloway Rd 88   1200   5400" among x y rows
                    label, values = f"{label} {' '.join(values[: len(values) - usual])}", values[len(values) - usual :]
                place = Place(label=clean(label))
                coded_row = _CODE_FIRST.match(place.label) if header[:1] and _ID_HEADER.fullmatch(header[0]) else None
                if coded_row:  # "job  site ..." over "J-101  Holloway Rd 88 ...": the job is what they call it
                    place = Place(label=coded_row.group("code"), aliases={coded_row.group("name"), place.label})
                for role, cell in zip(wanted, values, strict=False):
                    fill_cell(place, role, cell)
                if place.located and place.label:
                    out.places.append(place)
                    out.used_lines.add(k)
            out.coordinates = out.coordinates or ("latlon" if "lat" in wanted else "xy")
        i = j


def read_tables(text: str) -> TableReading:
    """Every tabular block in the text."""
    lines = text.splitlines()
    out = TableReading()
    defined = defined_roles(text)
    read_markdown(lines, out, defined)
    read_delimited(lines, out, defined)
    read_spaced(lines, out, defined)
    read_aligned(lines, out, defined)
    return out
