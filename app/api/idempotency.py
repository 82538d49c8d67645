"""Idempotent POST /api/v1/runs: one run per Idempotency-Key, even when the same POST races itself.

The same key and body give the same run; another body with the key is a 422; while the first POST with the
key is still creating its run a second one gets 409 with Retry-After. The key is reserved in the store before
the run is created (app/store/idempotency.py), so this holds across API processes on one database.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from typing import Any

from sqlalchemy.orm import Session

from app.api.deps import Sessions
from app.api.errors import ApiProblem
from app.api.serialize import document_of
from app.documents import RunDocument
from app.pipeline import RunRequest
from app.store import idempotency as keys
from app.store import repository as repo
from app.store.db import read_session

log = logging.getLogger(__name__)

RETRY_AFTER_S = 1  # a run is created in one short transaction: the first POST is done long before this
FIELD = "Idempotency-Key"

Complete = Callable[[Session, str], None]
Store = Callable[[Complete | None], RunDocument]


def canonical(request: dict[str, Any]) -> str:
    """What makes two POSTs the same request, from a request body or a stored run input."""
    fields = ("problem", "instance", "message", "options", "conversation_id")
    return json.dumps({k: request.get(k) for k in fields}, sort_keys=True, default=str)


def digest(body: RunRequest) -> str:
    return keys.fingerprint(canonical(body.model_dump(mode="json", exclude_none=True)))


def create_once(sessions: Sessions, body: RunRequest, key: str, takeover_s: float, store: Store) -> RunDocument:
    """The run for `key`: an earlier one, or one made now by `store(complete)`, where `complete(session,
    run_id)` must run in the transaction that stores the run (it raises, rolling it back, when the key was
    taken over meanwhile)."""
    if "\x00" in key:
        raise ApiProblem(422, "Invalid Idempotency-Key", f"{FIELD}: must not contain NUL", field=FIELD)
    if (earlier := _replay(sessions, body, key)) is not None:
        return earlier
    reservation = keys.reserve(sessions, key, digest(body), takeover_s)
    if reservation.state == "conflict":
        raise _reused()
    if reservation.state == "in_flight":
        raise ApiProblem(
            409,
            "Request in progress",
            f"{FIELD}: the first request with this key is still creating its run; retry in {RETRY_AFTER_S} s",
            headers={"Retry-After": str(RETRY_AFTER_S)},
            field=FIELD,
        )
    if reservation.state == "done":
        return _document(sessions, reservation.run_id)
    token = reservation.token
    assert token is not None

    def complete(session: Session, run_id: str) -> None:
        if not keys.complete(session, key, token, run_id):
            raise ApiProblem(
                409,
                "Request superseded",
                f"{FIELD}: another request took this key over while this one was slow; retry to get its run",
                headers={"Retry-After": str(RETRY_AFTER_S)},
                field=FIELD,
            )

    try:
        return store(complete)
    except BaseException:
        _release(sessions, key, token)
        raise


def _replay(sessions: Sessions, body: RunRequest, key: str) -> RunDocument | None:
    """The run an earlier POST with this key created, if the body is the same; 422 if not. Reads the runs
    table, so keys used before reservations existed keep working."""
    with read_session(sessions) as session:
        earlier = repo.run_by_idempotency_key(session, key)
    if earlier is None:
        return None
    stored = dict(earlier.input)
    if body.conversation_id is None:
        stored.pop("conversation_id", None)
    if canonical(stored) != canonical(body.model_dump(mode="json", exclude_none=True)):
        raise _reused()
    return document_of(earlier)


def _document(sessions: Sessions, run_id: str | None) -> RunDocument:
    run = repo.get_run(sessions, run_id) if run_id is not None else None
    if run is None:
        raise ApiProblem(404, "Not found", f"{FIELD}: the run made for this key is gone", field=FIELD)
    return document_of(run)


def _reused() -> ApiProblem:
    return ApiProblem(
        422, "Idempotency key reused", f"{FIELD}: this key was used for a different request body", field=FIELD
    )


def _release(sessions: Sessions, key: str, token: str) -> None:
    try:
        keys.release(sessions, key, token)
    except Exception:  # noqa: BLE001 - the reservation then ages out and is taken over
        log.warning("could not release the Idempotency-Key reservation", exc_info=True)
