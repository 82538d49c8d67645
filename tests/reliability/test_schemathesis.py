"""schemathesis over /openapi.json: generated requests to every operation, 0 server errors and 0 responses
that break the schema (status codes, content types and bodies as documented). Bounded examples per
operation so it stays a test, not a fuzzing campaign."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

schemathesis = pytest.importorskip("schemathesis")
from fastapi.testclient import TestClient  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from schemathesis.specs.openapi.checks import positive_data_acceptance  # noqa: E402

from app.config import Settings  # noqa: E402
from app.main import create_app  # noqa: E402
from app.store.db import migrate  # noqa: E402
from app.worker import start_in_process_workers  # noqa: E402
from tests.loopback import LOOPBACK  # noqa: E402

EXAMPLES = 25
# POST /api/v1/solve waits for a worker for up to the run's time limit (3,600 s allowed) plus 30 s. Here the
# in-process worker solves every run with at most SOLVE_LIMIT_S and the server waits at most SOLVE_WAIT_S,
# so each case answers within seconds: 200 with the finished run, or 202 with the run so far.
SOLVE_LIMIT_S = 0.2
SOLVE_WAIT_S = 5.0
# Left out: "schema-valid data must get a 2xx". Some refusals cannot be said in JSON Schema: an opaque
# cursor not made by the API, "exactly one of problem, instance or message", a route start that is not a
# location. Those are 4xx problem+json by design, which the other checks (documented status, content type
# and body) still hold to the schema.


def _quick(run_input: Any, problem: Any, callbacks: Any, should_stop: Any) -> Any:
    """The real pipeline with the run's time limit cut to SOLVE_LIMIT_S."""
    from app.pipeline import execute

    limit = min(run_input.options.time_limit_s, SOLVE_LIMIT_S)
    options = run_input.options.model_copy(update={"time_limit_s": limit})
    return execute(run_input.model_copy(update={"options": options}), problem, callbacks, should_stop)


@pytest.fixture(scope="module")
def api_schema(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    url = f"sqlite:///{Path(tmp_path_factory.mktemp('schemathesis')) / 'rw.db'}"
    migrate(url)
    settings = Settings(
        database_url=url,
        rate_burst=1_000_000,
        rate_per_s=1_000_000.0,
        solve_wait_s=SOLVE_WAIT_S,
        allowed_hosts="testserver,127.0.0.1",  # schemathesis' ASGI client sends Host: testserver
    )
    app = create_app(settings, workers=0)
    pool = start_in_process_workers(2, app.state.sessions, settings, execute=_quick)
    try:
        _warm_up(app)
        yield schemathesis.openapi.from_asgi("/openapi.json", app)
    finally:
        pool.stop()


def _warm_up(app: Any) -> None:
    """Solve a problem and a message before generating cases: the solvers' first use imports modules (rich,
    through a solver library, draws from the global random at import), and hypothesis fails a case whose
    generation saw the global random state change, even from the worker threads."""
    client = TestClient(app, base_url=LOOPBACK)
    problem = {"locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 3, "y": 4}], "routes": {"start": "D"}}
    for body in ({"problem": problem}, {"message": "Tour from the Depot: Depot (0, 0), A (3, 4), B (6, 0)"}):
        answered = client.post("/api/v1/solve", json={**body, "options": {"time_limit_s": 1}})
        assert answered.status_code == 200, answered.text


# schemathesis' own pytest plugin (schema.parametrize / from_fixture) breaks on pytest 9 ('Function' object has
# no attribute '_nodeid'), so each operation's strategy is driven with hypothesis directly.
def test_api_conforms_to_its_schema(api_schema: Any) -> None:
    failures: list[str] = []
    operations = [r.ok() for r in api_schema.get_all_operations()]
    assert "POST /api/v1/solve" in {op.label for op in operations}
    for operation in operations:

        @given(case=operation.as_strategy())
        @settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=list(HealthCheck), database=None)
        def check(case: Any) -> None:
            case.call_and_validate(excluded_checks=[positive_data_acceptance])

        try:
            check()
        except BaseException as exc:  # noqa: B036 - a FailureGroup; collect every operation's, then report all
            if isinstance(exc, KeyboardInterrupt):
                raise
            failures.append(f"{operation.label}: {_described(exc)}")
    assert not failures, "\n\n".join(failures)


def _described(exc: BaseException) -> str:
    """The failure and every sub-exception of its group, so a flaky one says what it was."""
    lines = [f"{type(exc).__name__}: {exc}"]
    for sub in getattr(exc, "exceptions", None) or []:
        lines += ["  " + line for line in _described(sub).splitlines()]
    return "\n".join(lines)
