"""The hand-written migration and the ORM models describe the same schema, on both databases."""

from __future__ import annotations

from pathlib import Path

from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import Column, Integer, MetaData, Table, inspect
from sqlalchemy.orm import Session, sessionmaker

from app.store.db import alembic_config, make_engine, migrate, migrations_current
from app.store.models import Base

TABLES = {"conversations", "runs", "messages", "candidates", "run_events", "llm_calls", "idempotency_keys"}


def _diffs(factory: sessionmaker[Session], metadata: MetaData) -> list[object]:
    engine = factory.kw["bind"]
    with engine.connect() as connection:
        context = MigrationContext.configure(connection, opts={"compare_type": True})
        return list(compare_metadata(context, metadata))


def test_migrated_schema_matches_the_models(store: sessionmaker[Session]) -> None:
    """Autogenerate finds nothing to change: same tables, columns, types, indexes and constraints."""
    assert _diffs(store, Base.metadata) == []
    names = set(inspect(store.kw["bind"]).get_table_names())
    assert names == TABLES | {"alembic_version"}


def test_the_comparison_would_notice_a_difference(store: sessionmaker[Session]) -> None:
    """Guards the test above: a model table the migration lacks is reported."""
    extended = MetaData()
    for table in Base.metadata.sorted_tables:
        table.to_metadata(extended)
    Table("extra", extended, Column("id", Integer, primary_key=True))
    assert [d[0] for d in _diffs(store, extended)] == ["add_table"]


def test_migrations_current_tracks_upgrade_and_downgrade(sqlite_url: str) -> None:
    """/readyz's check: False on an empty database, True at head, False again after a downgrade."""
    engine = make_engine(sqlite_url)
    try:
        assert migrations_current(engine) is False
        migrate(engine)
        assert migrations_current(engine) is True
        with engine.begin() as connection:
            command.downgrade(alembic_config(connection), "base")
        assert migrations_current(engine) is False
        assert set(inspect(engine).get_table_names()) == {"alembic_version"}
        migrate(sqlite_url)
        assert migrations_current(engine) is True
    finally:
        engine.dispose()


def test_migrating_a_url_creates_the_sqlite_folder(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'deep' / 'er' / 'routewright.db'}"
    migrate(url)
    migrate(url)  # at head already: nothing to do, no error
    assert (tmp_path / "deep" / "er" / "routewright.db").is_file()


def test_migrations_current_is_false_when_unreachable() -> None:
    """Nothing listens on port 1: readiness says no rather than raising."""
    engine = make_engine("postgresql://root@127.0.0.1:1/test?connect_timeout=2")
    assert migrations_current(engine) is False
    engine.dispose()
