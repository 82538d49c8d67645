"""Routes along the roads: polylines decoded as Valhalla writes them, long routes asked for in pieces that
join, and a line that starts and ends at the stops."""

from __future__ import annotations

import pytest

from app.roads.embedded import EmbeddedEngine, great_circle_km
from app.roads.geometry import decode_polyline, pieces, road_line
from tests.roads.conftest import HELSINKI


def test_a_polyline_decodes_to_its_points() -> None:
    # Google's documented example, at precision 5: (38.5, -120.2), (40.7, -120.95), (43.252, -126.453)
    points = decode_polyline("_p~iF~ps|U_ulLnnqC_mqNvxq`@", precision=5)
    assert points == [pytest.approx((38.5, -120.2)), pytest.approx((40.7, -120.95)), pytest.approx((43.252, -126.453))]


def test_pieces_share_their_ends_and_keep_to_the_limit() -> None:
    points = [(float(i), 0.0) for i in range(45)]
    cut = pieces(points, limit=20)
    assert [len(p) for p in cut] == [20, 20, 7]
    assert all(a[-1] == b[0] for a, b in zip(cut, cut[1:], strict=False))
    assert [p for piece in cut for p in piece[1:]] == points[1:]


def test_the_road_line_runs_from_stop_to_stop(helsinki_engine: EmbeddedEngine) -> None:
    stops = list(HELSINKI.values())
    tour = [*stops, stops[0]] * 3  # 31 points: two pieces for the engine
    line = road_line(helsinki_engine, tour)
    assert len(line) > 3 * len(tour)
    start, end = (line[0][1], line[0][0]), (line[-1][1], line[-1][0])
    assert great_circle_km(start, stops[0]) < 0.1 and great_circle_km(end, stops[0]) < 0.1
    assert all(a != b for a, b in zip(line, line[1:], strict=False))  # joins not repeated
