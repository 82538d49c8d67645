"""TSPLIB .tsp: coordinates, every distance type and explicit layout, and the published optima reproduced."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from app.problem.instances import parse_instance, parse_solution
from app.problem.metrics import distance_matrix
from app.problem.spec import Metric
from app.verify import verify
from tests.problem.helpers import data, optima


def test_euc_2d_file_keeps_labels_coordinates_and_one_closed_tour() -> None:
    spec = parse_instance("tsplib", data("eil51.tsp"))
    assert spec.name == "eil51"
    assert spec.metric is Metric.euc_2d and spec.matrix is None
    assert [loc.label for loc in spec.locations] == [str(i) for i in range(1, 52)]
    assert (spec.locations[0].x, spec.locations[0].y) == (37, 52)
    assert (spec.locations[50].x, spec.locations[50].y) == (30, 40)
    assert spec.routes.count == 1 and spec.routes.ends(0).start == spec.routes.ends(0).end == "1"
    assert spec.stop_labels() == [str(i) for i in range(2, 52)]
    assert spec.constraints == []


@pytest.mark.parametrize(
    ("name", "kind"),
    [
        ("eil51", "EUC_2D"),
        ("berlin52", "EUC_2D"),
        ("ulysses16", "GEO"),
        ("att48", "ATT"),
        ("gr17", "EXPLICIT LOWER_DIAG_ROW"),
    ],
)
def test_optimal_tours_cost_exactly_the_published_optimum(name: str, kind: str) -> None:
    """The TSPLIB distance definitions (rounding included) reproduce solutions.txt to the unit."""
    spec = parse_instance("tsplib", data(f"{name}.tsp"))
    tour = parse_solution("tsplib", data(f"{name}.opt.tour"), spec)
    verdict = verify(spec, tour.routes)
    assert verdict.feasible, verdict.messages()
    assert verdict.cost == optima(data("solutions.txt"))[name], kind


def test_tiny_convex_instance_identity_tour_is_its_optimum() -> None:
    spec = parse_instance("tsplib", data("tiny.tsp"))
    identity = verify(spec, [["2", "3", "4", "5"]])
    assert identity.feasible and identity.cost == 48  # 10 + nint(8.54) + 10 + 10 + nint(8.54)
    others = [verify(spec, [list(p)]).cost for p in itertools.permutations(["2", "3", "4", "5"])]
    assert min(others) == 48


def test_geo_and_att_keep_their_coordinates_and_name_their_metric() -> None:
    """Stored compactly: the file's coordinates and the metric, no matrix (a 1,000-node GEO file was 8.6 MB)."""
    geo = parse_instance("tsplib", data("ulysses16.tsp"))
    assert geo.metric is Metric.tsplib_geo and geo.matrix is None
    assert (geo.locations[10].x, geo.locations[10].y) == (36.08, -5.21)
    geo_matrix = distance_matrix(geo)
    assert geo_matrix.shape == (16, 16) and all(geo_matrix[i][i] == 0 for i in range(16))  # GEO's formula gives 1
    att = parse_instance("tsplib", data("att48.tsp"))
    assert att.metric is Metric.tsplib_att and att.matrix is None
    att_matrix = distance_matrix(att)
    assert att_matrix[0][1] == att_matrix[1][0] == 1495  # sqrt((4501² + 1443²) / 10) = 1494.7, rounded up


def _coords_text(kind: str, points: list[tuple[float, float]]) -> str:
    rows = "\n".join(f"{i} {x} {y}" for i, (x, y) in enumerate(points, start=1))
    head = f"NAME : t\nTYPE : TSP\nDIMENSION : {len(points)}\nEDGE_WEIGHT_TYPE : {kind}\n"
    return f"{head}NODE_COORD_SECTION\n{rows}\nEOF\n"


@pytest.mark.parametrize(
    ("kind", "d12", "d13", "d23"),
    [
        ("CEIL_2D", 6, 3, 6),  # ceil(5.16), ceil(2.5), ceil(5.009)
        ("MAN_2D", 7, 4, 7),  # nint(7.2), nint(3.5), nint(6.7)
        ("MAX_2D", 4, 2, 5),  # max(nint 3, nint 4.2), max(nint 1.5, nint 2), max(nint 4.5, nint 2.2)
    ],
)
def test_other_coordinate_types_follow_their_tsplib_definitions(kind: str, d12: int, d13: int, d23: int) -> None:
    spec = parse_instance("tsplib", _coords_text(kind, [(0, 0), (3, 4.2), (-1.5, 2)]))
    assert spec.metric is Metric(f"tsplib_{kind.lower()}") and spec.matrix is None
    assert distance_matrix(spec).tolist() == [[0, d12, d13], [d12, 0, d23], [d13, d23, 0]]
    assert (spec.locations[1].x, spec.locations[1].y) == (3, 4.2)


SYMMETRIC = [[0, 1, 2, 3], [1, 0, 4, 5], [2, 4, 0, 6], [3, 5, 6, 0]]


def _layout_values(layout: str, m: list[list[int]]) -> list[int]:
    n = len(m)
    upper = {"UPPER_ROW": 1, "LOWER_COL": 1, "UPPER_DIAG_ROW": 0, "LOWER_DIAG_COL": 0}
    lower = {"LOWER_ROW": -1, "UPPER_COL": -1, "LOWER_DIAG_ROW": 0, "UPPER_DIAG_COL": 0}
    if layout == "FULL_MATRIX":
        return [v for row in m for v in row]
    if layout in upper:
        return [m[i][j] for i in range(n) for j in range(n) if j - i >= upper[layout]]
    return [m[i][j] for i in range(n) for j in range(n) if i - j >= -lower[layout]]


@pytest.mark.parametrize(
    "layout",
    [
        "FULL_MATRIX",
        "UPPER_ROW",
        "LOWER_ROW",
        "UPPER_DIAG_ROW",
        "LOWER_DIAG_ROW",
        "UPPER_COL",
        "LOWER_COL",
        "UPPER_DIAG_COL",
        "LOWER_DIAG_COL",
    ],
)
def test_every_explicit_layout_gives_the_same_symmetric_matrix(layout: str) -> None:
    values = _layout_values(layout, SYMMETRIC)
    wrapped = "\n".join(" ".join(map(str, values[i : i + 4])) for i in range(0, len(values), 4))  # wraps anywhere
    text = (
        f"NAME: m4\nTYPE: TSP\nDIMENSION: 4\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: {layout}\n"
        f"EDGE_WEIGHT_SECTION\n{wrapped}\nEOF\n"
    )
    spec = parse_instance("tsplib", text)
    assert spec.metric is Metric.matrix and spec.matrix == SYMMETRIC
    assert all(loc.x is None for loc in spec.locations)


def test_explicit_file_takes_drawing_positions_from_display_data() -> None:
    spec = parse_instance("tsplib", data("tiny_upper_row.tsp"))
    assert spec.matrix == [[0, 2, 9, 3], [2, 0, 2, 8], [9, 2, 0, 3], [3, 8, 3, 0]]
    assert [(loc.x, loc.y) for loc in spec.locations] == [(0, 0), (2, 0), (2, 2), (0, 2)]
    assert verify(spec, [["2", "3", "4"]]).cost == 10


def test_full_matrix_keeps_asymmetry_and_zeroes_the_diagonal() -> None:
    text = (
        "NAME: a3\nTYPE: ATSP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\n"
        "EDGE_WEIGHT_SECTION\n9999 1 2\n3 9999 4\n5 6 9999\nEOF\n"
    )
    spec = parse_instance("tsplib", text)
    assert spec.matrix == [[0, 1, 2], [3, 0, 4], [5, 6, 0]]
    assert verify(spec, [["2", "3"]]).cost == 1 + 4 + 5


def test_header_variants_are_read() -> None:
    """Tabs, CRLF, no spaces round ':', lower-case keys, nodes listed out of order, no EOF line."""
    text = "name:\tv\t\r\ntype:TSP\r\nDIMENSION :\t3\t\r\nEDGE_WEIGHT_TYPE: EUC_2D\r\nNODE_COORD_SECTION\t\r\n"
    text += "3 0 1e1\r\n1 0.0 0\r\n2 3.0E0 4\r\n"
    spec = parse_instance("tsplib", text)
    assert spec.name == "v"
    assert [(loc.label, loc.x, loc.y) for loc in spec.locations] == [("1", 0, 0), ("2", 3, 4), ("3", 0, 10)]
    assert np.array_equal(distance_matrix(spec)[0], [0, 5, 10])


def test_single_node_file_is_an_empty_tour() -> None:
    spec = parse_instance("tsplib", _coords_text("EUC_2D", [(1, 1)]))
    assert verify(spec, [[]]).feasible
