"""The store's light listings that pages poll: recent conversations, candidate points, filtered runs."""

from __future__ import annotations

from datetime import timedelta

from sqlalchemy import update
from sqlalchemy.orm import Session, sessionmaker

from app.store import repository as repo
from app.store.models import RunRow, utcnow
from app.store.repository import NewCandidate, Progress

Store = sessionmaker[Session]
PROBLEM = {"locations": [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 1, "y": 1}], "routes": {"start": "D"}}


def _run(store: Store, minutes_ago: float, conversation_id: str | None = None, text: str = "r", **kw: object) -> str:
    run = repo.create_run(store, {"message": text}, None, conversation_id=conversation_id, request_text=text)
    with store.begin() as session:
        values = {"created_at": utcnow() - timedelta(minutes=minutes_ago), **kw}
        session.execute(update(RunRow).where(RunRow.id == run.id).values(**values))
    return run.id


def test_recent_conversations_by_their_newest_run(store: Store) -> None:
    quiet = repo.create_conversation(store, title="Quiet one")
    busy = repo.create_conversation(store)
    repo.create_conversation(store, title="No runs yet")
    _run(store, 50, quiet.id)
    _run(store, 40, busy.id, "first try")
    _run(store, 5, busy.id, "second try", status="failed")
    _run(store, 1)  # a run outside any conversation
    found = repo.recent_conversations(store, limit=10)
    assert [(c.id, c.runs, c.status) for c in found] == [(busy.id, 2, "failed"), (quiet.id, 1, "queued")]
    assert found[0].title is None and found[0].request_text == "second try"
    assert found[1].title == "Quiet one"
    assert [c.id for c in repo.recent_conversations(store, limit=1)] == [busy.id]


def test_candidate_points_carry_no_routes(store: Store) -> None:
    run = repo.create_run(store, {"problem": PROBLEM}, PROBLEM)
    claim = repo.claim_next_run(store, "w", 30)
    assert claim is not None
    batch = [NewCandidate(i, [["A"]], 10.0 - i, i % 2 == 0, [], "tsp", i, 0.1 * i) for i in range(5)]
    assert repo.add_candidates(store, run.id, claim.lease_token, batch, Progress(5), [])
    points = repo.candidate_points(store, run.id, limit=3)
    assert [(p.seq, p.cost, p.feasible) for p in points] == [(0, 10.0, True), (1, 9.0, False), (2, 8.0, True)]
    assert not hasattr(points[0], "routes")


def test_runs_are_filtered_by_template_and_time_in_the_store(store: Store) -> None:
    old = _run(store, 60 * 24 * 3, template="tsp")
    new = _run(store, 10, template="tsp")
    _run(store, 5, template="cvrp")
    runs, _ = repo.list_runs(store, template="tsp", limit=10)
    assert [r.id for r in runs] == [new, old]
    since = utcnow() - timedelta(days=1)
    assert [r.id for r in repo.list_runs(store, template="tsp", since=since, limit=10)[0]] == [new]
    assert [r.id for r in repo.list_runs(store, template="tsp", before=since, limit=10)[0]] == [old]


def test_json_is_stored_without_separator_spaces(store: Store) -> None:
    """Every improving candidate is kept, so each is stored compactly (14 % less for a 1,000-stop route)."""
    from sqlalchemy import text

    run = repo.create_run(store, {"problem": PROBLEM}, PROBLEM)
    claim = repo.claim_next_run(store, "w", 30)
    assert claim is not None
    batch = [NewCandidate(0, [["A", "B"], ["C"]], 3.0, True, [], "tsp", 0, 0.1)]
    assert repo.add_candidates(store, run.id, claim.lease_token, batch, Progress(1), [])
    with store() as session:
        raw = session.execute(
            text("SELECT CAST(routes AS TEXT) FROM candidates WHERE run_id = :r"), {"r": run.id}
        ).scalar()
    assert raw == '[["A","B"],["C"]]'
    assert repo.list_candidates(store, run.id)[0][0].routes == [["A", "B"], ["C"]]


def test_a_runs_reply_is_the_latest_assistant_message_about_it(store: Store) -> None:
    """What the run card shows in words: the assistant's newest message pointing at this run, nothing else."""
    conversation = repo.create_conversation(store)
    first, second = _run(store, 3, conversation.id), _run(store, 2, conversation.id)
    alone = _run(store, 1)
    assert repo.run_reply(store, first) is None  # no answer in words yet
    repo.add_message(store, conversation.id, "user", "plan it", first)
    repo.add_message(store, conversation.id, "assistant", "Here is the plan.", first)
    repo.add_message(store, conversation.id, "assistant", "About the other run.", second)
    repo.add_message(store, conversation.id, "assistant", "Here is the plan, again.", first)
    assert repo.run_reply(store, first) == "Here is the plan, again."
    assert repo.run_reply(store, second) == "About the other run."
    assert repo.run_reply(store, alone) is None and repo.run_reply(store, "no-such-run") is None
