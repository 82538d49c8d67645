"""Distance matrices as numpy arrays, one function per metric convention."""

from __future__ import annotations

import numpy as np

from app.problem import tsplib_metrics
from app.problem.spec import Metric, ProblemSpec

EARTH_RADIUS_KM = 6371.0


BLOCK_ROWS = 512


def _euclidean(xy: np.ndarray) -> np.ndarray:
    """sqrt(dx² + dy²) per pair (correctly rounded, as IEEE's sqrt is; np.hypot guards against overflow we
    cannot have below MAX_COORDINATE and is five times slower: 2.7 s for 5,000 locations), filled in row
    blocks so memory stays near one n x n matrix."""
    n = len(xy)
    out = np.empty((n, n), dtype=float)
    x, y = xy[:, 0], xy[:, 1]
    for lo in range(0, n, BLOCK_ROWS):
        hi = min(n, lo + BLOCK_ROWS)
        dx = x[lo:hi, None] - x[None, :]
        dy = y[lo:hi, None] - y[None, :]
        np.multiply(dx, dx, out=dx)
        np.multiply(dy, dy, out=dy)
        np.add(dx, dy, out=dx)
        np.sqrt(dx, out=out[lo:hi])
    return out


def is_symmetric(matrix: np.ndarray, atol: float = 1e-9) -> bool:
    """d(a, b) == d(b, a) within `atol` everywhere, compared in row blocks (np.allclose on the whole of a
    5,000 x 5,000 matrix takes seconds and builds several n x n temporaries)."""
    n = matrix.shape[0]
    if matrix.shape != (n, n):
        return False
    for lo in range(0, n, BLOCK_ROWS):
        hi = min(n, lo + BLOCK_ROWS)
        if np.abs(matrix[lo:hi] - matrix[:, lo:hi].T).max(initial=0.0) > atol:
            return False
    return True


def _haversine(latlon: np.ndarray) -> np.ndarray:
    """Great-circle kilometres per pair, filled in row blocks as _euclidean is: the whole-matrix expression
    held six n x n temporaries at its peak (1.2 GB beside the 200 MB answer at 5,000 locations). Each
    block evaluates the same expression in the same order, so every value is the same to the last bit."""
    n = len(latlon)
    out = np.empty((n, n), dtype=float)
    lat = np.radians(latlon[:, 0])
    lon = np.radians(latlon[:, 1])
    cos_lat = np.cos(lat)
    for lo in range(0, n, BLOCK_ROWS):
        hi = min(n, lo + BLOCK_ROWS)
        dlat = lat[lo:hi, None] - lat[None, :]
        dlon = lon[lo:hi, None] - lon[None, :]
        a = np.sin(dlat / 2) ** 2 + cos_lat[lo:hi, None] * cos_lat[None, :] * np.sin(dlon / 2) ** 2
        out[lo:hi] = 2 * EARTH_RADIUS_KM * np.arcsin(np.sqrt(np.clip(a, 0.0, 1.0)))
    return out


def distance_matrix(spec: ProblemSpec) -> np.ndarray:
    """The n x n matrix of the spec's metric, rows and columns in location order."""
    if spec.metric is Metric.matrix:
        assert spec.matrix is not None
        return np.asarray(spec.matrix, dtype=float)
    if spec.metric is Metric.road:
        if spec.matrix is None:
            raise ValueError("metric 'road' has no distances until the road engine answers (app/roads/resolve.py)")
        return np.asarray(spec.matrix, dtype=float)
    if spec.metric is Metric.haversine_km:
        return _haversine(np.array([[loc.lat, loc.lon] for loc in spec.locations], dtype=float))
    xy = np.array([[loc.x, loc.y] for loc in spec.locations], dtype=float)
    if (kind := spec.metric.tsplib_type) is not None:
        return tsplib_metrics.matrix(kind, xy, BLOCK_ROWS)
    raw = _euclidean(xy)
    if spec.metric is Metric.euc_2d:
        raw += 0.5
        np.floor(raw, out=raw)
        return raw
    if spec.metric is Metric.euclidean_trunc1:
        raw *= 10.0
        raw += 1e-9
        np.floor(raw, out=raw)
        raw /= 10.0
    return raw
