"""Solomon VRPTW .txt files (also Gehring-Homberger): a name, a VEHICLE block and a CUSTOMER table.

Read under the DIMACS 2021 / CVRPLIB convention the benchmarks use: distances and travel times are
Euclidean truncated to one decimal (Metric.euclidean_trunc1), the objective is distance only, and at most
NUMBER vehicles may leave. Labels are the customer numbers as written; the first row is the depot ("0").
"""

from __future__ import annotations

from dataclasses import dataclass

from app.problem.constraints import Capacity, TimeWindows
from app.problem.instances.common import (
    MAX_LOCATIONS,
    MAX_ROUTES,
    InstanceError,
    build_spec,
    check_coordinate,
    checked,
    integer,
    label_of,
    number,
    shown,
    split_lines,
)
from app.problem.spec import Location, Metric, ProblemSpec, RoutesSpec

COLUMNS = "CUST NO., XCOORD., YCOORD., DEMAND, READY TIME, DUE DATE, SERVICE TIME"
MAX_HEADER_LINES = 2  # column titles between a block name and its numbers


@dataclass(frozen=True)
class _Line:
    number: int
    text: str

    @property
    def tokens(self) -> list[str]:
        return self.text.split()

    def is_numeric(self) -> bool:
        return number(self.tokens[0]) is not None


@dataclass(frozen=True)
class _Customer:
    node: int
    x: float
    y: float
    demand: float
    ready: float
    due: float
    service: float
    line: int


class _Lines:
    """The non-blank lines, read front to back, remembering where the text ends for messages."""

    def __init__(self, text: str) -> None:
        raw = split_lines(text)
        self.items = [_Line(i, line.strip()) for i, line in enumerate(raw, start=1) if line.strip()]
        self.position = 0
        self.last = len(raw)

    def peek(self) -> _Line | None:
        return self.items[self.position] if self.position < len(self.items) else None

    def take(self, what: str) -> _Line:
        line = self.peek()
        if line is None:
            raise InstanceError(f"the text ends before {what} (is the file cut short?)", self.last or None)
        self.position += 1
        return line


def parse_solomon(text: str) -> ProblemSpec:
    """A Solomon text as a VRPTW: capacity, windows, service times, at most NUMBER routes from the depot."""
    lines = _Lines(text)
    if lines.peek() is None:
        raise InstanceError("the text is empty")
    title = _name(lines)
    vehicles, capacity = _vehicle_block(lines)
    rows = _customer_block(lines)
    depot, customers = rows[0], rows[1:]
    locations = [
        checked(Location, depot.line, label=label_of(depot.node), x=depot.x, y=depot.y, service_time=depot.service)
    ]
    locations += [
        checked(
            Location,
            c.line,
            label=label_of(c.node),
            x=c.x,
            y=c.y,
            demand=c.demand,
            service_time=c.service,
            window=(c.ready, c.due),
        )
        for c in customers
    ]
    return build_spec(
        name=title,
        locations=locations,
        metric=Metric.euclidean_trunc1,
        routes=RoutesSpec(
            count=None,
            min_count=1 if customers else 0,
            max_count=vehicles,
            empty_allowed=True,
            start=label_of(depot.node),
        ),
        constraints=[
            Capacity(capacity=capacity),
            TimeWindows(speed=1.0, start_time=depot.ready, end_by=depot.due),
        ],
    )


def _name(lines: _Lines) -> str | None:
    first = lines.peek()
    assert first is not None
    if first.text.upper() == "VEHICLE":
        return None
    lines.take("the name")
    return first.text


def _expect_word(lines: _Lines, word: str) -> None:
    line = lines.take(f"the {word} block")
    if line.text.upper() != word:
        raise InstanceError(f"expected {word!r}, got {shown(line.text)!r}", line.number)


def _numbers_after_header(lines: _Lines, block: str, width: int) -> _Line:
    """The first numeric line after at most MAX_HEADER_LINES lines of column titles."""
    for _ in range(MAX_HEADER_LINES + 1):
        line = lines.take(f"the numbers of the {block} block")
        if line.is_numeric():
            return line
    raise InstanceError(f"expected {width} numbers in the {block} block, got {shown(line.text)!r}", line.number)


def _row(line: _Line, block: str, width: int) -> list[float]:
    values = [number(t) for t in line.tokens]
    if len(values) != width or any(v is None for v in values):
        raise InstanceError(f"expected {width} numbers in the {block} block, got {shown(line.text)!r}", line.number)
    return [v for v in values if v is not None]


def _vehicle_block(lines: _Lines) -> tuple[int, float]:
    """VEHICLE / NUMBER CAPACITY / <number> <capacity>."""
    _expect_word(lines, "VEHICLE")
    line = _numbers_after_header(lines, "VEHICLE", 2)
    count, capacity = _row(line, "VEHICLE", 2)
    if not count.is_integer() or not 1 <= count <= MAX_ROUTES:
        raise InstanceError(
            f"the vehicle NUMBER must be a whole number from 1 to {MAX_ROUTES}, got {count:g}", line.number
        )
    if capacity <= 0:
        raise InstanceError(f"the vehicle CAPACITY must be greater than 0, got {capacity:g}", line.number)
    return int(count), capacity


def _customer_block(lines: _Lines) -> list[_Customer]:
    """CUSTOMER / column titles / one row of 7 numbers per customer, the depot first."""
    _expect_word(lines, "CUSTOMER")
    first = _numbers_after_header(lines, "CUSTOMER", 7)
    rows = [_customer(first)]
    seen = {rows[0].node: first.number}
    while (line := lines.peek()) is not None and len(rows) <= MAX_LOCATIONS:
        lines.take("a customer")
        row = _customer(line)
        if row.node in seen:
            raise InstanceError(f"customer {row.node} appears twice (first on line {seen[row.node]})", line.number)
        seen[row.node] = line.number
        rows.append(row)
    if len(rows) > MAX_LOCATIONS:
        raise InstanceError(f"more than the {MAX_LOCATIONS} locations a problem may have")
    return rows


def _customer(line: _Line) -> _Customer:
    node, x, y, demand, ready, due, service = _row(line, "CUSTOMER", 7)
    whole = integer(line.tokens[0])
    if whole is None or whole < 0:
        raise InstanceError(f"customer number {line.tokens[0]!r} is not a whole number >= 0", line.number)
    for value, what in ((demand, "DEMAND"), (service, "SERVICE TIME")):
        if value < 0:
            raise InstanceError(f"customer {whole} has a negative {what} {value:g}", line.number)
    if ready > due:
        raise InstanceError(f"customer {whole} has READY TIME {ready:g} after DUE DATE {due:g}", line.number)
    return _Customer(
        whole,
        check_coordinate(x, line.number, "XCOORD."),
        check_coordinate(y, line.number, "YCOORD."),
        demand,
        ready,
        due,
        service,
        line.number,
    )
