"""Compiled.symmetric: computed once at compile time, because engines ask it often and a full comparison of
a 5,000 x 5,000 matrix costs seconds."""

from __future__ import annotations

import numpy as np

from app.problem.metrics import BLOCK_ROWS, is_symmetric
from app.problem.spec import ProblemSpec
from app.verify import compile_spec


def matrix_spec(matrix: list[list[float]]) -> ProblemSpec:
    return ProblemSpec.model_validate(
        {
            "locations": [{"label": f"L{i}"} for i in range(len(matrix))],
            "metric": "matrix",
            "matrix": matrix,
            "routes": {"count": 1, "start": "L0"},
        }
    )


def test_coordinates_are_symmetric_and_an_explicit_matrix_is_checked() -> None:
    coords = ProblemSpec.model_validate(
        {
            "locations": [{"label": f"L{i}", "x": float(i * 7 % 5), "y": float(i)} for i in range(6)],
            "metric": "euclidean",
            "routes": {"count": 1, "start": "L0"},
        }
    )
    assert compile_spec(coords).symmetric
    skewed = [[0.0, 1.0, 2.0], [1.0, 0.0, 3.0], [2.0, 3.5, 0.0]]
    assert not compile_spec(matrix_spec(skewed)).symmetric
    assert compile_spec(matrix_spec([[0.0, 1.0], [1.0, 0.0]])).symmetric
    # a matrix handed to compile_spec is checked even when the spec has coordinates
    assert not compile_spec(coords, matrix=np.arange(36, dtype=float).reshape(6, 6)).symmetric


def test_one_asymmetric_pair_in_a_late_block_is_found() -> None:
    n = BLOCK_ROWS * 2 + 17
    rng = np.random.default_rng(0)
    m = rng.random((n, n))
    m = m + m.T
    assert is_symmetric(m)
    m[n - 3, 5] += 1e-6
    assert not is_symmetric(m)
    assert is_symmetric(m, atol=1e-5)
    assert not is_symmetric(np.zeros((3, 4)))
