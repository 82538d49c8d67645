"""Idempotency-Key reservations for POST /api/v1/runs, safe across API processes on SQLite and PostgreSQL.

A POST with a key first reserves it in a short transaction of its own: an INSERT that the primary key on
`key` lets only one request win (on PostgreSQL a concurrent INSERT of the same key waits for the winner's
commit; on SQLite BEGIN IMMEDIATE makes writers take turns). The winner then creates the run and, in the same
transaction, completes the reservation with the run's id, fenced by its reservation token: a creator whose
reservation was taken over commits nothing. Everyone else sees the row: completed (the same run again), still
in flight (409, retry shortly), older than the takeover age with no run (its creator died: taken over), or
made for another body (422). A stale reservation is taken over whatever its body, as no run was made for it.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from datetime import datetime
from typing import Literal

from sqlalchemy import CursorResult, Insert, delete, select, update
from sqlalchemy.dialects import postgresql, sqlite
from sqlalchemy.orm import Session

from app.store.db import SessionFactory, write_session
from app.store.models import IdempotencyKeyRow, new_id, utcnow

State = Literal["reserved", "done", "in_flight", "conflict"]


@dataclass(frozen=True)
class Reservation:
    """What reserving a key found: `reserved` (ours, with `token`), `done` (the earlier run's `run_id`),
    `in_flight` (another request is creating it; `age_s` since it began) or `conflict` (another body)."""

    state: State
    token: str | None = None
    run_id: str | None = None
    age_s: float = 0.0


def fingerprint(canonical: str) -> str:
    """A fixed-size digest of a request's canonical form, to compare bodies without storing them twice."""
    return hashlib.sha256(canonical.encode("utf-8", "surrogatepass")).hexdigest()


def reserve(
    factory: SessionFactory, key: str, digest: str, takeover_s: float, now: datetime | None = None
) -> Reservation:
    """Reserve `key` for a request whose body has `digest`, in its own committed transaction."""
    now = now or utcnow()
    token = new_id()
    with write_session(factory) as session:
        inserted = session.execute(_insert(session, key, digest, token, now)).first()  # rowcount: UPDATEs only
        if inserted is not None:
            return Reservation("reserved", token=token)
        row = session.scalars(select(IdempotencyKeyRow).where(IdempotencyKeyRow.key == key).with_for_update()).one()
        age_s = max(0.0, (now - row.reserved_at).total_seconds())
        if row.run_id is not None or age_s < takeover_s:
            if row.fingerprint != digest:
                return Reservation("conflict", run_id=row.run_id)
            if row.run_id is not None:
                return Reservation("done", run_id=row.run_id)
            return Reservation("in_flight", age_s=age_s)
        taken = session.execute(  # its creator died before creating the run: the key is ours now
            update(IdempotencyKeyRow)
            .where(IdempotencyKeyRow.key == key, IdempotencyKeyRow.token == row.token)
            .where(IdempotencyKeyRow.run_id.is_(None))
            .values(token=token, fingerprint=digest, reserved_at=now)
            .execution_options(synchronize_session=False)
        )
        assert isinstance(taken, CursorResult)  # an UPDATE's result; it has the row count
        return Reservation("reserved", token=token) if taken.rowcount == 1 else Reservation("in_flight")


def complete(session: Session, key: str, token: str, run_id: str, now: datetime | None = None) -> bool:
    """Attach the new run to our reservation inside the transaction that creates the run; False (roll the
    run back) when the reservation is no longer ours."""
    done = session.execute(
        update(IdempotencyKeyRow)
        .where(IdempotencyKeyRow.key == key, IdempotencyKeyRow.token == token)
        .where(IdempotencyKeyRow.run_id.is_(None))
        .values(run_id=run_id, completed_at=now or utcnow())
        .execution_options(synchronize_session=False)
    )
    assert isinstance(done, CursorResult)  # an UPDATE's result; it has the row count
    return done.rowcount == 1


def release(factory: SessionFactory, key: str, token: str) -> None:
    """Free our reservation after the run could not be created (a refused body), so the key can be used
    again; a reservation already taken over or completed is left alone."""
    with write_session(factory) as session:
        session.execute(
            delete(IdempotencyKeyRow)
            .where(IdempotencyKeyRow.key == key, IdempotencyKeyRow.token == token)
            .where(IdempotencyKeyRow.run_id.is_(None))
        )


def _insert(session: Session, key: str, digest: str, token: str, now: datetime) -> Insert:
    dialect = postgresql if session.get_bind().dialect.name == "postgresql" else sqlite
    row = {"key": key, "fingerprint": digest, "token": token, "reserved_at": now}
    insert: Insert = dialect.insert(IdempotencyKeyRow).values(row).on_conflict_do_nothing(index_elements=["key"])
    return insert.returning(IdempotencyKeyRow.key)
