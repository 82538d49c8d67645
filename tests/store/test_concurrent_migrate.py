"""Several `serve` processes starting at once on one PostgreSQL: each migrates, none fails or doubles a table."""

from __future__ import annotations

import subprocess
import sys

import pytest
from sqlalchemy import inspect

from app.store.db import make_engine, migrations_current

pytestmark = pytest.mark.postgres

MIGRATE = "import sys; from app.store.db import migrate; migrate(sys.argv[1])"


def test_processes_migrating_one_database_at_once_all_succeed(postgres_url: str) -> None:
    processes = [
        subprocess.Popen([sys.executable, "-c", MIGRATE, postgres_url], stderr=subprocess.PIPE, text=True)
        for _ in range(4)
    ]
    results = []
    for process in processes:
        _, err = process.communicate(timeout=120)  # communicate closes the pipe (an open one is a ResourceWarning)
        results.append((process.returncode, err or ""))
    assert [code for code, _ in results] == [0, 0, 0, 0], [err[-600:] for _, err in results]
    engine = make_engine(postgres_url)
    try:
        assert migrations_current(engine)
        assert "runs" in inspect(engine).get_table_names()
    finally:
        engine.dispose()
