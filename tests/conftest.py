"""Shared fixtures: fresh databases to test against, real SQLite files and real PostgreSQL schemas.

`sqlite_url` and `postgres_url` are empty databases (migrate them with app.store.db.migrate);
`store` is a migrated database's session factory, once on SQLite and once on PostgreSQL.
PostgreSQL tests need the server on 127.0.0.1:5432 (override with ROUTEWRIGHT_TEST_POSTGRES_URL); each
schema is created for the test (or session) and dropped after, and search_path points at it.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from sqlalchemy import text
from sqlalchemy.exc import OperationalError
from sqlalchemy.orm import Session, sessionmaker

from app.store.db import make_engine, migrate, normalize_url, session_factory
from app.store.models import Base

POSTGRES_URL = os.environ.get("ROUTEWRIGHT_TEST_POSTGRES_URL", "postgresql://root@127.0.0.1:5432/test")


@contextmanager
def _postgres_schema() -> Iterator[str]:
    """A URL whose connections use a new, empty schema; the schema is dropped afterwards."""
    admin = make_engine(POSTGRES_URL)
    schema = f"rw_test_{uuid.uuid4().hex[:12]}"
    try:
        with admin.begin() as connection:
            connection.execute(text(f'CREATE SCHEMA "{schema}"'))
    except OperationalError as exc:
        admin.dispose()
        pytest.skip(f"PostgreSQL is not reachable: {exc.orig}")
    url = normalize_url(POSTGRES_URL).update_query_dict({"options": f"-csearch_path={schema}"})
    try:
        yield url.render_as_string(hide_password=False)
    finally:
        with admin.begin() as connection:
            connection.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))
        admin.dispose()


@pytest.fixture
def sqlite_url(tmp_path: Path) -> str:
    """An empty SQLite file database in the test's temporary directory."""
    return f"sqlite:///{tmp_path / 'routewright.db'}"


@pytest.fixture
def postgres_url() -> Iterator[str]:
    """An empty PostgreSQL schema of its own for this test."""
    with _postgres_schema() as url:
        yield url


@pytest.fixture(scope="session")
def _migrated_postgres() -> Iterator[str]:
    with _postgres_schema() as url:
        migrate(url)
        yield url


@pytest.fixture(params=["sqlite", pytest.param("postgres", marks=pytest.mark.postgres)])
def store(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[sessionmaker[Session]]:
    """A migrated database's session factory: a fresh SQLite file, or the session's PostgreSQL schema
    emptied after the test."""
    if request.param == "sqlite":
        url = f"sqlite:///{tmp_path / 'store.db'}"
        migrate(url)
    else:
        url = request.getfixturevalue("_migrated_postgres")
    engine = make_engine(url)
    try:
        yield session_factory(engine)
    finally:
        if request.param == "postgres":
            tables = ", ".join(t.name for t in Base.metadata.sorted_tables)
            with engine.begin() as connection:
                connection.execute(text(f"TRUNCATE {tables} RESTART IDENTITY CASCADE"))
        engine.dispose()
