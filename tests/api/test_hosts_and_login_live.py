"""Which hosts the server answers and where its login page may send people, against a real server."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from urllib.parse import urljoin, urlsplit

import httpx
import pytest

from tests.api.conftest import LiveServer, serving


@pytest.fixture
def keyed_server(tmp_path: Path) -> Iterator[LiveServer]:
    with serving(tmp_path / "keyed.db", {"ROUTEWRIGHT_API_KEY": "s3cret"}) as server:
        yield server


def _as_a_browser_reads(href: str, base: str) -> str:
    """The host a browser goes to for `href`: tabs and newlines dropped, backslashes read as slashes (WHATWG)."""
    cleaned = re.sub(r"[\t\n\r]", "", href).replace("\\", "/")
    return urlsplit(urljoin(base, cleaned)).netloc


@pytest.mark.parametrize(
    "target", ["/\t/evil.example", "/\n/evil.example", "/\\evil.example", "//evil.example", "https://evil.example/x"]
)
def test_the_login_page_links_only_within_this_site(keyed_server: LiveServer, target: str) -> None:
    base = keyed_server.url + "/login"
    page = httpx.get(base, params={"next": target}, timeout=10)
    assert page.status_code == 200
    links = re.findall(r'(?:href|action|value)="([^"]*)"', page.text)
    assert links, page.text
    own = urlsplit(keyed_server.url).netloc
    for link in links:
        if link.startswith(("/", "http", "\\")) or "evil" in link:
            assert _as_a_browser_reads(link, base) == own, (target, link)
    signed = httpx.post(base, data={"key": "s3cret", "next": target}, timeout=10)
    assert signed.status_code == 303
    assert _as_a_browser_reads(signed.headers["location"], base) == own


def test_a_keyless_server_answers_only_to_its_own_names(live_server: LiveServer) -> None:
    """DNS rebinding: a page on evil.example that points its name at 127.0.0.1 sends Host: evil.example."""
    port = live_server.port
    with httpx.Client(base_url=live_server.url, timeout=10) as client:
        for name in ("evil.example", f"evil.example:{port}", "127.0.0.1.evil.example"):
            refused = client.get("/api/v1/runs", headers={"Host": name})
            assert refused.status_code == 421, name
            assert "evil.example" in refused.json()["detail"]
            assert client.get("/", headers={"Host": name, "accept": "text/html"}).status_code == 421
        for name in (f"127.0.0.1:{port}", f"localhost:{port}", "localhost"):
            assert client.get("/api/v1/runs", headers={"Host": name}).status_code == 200, name
        assert client.get("/healthz", headers={"Host": "evil.example"}).status_code == 200  # probes name no host


def test_configured_host_names_replace_the_loopback_ones(tmp_path: Path) -> None:
    with (
        serving(tmp_path / "named.db", {"ROUTEWRIGHT_ALLOWED_HOSTS": "routes.example, ops"}) as server,
        httpx.Client(base_url=server.url, timeout=10) as client,
    ):
        assert client.get("/api/v1/runs", headers={"Host": "routes.example"}).status_code == 200
        assert client.get("/api/v1/runs", headers={"Host": "OPS:8443"}).status_code == 200
        assert client.get("/api/v1/runs", headers={"Host": "evil.example"}).status_code == 421
