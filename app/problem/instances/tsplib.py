"""TSPLIB .tsp files: one closed tour from node 1 through every node.

Labels are the node numbers as written ("1".."n"), so answers read like the file. EUC_2D keeps the
coordinates and uses Metric.euc_2d; CEIL_2D, MAN_2D, MAX_2D, ATT and GEO keep them too, with their tsplib_*
metric; an EXPLICIT file becomes an explicit matrix (Metric.matrix), with
coordinates still on the locations when the file has them (for drawing).
"""

from __future__ import annotations

from dataclasses import dataclass

from app.problem.instances import distances
from app.problem.instances.common import InstanceError, build_spec, label_of, number
from app.problem.instances.tsplib_text import (
    TsplibText,
    coordinates,
    dimension,
    name,
    require,
    scan,
    stream,
    word,
)
from app.problem.spec import Location, Metric, ProblemSpec, RoutesSpec

COORDINATE_TYPES = ("EUC_2D", *distances.COMPUTED)
SUPPORTED_TYPES = (*COORDINATE_TYPES, "EXPLICIT")
TOUR_TYPES = ("TSP", "ATSP")


@dataclass(frozen=True)
class Geometry:
    """Where the n nodes are and how far apart: coordinates (node order) and/or an explicit matrix."""

    metric: Metric
    coords: list[tuple[float, float]] | None
    matrix: list[list[float]] | None

    def xy(self, index: int) -> tuple[float | None, float | None]:
        """Coordinates of node index+1, (None, None) when the file has none."""
        return self.coords[index] if self.coords is not None else (None, None)


def parse_tsplib(text: str) -> ProblemSpec:
    """A TSPLIB .tsp text as a one-route closed tour starting and ending at node 1."""
    doc = scan(text)
    _check_type(doc)
    n = dimension(doc)
    geometry = read_geometry(doc, n)
    return build_spec(
        name=name(doc),
        locations=[Location(label=label_of(i + 1), x=geometry.xy(i)[0], y=geometry.xy(i)[1]) for i in range(n)],
        metric=geometry.metric,
        matrix=geometry.matrix,
        routes=RoutesSpec(count=1, start=label_of(1), empty_allowed=n == 1),
    )


def _check_type(doc: TsplibText) -> None:
    found = word(doc, "TYPE")
    if found is None or found[0] in TOUR_TYPES:
        return
    kind, line = found
    hint = "; read it as vrplib" if "VRP" in kind else ""
    raise InstanceError(f"TYPE {kind} is not a travelling salesman problem (TSP or ATSP){hint}", line)


def read_geometry(doc: TsplibText, n: int) -> Geometry:
    """Coordinates and distances from NODE_COORD/EDGE_WEIGHT/DISPLAY_DATA sections and the type keys."""
    coords = _node_coords(doc, n)
    kind, line = _edge_weight_type(doc)
    if kind == "EUC_2D":
        return Geometry(Metric.euc_2d, _needed(coords, kind), None)
    if kind in distances.COMPUTED:  # kept as coordinates and the metric: the matrix is computed when used
        return Geometry(Metric(f"tsplib_{kind.lower()}"), _needed(coords, kind), None)
    matrix = _explicit(doc, n)
    return Geometry(Metric.matrix, coords if coords is not None else _display_coords(doc, n), matrix)


def _node_coords(doc: TsplibText, n: int) -> list[tuple[float, float]] | None:
    """NODE_COORD_SECTION, read before the type checks so a bad row is reported with its line."""
    section = doc.section("NODE_COORD_SECTION")
    if section is None:
        return None
    found = word(doc, "NODE_COORD_TYPE")
    if found is not None and found[0] not in ("TWOD_COORDS", "NO_COORDS"):
        raise InstanceError(f"NODE_COORD_TYPE {found[0]} is not supported; only 2D coordinates are", found[1])
    return coordinates(section, n)


def _edge_weight_type(doc: TsplibText) -> tuple[str, int]:
    found = word(doc, "EDGE_WEIGHT_TYPE")
    if found is None:
        raise InstanceError(f"EDGE_WEIGHT_TYPE is missing; it must be one of {', '.join(SUPPORTED_TYPES)}")
    kind, line = found
    if kind not in SUPPORTED_TYPES:
        raise InstanceError(f"EDGE_WEIGHT_TYPE {kind} is not supported; use one of {', '.join(SUPPORTED_TYPES)}", line)
    return kind, line


def _needed(coords: list[tuple[float, float]] | None, kind: str) -> list[tuple[float, float]]:
    if coords is None:
        raise InstanceError(f"NODE_COORD_SECTION is missing; EDGE_WEIGHT_TYPE {kind} needs coordinates")
    return coords


def _explicit(doc: TsplibText, n: int) -> list[list[float]]:
    """EDGE_WEIGHT_SECTION in its EDGE_WEIGHT_FORMAT, checked for count and sign."""
    found = word(doc, "EDGE_WEIGHT_FORMAT")
    if found is None:
        raise InstanceError("EDGE_WEIGHT_FORMAT is missing; EDGE_WEIGHT_TYPE EXPLICIT needs it")
    layout, line = found
    if layout not in distances.FORMATS:
        raise InstanceError(
            f"EDGE_WEIGHT_FORMAT {layout} is not supported; use one of {', '.join(distances.FORMATS)}", line
        )
    section = require(doc, "EDGE_WEIGHT_SECTION", "EDGE_WEIGHT_TYPE EXPLICIT needs the distances")
    distances.check_size(n, "EDGE_WEIGHT_TYPE EXPLICIT", section.line)
    values = stream(section)
    expected = distances.weight_count(layout, n)
    if len(values) != expected:
        raise InstanceError(
            f"EDGE_WEIGHT_SECTION has {len(values)} numbers, but {layout} for DIMENSION {n} needs {expected}",
            section.line,
        )
    if any(v < 0 for v in values):
        raise InstanceError("EDGE_WEIGHT_SECTION has a negative distance", _first_negative_line(doc))
    matrix: list[list[float]] = distances.explicit_matrix(layout, values, n).tolist()
    return matrix


def _first_negative_line(doc: TsplibText) -> int | None:
    section = doc.sections["EDGE_WEIGHT_SECTION"]
    return next((row.line for row in section.rows if any((number(t) or 0.0) < 0 for t in row.tokens)), None)


def _display_coords(doc: TsplibText, n: int) -> list[tuple[float, float]] | None:
    """DISPLAY_DATA_SECTION: drawing positions for files whose distances are explicit."""
    section = doc.section("DISPLAY_DATA_SECTION")
    return coordinates(section, n) if section is not None else None
