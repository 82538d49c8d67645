"""The store's one owner of SQL: every read and write of runs, candidates, events, chats and LLM calls.

Rows become frozen records here and nowhere else. Each function takes either a Session, and works inside the
caller's transaction (the API composes several calls into one, via app.store.db.write_session), or a session
factory, and then runs one short transaction of its own (the worker: never a transaction across a solve).

The runs table is also the work queue. A worker claims a run and gets a random lease token; every later write
for that run (heartbeat, candidates, finish, release) is fenced by it: the UPDATE matches only while the run is
still `running` with that token, so a worker whose lease expired and was handed to another cannot overwrite
the new owner's work. Event seqs are allocated only while holding the run's row (an UPDATE or SELECT ... FOR
UPDATE on PostgreSQL, BEGIN IMMEDIATE on SQLite), so they are gap-free and never collide.
"""

from __future__ import annotations

import base64
import binascii
import json
import logging
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timedelta
from typing import Any

from sqlalchemy import CursorResult, and_, case, delete, func, or_, select, update
from sqlalchemy.dialects import postgresql, sqlite
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app.result import TERMINAL, BestAnswer, RunStatus
from app.store.db import SessionFactory, read_session, write_session
from app.store.models import (
    CandidateRow,
    ConversationRow,
    IdempotencyKeyRow,
    LlmCallRow,
    MessageRow,
    RunEventRow,
    RunRow,
    new_id,
    utcnow,
)

Db = Session | SessionFactory
INSERT_CHUNK = 500  # rows per INSERT, well inside SQLite's and PostgreSQL's bound-parameter limits

log = logging.getLogger("app.store")


@contextmanager
def _writing(db: Db) -> Iterator[Session]:
    """The caller's session as it is (its transaction, its commit), or a new write transaction."""
    if isinstance(db, Session):
        yield db
    else:
        with write_session(db) as session:
            yield session


@contextmanager
def _reading(db: Db) -> Iterator[Session]:
    if isinstance(db, Session):
        yield db
    else:
        with read_session(db) as session:
            yield session


# --- records ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Progress:
    """How far a run has got: candidates stored, best feasible cost so far, seconds searched."""

    candidates: int = 0
    best_cost: float | None = None
    elapsed_s: float = 0.0


@dataclass(frozen=True)
class RunRecord:
    """A run as the API and pages see it (the lease token stays in the store and the worker)."""

    id: str
    status: RunStatus
    input: dict[str, Any]
    problem: dict[str, Any] | None
    template: str | None
    pathway: str | None
    interpreter: str | None
    candidates: int
    best_cost: float | None
    elapsed_s: float
    best: BestAnswer | None
    cost_history: list[Any]
    notes: list[str]
    question: str | None
    error: str | None
    attempts: int
    worker_id: str | None
    heartbeat_at: datetime | None
    lease_expires_at: datetime | None
    cancel_requested: bool
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None
    conversation_id: str | None
    idempotency_key: str | None
    request_text: str | None

    @property
    def terminal(self) -> bool:
        return self.status.terminal

    @property
    def progress(self) -> Progress:
        return Progress(self.candidates, self.best_cost, self.elapsed_s)


@dataclass(frozen=True)
class Claim:
    """A run a worker now owns: its token fences every write; `next_seq` continues after earlier attempts."""

    run_id: str
    lease_token: str
    input: dict[str, Any]
    problem: dict[str, Any] | None
    attempts: int
    next_seq: int


@dataclass(frozen=True)
class NewCandidate:
    """A verified candidate to store; `seq` is the worker's counter, so redelivery is harmless."""

    seq: int
    routes: list[list[str]]
    cost: float
    feasible: bool
    violations: list[dict[str, Any]]
    generator: str
    iteration: int
    elapsed_s: float


@dataclass(frozen=True)
class CandidateRecord:
    run_id: str
    seq: int
    routes: list[list[str]]
    cost: float
    feasible: bool
    violations: list[dict[str, Any]]
    generator: str
    iteration: int
    elapsed_s: float
    created_at: datetime


@dataclass(frozen=True)
class NewEvent:
    type: str
    data: dict[str, Any]


@dataclass(frozen=True)
class EventRecord:
    """One server-sent event; `seq` (from 1) is its id, so a client resumes with Last-Event-ID."""

    run_id: str
    seq: int
    type: str
    data: dict[str, Any]
    created_at: datetime


@dataclass(frozen=True)
class ConversationRecord:
    id: str
    title: str | None
    created_at: datetime


@dataclass(frozen=True)
class MessageRecord:
    id: int
    conversation_id: str
    role: str
    text: str
    run_id: str | None
    created_at: datetime


def _run_record(row: RunRow) -> RunRecord:
    return RunRecord(
        id=row.id,
        status=RunStatus(row.status),
        input=row.input,
        problem=row.problem,
        template=row.template,
        pathway=row.pathway,
        interpreter=row.interpreter,
        candidates=row.candidates,
        best_cost=row.best_cost,
        elapsed_s=row.elapsed_s,
        best=_answer(row.best),
        cost_history=row.cost_history or [],
        notes=row.notes or [],
        question=row.question,
        error=row.error,
        attempts=row.attempts,
        worker_id=row.worker_id,
        heartbeat_at=row.heartbeat_at,
        lease_expires_at=row.lease_expires_at,
        cancel_requested=row.cancel_requested,
        created_at=row.created_at,
        started_at=row.started_at,
        finished_at=row.finished_at,
        conversation_id=row.conversation_id,
        idempotency_key=row.idempotency_key,
        request_text=row.request_text,
    )


def _answer(stored: dict[str, Any] | None) -> BestAnswer | None:
    """The `best` column (JSON) as the answer it holds."""
    return BestAnswer.model_validate(stored) if stored is not None else None


def _stored(best: BestAnswer | None) -> dict[str, Any] | None:
    """An answer as the `best` column keeps it."""
    return best.model_dump(mode="json") if best is not None else None


@dataclass(frozen=True)
class CandidatePoint:
    """A candidate as the cost figure draws it: no routes, no violations."""

    seq: int
    cost: float
    feasible: bool
    generator: str
    iteration: int
    elapsed_s: float


def candidate_points(db: Db, run_id: str, limit: int) -> list[CandidatePoint]:
    """The first `limit` candidates of a run, in the order found, with only the columns a figure needs (the
    routes of 20,000 candidates of 1,000 stops were 100 MB read for a picture of their costs)."""
    columns = (
        CandidateRow.seq,
        CandidateRow.cost,
        CandidateRow.feasible,
        CandidateRow.generator,
        CandidateRow.iteration,
        CandidateRow.elapsed_s,
    )
    query = select(*columns).where(CandidateRow.run_id == run_id).order_by(CandidateRow.seq).limit(limit)
    with _reading(db) as session:
        return [CandidatePoint(*row) for row in session.execute(query)]


def first_feasible_candidate(db: Db, run_id: str) -> CandidateRecord | None:
    """The run's first feasible candidate in the order found (the "before" of the before/after figure)."""
    query = (
        select(CandidateRow)
        .where(CandidateRow.run_id == run_id, CandidateRow.feasible.is_(True))
        .order_by(CandidateRow.seq)
        .limit(1)
    )
    with _reading(db) as session:
        row = session.scalars(query).first()
    return _candidate_record(row) if row is not None else None


def _candidate_record(row: CandidateRow) -> CandidateRecord:
    return CandidateRecord(
        run_id=row.run_id,
        seq=row.seq,
        routes=row.routes,
        cost=row.cost,
        feasible=row.feasible,
        violations=row.violations,
        generator=row.generator,
        iteration=row.iteration,
        elapsed_s=row.elapsed_s,
        created_at=row.created_at,
    )


def _event_record(row: RunEventRow) -> EventRecord:
    return EventRecord(row.run_id, row.seq, row.type, row.data, row.created_at)


def _message_record(row: MessageRow) -> MessageRecord:
    return MessageRecord(row.id, row.conversation_id, row.role, row.text, row.run_id, row.created_at)


# --- text PostgreSQL can store ------------------------------------------------------------------------------

NUL_STAND_IN = "\u2400"  # SYMBOL FOR NULL: PostgreSQL text columns reject NUL, so a NUL is stored as this


def _text(value: str | None) -> str | None:
    """Text for a text column: NUL escaped as U+2400, the same on SQLite and PostgreSQL (JSON columns keep
    NUL as their \\u0000 escape, which PostgreSQL's json type accepts)."""
    return value.replace("\x00", NUL_STAND_IN) if value is not None and "\x00" in value else value


def _key(value: str) -> str | None:
    """An id or key from a client, or None when it cannot name a stored row (a NUL is never in one)."""
    return None if "\x00" in value else value


# --- cursors ----------------------------------------------------------------------------------------------

MAX_SEQ = 2**62  # a sequence number past this is no seq of ours (and past 2**63 SQLite raises OverflowError)


def _encode_cursor(*parts: str | int) -> str:
    return base64.urlsafe_b64encode(json.dumps(list(parts)).encode()).decode().rstrip("=")


def _decode_cursor(cursor: str, size: int) -> list[Any]:
    """The parts of a cursor made by _encode_cursor; anything else is a ValueError (the API's 400)."""
    try:
        raw = base64.urlsafe_b64decode(cursor + "=" * (-len(cursor) % 4))
        parts = json.loads(raw)
    except (binascii.Error, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError("bad cursor") from exc
    if not isinstance(parts, list) or len(parts) != size:
        raise ValueError("bad cursor")
    return parts


def _run_cursor(cursor: str) -> tuple[datetime, str]:
    created, run_id = _decode_cursor(cursor, 2)
    try:
        when = datetime.fromisoformat(created)
    except (TypeError, ValueError) as exc:
        raise ValueError("bad cursor") from exc
    if when.tzinfo is None or not isinstance(run_id, str):
        raise ValueError("bad cursor")
    return when, run_id


def _seq_cursor(cursor: str) -> int:
    (seq,) = _decode_cursor(cursor, 1)
    if not isinstance(seq, int) or isinstance(seq, bool) or not -1 <= seq <= MAX_SEQ:
        raise ValueError("bad cursor")
    return seq


# --- conversations and messages ---------------------------------------------------------------------------


def create_conversation(db: Db, title: str | None = None) -> ConversationRecord:
    with _writing(db) as session:
        row = ConversationRow(id=new_id(), title=_text(title), created_at=utcnow())
        session.add(row)
    return ConversationRecord(row.id, row.title, row.created_at)


def get_conversation(db: Db, conversation_id: str) -> ConversationRecord | None:
    if _key(conversation_id) is None:
        return None
    with _reading(db) as session:
        row = session.get(ConversationRow, conversation_id)
        return None if row is None else ConversationRecord(row.id, row.title, row.created_at)


@dataclass(frozen=True)
class ConversationActivity:
    """A conversation as a list of recent ones shows it: its title (else its newest request), when its
    newest run was made, that run's status and how many runs it has."""

    id: str
    title: str | None
    request_text: str | None
    updated_at: datetime
    status: str
    runs: int


def recent_conversations(db: Db, limit: int = 30) -> list[ConversationActivity]:
    """Conversations by their newest run, most recent first: one grouped query over the runs' conversation,
    time and status columns (no run's problem or answer is read)."""
    newest = (
        select(RunRow.conversation_id, func.max(RunRow.created_at).label("last"), func.count().label("runs"))
        .where(RunRow.conversation_id.is_not(None))
        .group_by(RunRow.conversation_id)
        .order_by(func.max(RunRow.created_at).desc())
        .limit(limit)
        .subquery()
    )
    query = (
        select(
            newest.c.conversation_id,
            ConversationRow.title,
            RunRow.request_text,
            newest.c.last,
            RunRow.status,
            newest.c.runs,
        )
        .join(ConversationRow, ConversationRow.id == newest.c.conversation_id)
        .join(RunRow, and_(RunRow.conversation_id == newest.c.conversation_id, RunRow.created_at == newest.c.last))
        .order_by(newest.c.last.desc(), RunRow.id.desc())
    )
    found: dict[str, ConversationActivity] = {}
    with _reading(db) as session:
        for conversation_id, title, request_text, last, status, runs in session.execute(query):
            if conversation_id not in found:  # two runs made in the same instant: the first is enough
                found[conversation_id] = ConversationActivity(conversation_id, title, request_text, last, status, runs)
    return list(found.values())


def add_message(db: Db, conversation_id: str, role: str, text: str, run_id: str | None = None) -> MessageRecord:
    with _writing(db) as session:
        row = MessageRow(
            conversation_id=conversation_id, role=role, text=_text(text), run_id=run_id, created_at=utcnow()
        )
        session.add(row)
        session.flush()
        return _message_record(row)


def list_messages(db: Db, conversation_id: str) -> list[MessageRecord]:
    """The conversation's messages, oldest first."""
    with _reading(db) as session:
        query = select(MessageRow).where(MessageRow.conversation_id == conversation_id)
        rows = session.scalars(query.order_by(MessageRow.created_at, MessageRow.id))
        return [_message_record(row) for row in rows]


def run_reply(db: Db, run_id: str) -> str | None:
    """The assistant's latest message about this run (its answer in words), or None while it has none."""
    conversation = select(RunRow.conversation_id).where(RunRow.id == run_id).scalar_subquery()
    with _reading(db) as session:  # through the run's conversation, whose messages are indexed
        query = select(MessageRow.text).where(
            MessageRow.conversation_id == conversation, MessageRow.run_id == run_id, MessageRow.role == "assistant"
        )
        return session.scalar(query.order_by(MessageRow.created_at.desc(), MessageRow.id.desc()).limit(1))


# --- runs: create, read, list -----------------------------------------------------------------------------


def create_run(
    db: Db,
    input: dict[str, Any],
    problem: dict[str, Any] | None = None,
    conversation_id: str | None = None,
    request_text: str | None = None,
    status: RunStatus = RunStatus.queued,
    *,
    interpreter: str | None = None,
    idempotency_key: str | None = None,
) -> RunRecord:
    """A new run (queued unless told otherwise) with its first status event. With an idempotency key
    already used, the earlier run is returned instead and nothing is created."""
    status = RunStatus(status)
    now = utcnow()
    row = RunRow(
        id=new_id(),
        status=status,
        input=input,
        problem=problem,
        conversation_id=conversation_id,
        request_text=_text(request_text),
        interpreter=interpreter,
        idempotency_key=idempotency_key,
        created_at=now,
        finished_at=now if status.terminal else None,
        cost_history=[],
        notes=[],
    )
    with _writing(db) as session:
        if idempotency_key is not None:
            earlier = _insert_once(session, row, idempotency_key)
            if earlier is not None:
                return _run_record(earlier)
        else:
            session.add(row)
            session.flush()
        _append_status(session, row.id, status)
        return _run_record(row)


def _insert_once(session: Session, row: RunRow, key: str) -> RunRow | None:
    """Insert `row` unless a run already has its idempotency key; that earlier run, or None if inserted.
    A savepoint lets a concurrent insert of the same key lose cleanly."""
    query = select(RunRow).where(RunRow.idempotency_key == key)
    earlier = session.scalars(query).first()
    if earlier is not None:
        return earlier
    try:
        with session.begin_nested():
            session.add(row)
    except IntegrityError:
        return session.scalars(query).one()
    return None


def run_by_idempotency_key(db: Db, key: str) -> RunRecord | None:
    """The run created earlier with this Idempotency-Key, if any."""
    if _key(key) is None:
        return None
    with _reading(db) as session:
        row = session.scalars(select(RunRow).where(RunRow.idempotency_key == key)).first()
        return _run_record(row) if row is not None else None


def get_run(db: Db, run_id: str) -> RunRecord | None:
    if _key(run_id) is None:
        return None
    with _reading(db) as session:
        row = session.get(RunRow, run_id)
        return None if row is None else _run_record(row)


def run_status(db: Db, run_id: str) -> RunStatus | None:
    """Only the run's status column (what polling loops need, several times a second): None if no such run."""
    if _key(run_id) is None:
        return None
    with _reading(db) as session:
        status = session.scalar(select(RunRow.status).where(RunRow.id == run_id))
    return RunStatus(status) if status is not None else None


def last_solved_problem(db: Db, conversation_id: str) -> dict[str, Any] | None:
    """The problem of the conversation's newest run that has one (what a follow-up message amends)."""
    query = (
        select(RunRow.problem)
        .where(RunRow.conversation_id == conversation_id, RunRow.problem.is_not(None))
        .order_by(RunRow.created_at.desc(), RunRow.id.desc())
        .limit(1)
    )
    with _reading(db) as session:
        return session.scalars(query).first()


def list_runs(
    db: Db,
    cursor: str | None = None,
    limit: int = 20,
    status: str | None = None,
    search: str | None = None,
    template: str | None = None,
    since: datetime | None = None,
    before: datetime | None = None,
) -> tuple[list[RunRecord], str | None]:
    """Runs newest first, `limit` a page; the next page's opaque cursor, or None on the last page.
    `search` matches the request text, case-insensitively; `since` and `before` bound the creation time
    (from, inclusive; to, exclusive). A cursor not made here is a ValueError."""
    query = select(RunRow)
    if template is not None:
        query = query.where(RunRow.template == _text(template))
    if since is not None:
        query = query.where(RunRow.created_at >= since)
    if before is not None:
        query = query.where(RunRow.created_at < before)
    if cursor is not None:
        created, run_id = _run_cursor(cursor)
        older = or_(RunRow.created_at < created, and_(RunRow.created_at == created, RunRow.id < run_id))
        query = query.where(older)
    if status is not None:
        query = query.where(RunRow.status == _text(status))
    if search:
        query = query.where(RunRow.request_text.icontains(_text(search), autoescape=True))
    query = query.order_by(RunRow.created_at.desc(), RunRow.id.desc()).limit(limit + 1)
    with _reading(db) as session:
        rows = list(session.scalars(query))
    items = [_run_record(row) for row in rows[:limit]]
    more = len(rows) > limit
    next_cursor = _encode_cursor(items[-1].created_at.isoformat(), items[-1].id) if more else None
    return items, next_cursor


# --- runs: the queue ---------------------------------------------------------------------------------------


def claim_next_run(db: Db, worker_id: str, lease_s: float, now: datetime | None = None) -> Claim | None:
    """Take the oldest queued run, or None. One UPDATE ... WHERE id = (SELECT ... FOR UPDATE SKIP LOCKED)
    on PostgreSQL (concurrent claimers skip each other's row); the same statement under BEGIN IMMEDIATE
    on SQLite, where writers take turns."""
    now = now or utcnow()
    token = new_id()
    oldest = (
        select(RunRow.id)
        .where(RunRow.status == RunStatus.queued)
        .order_by(RunRow.created_at, RunRow.id)
        .limit(1)
        .with_for_update(skip_locked=True)
        .scalar_subquery()
    )
    statement = (
        update(RunRow)
        .where(RunRow.id == oldest)
        .values(
            status=RunStatus.running,
            lease_token=token,
            lease_expires_at=now + timedelta(seconds=lease_s),
            worker_id=worker_id,
            heartbeat_at=now,
            attempts=RunRow.attempts + 1,
            cancel_requested=False,
            started_at=func.coalesce(RunRow.started_at, now),
        )
        .returning(RunRow.id, RunRow.input, RunRow.problem, RunRow.attempts)
        .execution_options(synchronize_session=False)
    )
    with _writing(db) as session:
        claimed = session.execute(statement).first()
        if claimed is None:
            return None
        next_seq = session.scalar(
            select(func.coalesce(func.max(CandidateRow.seq) + 1, 0)).where(CandidateRow.run_id == claimed.id)
        )
        _append(session, claimed.id, [NewEvent("status", {"status": RunStatus.running, "attempt": claimed.attempts})])
    return Claim(claimed.id, token, claimed.input, claimed.problem, claimed.attempts, int(next_seq or 0))


def _fence(session: Session, run_id: str, token: str, **values: Any) -> bool:
    """Update our run only while it is still running under our lease; False means the lease is gone."""
    statement = (
        update(RunRow)
        .where(RunRow.id == run_id, RunRow.lease_token == token, RunRow.status == RunStatus.running)
        .values(**values)
        .execution_options(synchronize_session=False)
    )
    result = session.execute(statement)
    assert isinstance(result, CursorResult)  # an UPDATE's result; it has the row count
    return result.rowcount == 1


def _progress_values(progress: Progress | None) -> dict[str, Any]:
    if progress is None:
        return {}
    return {"candidates": progress.candidates, "best_cost": progress.best_cost, "elapsed_s": progress.elapsed_s}


def record_interpretation(db: Db, run_id: str, token: str, reading: dict[str, Any]) -> bool:
    """Store how a message was understood while its run is still solving (fenced like every write), and
    tell event listeners with a status event."""
    values = {k: reading.get(k) for k in ("problem", "template", "pathway", "interpreter")}
    with _writing(db) as session:
        if not _fence(session, run_id, token, **values):
            return False
        _append(session, run_id, [NewEvent("status", {"status": RunStatus.running, "interpreted": True})])
        return True


def heartbeat(
    db: Db,
    run_id: str,
    token: str,
    lease_s: float,
    progress: Progress | None = None,
    now: datetime | None = None,
) -> bool:
    """Extend our lease by `lease_s` (and record progress); False when the lease is no longer ours."""
    now = now or utcnow()
    expires = now + timedelta(seconds=lease_s)
    with _writing(db) as session:
        return _fence(session, run_id, token, heartbeat_at=now, lease_expires_at=expires, **_progress_values(progress))


def add_candidates(
    db: Db,
    run_id: str,
    token: str,
    candidates: Sequence[NewCandidate],
    progress: Progress | None = None,
    events: Sequence[NewEvent] = (),
) -> bool:
    """Store a batch with its progress and events in one transaction, fenced by the lease token.
    A (run, seq) already stored is skipped (INSERT ... ON CONFLICT DO NOTHING), so a retried batch is
    harmless. False, and nothing stored, when the lease is no longer ours."""
    with _writing(db) as session:
        if not _fence(session, run_id, token, heartbeat_at=utcnow(), **_progress_values(progress)):
            return False
        for start in range(0, len(candidates), INSERT_CHUNK):
            session.execute(_insert_ignoring_duplicates(session, candidates[start : start + INSERT_CHUNK], run_id))
        _append(session, run_id, events)
        return True


def _insert_ignoring_duplicates(session: Session, candidates: Sequence[NewCandidate], run_id: str) -> Any:
    dialect = postgresql if session.get_bind().dialect.name == "postgresql" else sqlite
    now = utcnow()
    rows = [{**vars(c), "run_id": run_id, "created_at": now} for c in candidates]
    return dialect.insert(CandidateRow).values(rows).on_conflict_do_nothing(index_elements=["run_id", "seq"])


def finish_run(
    db: Db,
    run_id: str,
    token: str,
    status: RunStatus,
    *,
    problem: dict[str, Any] | None = None,
    template: str | None = None,
    pathway: str | None = None,
    interpreter: str | None = None,
    best: BestAnswer | None = None,
    cost_history: list[Any] | None = None,
    notes: Sequence[str] = (),
    question: str | None = None,
    error: str | None = None,
    reply: str | None = None,
    elapsed_s: float | None = None,
) -> bool:
    """End our run with its outcome and the final 'status' and 'done' events, and (in a chat) add the
    reply as the assistant's message; False, with nothing written, when the lease is no longer ours.
    A None problem, template, pathway, interpreter or elapsed_s keeps what is stored; the candidate count
    becomes the number actually stored. `notes` (assumptions, disagreements, the model's unverified claims)
    are the result's own, so they replace whatever was stored."""
    status = RunStatus(status)
    if not status.terminal:
        raise ValueError(f"finish_run needs a terminal status, not {status.value!r}")
    given = {
        "problem": problem,
        "template": template,
        "pathway": pathway,
        "interpreter": interpreter,
        "elapsed_s": elapsed_s,
    }
    values = {k: v for k, v in given.items() if v is not None}
    if best is not None and best.feasible:
        values["best_cost"] = best.total_cost
    stored = select(func.count()).select_from(CandidateRow).where(CandidateRow.run_id == run_id)
    with _writing(db) as session:
        ended = _fence(
            session,
            run_id,
            token,
            status=status,
            best=_stored(best),
            cost_history=cost_history or [],
            notes=list(notes),
            question=_text(question),
            error=_text(error),
            finished_at=utcnow(),
            lease_token=None,
            lease_expires_at=None,
            candidates=stored.scalar_subquery(),
            **values,
        )
        if ended:
            _append_final(session, run_id, status, question=question, error=error)
            _add_reply(session, run_id, _text(reply))
        return ended


def _add_reply(session: Session, run_id: str, reply: str | None) -> None:
    conversation_id = session.scalar(select(RunRow.conversation_id).where(RunRow.id == run_id))
    if reply and conversation_id is not None:
        session.add(
            MessageRow(
                conversation_id=conversation_id, role="assistant", text=reply, run_id=run_id, created_at=utcnow()
            )
        )


def release_run(db: Db, run_id: str, token: str) -> bool:
    """Hand our run back to the queue (a worker shutting down): queued again, lease cleared, and the
    attempt not counted against it. False when the lease was no longer ours."""
    with _writing(db) as session:
        released = _fence(
            session,
            run_id,
            token,
            status=RunStatus.queued,
            lease_token=None,
            lease_expires_at=None,
            worker_id=None,
            attempts=case((RunRow.attempts > 0, RunRow.attempts - 1), else_=0),
        )
        if released:
            _append(session, run_id, [NewEvent("status", {"status": RunStatus.queued, "reason": "worker stopped"})])
        return released


def request_cancel(db: Db, run_id: str) -> RunRecord | None:
    """Cancel a run: a queued one at once, a running one by flagging it for its worker (which stops and
    finishes it as cancelled). A finished run is left alone. None if there is no such run."""
    with _writing(db) as session:
        row = session.get(RunRow, run_id, with_for_update=True)
        if row is None:
            return None
        if row.status == RunStatus.queued:
            row.status, row.finished_at = RunStatus.cancelled, utcnow()
            session.flush()
            _append_final(session, run_id, RunStatus.cancelled)
        elif row.status == RunStatus.running and not row.cancel_requested:
            row.cancel_requested = True
            session.flush()
            _append(session, run_id, [NewEvent("status", {"status": RunStatus.running, "cancel_requested": True})])
        return _run_record(row)


def cancel_requested(db: Db, run_id: str) -> bool:
    with _reading(db) as session:
        return bool(session.scalar(select(RunRow.cancel_requested).where(RunRow.id == run_id)))


def has_expired_leases(db: Db, now: datetime | None = None) -> bool:
    """Whether any running run's lease has expired: a read, so an idle sweep takes no write lock."""
    query = (
        select(RunRow.id)
        .where(RunRow.status == RunStatus.running, RunRow.lease_expires_at < (now or utcnow()))
        .limit(1)
    )
    with _reading(db) as session:
        return session.scalar(query) is not None


BestOfStored = Callable[[dict[str, Any], list[list[str]], str], BestAnswer | None]


def requeue_expired(
    db: Db, now: datetime | None = None, max_attempts: int = 3, best_of: BestOfStored | None = None
) -> dict[str, RunStatus]:
    """Runs whose lease expired (their worker died) go back to the queue; after `max_attempts` claims they
    fail with the reason, and a run whose cancel was requested is cancelled. Returns run id -> new status.
    `best_of(problem, routes, generator)` turns the best stored candidate of a run that ends here into its
    `best` block (app/stored_best.py: the store does not judge routes itself)."""
    now = now or utcnow()
    expired = (
        select(RunRow)
        .where(RunRow.status == RunStatus.running, RunRow.lease_expires_at < now)
        .with_for_update(skip_locked=True)
    )
    changed: dict[str, RunStatus] = {}
    with _writing(db) as session:
        for row in session.scalars(expired).all():
            changed[row.id] = _expire(session, row, now, max_attempts, best_of)
    return changed


def _expire(session: Session, row: RunRow, now: datetime, max_attempts: int, best_of: BestOfStored | None) -> RunStatus:
    row.lease_token = row.lease_expires_at = row.worker_id = None
    if row.cancel_requested:
        status, row.finished_at = RunStatus.cancelled, now
    elif row.attempts >= max_attempts:
        status, row.finished_at = RunStatus.failed, now
        row.error = f"The run was abandoned {row.attempts} times (its worker stopped responding); giving up."
    else:
        status = RunStatus.queued
    row.status = status
    if status.terminal and best_of is not None and row.problem is not None and row.best is None:
        row.best = _stored(_stored_best(session, row, best_of))
    session.flush()
    if status.terminal:
        _append_final(session, row.id, status, error=row.error)
    else:
        _append(session, row.id, [NewEvent("status", {"status": status, "reason": "lease expired"})])
    return status


def _stored_best(session: Session, row: RunRow, best_of: BestOfStored) -> BestAnswer | None:
    found = session.scalars(_best_feasible(row.id)).first()
    if found is None or row.problem is None:
        return None
    try:
        return best_of(row.problem, [list(r) for r in found.routes], found.generator)
    except Exception:  # noqa: BLE001 - a best that cannot be rebuilt must not stop the sweep
        log.warning("run %s: its best stored candidate could not be judged again", row.id, exc_info=True)
        return None


# --- retention --------------------------------------------------------------------------------------------


def prune_runs(db: Db, before: datetime, dry_run: bool = False) -> int:
    """Delete runs that ended before `before`, with their candidates, events, model calls and Idempotency-Key
    reservations; runs still queued or running stay, as do conversations and their messages (a message's
    link to a deleted run is cleared). Returns how many runs went (or would go, with `dry_run`)."""
    ended = select(RunRow.id).where(
        RunRow.status.in_(sorted(TERMINAL)), func.coalesce(RunRow.finished_at, RunRow.created_at) < before
    )
    with _writing(db) as session:
        ids = list(session.scalars(ended))
        if dry_run or not ids:
            return len(ids)
        for start in range(0, len(ids), 500):  # bounded IN lists
            chunk = ids[start : start + 500]
            for child in (CandidateRow, RunEventRow, IdempotencyKeyRow, LlmCallRow):
                session.execute(delete(child).where(child.run_id.in_(chunk)))
            session.execute(update(MessageRow).where(MessageRow.run_id.in_(chunk)).values(run_id=None))
            session.execute(delete(RunRow).where(RunRow.id.in_(chunk)))
    return len(ids)


# --- candidates and events ---------------------------------------------------------------------------------


def _best_feasible(run_id: str) -> Any:
    """The run's cheapest feasible candidate row over all its attempts (the first found among equals)."""
    return (
        select(CandidateRow)
        .where(CandidateRow.run_id == run_id, CandidateRow.feasible.is_(True))
        .order_by(CandidateRow.cost, CandidateRow.seq)
        .limit(1)
    )


def best_stored_candidate(db: Db, run_id: str) -> CandidateRecord | None:
    """The run's cheapest feasible candidate over all its attempts (the first found among equals)."""
    with _reading(db) as session:
        row = session.scalars(_best_feasible(run_id)).first()
        return _candidate_record(row) if row is not None else None


def list_candidates(
    db: Db, run_id: str, cursor: str | None = None, limit: int = 100
) -> tuple[list[CandidateRecord], str | None]:
    """A run's candidates in the order found; the next page's cursor or None. A bad cursor is a ValueError."""
    query = select(CandidateRow).where(CandidateRow.run_id == run_id)
    if cursor is not None:
        query = query.where(CandidateRow.seq > _seq_cursor(cursor))
    with _reading(db) as session:
        rows = list(session.scalars(query.order_by(CandidateRow.seq).limit(limit + 1)))
    items = [_candidate_record(row) for row in rows[:limit]]
    next_cursor = _encode_cursor(items[-1].seq) if len(rows) > limit else None
    return items, next_cursor


def append_events(db: Db, run_id: str, events: Sequence[NewEvent]) -> list[EventRecord]:
    """Append events outside a worker's lease (the run's row is locked while their seqs are taken)."""
    with _writing(db) as session:
        session.execute(select(RunRow.id).where(RunRow.id == run_id).with_for_update())
        return _append(session, run_id, events)


def events_after(db: Db, run_id: str, after_seq: int = 0, limit: int = 100) -> list[EventRecord]:
    """Events with seq > after_seq, oldest first: what an SSE client missed since its Last-Event-ID."""
    query = select(RunEventRow).where(RunEventRow.run_id == run_id, RunEventRow.seq > after_seq)
    with _reading(db) as session:
        return [_event_record(row) for row in session.scalars(query.order_by(RunEventRow.seq).limit(limit))]


def _append(session: Session, run_id: str, events: Iterable[NewEvent]) -> list[EventRecord]:
    """Insert events with the next seqs; the caller holds the run's row, so no one else takes them."""
    events = list(events)
    if not events:
        return []
    last = session.scalar(select(func.coalesce(func.max(RunEventRow.seq), 0)).where(RunEventRow.run_id == run_id))
    now = utcnow()
    rows = [
        RunEventRow(run_id=run_id, seq=int(last or 0) + i, type=e.type, data=e.data, created_at=now)
        for i, e in enumerate(events, start=1)
    ]
    session.add_all(rows)
    session.flush()
    return [_event_record(row) for row in rows]


def _append_status(session: Session, run_id: str, status: RunStatus) -> None:
    if status.terminal:
        _append_final(session, run_id, status)
    else:
        _append(session, run_id, [NewEvent("status", {"status": status})])


def _append_final(session: Session, run_id: str, status: RunStatus, **details: str | None) -> None:
    data: dict[str, Any] = {"status": status, **{k: v for k, v in details.items() if v is not None}}
    _append(session, run_id, [NewEvent("status", data), NewEvent("done", {"status": status})])


# --- LLM calls ---------------------------------------------------------------------------------------------


def record_llm_call(
    db: Db,
    *,
    purpose: str,
    messages: list[Any],
    model: str | None = None,
    response: str | None = None,
    run_id: str | None = None,
    prompt_tokens: int | None = None,
    completion_tokens: int | None = None,
    latency_s: float | None = None,
    error: str | None = None,
    temperature: float | None = None,
) -> int:
    """Log one language-model call (prompt, response, tokens, latency, the temperature it was sampled at when
    the caller set one); returns its id."""
    row = LlmCallRow(
        run_id=run_id,
        purpose=purpose,
        model=model,
        messages=messages,
        response=response,
        prompt_tokens=prompt_tokens,
        completion_tokens=completion_tokens,
        latency_s=latency_s,
        error=error,
        temperature=temperature,
        created_at=utcnow(),
    )
    with _writing(db) as session:
        session.add(row)
        session.flush()
        return row.id
