"""TSPLIB distance definitions (Reinelt 1991/1995) that ProblemSpec has no metric for, as explicit matrices.

EUC_2D maps to Metric.euc_2d and is never computed here. Every other coordinate type is computed once
into a matrix, with the exact integer rounding TSPLIB prescribes, so published optima stay reproducible.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from app.problem.instances.common import InstanceError

MAX_MATRIX_NODES = 2_000  # an explicit n x n matrix of Python floats: 4M entries is ~130 MB already

GEO_PI = 3.141592  # TSPLIB's own value of pi for GEO, not math.pi
GEO_RADIUS = 6378.388


def _nint(values: np.ndarray) -> np.ndarray:
    """TSPLIB nint: (int)(x + 0.5)."""
    return np.floor(values + 0.5)


def _deltas(xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1]


def ceil_2d(xy: np.ndarray) -> np.ndarray:
    dx, dy = _deltas(xy)
    return np.ceil(np.sqrt(dx * dx + dy * dy))


def man_2d(xy: np.ndarray) -> np.ndarray:
    dx, dy = _deltas(xy)
    return _nint(np.abs(dx) + np.abs(dy))


def max_2d(xy: np.ndarray) -> np.ndarray:
    dx, dy = _deltas(xy)
    return np.maximum(_nint(np.abs(dx)), _nint(np.abs(dy)))


def att(xy: np.ndarray) -> np.ndarray:
    """Pseudo-Euclidean (att48, att532): r = sqrt((dx²+dy²)/10), rounded up unless nint(r) >= r."""
    dx, dy = _deltas(xy)
    r = np.sqrt((dx * dx + dy * dy) / 10.0)
    t = _nint(r)
    return np.where(t < r, t + 1.0, t)


def _geo_radians(degrees_minutes: np.ndarray) -> np.ndarray:
    """DDD.MM (degrees and minutes) to radians; degrees truncate toward zero as in TSPLIB's reference code."""
    deg = np.trunc(degrees_minutes)
    minutes = degrees_minutes - deg
    return GEO_PI * (deg + 5.0 * minutes / 3.0) / 180.0


def geo(xy: np.ndarray) -> np.ndarray:
    """Great circle on TSPLIB's idealised sphere, x = latitude and y = longitude in DDD.MM."""
    lat = _geo_radians(xy[:, 0])
    lon = _geo_radians(xy[:, 1])
    q1 = np.cos(lon[:, None] - lon[None, :])
    q2 = np.cos(lat[:, None] - lat[None, :])
    q3 = np.cos(lat[:, None] + lat[None, :])
    cosine = np.clip(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3), -1.0, 1.0)
    return np.trunc(GEO_RADIUS * np.arccos(cosine) + 1.0)


COMPUTED: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "CEIL_2D": ceil_2d,
    "MAN_2D": man_2d,
    "MAX_2D": max_2d,
    "ATT": att,
    "GEO": geo,
}


def check_size(n: int, what: str, line: int | None) -> None:
    """Refuse explicit matrices too big to hold as a list of lists."""
    if n > MAX_MATRIX_NODES:
        raise InstanceError(
            f"{what} needs an explicit {n} x {n} matrix; at most {MAX_MATRIX_NODES} nodes are supported", line
        )


def computed_matrix(kind: str, coords: list[tuple[float, float]]) -> np.ndarray:
    """The TSPLIB distance matrix of `kind` for these coordinates, zero on the diagonal."""
    xy = np.asarray(coords, dtype=float).reshape(-1, 2)
    try:
        with np.errstate(all="raise"):
            matrix = COMPUTED[kind](xy)
    except FloatingPointError as exc:
        raise InstanceError(f"{kind} distances overflow for these coordinates") from exc
    np.fill_diagonal(matrix, 0.0)  # GEO gives 1 for a node to itself
    return matrix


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
