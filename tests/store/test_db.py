"""Engine set-up: the driver for plain postgresql:// URLs, SQLite's pragmas and its BEGIN IMMEDIATE."""

from __future__ import annotations

import math
import threading
import time
from typing import Any

import pytest
from sqlalchemy import event, text

from app.store.db import dumps_json, make_engine, normalize_url, read_session, session_factory, write_session


@pytest.mark.parametrize(
    ("given", "driver"),
    [
        ("postgresql://u@h:5432/db", "postgresql+psycopg"),
        ("postgres://u@h/db", "postgresql+psycopg"),
        ("postgresql+psycopg://u@h/db", "postgresql+psycopg"),
        ("sqlite:///x.db", "sqlite"),
    ],
)
def test_plain_postgres_urls_use_psycopg3(given: str, driver: str) -> None:
    assert normalize_url(given).drivername == driver


def test_sqlite_connections_get_wal_busy_timeout_and_foreign_keys(sqlite_url: str) -> None:
    engine = make_engine(sqlite_url)
    with engine.connect() as connection:
        assert connection.exec_driver_sql("PRAGMA journal_mode").scalar() == "wal"
        assert connection.exec_driver_sql("PRAGMA busy_timeout").scalar() == 30_000
        assert connection.exec_driver_sql("PRAGMA foreign_keys").scalar() == 1
    engine.dispose()


def _begins(engine: Any) -> list[str]:
    seen: list[str] = []

    @event.listens_for(engine, "before_cursor_execute")
    def _record(conn: Any, cursor: Any, statement: str, *args: Any) -> None:
        if statement.startswith("BEGIN"):
            seen.append(statement)

    return seen


def test_write_sessions_begin_immediate_and_reads_deferred(sqlite_url: str) -> None:
    engine = make_engine(sqlite_url)
    factory = session_factory(engine)
    seen = _begins(engine)
    with write_session(factory) as session:
        session.execute(text("CREATE TABLE t (x INTEGER)"))
    with read_session(factory) as session:
        session.execute(text("SELECT count(*) FROM t"))
    assert seen == ["BEGIN IMMEDIATE", "BEGIN"]
    engine.dispose()


def test_a_second_writer_waits_instead_of_failing(sqlite_url: str) -> None:
    """BEGIN IMMEDIATE plus busy_timeout: a writer blocked by another waits its turn ('database is locked'
    never reaches the caller), and a reader is not blocked at all (WAL)."""
    engine = make_engine(sqlite_url)
    factory = session_factory(engine)
    with write_session(factory) as session:
        session.execute(text("CREATE TABLE t (x INTEGER)"))
    holding = threading.Event()

    def hold_the_lock() -> None:
        with write_session(factory) as session:
            session.execute(text("INSERT INTO t VALUES (1)"))
            holding.set()
            time.sleep(0.3)

    holder = threading.Thread(target=hold_the_lock)
    holder.start()
    holding.wait()
    with read_session(factory) as session:
        assert session.execute(text("SELECT count(*) FROM t")).scalar() == 0
    started = time.monotonic()
    with write_session(factory) as session:
        session.execute(text("INSERT INTO t VALUES (2)"))
    assert time.monotonic() - started > 0.1
    holder.join()
    with read_session(factory) as session:
        assert session.execute(text("SELECT count(*) FROM t")).scalar() == 2
    engine.dispose()


def test_json_writes_non_finite_numbers_as_null() -> None:
    """PostgreSQL's json type rejects NaN and Infinity; a violation amount of inf must still store."""
    assert dumps_json({"a": [1.5, math.inf, {"b": math.nan}], "c": (1, -math.inf)}) == (
        '{"a":[1.5,null,{"b":null}],"c":[1,null]}'  # and compact: no spaces after separators
    )
