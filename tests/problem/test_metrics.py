"""The haversine matrix: the textbook great circle per pair, computed in row blocks within a small peak."""

from __future__ import annotations

import math
import tracemalloc

import numpy as np

from app.problem import metrics


def _great_circle(a: tuple[float, float], b: tuple[float, float]) -> float:
    lat1, lon1, lat2, lon2 = map(math.radians, (*a, *b))
    h = math.sin((lat2 - lat1) / 2) ** 2 + math.cos(lat1) * math.cos(lat2) * math.sin((lon2 - lon1) / 2) ** 2
    return 2 * metrics.EARTH_RADIUS_KM * math.asin(math.sqrt(min(1.0, max(0.0, h))))


def test_haversine_blocks_agree_with_the_formula_per_pair() -> None:
    rng = np.random.default_rng(3)
    n = metrics.BLOCK_ROWS + 37  # more than one block, the last one short
    points = np.column_stack([rng.uniform(-90, 90, n), rng.uniform(-180, 180, n)])
    matrix = metrics._haversine(points)
    for i, j in [(0, 1), (5, n - 1), (n - 1, 0), (metrics.BLOCK_ROWS, 3), (n - 2, n - 1), (7, 7)]:
        assert math.isclose(
            matrix[i, j], _great_circle(tuple(points[i]), tuple(points[j])), rel_tol=1e-12, abs_tol=1e-9
        )
    assert np.array_equal(matrix, matrix.T) or np.abs(matrix - matrix.T).max() < 1e-9


def test_haversine_peaks_near_its_own_size() -> None:
    """The whole-matrix expression peaked at six times the matrix; in blocks it stays under two and a half."""
    rng = np.random.default_rng(4)
    points = np.column_stack([rng.uniform(-60, 60, 3000), rng.uniform(-180, 180, 3000)])
    tracemalloc.start()
    try:
        matrix = metrics._haversine(points)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 2.5 * matrix.nbytes
