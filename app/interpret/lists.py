"""Per-place values written apart from the coordinates: "Demand list: City 1: 19 ...", "Demands: A=4, B=3",
"Service times:" / "Time windows:" / "Penalties:" blocks, and groups ("Group 0: [1, 2, 6]", "{A, B}, {C, D}").

The names are returned as written; the interpreter resolves them against the places it knows, so a list
that says "City 1" finds the place labelled "1".
"""

from __future__ import annotations

import re
from dataclasses import dataclass

_HEADING = re.compile(r"^\s*(?:#+\s*)?(?P<head>[A-Za-z][A-Za-z ()/_-]{1,40}?)\s*(?:list)?\s*[:=]\s*(?P<rest>.*)$")
_ITEM = re.compile(r"^\s*(?:[-*•]\s*)?(?P<name>[^:=,;\[\](){}]{1,40}?)\s*(?:[:=]|\s)\s*(?P<value>[^:=;]+?)\s*$")
_GROUP_LINE = re.compile(
    r"^\s*(?:[-*•]\s*)?(?:group|cluster|set|zone)\s*(?P<id>[\w]+)?\s*[:=]\s*[\[{(]?(?P<members>[^\]})]+)[\]})]?\s*$",
    re.IGNORECASE,
)
_BRACES = re.compile(r"[{\[(]([^{}\[\]()]+)[}\])]")
_EITHER = re.compile(
    r"\b(?:exactly\s+)?(?:1|one)\s+of\s+(?P<members>[\w' .-]+?(?:\s*,\s*[\w' .-]+?)*\s*(?:,?\s*(?:or|and)\s+[\w'.-]+))",
    re.IGNORECASE,
)
VALUE_ROLES = ("demand", "service", "window", "prize", "day", "earliest", "latest")


@dataclass(frozen=True)
class ListedValue:
    """One (name, role, raw value) from a value list."""

    name: str
    role: str
    value: str


_HEADINGS = {
    "demand": r"(?:customer\s+)?(?:demands?|loads?|pallets|quantit(?:y|ies)|orders?|weights?|volumes?)",
    "service": r"service(?:\s+(?:times?|durations?|minutes))?|(?:visit|stop)\s+(?:times|durations)",
    "window": r"(?:time\s+)?windows?|opening\s+hours|time\s+slots?",
    "prize": r"prizes?|penalt(?:y|ies)|rewards?|skip\s+(?:costs?|penalt(?:y|ies))",
    "earliest": r"ready\s+times?|earliest(?:\s+(?:start|times?))*",
    "latest": r"due\s+(?:dates?|times?)|latest(?:\s+(?:start|times?))*|deadlines?",
}


def _role_of_heading(head: str) -> str | None:
    """The role a value-list heading announces ('Demand list' -> demand); None for any other line."""
    words = " ".join(head.strip().lower().split())
    words = re.sub(r"^(?:the|our|my)\s+|\s*\([^)]*\)$", "", words)
    for role, pattern in _HEADINGS.items():
        if re.fullmatch(pattern, words):
            return role
    return None


def _items(text: str) -> list[tuple[str, str]]:
    """'A=4, B=3' or 'A 4; B 3' -> [('A', '4'), ('B', '3')]."""
    out = []
    for part in re.split(r"\s*[,;]\s*(?=[^\d\s])", text):
        match = _ITEM.match(part)
        if match:
            out.append((match.group("name").strip(), match.group("value").strip()))
    return out


def read_value_lists(text: str) -> list[ListedValue]:
    """Every value list in the text, as (name, role, raw value)."""
    lines = text.splitlines()
    found: list[ListedValue] = []
    i = 0
    while i < len(lines):
        heading = _HEADING.match(lines[i])
        role = _role_of_heading(heading.group("head")) if heading else None
        if heading is None or role is None:
            i += 1
            continue
        rest = heading.group("rest").strip()
        if rest:
            found += [ListedValue(n, role, v) for n, v in _items(rest)]
        j = i + 1
        while j < len(lines) and lines[j].strip():
            match = _ITEM.match(lines[j])
            heading_here = _HEADING.match(lines[j])
            if match is None or (heading_here and _role_of_heading(heading_here.group("head"))):
                break
            found.append(ListedValue(match.group("name").strip(), role, match.group("value").strip()))
            j += 1
        i = j
    return found


def _members(text: str) -> list[str]:
    return [m.strip().strip("\"'") for m in re.split(r"\s*,\s*|\s+or\s+|\s+and\s+|\s*;\s*", text) if m.strip()]


def read_groups(text: str) -> list[list[str]]:
    """Groups of which exactly one member is visited, in the order written."""
    groups = []
    for line in text.splitlines():
        match = _GROUP_LINE.match(line)
        if match:
            members = _members(match.group("members"))
            if len(members) >= 1:
                groups.append(members)
    if groups:
        return groups
    at = re.search(r"\bgroups?\b", text, re.IGNORECASE)
    if at:
        tail = text[at.end() : at.end() + 2000]
        for braces in _BRACES.finditer(tail):
            members = _members(braces.group(1))
            if (
                len(members) >= 2
                and not all(re.fullmatch(r"[-+]?\d+(?:\.\d+)?", m) for m in members[:2])
                or len(members) > 2
            ):
                groups.append(members)
    return groups
