"""Published solutions, as routes of labels the verifier reads: CVRPLIB .sol files and TSPLIB .tour files.

CVRPLIB .sol lines are `Route #1: 21 31 19 ...` and `Cost 784`. Their numbers follow the file kind: for
CVRPLIB .vrp files a number i is the i-th node counted from 0, i.e. the file's node i + 1 (the depot, node
1, is 0 and never written); for Solomon files it is the customer number itself.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

from app.problem.instances.common import InstanceError, integer, number, shown, split_lines
from app.problem.instances.tsplib_text import dimension, node_list, require, scan
from app.problem.spec import ProblemSpec

_ROUTE = re.compile(r"route\s*#?\s*(\d+)\s*:(.*)", re.IGNORECASE)
_COST = re.compile(r"cost\s*:?\s*(\S+)", re.IGNORECASE)


@dataclass(frozen=True)
class KnownSolution:
    """Routes of stop labels (depots left out, as verify() takes them) and the cost the file states."""

    routes: list[list[str]]
    cost: float | None


def parse_solution(fmt: Literal["tsplib", "vrplib", "solomon"], text: str, spec: ProblemSpec) -> KnownSolution:
    """A solution file for `spec`, read from `fmt` instance: a .tour for tsplib, a .sol otherwise."""
    if fmt == "tsplib":
        return KnownSolution(routes=[tour_stops(parse_tour(text), spec)], cost=None)
    if fmt in ("vrplib", "solomon"):
        return _parse_sol(text, spec, by_index=fmt == "vrplib")
    raise InstanceError(f"unknown format {fmt!r}; use tsplib, vrplib or solomon")


def _parse_sol(text: str, spec: ProblemSpec, *, by_index: bool) -> KnownSolution:
    routes: list[list[str]] = []
    cost: float | None = None
    labels = {loc.label for loc in spec.locations}
    for line_number, raw in enumerate(split_lines(text), start=1):
        line = raw.strip()
        if not line:
            continue
        if route := _ROUTE.fullmatch(line):
            known = None if by_index else labels
            routes.append([_sol_label(t, spec, known, line_number) for t in route.group(2).split()])
        elif found := _COST.fullmatch(line):
            cost = number(found.group(1))
            if cost is None:
                raise InstanceError(f"the cost {found.group(1)!r} is not a number", line_number)
        else:
            raise InstanceError(f"expected 'Route #k: ...' or 'Cost ...', got {shown(line)!r}", line_number)
    if not routes:
        raise InstanceError("the solution has no 'Route #k:' lines")
    return KnownSolution(routes=routes, cost=cost)


def _sol_label(token: str, spec: ProblemSpec, labels: set[str] | None, line: int) -> str:
    """The label a .sol number means: by node index (labels None) or the customer number itself."""
    value = integer(token)
    if value is None:
        raise InstanceError(f"expected customer numbers, got {shown(token)!r}", line)
    if labels is None:
        if not 1 <= value < len(spec.locations):
            raise InstanceError(f"customer {value} is outside 1..{len(spec.locations) - 1}", line)
        return spec.locations[value].label
    label = str(value)
    if label not in labels:
        raise InstanceError(f"customer {value} is not in the instance", line)
    return label


def parse_tour(text: str) -> list[str]:
    """A TSPLIB .tour file's TOUR_SECTION, as node labels in tour order."""
    doc = scan(text)
    n = dimension(doc)
    nodes = node_list(require(doc, "TOUR_SECTION", "it lists the tour"), n)
    return [str(node) for node in nodes]


def tour_stops(tour: list[str], spec: ProblemSpec) -> list[str]:
    """A closed tour as the stops of the spec's one route: rotated to start at the depot, depot dropped."""
    depot = spec.routes.ends(0).start
    if depot not in tour:
        raise InstanceError(f"the tour does not visit the depot {depot}")
    at = tour.index(depot)
    return tour[at + 1 :] + tour[:at]
