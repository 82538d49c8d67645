"""One worker process for the exclusive-claims test: a real Worker (claims, leases, tender, fenced finish)
with a trivial execute that appends the run id to this process's log, so the test can count executions.

`python -m tests.reliability.claim_worker DATABASE_URL LOG_PATH`; exits 0 once the queue is empty.
"""

from __future__ import annotations

import logging
import os
import sys
from pathlib import Path
from typing import Any

from app.config import Settings
from app.store.db import make_engine, session_factory
from app.worker import Worker


class _Done:
    """A RunOutcome's shape without importing the solvers: a succeeded run with no answer to store."""

    status = "succeeded"
    problem = template = pathway = best = question = error = reply = None
    cost_history: list[Any] = []
    elapsed_s = 0.0


def main(argv: list[str]) -> int:
    url, log_path = argv
    logging.basicConfig(level=logging.WARNING, stream=sys.stderr)
    engine = make_engine(url)
    settings = Settings(database_url=url, lease_s=30.0, heartbeat_s=5.0)
    with Path(log_path).open("a", encoding="utf-8") as log:

        def execute(run_input: Any, problem: Any, callbacks: Any, should_stop: Any) -> Any:
            log.write(run_input.message + "\n")
            log.flush()
            os.fsync(log.fileno())
            return _Done()

        worker = Worker(session_factory(engine), settings, f"claims-{os.getpid()}", execute=execute)
        idle = 0
        while idle < 3:  # a few empty claims in a row: the others have taken the rest
            idle = 0 if worker.run_once() else idle + 1
    engine.dispose()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
