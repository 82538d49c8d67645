"""Benchmark instance files (TSPLIB .tsp, CVRPLIB .vrp, Solomon .txt) read into a ProblemSpec.

Unreadable text always raises InstanceError, whose `line` (1-based, or None) points at the fault, so the
API can answer 422 naming the line rather than fail the run later.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import Literal, get_args

from app.problem.instances.common import InstanceError, guarded
from app.problem.instances.solomon import parse_solomon
from app.problem.instances.solutions import KnownSolution, parse_solution, parse_tour, tour_stops
from app.problem.instances.tsplib import parse_tsplib
from app.problem.instances.vrplib import parse_vrplib
from app.problem.spec import ProblemSpec

Format = Literal["tsplib", "vrplib", "solomon"]
FORMATS: tuple[str, ...] = get_args(Format)

_READERS: dict[str, Callable[[str], ProblemSpec]] = {
    "tsplib": parse_tsplib,
    "vrplib": parse_vrplib,
    "solomon": parse_solomon,
}
_EXTENSIONS: dict[str, Format] = {".tsp": "tsplib", ".vrp": "vrplib"}

__all__ = [
    "FORMATS",
    "Format",
    "InstanceError",
    "KnownSolution",
    "guess_format",
    "parse_instance",
    "parse_instance_file",
    "parse_solution",
    "parse_tour",
    "tour_stops",
]


def parse_instance(fmt: Format, text: str) -> ProblemSpec:
    """The ProblemSpec an instance text describes; raises InstanceError when the text cannot be read."""
    reader = _READERS.get(fmt)
    if reader is None:
        raise InstanceError(f"unknown format {fmt!r}; use one of {', '.join(FORMATS)}")
    if not isinstance(text, str):
        raise InstanceError("the instance must be text")
    return guarded(reader, text)


def parse_instance_file(path: str | os.PathLike[str], fmt: Format | None = None) -> ProblemSpec:
    """Read an instance file; without `fmt` the extension decides (.tsp, .vrp), else the content does.

    A missing or unreadable file raises OSError, as open() does; bad content raises InstanceError.
    """
    file = Path(path)
    text = _decode(file.read_bytes())
    if fmt is None:
        fmt = _EXTENSIONS.get(file.suffix.lower()) or guess_format(text)
    return parse_instance(fmt, text)


def guess_format(text: str) -> Format:
    """The format a text looks like: a VEHICLE and CUSTOMER block is Solomon, TSPLIB keys tsplib/vrplib."""
    head = text[:20_000]
    if re.search(r"^\s*VEHICLE\s*$", head, re.MULTILINE | re.IGNORECASE) and re.search(
        r"^\s*CUSTOMER\s*$", head, re.MULTILINE | re.IGNORECASE
    ):
        return "solomon"
    if re.search(r"^\s*(DIMENSION|NODE_COORD_SECTION|EDGE_WEIGHT_SECTION)\b", head, re.MULTILINE | re.IGNORECASE):
        vrp = re.search(r"^\s*(CAPACITY\s*:|TYPE\s*:\s*\S*VRP|DEMAND_SECTION)", head, re.MULTILINE | re.IGNORECASE)
        return "vrplib" if vrp else "tsplib"
    raise InstanceError("cannot tell the instance format (tsplib, vrplib or solomon); name it explicitly")


def _decode(raw: bytes) -> str:
    """UTF-8 text; old files with Latin-1 comments still decode, binary junk then fails to parse."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        return raw.decode("latin-1")
