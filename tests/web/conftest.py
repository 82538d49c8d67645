"""Fixtures for the page tests: the app over a migrated SQLite file, and a client that keeps its context."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from pathlib import Path

import pytest
from starlette.exceptions import StarletteDeprecationWarning

from app.config import Settings
from app.main import create_app
from app.store.db import SessionFactory, migrate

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
    with TestClient(app) as client:
        yield client, app.state.sessions
