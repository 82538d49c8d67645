"""The hand-written migration and the ORM models describe the same schema, on both databases."""

from __future__ import annotations

from pathlib import Path

import pytest
import sqlalchemy as sa
from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import Column, Integer, MetaData, Table, inspect
from sqlalchemy.orm import Session, sessionmaker

from app.api.serialize import document_of
from app.store import repository as repo
from app.store.db import alembic_config, make_engine, migrate, migrations_current, session_factory
from app.store.models import Base, UtcDateTime, utcnow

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


BEFORE_NOTES = "0002_idempotency_keys"
# the runs table as 0002 left it, with only the columns a run needs (the ORM model has notes)
OLD_RUNS = sa.table(
    "runs",
    sa.column("id", sa.String),
    sa.column("status", sa.String),
    sa.column("input", sa.JSON),
    sa.column("created_at", UtcDateTime()),
)


@pytest.fixture(params=["sqlite", pytest.param("postgres", marks=pytest.mark.postgres)])
def empty_url(request: pytest.FixtureRequest) -> str:
    """An empty database of either kind (the `store` fixture's are migrated already)."""
    return str(request.getfixturevalue(f"{request.param}_url"))


def _count(engine: sa.Engine, table: str) -> int:
    with engine.connect() as connection:
        return int(connection.execute(sa.text(f"SELECT count(*) FROM {table}")).scalar_one())


def test_notes_upgrade_keeps_old_runs_with_no_notes_and_downgrade_keeps_the_runs(empty_url: str) -> None:
    """0003 adds runs.notes: a run stored before it reads back with notes == [] (in its document too); going
    back to 0002 drops the column and nothing else (on SQLite a table copy would cascade to the candidates)."""
    engine = make_engine(empty_url)
    try:
        with engine.begin() as connection:
            command.upgrade(alembic_config(connection), BEFORE_NOTES)
            connection.execute(OLD_RUNS.insert().values(id="old", status="succeeded", input={}, created_at=utcnow()))
        migrate(engine)
        factory = session_factory(engine)
        old = repo.get_run(factory, "old")
        assert old is not None and old.notes == [] and document_of(old).notes == []
        run = repo.create_run(factory, {"problem": {"name": "p"}})
        claim = repo.claim_next_run(factory, "w", 30)
        assert claim is not None and claim.run_id == run.id
        candidate = repo.NewCandidate(0, [["A"]], 1.0, True, [], "test", 0, 0.1)
        assert repo.add_candidates(factory, run.id, claim.lease_token, [candidate])
        assert repo.finish_run(factory, run.id, claim.lease_token, "succeeded", notes=["kept"])
        assert repo.get_run(factory, run.id).notes == ["kept"]
        rows = {table: _count(engine, table) for table in ("runs", "candidates", "run_events")}
        assert rows["runs"] == 2 and rows["candidates"] == 1 and rows["run_events"] > 0
        with engine.begin() as connection:
            command.downgrade(alembic_config(connection), BEFORE_NOTES)
        assert "notes" not in {column["name"] for column in inspect(engine).get_columns("runs")}
        assert {table: _count(engine, table) for table in rows} == rows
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
