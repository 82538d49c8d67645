"""Idempotency-Key reservations on SQLite and PostgreSQL: one winner, fenced completion, takeover, release."""

from __future__ import annotations

import threading
from collections import Counter
from datetime import timedelta

from sqlalchemy.orm import Session, sessionmaker

from app.store import idempotency as keys
from app.store import repository as repo
from app.store.db import write_session
from app.store.models import utcnow

Store = sessionmaker[Session]
INPUT = {"message": "visit A and B"}
BODY = keys.fingerprint("body one")
OTHER = keys.fingerprint("body two")


def _complete(store: Store, key: str, token: str) -> tuple[bool, str]:
    """Create a run and complete the reservation in one transaction, as the API does; rolled back if refused."""
    outcome = {"done": False, "run": ""}

    class _Refused(Exception):
        pass

    try:
        with write_session(store) as session:
            run = repo.create_run(session, INPUT, idempotency_key=key)
            outcome["run"] = run.id
            if not keys.complete(session, key, token, run.id):
                raise _Refused
            outcome["done"] = True
    except _Refused:
        pass
    return bool(outcome["done"]), str(outcome["run"])


def test_first_reserves_then_in_flight_then_done(store: Store) -> None:
    first = keys.reserve(store, "k1", BODY, takeover_s=30)
    assert first.state == "reserved" and first.token
    assert keys.reserve(store, "k1", BODY, takeover_s=30).state == "in_flight"
    assert keys.reserve(store, "k1", OTHER, takeover_s=30).state == "conflict"
    done, run_id = _complete(store, "k1", first.token)  # type: ignore[arg-type]
    assert done
    again = keys.reserve(store, "k1", BODY, takeover_s=30)
    assert (again.state, again.run_id) == ("done", run_id)
    assert keys.reserve(store, "k1", OTHER, takeover_s=30).state == "conflict"
    assert keys.reserve(store, "k2", OTHER, takeover_s=30).state == "reserved"  # keys are independent


def test_a_stale_reservation_is_taken_over_and_the_old_creator_is_fenced(store: Store) -> None:
    """Its creator died (or stalled) before creating the run: after takeover_s the next POST owns the key,
    and the old creator's late completion is refused, so its run is rolled back and only one run exists."""
    long_ago = utcnow() - timedelta(seconds=31)
    stale = keys.reserve(store, "k", BODY, takeover_s=30, now=long_ago)
    assert keys.reserve(store, "k", BODY, takeover_s=30, now=long_ago + timedelta(seconds=29)).state == "in_flight"
    taker = keys.reserve(store, "k", OTHER, takeover_s=30)
    assert taker.state == "reserved" and taker.token != stale.token
    assert _complete(store, "k", stale.token)[0] is False  # type: ignore[arg-type]
    assert repo.run_by_idempotency_key(store, "k") is None
    done, run_id = _complete(store, "k", taker.token)  # type: ignore[arg-type]
    assert done and repo.run_by_idempotency_key(store, "k").id == run_id  # type: ignore[union-attr]
    assert keys.reserve(store, "k", OTHER, takeover_s=30).run_id == run_id


def test_release_frees_the_key_but_never_a_completed_one(store: Store) -> None:
    refused = keys.reserve(store, "k", BODY, takeover_s=30)
    keys.release(store, "k", refused.token)  # type: ignore[arg-type]
    retried = keys.reserve(store, "k", OTHER, takeover_s=30)
    assert retried.state == "reserved"
    keys.release(store, "k", "not-the-token")
    assert keys.reserve(store, "k", OTHER, takeover_s=30).state == "in_flight"
    assert _complete(store, "k", retried.token)[0]  # type: ignore[arg-type]
    keys.release(store, "k", retried.token)  # type: ignore[arg-type]
    assert keys.reserve(store, "k", OTHER, takeover_s=30).state == "done"


def test_concurrent_reservations_have_one_winner(store: Store) -> None:
    """Eight threads reserve the same key at once, each on its own connection: exactly one wins."""
    barrier = threading.Barrier(8)
    states: list[str] = []
    lock = threading.Lock()

    def reserve() -> None:
        barrier.wait()
        state = keys.reserve(store, "race", BODY, takeover_s=30).state
        with lock:
            states.append(state)

    threads = [threading.Thread(target=reserve) for _ in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=60)
    assert Counter(states) == {"reserved": 1, "in_flight": 7}
