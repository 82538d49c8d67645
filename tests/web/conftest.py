"""Fixtures for the page tests: the app over a migrated SQLite file, and a client that keeps its context;
for the browser tests, one chromium per module and a guarded tab per test on the module's `server`."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from starlette.exceptions import StarletteDeprecationWarning

from app.config import Settings
from app.main import create_app
from app.store.db import SessionFactory, migrate
from tests.api.conftest import LiveServer
from tests.loopback import LOOPBACK
from tests.web.browser import ARGS, CHROMIUM, NetworkGuard, csp_listener_script

with warnings.catch_warnings():
    # Starlette asks for httpx2 under its TestClient; httpx (a runtime dependency) still works the same.
    warnings.simplefilter("ignore", StarletteDeprecationWarning)
    from starlette.testclient import TestClient


@pytest.fixture
def web(tmp_path: Path) -> Iterator[tuple[TestClient, SessionFactory]]:
    """The whole app (API and pages) with no workers, over a fresh migrated SQLite file."""
    url = f"sqlite:///{tmp_path / 'web.db'}"
    migrate(url)
    app = create_app(Settings(database_url=url), workers=0)
    with TestClient(app, base_url=LOOPBACK) as client:
        yield client, app.state.sessions


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """Debian's chromium, launched once for the module (its tests skip first when it is missing)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            yield launched
        finally:
            launched.close()


@pytest.fixture
def page(browser: Any, server: LiveServer) -> Iterator[Any]:
    """A fresh context with the network guard on the module's `server`; fails the test if any request left
    the server or a script raised."""
    guard = NetworkGuard(server.url)
    context = browser.new_context(accept_downloads=True, viewport={"width": 1200, "height": 900})
    context.route("**/*", guard.handle)
    context.add_init_script(csp_listener_script())
    tab = context.new_page()
    errors: list[str] = []
    tab.on("pageerror", lambda exc: errors.append(str(exc)))
    tab.set_default_timeout(20_000)
    tab.guard = guard
    try:
        yield tab
    finally:
        context.close()
    assert guard.blocked == [], f"requests outside the server: {guard.blocked}"
    assert errors == [], f"script errors: {errors}"
