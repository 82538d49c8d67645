"""The login cookie holds a session, never the key; a trusted proxy's scheme and client address count, an
untrusted sender's forwarded headers do not. Against a real server on loopback."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from app.api.auth import COOKIE, issue_session, session_valid
from tests.api.conftest import LiveServer, serving

KEY = "s3cret-key-for-tests"


def _settings(**env: str) -> dict[str, str]:
    return {"ROUTEWRIGHT_API_KEY": KEY, "ROUTEWRIGHT_RATE_BURST": "3", "ROUTEWRIGHT_RATE_PER_S": "0.01", **env}


@pytest.fixture
def behind_proxy(tmp_path: Path) -> Iterator[LiveServer]:
    with serving(tmp_path / "proxied.db", _settings(ROUTEWRIGHT_TRUSTED_PROXIES="127.0.0.1")) as server:
        yield server


@pytest.fixture
def direct(tmp_path: Path) -> Iterator[LiveServer]:
    with serving(tmp_path / "direct.db", _settings()) as server:
        yield server


@pytest.fixture
def roomy(tmp_path: Path) -> Iterator[LiveServer]:
    """No proxy, and room for many requests."""
    with serving(tmp_path / "roomy.db", _settings(ROUTEWRIGHT_RATE_BURST="1000")) as server:
        yield server


def _sign_in(client: httpx.Client, headers: dict[str, str] | None = None) -> httpx.Response:
    return client.post("/login", data={"key": KEY, "next": "/runs"}, headers=headers or {})


def test_the_cookie_holds_a_signed_session_not_the_key(roomy: LiveServer) -> None:
    with httpx.Client(base_url=roomy.url, timeout=10) as client:
        signed = _sign_in(client)
        assert signed.status_code == 303
        token = client.cookies[COOKIE]
        assert KEY not in token and KEY not in signed.headers["set-cookie"]
        assert "secure" not in signed.headers["set-cookie"].lower()  # plain http, no proxy said otherwise
        assert session_valid(token, KEY) and not session_valid(token, KEY + "-rotated")
        assert client.get("/api/v1/runs").status_code == 200  # the chat's own API calls use the cookie
    forged = token[:-2] + ("AA" if not token.endswith("AA") else "BB")
    expired = issue_session(KEY, days=-1)
    for bad in (forged, expired, KEY):
        with httpx.Client(base_url=roomy.url, timeout=10, cookies={COOKIE: bad}) as other:
            assert other.get("/api/v1/runs").status_code == 401, bad


def test_forwarded_headers_count_only_from_a_trusted_proxy(behind_proxy: LiveServer, direct: LiveServer) -> None:
    tls = {"X-Forwarded-Proto": "https", "X-Forwarded-For": "203.0.113.7"}
    with httpx.Client(base_url=behind_proxy.url, timeout=10) as client:
        assert "secure" in _sign_in(client, tls).headers["set-cookie"].lower()
    with httpx.Client(base_url=direct.url, timeout=10) as client:
        assert "secure" not in _sign_in(client, tls).headers["set-cookie"].lower()


def test_the_rate_limit_keys_on_the_client_the_trusted_proxy_reports(behind_proxy: LiveServer) -> None:
    headers = {"Authorization": f"Bearer {KEY}"}
    with httpx.Client(base_url=behind_proxy.url, timeout=10, headers=headers) as client:
        first = {"X-Forwarded-For": "198.51.100.1"}
        statuses = [client.get("/api/v1/runs", headers=first).status_code for _ in range(4)]
        assert statuses == [200, 200, 200, 429]
        assert "198.51.100.1" in client.get("/api/v1/runs", headers=first).json()["detail"]
        assert client.get("/api/v1/runs", headers={"X-Forwarded-For": "198.51.100.2"}).status_code == 200


def test_an_untrusted_sender_cannot_dodge_the_rate_limit(direct: LiveServer) -> None:
    headers = {"Authorization": f"Bearer {KEY}"}
    with httpx.Client(base_url=direct.url, timeout=10, headers=headers) as client:
        statuses = [
            client.get("/api/v1/runs", headers={"X-Forwarded-For": f"198.51.100.{i}"}).status_code for i in range(4)
        ]
        assert statuses == [200, 200, 200, 429]
