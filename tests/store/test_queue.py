"""The runs table as a work queue: exclusive claims, leases, fencing, recovery and cancellation."""

from __future__ import annotations

import threading
from datetime import timedelta

from sqlalchemy.orm import Session, sessionmaker

from app.result import BestAnswer, RouteResult
from app.store import repository as repo
from app.store.models import utcnow
from app.store.repository import NewCandidate, NewEvent, Progress

Store = sessionmaker[Session]
INPUT = {"problem": {"name": "p"}, "options": {"time_limit_s": 1.0}}


def _candidate(seq: int, cost: float = 10.0, feasible: bool = True) -> NewCandidate:
    return NewCandidate(
        seq=seq,
        routes=[["A", "B"]],
        cost=cost,
        feasible=feasible,
        violations=[],
        generator="test",
        iteration=seq,
        elapsed_s=0.1 * seq,
    )


def _answer(cost: float) -> BestAnswer:
    """A feasible one-route answer costing `cost`."""
    route = RouteResult(stops=["D", "A", "D"], cost=cost)
    return BestAnswer(routes=[route], total_cost=cost, feasible=True, violations=[], optimal=False, unassigned=[])


def _claimed(store: Store, lease_s: float = 30.0) -> repo.Claim:
    repo.create_run(store, INPUT, INPUT["problem"])
    claim = repo.claim_next_run(store, "w1", lease_s)
    assert claim is not None
    return claim


def test_claims_take_the_oldest_queued_run_and_lease_it(store: Store) -> None:
    first = repo.create_run(store, INPUT, {"name": "first"})
    repo.create_run(store, INPUT)
    claim = repo.claim_next_run(store, "worker-a", lease_s=30)
    assert claim is not None
    assert (claim.run_id, claim.problem, claim.input, claim.attempts, claim.next_seq) == (
        first.id,
        {"name": "first"},
        INPUT,
        1,
        0,
    )
    run = repo.get_run(store, first.id)
    assert run.status == "running" and run.worker_id == "worker-a" and run.started_at is not None
    assert run.lease_expires_at > utcnow() + timedelta(seconds=25)
    assert [e.data for e in repo.events_after(store, first.id)][-1] == {"status": "running", "attempt": 1}


def test_an_empty_queue_claims_nothing(store: Store) -> None:
    assert repo.claim_next_run(store, "w", 30) is None


def test_concurrent_claimers_each_get_distinct_runs(store: Store) -> None:
    """Eight threads drain 100 runs: every run claimed exactly once, no 'database is locked'."""
    ids = {repo.create_run(store, INPUT).id for _ in range(100)}
    claimed: list[str] = []
    errors: list[BaseException] = []
    lock = threading.Lock()

    def drain(name: str) -> None:
        try:
            while (claim := repo.claim_next_run(store, name, 30)) is not None:
                with lock:
                    claimed.append(claim.run_id)
        except BaseException as exc:  # noqa: BLE001 - reported by the assertion below
            errors.append(exc)

    threads = [threading.Thread(target=drain, args=(f"w{i}",)) for i in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert errors == []
    assert sorted(claimed) == sorted(ids)
    assert {r.status for r in repo.list_runs(store, limit=200)[0]} == {"running"}


def test_heartbeat_extends_our_lease_and_records_progress(store: Store) -> None:
    claim = _claimed(store, lease_s=1)
    later = utcnow() + timedelta(seconds=100)
    assert repo.heartbeat(store, claim.run_id, claim.lease_token, 30, Progress(5, 12.5, 2.0), now=later)
    run = repo.get_run(store, claim.run_id)
    assert run.lease_expires_at >= later + timedelta(seconds=29)
    assert (run.candidates, run.best_cost, run.elapsed_s) == (5, 12.5, 2.0)
    assert not repo.heartbeat(store, claim.run_id, "not-our-token", 30)


def test_candidates_are_stored_once_per_seq(store: Store) -> None:
    """A redelivered batch (the same seqs again) stores nothing twice and keeps the first version."""
    claim = _claimed(store)
    assert repo.add_candidates(store, claim.run_id, claim.lease_token, [_candidate(0), _candidate(1)])
    again = [_candidate(1, cost=99.0), _candidate(2)]
    assert repo.add_candidates(store, claim.run_id, claim.lease_token, again, Progress(3, 10.0, 0.3))
    stored, _ = repo.list_candidates(store, claim.run_id)
    assert [(c.seq, c.cost) for c in stored] == [(0, 10.0), (1, 10.0), (2, 10.0)]
    assert stored[0].routes == [["A", "B"]] and stored[0].feasible and stored[0].generator == "test"


def test_candidates_page_in_seq_order(store: Store) -> None:
    claim = _claimed(store)
    repo.add_candidates(store, claim.run_id, claim.lease_token, [_candidate(i) for i in range(5)])
    page, cursor = repo.list_candidates(store, claim.run_id, limit=2)
    seqs = [c.seq for c in page]
    while cursor is not None:
        page, cursor = repo.list_candidates(store, claim.run_id, cursor=cursor, limit=2)
        seqs += [c.seq for c in page]
    assert seqs == [0, 1, 2, 3, 4]


def test_a_stale_token_writes_nothing(store: Store) -> None:
    """After the lease expired and another worker claimed the run, the first worker's candidates, progress,
    finish and release are all discarded; the new owner's stand."""
    old = _claimed(store, lease_s=1)
    assert repo.requeue_expired(store, utcnow() + timedelta(seconds=5), max_attempts=3) == {old.run_id: "queued"}
    new = repo.claim_next_run(store, "w2", 30)
    assert new is not None and new.run_id == old.run_id and new.attempts == 2

    assert not repo.add_candidates(store, old.run_id, old.lease_token, [_candidate(0, cost=1.0)], Progress(1))
    assert not repo.finish_run(store, old.run_id, old.lease_token, "succeeded", best=_answer(1.0))
    assert not repo.release_run(store, old.run_id, old.lease_token)
    assert repo.list_candidates(store, old.run_id) == ([], None)
    assert repo.get_run(store, old.run_id).status == "running"

    assert repo.add_candidates(store, new.run_id, new.lease_token, [_candidate(0, cost=2.0)])
    best = _answer(2.0)
    assert repo.finish_run(store, new.run_id, new.lease_token, "succeeded", best=best, elapsed_s=1.5)
    run = repo.get_run(store, new.run_id)
    assert (run.status, run.best, run.best_cost, run.candidates, run.elapsed_s) == ("succeeded", best, 2.0, 1, 1.5)
    assert run.finished_at is not None and run.lease_expires_at is None
    assert not repo.finish_run(store, new.run_id, new.lease_token, "failed", error="twice")
    assert [e.type for e in repo.events_after(store, run.id)][-2:] == ["status", "done"]


def test_notes_are_written_with_the_result_and_fenced_like_it(store: Store) -> None:
    """A run's notes come back exactly as given (model text: markup, newlines, a NUL), only from the lease
    holder; a finish without notes stores none."""
    old = _claimed(store, lease_s=1)
    repo.requeue_expired(store, utcnow() + timedelta(seconds=5), max_attempts=3)
    new = repo.claim_next_run(store, "w2", 30)
    assert new is not None and new.run_id == old.run_id
    assert not repo.finish_run(store, old.run_id, old.lease_token, "succeeded", notes=["from the stale lease"])
    notes = [
        'The model\'s own claim, NOT verified mathematically: "<b>quiet</b> streets" — met.',
        "two\nlines and a NUL \x00 too",
    ]
    assert repo.finish_run(store, new.run_id, new.lease_token, "succeeded", notes=notes)
    assert repo.get_run(store, new.run_id).notes == notes
    plain = _claimed(store)
    assert repo.finish_run(store, plain.run_id, plain.lease_token, "failed", error="none found")
    assert repo.get_run(store, plain.run_id).notes == []


def test_a_reclaimed_run_continues_the_candidate_seqs(store: Store) -> None:
    old = _claimed(store, lease_s=1)
    repo.add_candidates(store, old.run_id, old.lease_token, [_candidate(0), _candidate(1)])
    repo.requeue_expired(store, utcnow() + timedelta(seconds=5), max_attempts=3)
    new = repo.claim_next_run(store, "w2", 30)
    assert new is not None and new.next_seq == 2


def test_requeue_leaves_live_leases_alone_and_fails_after_max_attempts(store: Store) -> None:
    live = _claimed(store, lease_s=60)
    dying = repo.create_run(store, INPUT)
    for attempt in (1, 2, 3):
        claim = repo.claim_next_run(store, "w", lease_s=1)
        assert claim is not None and claim.run_id == dying.id and claim.attempts == attempt
        expected = "queued" if attempt < 3 else "failed"
        assert repo.requeue_expired(store, utcnow() + timedelta(seconds=5), max_attempts=3) == {dying.id: expected}
    run = repo.get_run(store, dying.id)
    assert run.status == "failed" and "abandoned 3 times" in run.error and run.finished_at is not None
    assert repo.events_after(store, dying.id)[-1].type == "done"
    assert repo.get_run(store, live.run_id).status == "running"


def test_cancelling_a_queued_run_ends_it_at_once(store: Store) -> None:
    run = repo.create_run(store, INPUT)
    cancelled = repo.request_cancel(store, run.id)
    assert cancelled is not None and cancelled.status == "cancelled" and cancelled.finished_at is not None
    assert repo.claim_next_run(store, "w", 30) is None
    assert repo.request_cancel(store, "missing") is None


def test_cancelling_a_running_run_flags_it_for_its_worker(store: Store) -> None:
    claim = _claimed(store)
    assert not repo.cancel_requested(store, claim.run_id)
    flagged = repo.request_cancel(store, claim.run_id)
    assert flagged is not None and flagged.status == "running" and flagged.cancel_requested
    assert repo.cancel_requested(store, claim.run_id)
    assert repo.finish_run(store, claim.run_id, claim.lease_token, "cancelled")
    again = repo.request_cancel(store, claim.run_id)
    assert again is not None and again.status == "cancelled"


def test_an_abandoned_run_with_cancel_requested_is_cancelled(store: Store) -> None:
    claim = _claimed(store, lease_s=1)
    repo.request_cancel(store, claim.run_id)
    assert repo.requeue_expired(store, utcnow() + timedelta(seconds=5)) == {claim.run_id: "cancelled"}


def test_release_hands_the_run_back_without_counting_the_attempt(store: Store) -> None:
    claim = _claimed(store)
    assert repo.release_run(store, claim.run_id, claim.lease_token)
    run = repo.get_run(store, claim.run_id)
    assert (run.status, run.attempts, run.worker_id, run.lease_expires_at) == ("queued", 0, None, None)
    assert repo.claim_next_run(store, "w2", 30) is not None


def test_events_page_after_a_seq(store: Store) -> None:
    claim = _claimed(store)
    events = [NewEvent("progress", {"candidates": i}) for i in range(5)]
    assert repo.add_candidates(store, claim.run_id, claim.lease_token, [], events=events)
    appended = repo.append_events(store, claim.run_id, [NewEvent("best", {"cost": 1.0})])
    everything = repo.events_after(store, claim.run_id, after_seq=0, limit=100)
    assert [e.seq for e in everything] == list(range(1, len(everything) + 1))
    assert everything[-1] == appended[0]
    page = repo.events_after(store, claim.run_id, after_seq=3, limit=2)
    assert [e.seq for e in page] == [4, 5]
    assert [e.data for e in page] == [{"candidates": 1}, {"candidates": 2}]
    assert repo.events_after(store, claim.run_id, after_seq=everything[-1].seq) == []


def test_finishing_a_chat_run_adds_the_reply(store: Store) -> None:
    conversation = repo.create_conversation(store)
    repo.create_run(store, INPUT, conversation_id=conversation.id)
    claim = repo.claim_next_run(store, "w", 30)
    assert claim is not None
    assert repo.finish_run(
        store,
        claim.run_id,
        claim.lease_token,
        "needs_input",
        problem={"name": "partial"},
        question="Where do you start?",
        reply="Where do you start?",
        template="tsp",
        pathway="matched",
        interpreter="builtin",
    )
    run = repo.get_run(store, claim.run_id)
    assert (run.status, run.question, run.problem, run.template, run.pathway, run.interpreter) == (
        "needs_input",
        "Where do you start?",
        {"name": "partial"},
        "tsp",
        "matched",
        "builtin",
    )
    (message,) = repo.list_messages(store, conversation.id)
    assert (message.role, message.text, message.run_id) == ("assistant", "Where do you start?", run.id)


def test_a_batch_larger_than_one_insert_is_stored_whole(store: Store) -> None:
    claim = _claimed(store)
    batch = [_candidate(i) for i in range(repo.INSERT_CHUNK * 2 + 7)]
    assert repo.add_candidates(store, claim.run_id, claim.lease_token, batch)
    assert repo.add_candidates(store, claim.run_id, claim.lease_token, batch)
    stored, _ = repo.list_candidates(store, claim.run_id, limit=10_000)
    assert [c.seq for c in stored] == list(range(len(batch)))
