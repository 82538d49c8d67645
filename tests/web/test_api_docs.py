"""/docs in a real browser: Swagger UI from this server alone, and closed behind the key when one is set."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import httpx
import pytest

from tests.api.conftest import LiveServer, serving
from tests.web.browser import missing

pytestmark = pytest.mark.skipif(missing() is not None, reason=missing() or "")


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    with serving(tmp_path_factory.mktemp("docs") / "routewright.db") as live:
        yield live


def test_the_api_docs_render_from_this_server_alone(page: Any, server: LiveServer) -> None:
    """The page fixture fails the test on any request outside the server or any script error."""
    page.goto(f"{server.url}/docs")
    page.wait_for_selector(".opblock-summary-path", timeout=20_000)  # one block per operation of /openapi.json
    paths = [text.strip() for text in page.locator(".opblock-summary-path").all_inner_texts()]
    assert "/api/v1/runs" in paths and "/api/v1/runs/{run_id}" in paths
    assert any(url.endswith("/openapi.json") for url in page.guard.seen)
    assert [v for v in page.evaluate("window.__csp") if v["directive"].startswith("script-src")] == []


def test_with_a_key_the_docs_and_schema_are_closed(tmp_path: Any) -> None:
    with (
        serving(tmp_path / "keyed.db", {"ROUTEWRIGHT_API_KEY": "s3cret"}) as keyed,
        httpx.Client(base_url=keyed.url, timeout=10) as client,
    ):
        page = client.get("/docs", headers={"accept": "text/html"})
        assert page.status_code == 303 and page.headers["location"].startswith("/login?next=%2Fdocs")
        assert client.get("/openapi.json").status_code == 401
        schema = client.get("/openapi.json", headers={"Authorization": "Bearer s3cret"})
        assert schema.status_code == 200 and "/api/v1/runs" in schema.json()["paths"]
        client.post("/login", data={"key": "s3cret", "next": "/docs"})
        assert client.get("/docs", headers={"accept": "text/html"}).status_code == 200
        assert client.get("/openapi.json").status_code == 200  # the login cookie opens it too
