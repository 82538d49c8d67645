"""A fleet table in the prose: a header naming the vehicles' column and what each carries or when it works,
then one row per vehicle.

    Vehicle | Capacity | Shift        | Break
    Van A   | 12       | 8:00-16:00   | 30 min 12-14
    Van B   | 20       | 9:00-17:00   |

Cells are split on "|", tabs or ";". The vehicles reader (app/interpret/fleet_vehicles.py) takes each row's
name and capacity, the shifts reader (app/interpret/shifts.py) its shift (or start and end) and break, as if
each row were said in words. Rows a place table already took are not prose, and never reach this.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass

_NAME = re.compile(r"^(?:vehicles?|vans?|trucks?|lorr(?:y|ies)|drivers?|names?|fleet|who|id)$", re.IGNORECASE)
_COLUMNS = {
    "capacity": re.compile(
        r"^(?:capacity|cap\.?|carries|load|max(?:imum)?\s+load|payload|crates|boxes|pallets)$", re.I
    ),
    "shift": re.compile(r"^(?:shift|hours|working\s+hours|works?|time\s+window|availability)$", re.I),
    "start": re.compile(r"^(?:start(?:s)?|from|begins?|shift\s+start|on)$", re.I),
    "end": re.compile(r"^(?:end(?:s)?|until|to|finish(?:es)?|shift\s+end|off)$", re.I),
    "break": re.compile(r"^(?:breaks?|lunch|lunch\s+break|pause)$", re.I),
}
_SPLIT = re.compile(r"\s*(?:\||\t|;)\s*")


@dataclass(frozen=True)
class FleetRow:
    """One vehicle's row, its cells by column kind ("capacity", "shift", "start", "end", "break")."""

    name: str
    cells: dict[str, str]


def _cells(line: str) -> list[str]:
    return [c.strip() for c in _SPLIT.split(line.strip().strip("|"))]


def fleet_rows(text: str) -> Iterator[FleetRow]:
    """Each row of each fleet table in the text."""
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        header = _cells(lines[i]) if _SPLIT.search(lines[i]) else []
        kinds = [
            next((k for k, p in _COLUMNS.items() if p.match(h)), "name" if _NAME.match(h) else None) for h in header
        ]
        if not header or kinds[0] != "name" or not any(k in _COLUMNS for k in kinds):
            i += 1
            continue
        i += 1
        while i < len(lines) and _SPLIT.search(lines[i]):
            row = _cells(lines[i])
            i += 1
            if set("".join(row)) <= set("-:= "):
                continue  # the "---|---" line under a Markdown header
            if len(header) > len(row) and lines[i - 1].rstrip(" ")[-1:] in ("|", "\t", ";"):
                row += [""] * (len(header) - len(row))  # "Van B | 20 | 9:00-17:00 |": the last cell empty
            if len(row) != len(header) or not row[0]:
                break
            cells = {k: c for k, c in zip(kinds, row, strict=True) if k in _COLUMNS and c}
            yield FleetRow(name=" ".join(row[0].split()), cells=cells)
