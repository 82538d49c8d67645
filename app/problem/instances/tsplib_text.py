"""The TSPLIB text layout, shared by .tsp and CVRPLIB .vrp files: `KEY : value` lines and data sections.

Scanning only splits the text into keys and sections (with line numbers); the readers then ask for the
pieces they need, so every complaint can name the line it is about. A section runs until the next key,
section name or EOF line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from app.problem.instances.common import (
    MAX_LOCATIONS,
    InstanceError,
    check_coordinate,
    integer,
    number,
    shown,
    split_lines,
)

_KEYWORD = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\s*(:?)(.*)")


@dataclass(frozen=True)
class Row:
    """One data line of a section: its number, its tokens and its text for messages."""

    line: int
    tokens: list[str]
    text: str


@dataclass
class Section:
    """A data section (NODE_COORD_SECTION, ...) from its name line to the next keyword."""

    name: str
    line: int
    rows: list[Row] = field(default_factory=list)


@dataclass(frozen=True)
class Entry:
    """A `KEY : value` line."""

    value: str
    line: int


@dataclass
class TsplibText:
    """A scanned file: keys and sections by name."""

    keys: dict[str, Entry]
    sections: dict[str, Section]

    def value(self, key: str) -> Entry | None:
        return self.keys.get(key)

    def section(self, name: str) -> Section | None:
        return self.sections.get(name)


def scan(text: str) -> TsplibText:
    """Split the text into keys and sections; anything else outside a section is an error."""
    lines = split_lines(text)
    if not any(line.strip() for line in lines):
        raise InstanceError("the text is empty")
    doc = TsplibText(keys={}, sections={})
    current: Section | None = None
    for line_no, raw in enumerate(lines, start=1):
        stripped = raw.strip()
        if not stripped:
            continue
        match = _KEYWORD.fullmatch(stripped)
        keyword = match.group(1).upper() if match else ""
        if keyword == "EOF":
            break
        if match and keyword.endswith("_SECTION"):
            current = _open_section(doc, keyword, line_no)
            rest = match.group(3).lstrip(":").strip()
            if rest:
                current.rows.append(Row(line_no, rest.split(), rest))
        elif match and match.group(2):
            _add_key(doc, keyword, match.group(3).strip(), line_no)
            current = None
        elif current is not None:
            current.rows.append(Row(line_no, stripped.split(), stripped))
        else:
            raise InstanceError(f"expected a 'KEY : value' line or a section name, got {shown(stripped)!r}", line_no)
    return doc


def _open_section(doc: TsplibText, name: str, line: int) -> Section:
    if name in doc.sections:
        raise InstanceError(f"{name} appears twice (first on line {doc.sections[name].line})", line)
    section = Section(name, line)
    doc.sections[name] = section
    return section


def _add_key(doc: TsplibText, key: str, value: str, line: int) -> None:
    if key in doc.keys:
        raise InstanceError(f"{key} is given twice (first on line {doc.keys[key].line})", line)
    doc.keys[key] = Entry(value, line)


# --- keys ------------------------------------------------------------------------------------------------


def word(doc: TsplibText, key: str) -> tuple[str, int] | None:
    """The first word of a key's value, upper-cased (TYPE : CVRP), with its line."""
    entry = doc.value(key)
    if entry is None:
        return None
    words = entry.value.split()
    if not words:
        raise InstanceError(f"{key} has no value", entry.line)
    return words[0].upper(), entry.line


def whole(doc: TsplibText, key: str, *, least: int) -> int | None:
    """A key that must be a whole number >= least, or None when absent."""
    entry = doc.value(key)
    if entry is None:
        return None
    value = integer(entry.value)
    if value is None or value < least:
        raise InstanceError(f"{key} must be a whole number of at least {least}, got {shown(entry.value)!r}", entry.line)
    return value


def positive(doc: TsplibText, key: str, *, allow_zero: bool = False) -> float | None:
    """A key that must be a number > 0 (or >= 0), or None when absent."""
    entry = doc.value(key)
    if entry is None:
        return None
    value = number(entry.value)
    if value is None or value < 0 or (value == 0 and not allow_zero):
        bound = "0 or more" if allow_zero else "greater than 0"
        raise InstanceError(f"{key} must be a number {bound}, got {shown(entry.value)!r}", entry.line)
    return value


def dimension(doc: TsplibText) -> int:
    """DIMENSION: the number of nodes, depots included."""
    n = whole(doc, "DIMENSION", least=1)
    if n is None:
        raise InstanceError("DIMENSION is missing; it gives the number of nodes")
    if n > MAX_LOCATIONS:
        entry = doc.keys["DIMENSION"]
        raise InstanceError(f"DIMENSION {n} is more than the {MAX_LOCATIONS} locations a problem may have", entry.line)
    return n


def name(doc: TsplibText) -> str | None:
    entry = doc.value("NAME")
    if entry is None:
        return None
    return entry.value.strip() or None


# --- sections --------------------------------------------------------------------------------------------


def require(doc: TsplibText, section: str, why: str) -> Section:
    found = doc.section(section)
    if found is None:
        raise InstanceError(f"{section} is missing; {why}")
    return found


def numbers(section: Section, row: Row, width: int) -> list[float]:
    """The row as exactly `width` numbers."""
    values = [number(token) for token in row.tokens]
    if len(values) != width or any(v is None for v in values):
        raise InstanceError(f"expected {width} numbers in {section.name}, got {shown(row.text)!r}", row.line)
    return [v for v in values if v is not None]


def node_table(section: Section, width: int, n: int) -> dict[int, tuple[list[float], int]]:
    """Rows `node value...` for every node 1..n exactly once: node -> (values, line)."""
    table: dict[int, tuple[list[float], int]] = {}
    for row in section.rows:
        values = numbers(section, row, width)
        node = integer(row.tokens[0])
        if node is None:
            raise InstanceError(f"node number {row.tokens[0]!r} in {section.name} is not a whole number", row.line)
        if not 1 <= node <= n:
            raise InstanceError(f"node {node} in {section.name} is outside 1..{n} (DIMENSION is {n})", row.line)
        if node in table:
            raise InstanceError(
                f"node {node} appears twice in {section.name} (first on line {table[node][1]})", row.line
            )
        table[node] = (values[1:], row.line)
    if len(table) != n:
        missing = next(i for i in range(1, n + 1) if i not in table)
        raise InstanceError(
            f"{section.name} lists {len(table)} nodes, but DIMENSION is {n} (node {missing} is missing)",
            section.line,
        )
    return table


def coordinates(section: Section, n: int) -> list[tuple[float, float]]:
    """`node x y` rows, in node order."""
    table = node_table(section, 3, n)
    out = []
    for node in range(1, n + 1):
        (x, y), line = table[node]
        out.append((check_coordinate(x, line, "coordinate"), check_coordinate(y, line, "coordinate")))
    return out


def stream(section: Section) -> list[float]:
    """Every token of the section as one list of numbers, however the lines wrap (EDGE_WEIGHT_SECTION)."""
    out = []
    for row in section.rows:
        for token in row.tokens:
            value = number(token)
            if value is None:
                raise InstanceError(f"expected numbers in {section.name}, got {shown(token)!r}", row.line)
            out.append(value)
    return out


def node_list(section: Section, n: int) -> list[int]:
    """Node numbers ending with -1 (DEPOT_SECTION, TOUR_SECTION), each in 1..n and listed once."""
    nodes: list[int] = []
    for row in section.rows:
        for token in row.tokens:
            node = integer(token)
            if node is None:
                raise InstanceError(f"expected node numbers in {section.name}, got {shown(token)!r}", row.line)
            if node == -1:
                return _checked_nodes(section, nodes, row.line)
            if not 1 <= node <= n:
                raise InstanceError(f"node {node} in {section.name} is outside 1..{n} (DIMENSION is {n})", row.line)
            if node in nodes:
                raise InstanceError(f"node {node} appears twice in {section.name}", row.line)
            nodes.append(node)
    last = section.rows[-1].line if section.rows else section.line
    raise InstanceError(f"{section.name} does not end with -1 (is the file cut short?)", last)


def _checked_nodes(section: Section, nodes: list[int], line: int) -> list[int]:
    if not nodes:
        raise InstanceError(f"{section.name} lists no nodes before -1", line)
    return nodes
