"""Engines, sessions and migrations for SQLite and PostgreSQL.

SQLite gets WAL (readers never block the writer), a 30 s busy timeout and foreign keys on every connection,
and SQLAlchemy emits BEGIN itself (pysqlite's own BEGIN handling is turned off, as SQLAlchemy documents) so
a write transaction can start with BEGIN IMMEDIATE: it takes the write lock up front and waits for it,
instead of failing with "database is locked" when a reader later tries to write.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from sqlalchemy import Connection, Engine, create_engine, event, text
from sqlalchemy.engine import URL, make_url
from sqlalchemy.orm import Session, sessionmaker

MIGRATIONS_DIR = Path(__file__).resolve().parents[2] / "migrations"
BUSY_TIMEOUT_MS = 30_000
IMMEDIATE = {"sqlite_begin": "IMMEDIATE"}

SessionFactory = sessionmaker[Session]


def normalize_url(url: str | URL) -> URL:
    """Plain postgresql:// (or postgres://) means psycopg 3, the driver we install."""
    parsed = make_url(url) if isinstance(url, str) else url
    if parsed.drivername in ("postgresql", "postgres"):
        parsed = parsed.set(drivername="postgresql+psycopg")
    return parsed


def make_engine(url: str | URL, **kwargs: Any) -> Engine:
    """An engine for `url`, with the SQLite pragmas and BEGIN handling described above."""
    parsed = normalize_url(url)
    kwargs.setdefault("json_serializer", dumps_json)
    if parsed.get_backend_name() != "sqlite":
        kwargs.setdefault("pool_pre_ping", True)
        return create_engine(parsed, **kwargs)
    _ensure_sqlite_dir(parsed)
    engine = create_engine(parsed, **kwargs)
    event.listen(engine, "connect", _sqlite_on_connect)
    event.listen(engine, "begin", _sqlite_on_begin)
    return engine


def session_factory(engine: Engine) -> SessionFactory:
    """Sessions that keep loaded values after commit, so records can be built once a transaction ends."""
    return sessionmaker(engine, expire_on_commit=False)


@contextmanager
def write_session(factory: SessionFactory) -> Iterator[Session]:
    """A transaction that will write: BEGIN IMMEDIATE on SQLite; commits on success, rolls back on error."""
    with factory.begin() as session:
        session.connection(execution_options=IMMEDIATE)
        yield session


@contextmanager
def read_session(factory: SessionFactory) -> Iterator[Session]:
    """A read-only transaction (a deferred BEGIN on SQLite, so it never waits for the writer)."""
    with factory() as session, session.begin():
        yield session


def dumps_json(value: Any) -> str:
    """JSON with NaN and infinities written as null (PostgreSQL's json type rejects them), without the spaces
    json.dumps puts after separators: a stored route of 1,000 stops is 14 % smaller."""
    return json.dumps(_finite(value), allow_nan=False, separators=(",", ":"))


def _finite(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def _ensure_sqlite_dir(url: URL) -> None:
    database = url.database
    if database and database != ":memory:" and not database.startswith("file:"):
        Path(database).expanduser().parent.mkdir(parents=True, exist_ok=True)


def _sqlite_on_connect(dbapi_connection: Any, _record: Any) -> None:
    dbapi_connection.isolation_level = None  # SQLAlchemy emits BEGIN (see _sqlite_on_begin)
    cursor = dbapi_connection.cursor()
    for pragma in ("journal_mode=WAL", f"busy_timeout={BUSY_TIMEOUT_MS}", "foreign_keys=ON", "synchronous=NORMAL"):
        cursor.execute(f"PRAGMA {pragma}")
    cursor.close()


def _sqlite_on_begin(conn: Connection) -> None:
    mode = conn.get_execution_options().get("sqlite_begin", "")
    conn.exec_driver_sql(f"BEGIN {mode}".strip())


# --- migrations -------------------------------------------------------------------------------------------


def alembic_config(connection: Connection | None = None) -> Config:
    """Alembic's config pointed at the repo's migrations/; with `connection`, env.py migrates through it."""
    config = Config()
    config.set_main_option("script_location", str(MIGRATIONS_DIR))
    if connection is not None:
        config.attributes["connection"] = connection
    return config


MIGRATION_LOCK_KEY = 0x526F757465  # "Route": the PostgreSQL advisory lock `migrate` holds while it upgrades


def migrate(target: str | URL | Engine) -> None:
    """`alembic upgrade head` on a URL or an engine (an engine keeps its connect args, e.g. search_path)."""
    engine = target if isinstance(target, Engine) else make_engine(target)
    try:
        with engine.begin() as connection:
            if connection.dialect.name == "postgresql":
                # processes starting at once take turns: the lock is held to this transaction's end, and the
                # next one finds the schema already at head (without it, 3 of 4 failed on alembic_version)
                connection.execute(text("SELECT pg_advisory_xact_lock(:key)"), {"key": MIGRATION_LOCK_KEY})
            command.upgrade(alembic_config(connection), "head")
    finally:
        if engine is not target:
            engine.dispose()


def migrations_current(engine: Engine) -> bool:
    """True when the database is at the newest revision (for /readyz); False if behind or unreachable."""
    heads = set(ScriptDirectory.from_config(alembic_config()).get_heads())
    try:
        with engine.connect() as connection:
            current = set(MigrationContext.configure(connection).get_current_heads())
    except Exception:  # noqa: BLE001 - readiness means "no" for any database error
        return False
    return current == heads
