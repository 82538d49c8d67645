"""The sweeper: a timer thread in every API and worker process that hands runs whose lease expired back
to the queue (or fails them after max_attempts).

It runs on its own clock, not between runs: a worker busy in a long solve, or an API process with no
workers at all, still requeues a dead worker's run within lease_s + sweep_interval_s (30 s + 10 s by
default), so another worker can take it. Sweeps from several processes are safe together: the sweep locks
the expired rows it changes (SKIP LOCKED on PostgreSQL, BEGIN IMMEDIATE on SQLite), and a quick read first
means a sweep with nothing to do never takes SQLite's write lock.
"""

from __future__ import annotations

import logging
import threading

from app.result import RunStatus
from app.store import repository as repo
from app.store.db import SessionFactory

log = logging.getLogger("app.sweeper")


def sweep(factory: SessionFactory, max_attempts: int, best_of: repo.BestOfStored | None = None) -> dict[str, RunStatus]:
    """Requeue (or fail, after max_attempts) every run whose worker stopped heartbeating; run id -> status.
    A run that ends here reports its best stored candidate as `best_of` builds it (app/stored_best.py)."""
    if not repo.has_expired_leases(factory):
        return {}
    changed = repo.requeue_expired(factory, max_attempts=max_attempts, best_of=best_of)
    for run_id, status in changed.items():
        log.warning("run %s: lease expired; now %s", run_id, status)
    return changed


class Sweeper:
    """Sweeps every `interval_s` on a daemon thread from `start()` until `stop()`; the first sweep is at once."""

    def __init__(
        self, factory: SessionFactory, interval_s: float, max_attempts: int, best_of: repo.BestOfStored | None = None
    ) -> None:
        self.factory = factory
        self.interval_s = interval_s
        self.max_attempts = max_attempts
        self.best_of = best_of
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="sweeper", daemon=True)

    def start(self) -> Sweeper:
        self._thread.start()
        return self

    def stop(self, timeout_s: float = 5.0) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout_s)

    def alive(self) -> bool:
        return self._thread.is_alive()

    def _loop(self) -> None:
        while not self._stop.is_set():
            try:
                sweep(self.factory, self.max_attempts, self.best_of)
            except Exception:  # noqa: BLE001 - the database may be briefly away; the next tick tries again
                log.warning("sweep failed; retrying in %.1f s", self.interval_s, exc_info=True)
            self._stop.wait(self.interval_s)
