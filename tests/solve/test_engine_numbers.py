"""The engines' own guard on numbers the spec bounds: a gap in those bounds fails one solve with a reason.

Before, a 40-location matrix of 1e301 made the C spanning tree find no edge below its 1e300 start key and
index its arrays at -1 (heap corruption, abort); 1e19 wrapped PyVRP's int64 scaling.
"""

from __future__ import annotations

import numpy as np
import pytest

from app.solve.pyvrp_engine import SAFE_INT, power_scale, up, within_int64
from app.solve.tsp import tour_native

pytestmark = pytest.mark.skipif(tour_native.available() is None, reason="the C extension is not built")


@pytest.mark.parametrize("fill", [1e301, 1e308])
def test_penalties_on_huge_distances_return_without_a_bound_or_a_crash(fill: float) -> None:
    matrix = np.full((40, 40), fill)
    np.fill_diagonal(matrix, 0.0)
    result = tour_native.candidates(matrix, np.arange(40, dtype=np.int32), 40 * fill, 0.2, 5)
    assert result is not None
    neighbours, bound = result
    assert ((neighbours >= 0) & (neighbours < 40)).all()  # every candidate a real node
    assert bound is None or (np.isfinite(bound) and bound <= 40 * fill)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_distances_are_refused_with_a_reason(bad: float) -> None:
    matrix = np.full((30, 30), 3.0)
    matrix[4, 9] = bad
    with pytest.raises(ValueError, match="not finite"):
        tour_native.candidates(matrix, np.arange(30, dtype=np.int32), 100.0, 0.2, 5)


def test_integer_scale_leaves_room_for_a_route_of_every_leg() -> None:
    matrix = np.full((5, 5), 123.4567)  # not whole at 1000: about 1e6 units on the largest, scale 1e4
    assert power_scale(matrix) == 10_000
    huge = np.full((5, 5), 4.5e14 + 0.5)  # whole at 10, but 10,001 legs of 4.5e15 would pass 2**62
    scale = power_scale(huge)
    assert scale == 1
    assert float(up(huge, scale).max()) * 10_001 < SAFE_INT
    with pytest.raises(ValueError, match="too large"):
        within_int64(1, 1e16)
