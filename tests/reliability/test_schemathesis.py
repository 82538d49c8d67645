"""schemathesis over /openapi.json: generated requests to every operation, 0 server errors and 0 responses
that break the schema (status codes, content types and bodies as documented). Bounded examples per
operation so it stays a test, not a fuzzing campaign."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

schemathesis = pytest.importorskip("schemathesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from schemathesis.specs.openapi.checks import positive_data_acceptance  # noqa: E402

from app.config import Settings  # noqa: E402
from app.main import create_app  # noqa: E402
from app.store.db import migrate  # noqa: E402

EXAMPLES = 25
# POST /api/v1/solve waits for a worker up to the request's time limit (3,600 s allowed) plus 30 s; its body
# and refusals are POST /api/v1/runs', which is tested.
UNTESTED = {"POST /api/v1/solve"}
# Left out: "schema-valid data must get a 2xx". Some refusals cannot be said in JSON Schema: an opaque
# cursor not made by the API, "exactly one of problem, instance or message", a route start that is not a
# location. Those are 4xx problem+json by design, which the other checks (documented status, content type
# and body) still hold to the schema.


@pytest.fixture(scope="module")
def api_schema(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    url = f"sqlite:///{Path(tmp_path_factory.mktemp('schemathesis')) / 'rw.db'}"
    migrate(url)
    app = create_app(Settings(database_url=url, rate_burst=1_000_000, rate_per_s=1_000_000.0), workers=0)
    yield schemathesis.openapi.from_asgi("/openapi.json", app)


# schemathesis' own pytest plugin (schema.parametrize / from_fixture) breaks on pytest 9 ('Function' object has
# no attribute '_nodeid'), so each operation's strategy is driven with hypothesis directly.
def test_api_conforms_to_its_schema(api_schema: Any) -> None:
    failures: list[str] = []
    operations = [op for op in (r.ok() for r in api_schema.get_all_operations()) if op.label not in UNTESTED]
    assert operations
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
            failures.append(f"{operation.label}: {exc}")
    assert not failures, "\n\n".join(failures)
