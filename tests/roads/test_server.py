"""Road questions to a routing server over HTTP: Valhalla's own valhalla_service on loopback (from the
wheel) answers as the embedded engine does; servers that hang up or answer nonsense are unavailable, not a
crash; an OSRM-shaped server on loopback is read in its own units."""

from __future__ import annotations

import json
import socket
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import httpx
import numpy as np
import pytest

from app.roads.embedded import EmbeddedEngine
from app.roads.engine import OffRoad, RoadsUnavailable
from app.roads.server import OsrmServer, ValhallaServer
from tests.roads.conftest import FAR_FROM_ROADS, HELSINKI


class Counting(httpx.HTTPTransport):
    """A real transport that counts the requests it sends."""

    def __init__(self) -> None:
        super().__init__()
        self.sent = 0

    def handle_request(self, request: httpx.Request) -> httpx.Response:
        self.sent += 1
        return super().handle_request(request)


def test_the_service_answers_the_embedded_engines_numbers(
    valhalla_service: str, helsinki_engine: EmbeddedEngine
) -> None:
    points = list(HELSINKI.values())
    transport = Counting()
    server = ValhallaServer(valhalla_service, transport=transport)
    try:
        table = server.matrix(points)
        embedded = helsinki_engine.matrix(points)
        assert np.allclose(table.km, embedded.km) and np.allclose(table.seconds, embedded.seconds)
        sent = transport.sent
        assert server.matrix(points) is table and transport.sent == sent  # cached per set of points
        assert server.matrix(points[:3]) is not table and transport.sent > sent
        line = server.shape(points[:3])
        assert len(line) > 6 and line == helsinki_engine.shape(points[:3])
    finally:
        server.http.close()


def test_the_service_names_a_place_off_its_roads(valhalla_service: str) -> None:
    server = ValhallaServer(valhalla_service)
    try:
        with pytest.raises(OffRoad) as raised:
            server.matrix([*list(HELSINKI.values())[:3], FAR_FROM_ROADS])
        assert raised.value.where == [3]
    finally:
        server.http.close()


@contextmanager
def loopback(answer: Callable[[BaseHTTPRequestHandler], None]) -> Iterator[str]:
    """A tiny HTTP server on loopback whose every GET and POST is answered by `answer`."""

    class Handler(BaseHTTPRequestHandler):
        def do_GET(self) -> None:
            answer(self)

        def do_POST(self) -> None:
            self.rfile.read(int(self.headers.get("content-length") or 0))
            answer(self)

        def log_message(self, *args: object) -> None:
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


def hang_up(handler: BaseHTTPRequestHandler) -> None:
    """The engine dies mid-question: the connection closes with no answer."""
    handler.close_connection = True
    handler.connection.shutdown(socket.SHUT_RDWR)


def garbage(handler: BaseHTTPRequestHandler) -> None:
    body = b"<html>502 from a proxy, or a mistaken URL</html>"
    handler.send_response(200)
    handler.send_header("content-type", "text/html")
    handler.send_header("content-length", str(len(body)))
    handler.end_headers()
    handler.wfile.write(body)


def wrong_shape(handler: BaseHTTPRequestHandler) -> None:
    body = json.dumps({"sources_to_targets": [[{"distance": 1, "time": 2}]]}).encode()
    handler.send_response(200)
    handler.send_header("content-type", "application/json")
    handler.send_header("content-length", str(len(body)))
    handler.end_headers()
    handler.wfile.write(body)


@pytest.mark.parametrize("answer", [hang_up, garbage, wrong_shape], ids=["hangs-up", "garbage", "wrong-shape"])
def test_a_server_that_does_not_answer_properly_is_unavailable(answer: Callable[..., None]) -> None:
    points = list(HELSINKI.values())[:3]
    with loopback(answer) as url:
        server = ValhallaServer(url, timeout_s=5, retries=1)
        try:
            with pytest.raises(RoadsUnavailable, match=url.replace(".", r"\.")):
                server.matrix(points)
        finally:
            server.http.close()


def test_a_server_that_is_not_there_is_unavailable_after_its_retries() -> None:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]  # bound, not listening: connections are refused
        transport = Counting()
        server = ValhallaServer(f"http://127.0.0.1:{port}", timeout_s=5, retries=2, transport=transport)
        try:
            with pytest.raises(RoadsUnavailable, match="gave no answer within 5 s"):
                server.matrix(list(HELSINKI.values())[:2])
        finally:
            server.http.close()
    assert transport.sent == 3


def osrm(handler: BaseHTTPRequestHandler) -> None:
    """OSRM's documented answers for three points (metres, seconds; polyline6 geometry)."""
    if handler.path.startswith("/table/v1/driving/"):
        answer: dict[str, object] = {
            "code": "Ok",
            "distances": [[0, 1500.5, 2200], [1400, 0, 900], [2300, 950, 0]],
            "durations": [[0, 180, 260], [170, 0, 100], [270, 110, 0]],
            "sources": [{"location": [24.9, 60.1], "distance": 4.2}] * 3,
        }
    else:
        answer = {"code": "Ok", "routes": [{"geometry": "_p~iF~ps|U_ulLnnqC_mqNvxq`@"}]}
    body = json.dumps(answer).encode()
    handler.send_response(200)
    handler.send_header("content-type", "application/json")
    handler.send_header("content-length", str(len(body)))
    handler.end_headers()
    handler.wfile.write(body)


def test_an_osrm_table_is_read_in_kilometres_and_seconds() -> None:
    with loopback(osrm) as url:
        server = OsrmServer(url)
        try:
            table = server.matrix(list(HELSINKI.values())[:3])
            line = server.shape(list(HELSINKI.values())[:2])
        finally:
            server.http.close()
    assert table.km[0, 1] == pytest.approx(1.5005) and table.km[2, 0] == pytest.approx(2.3)
    assert table.seconds[1, 2] == 100
    assert len(line) == 3 and line[0] == pytest.approx((3.85, -12.02))  # precision 6 read of a precision-5 text
