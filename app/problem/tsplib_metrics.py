"""TSPLIB's coordinate distance types other than EUC_2D (Reinelt 1991/1995), as metrics of their own.

A GEO or ATT instance used to become an explicit matrix at parse time: a 17 KB file of 1,000 nodes was stored
as an 8.6 MB matrix and its run page weighed 15 MB. Now the spec keeps the coordinates and names the metric;
the matrix is computed when a stage needs it, in row blocks, with TSPLIB's exact integer rounding so the
published optima stay reproducible. x and y are TSPLIB's two coordinates (for GEO: latitude and longitude
in DDD.MM).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

GEO_PI = 3.141592  # TSPLIB's own value of pi for GEO, not math.pi
GEO_RADIUS = 6378.388

Block = Callable[[np.ndarray, np.ndarray], np.ndarray]  # (rows' x/y, every x/y) -> rows x n distances


def _nint(values: np.ndarray) -> np.ndarray:
    """TSPLIB nint: (int)(x + 0.5)."""
    rounded: np.ndarray = np.floor(values + 0.5)
    return rounded


def _deltas(rows: np.ndarray, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return rows[:, None, 0] - cols[None, :, 0], rows[:, None, 1] - cols[None, :, 1]


def ceil_2d(rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    dx, dy = _deltas(rows, cols)
    return np.asarray(np.ceil(np.sqrt(dx * dx + dy * dy)))


def man_2d(rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    dx, dy = _deltas(rows, cols)
    return _nint(np.abs(dx) + np.abs(dy))


def max_2d(rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    dx, dy = _deltas(rows, cols)
    return np.asarray(np.maximum(_nint(np.abs(dx)), _nint(np.abs(dy))))


def att(rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Pseudo-Euclidean (att48, att532): r = sqrt((dx²+dy²)/10), rounded up unless nint(r) >= r."""
    dx, dy = _deltas(rows, cols)
    r = np.sqrt((dx * dx + dy * dy) / 10.0)
    t = _nint(r)
    return np.where(t < r, t + 1.0, t)


def _geo_radians(degrees_minutes: np.ndarray) -> np.ndarray:
    """DDD.MM (degrees and minutes) to radians; degrees truncate toward zero as in TSPLIB's reference code."""
    deg = np.trunc(degrees_minutes)
    minutes = degrees_minutes - deg
    return np.asarray(GEO_PI * (deg + 5.0 * minutes / 3.0) / 180.0)


def geo(rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Great circle on TSPLIB's idealised sphere, x = latitude and y = longitude in DDD.MM."""
    lat_r, lon_r = _geo_radians(rows[:, 0]), _geo_radians(rows[:, 1])
    lat_c, lon_c = _geo_radians(cols[:, 0]), _geo_radians(cols[:, 1])
    q1 = np.cos(lon_r[:, None] - lon_c[None, :])
    q2 = np.cos(lat_r[:, None] - lat_c[None, :])
    q3 = np.cos(lat_r[:, None] + lat_c[None, :])
    cosine = np.clip(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3), -1.0, 1.0)
    return np.asarray(np.trunc(GEO_RADIUS * np.arccos(cosine) + 1.0))


BY_TYPE: dict[str, Block] = {"CEIL_2D": ceil_2d, "MAN_2D": man_2d, "MAX_2D": max_2d, "ATT": att, "GEO": geo}


def matrix(kind: str, xy: np.ndarray, block_rows: int = 512) -> np.ndarray:
    """The n x n distances of TSPLIB type `kind`, zero on the diagonal (GEO's formula gives 1 there), in
    blocks of rows so memory stays near the one matrix."""
    n = len(xy)
    out = np.empty((n, n), dtype=float)
    distance = BY_TYPE[kind]
    with np.errstate(over="raise", invalid="raise"):  # overflow is an error, never a silent inf
        for lo in range(0, n, block_rows):
            hi = min(n, lo + block_rows)
            out[lo:hi] = distance(xy[lo:hi], xy)
    np.fill_diagonal(out, 0.0)
    return out
