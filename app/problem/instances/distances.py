"""TSPLIB's explicit EDGE_WEIGHT_SECTION layouts, read into matrices; the size limit for them.

Coordinate types have metrics of their own (EUC_2D is Metric.euc_2d, the others app/problem/tsplib_metrics.py),
so only a file that lists its weights is stored as a matrix.
"""

from __future__ import annotations

import numpy as np

from app.problem import tsplib_metrics
from app.problem.instances.common import InstanceError

MAX_MATRIX_NODES = 2_000  # an explicit n x n matrix of Python floats: 4M entries is ~130 MB already

COMPUTED = tsplib_metrics.BY_TYPE  # the coordinate types with a metric of their own (Metric.tsplib_*)


def check_size(n: int, what: str, line: int | None) -> None:
    """Refuse explicit matrices too big to hold as a list of lists."""
    if n > MAX_MATRIX_NODES:
        raise InstanceError(
            f"{what} needs an explicit {n} x {n} matrix; at most {MAX_MATRIX_NODES} nodes are supported", line
        )


# --- EDGE_WEIGHT_SECTION layouts --------------------------------------------------------------------------

# For a symmetric matrix a column-wise upper triangle lists the same numbers as a row-wise lower one.
_TRIANGLES = {
    "UPPER_ROW": ("upper", 1),
    "LOWER_COL": ("upper", 1),
    "LOWER_ROW": ("lower", -1),
    "UPPER_COL": ("lower", -1),
    "UPPER_DIAG_ROW": ("upper", 0),
    "LOWER_DIAG_COL": ("upper", 0),
    "LOWER_DIAG_ROW": ("lower", 0),
    "UPPER_DIAG_COL": ("lower", 0),
}
FORMATS = ("FULL_MATRIX", *_TRIANGLES)


def weight_count(layout: str, n: int) -> int:
    """How many numbers EDGE_WEIGHT_SECTION holds in this layout."""
    if layout == "FULL_MATRIX":
        return n * n
    _, offset = _TRIANGLES[layout]
    return n * (n - 1) // 2 if offset else n * (n + 1) // 2


def explicit_matrix(layout: str, values: list[float], n: int) -> np.ndarray:
    """The n x n matrix from EDGE_WEIGHT_SECTION numbers; triangles are mirrored, the diagonal zeroed.

    The diagonal is zeroed because some files put 9999 there, and an unused vehicle's depot-to-depot
    'route' would otherwise cost that much.
    """
    flat = np.asarray(values, dtype=float)
    if layout == "FULL_MATRIX":
        matrix = flat.reshape(n, n).copy()
    else:
        side, offset = _TRIANGLES[layout]
        rows, cols = np.triu_indices(n, offset) if side == "upper" else np.tril_indices(n, offset)
        matrix = np.zeros((n, n))
        matrix[rows, cols] = flat
        matrix[cols, rows] = flat
    np.fill_diagonal(matrix, 0.0)
    return matrix
