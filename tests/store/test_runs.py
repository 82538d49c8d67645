"""Creating, reading and paging runs; conversations, messages and the LLM call log."""

from __future__ import annotations

import base64
from datetime import UTC

import pytest
from sqlalchemy.orm import Session, sessionmaker

from app.store import repository as repo
from app.store.db import read_session, write_session

Store = sessionmaker[Session]
INPUT = {"message": "visit A, B and C from the depot", "options": {"time_limit_s": 1.0}}


def _runs(store: Store, n: int, text: str = "run") -> list[str]:
    return [repo.create_run(store, INPUT, request_text=f"{text} {i}").id for i in range(n)]


def test_create_and_get_round_trip(store: Store) -> None:
    """What is stored comes back as a frozen record, timestamps aware UTC, and a first status event."""
    problem = {"locations": [{"label": "D", "x": 0.0, "y": 0.0}], "routes": {"start": "D"}}
    created = repo.create_run(store, INPUT, problem, request_text="hello", interpreter="builtin")
    got = repo.get_run(store, created.id)
    assert got == created
    assert got.status == "queued" and got.input == INPUT and got.problem == problem
    assert (got.candidates, got.best_cost, got.elapsed_s, got.attempts) == (0, None, 0.0, 0)
    assert got.cost_history == [] and got.notes == []
    assert got.cancel_requested is False and got.interpreter == "builtin"
    assert got.created_at.tzinfo is UTC and got.finished_at is None
    assert len(created.id) == 32 and int(created.id, 16) >= 0
    with pytest.raises(AttributeError):
        got.status = "failed"  # type: ignore[misc]
    assert [(e.seq, e.type, e.data) for e in repo.events_after(store, created.id)] == [
        (1, "status", {"status": "queued"})
    ]
    assert repo.get_run(store, "nope") is None


def test_a_run_created_finished_gets_its_done_event(store: Store) -> None:
    run = repo.create_run(store, INPUT, status="needs_input")
    assert run.finished_at is not None
    assert [e.type for e in repo.events_after(store, run.id)] == ["status", "done"]


def test_list_pages_newest_first_with_an_opaque_cursor(store: Store) -> None:
    ids = _runs(store, 7)
    seen: list[str] = []
    cursor: str | None = None
    pages = 0
    while True:
        items, cursor = repo.list_runs(store, cursor=cursor, limit=3)
        seen += [r.id for r in items]
        pages += 1
        if cursor is None:
            break
    assert seen == ids[::-1] and pages == 3


def test_a_full_last_page_has_no_next_cursor(store: Store) -> None:
    _runs(store, 4)
    first, cursor = repo.list_runs(store, limit=2)
    second, after = repo.list_runs(store, cursor=cursor, limit=2)
    assert len(first) == len(second) == 2 and after is None


@pytest.mark.parametrize(
    "cursor",
    [
        "garbage!",
        "",
        base64.urlsafe_b64encode(b'["x"]').decode(),
        base64.urlsafe_b64encode(b'["x", 1]').decode(),
        base64.urlsafe_b64encode(b'["2024-01-01T00:00:00", "id"]').decode(),
    ],
)
def test_a_bad_cursor_is_a_value_error(store: Store, cursor: str) -> None:
    with pytest.raises(ValueError, match="bad cursor"):
        repo.list_runs(store, cursor=cursor)
    with pytest.raises(ValueError, match="bad cursor"):
        repo.list_candidates(store, "run", cursor=cursor)


def test_list_filters_by_status_and_searches_the_request_text(store: Store) -> None:
    _runs(store, 3, "Tour of Paris")
    london = repo.create_run(store, INPUT, request_text="100% of London_stops")
    repo.request_cancel(store, london.id)
    assert [r.id for r in repo.list_runs(store, status="cancelled")[0]] == [london.id]
    assert len(repo.list_runs(store, search="paris")[0]) == 3
    assert [r.id for r in repo.list_runs(store, search="100%")[0]] == [london.id]
    assert repo.list_runs(store, search="n_s")[0] == [repo.get_run(store, london.id)]
    assert repo.list_runs(store, search="%")[0][0].id == london.id
    assert repo.list_runs(store, search="Rome") == ([], None)


def test_idempotency_key_returns_the_first_run(store: Store) -> None:
    first = repo.create_run(store, INPUT, idempotency_key="abc")
    again = repo.create_run(store, {"message": "other"}, idempotency_key="abc")
    assert again.id == first.id and again.input == INPUT
    assert len(repo.list_runs(store)[0]) == 1


def test_functions_compose_inside_one_caller_transaction(store: Store) -> None:
    """The API passes its own session: conversation, run and message commit together or not at all."""
    with pytest.raises(RuntimeError), write_session(store) as session:
        conversation = repo.create_conversation(session, title="lost")
        repo.create_run(session, INPUT, conversation_id=conversation.id)
        raise RuntimeError("the request failed")
    assert repo.list_runs(store) == ([], None)
    with write_session(store) as session:
        conversation = repo.create_conversation(session, title="kept")
        run = repo.create_run(session, INPUT, conversation_id=conversation.id, idempotency_key="k")
        repo.add_message(session, conversation.id, "user", "hello", run.id)
    with read_session(store) as session:
        assert repo.get_run(session, run.id) is not None
        assert [m.text for m in repo.list_messages(session, conversation.id)] == ["hello"]


def test_conversations_keep_messages_in_order(store: Store) -> None:
    conversation = repo.create_conversation(store, title="Trip")
    assert repo.get_conversation(store, conversation.id) == conversation
    run = repo.create_run(store, INPUT, conversation_id=conversation.id)
    repo.add_message(store, conversation.id, "user", "first", run.id)
    repo.add_message(store, conversation.id, "assistant", "second")
    messages = repo.list_messages(store, conversation.id)
    assert [(m.role, m.text, m.run_id) for m in messages] == [("user", "first", run.id), ("assistant", "second", None)]
    assert repo.get_conversation(store, "missing") is None


def test_last_solved_problem_is_the_newest_with_a_problem(store: Store) -> None:
    conversation = repo.create_conversation(store)
    repo.create_run(store, INPUT, {"name": "old"}, conversation_id=conversation.id)
    repo.create_run(store, INPUT, {"name": "new"}, conversation_id=conversation.id)
    repo.create_run(store, INPUT, None, conversation_id=conversation.id)
    assert repo.last_solved_problem(store, conversation.id) == {"name": "new"}
    assert repo.last_solved_problem(store, "other") is None


def test_llm_calls_are_logged(store: Store) -> None:
    run = repo.create_run(store, INPUT)
    first = repo.record_llm_call(
        store,
        purpose="interpret",
        model="m",
        messages=[{"role": "user", "content": "hi"}],
        response="{}",
        run_id=run.id,
        prompt_tokens=3,
        completion_tokens=1,
        latency_s=0.2,
    )
    second = repo.record_llm_call(store, purpose="improve", messages=[], error="timeout")
    assert second > first


def test_an_llm_calls_temperature_is_stored_with_its_prompt(store: Store) -> None:
    """The population refinement samples at a temperature; the call log keeps it (None: the server's own)."""
    from app.store.models import LlmCallRow

    sampled = repo.record_llm_call(
        store, purpose="generate.population", messages=[{"role": "user", "content": "p"}], temperature=0.7
    )
    plain = repo.record_llm_call(store, purpose="interpret", messages=[])
    with store() as session:
        rows = {row.id: row for row in session.query(LlmCallRow).filter(LlmCallRow.id.in_([sampled, plain]))}
    assert rows[sampled].temperature == 0.7 and rows[sampled].messages == [{"role": "user", "content": "p"}]
    assert rows[plain].temperature is None
