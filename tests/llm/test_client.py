"""ChatClient against a real loopback server: structured output and its fallback, retries only where they
help, deadlines that hold against slow and dripping servers, the run budget, the breaker and the call log."""

from __future__ import annotations

import json
import time

import pytest

from app.llm.breaker import breaker_for
from app.llm.budget import LlmBudget
from app.llm.client import ChatClient
from app.llm.errors import BreakerOpen, BudgetSpent, DeadlineExceeded, Rejected, Unavailable
from tests.llm.conftest import CallLog
from tests.llm.scripted import Reply, ScriptedServer, status

HELLO = [{"role": "user", "content": "hello"}]
SCHEMA = {"title": "answer", "type": "object", "properties": {"a": {"type": "integer"}}}
KEY = "sk-test-secret-key-123"


def ok(text: str = '{"a": 1}') -> Reply:
    return Reply(text)


def client(server: ScriptedServer, calls: CallLog, **kwargs: object) -> ChatClient:
    options: dict[str, object] = {"timeout_s": 2.0, "max_retries": 2, "backoff_s": 0.05, "api_key": KEY}
    options.update(kwargs)
    return ChatClient(server.url, "scripted-model", logger=calls, **options)  # type: ignore[arg-type]


def test_structured_request_and_logged_fields(calls: CallLog) -> None:
    """A schema goes out as response_format json_schema; the call is logged with every field, key excluded."""
    with ScriptedServer(lambda body, n: ok()) as server, client(server, calls, max_tokens_per_call=321) as chat:
        result = chat.complete(HELLO, SCHEMA, "test.structured")
    sent = server.requests[0]
    assert sent.body["response_format"] == {
        "type": "json_schema",
        "json_schema": {"name": "answer", "schema": SCHEMA, "strict": False},
    }
    assert sent.body["max_tokens"] == 321 and sent.body["model"] == "scripted-model"
    assert sent.headers["Authorization"] == f"Bearer {KEY}"
    assert result.text == '{"a": 1}' and result.structured
    assert (result.prompt_tokens, result.completion_tokens) == (100, 20)
    [log] = calls
    assert log["purpose"] == "test.structured" and log["model"] == "scripted-model"
    assert log["messages"] == HELLO and log["response"] == '{"a": 1}' and log["error"] is None
    assert (log["prompt_tokens"], log["completion_tokens"]) == (100, 20) and log["latency_s"] > 0
    assert KEY not in json.dumps(calls)


def test_falls_back_to_json_in_text_when_response_format_is_rejected(calls: CallLog) -> None:
    """A 400 naming response_format: the same call is resent once with the schema in the prompt instead."""

    def script(body: dict, n: int) -> Reply:
        if "response_format" in body:
            return Reply(status=400, body='{"error": {"message": "unsupported response_format json_schema"}}')
        return ok('Sure: {"a": 2}')

    with ScriptedServer(script) as server, client(server, calls) as chat:
        first = chat.complete(HELLO, SCHEMA, "t")
        second = chat.complete(HELLO, SCHEMA, "t")
    assert len(server.requests) == 3  # the rejected one, its resend, and the second call straight in text
    assert "response_format" not in server.requests[1].body
    assert "JSON schema" in server.requests[1].body["messages"][0]["content"]
    assert not first.structured and first.text == 'Sure: {"a": 2}' and not second.structured
    assert len(calls) == 3 and calls[0]["error"].startswith("HTTP 400")


def test_429_honours_retry_after(calls: CallLog) -> None:
    """One 429 with Retry-After: 0.4, then success: the retry waits the server's time, not the backoff."""
    script = status(429, {"Retry-After": "0.4"}, then=lambda body, n: ok(), times=1)
    with ScriptedServer(script) as server, client(server, calls) as chat:
        chat.complete(HELLO, None, "t")
    first, second = server.requests
    assert 0.38 <= second.at - first.at < 1.0
    assert [c["error"] is None for c in calls] == [False, True]


def test_retry_after_beyond_the_deadline_gives_up_at_once(calls: CallLog) -> None:
    """A Retry-After longer than the time left is not slept through: the call fails now."""
    with ScriptedServer(status(429, {"Retry-After": "30"})) as server, client(server, calls, timeout_s=1.0) as chat:
        started = time.monotonic()
        with pytest.raises(DeadlineExceeded):
            chat.complete(HELLO, None, "t")
    assert time.monotonic() - started < 0.5 and len(server.requests) == 1


def test_5xx_is_retried_a_bounded_number_of_times(calls: CallLog) -> None:
    with ScriptedServer(status(500)) as server, client(server, calls, max_retries=2) as chat:
        with pytest.raises(Unavailable, match="gave up after 3 attempts"):
            chat.complete(HELLO, None, "t")
    assert len(server.requests) == 3 and len(calls) == 3
    assert all("HTTP 500" in c["error"] for c in calls)


@pytest.mark.parametrize("code", [400, 401, 404, 422])
def test_other_4xx_are_never_retried(calls: CallLog, code: int) -> None:
    with ScriptedServer(status(code)) as server, client(server, calls, max_retries=3) as chat:
        with pytest.raises(Rejected):
            chat.complete(HELLO, SCHEMA, "t")
    assert len(server.requests) == 1 and len(calls) == 1


def test_a_bad_completion_body_is_retried(calls: CallLog) -> None:
    """200 with a body that is not a chat completion is a server fault, like a 5xx."""
    script = status(200, then=lambda body, n: ok(), times=1)  # first body is {"error": ...}, not a completion
    with ScriptedServer(script) as server, client(server, calls) as chat:
        assert chat.complete(HELLO, None, "t").text == '{"a": 1}'
    assert len(server.requests) == 2 and "not a chat completion" in calls[0]["error"]


@pytest.mark.parametrize(
    "reply",
    [Reply('{"a": 1}', delay_s=3.0), Reply('{"a": 1}', drip_s=0.05)],
    ids=["slow-headers", "dripping-body"],
)
def test_the_deadline_holds_against_slow_and_dripping_servers(calls: CallLog, reply: Reply) -> None:
    """A 1 s deadline covers the whole call: waiting for headers and a body dripping a byte per 50 ms."""
    with ScriptedServer(lambda body, n: reply) as server, client(server, calls, timeout_s=1.0) as chat:
        started = time.monotonic()
        with pytest.raises(DeadlineExceeded):
            chat.complete(HELLO, None, "t")
        took = time.monotonic() - started
    assert took < 1.5, took
    assert calls and calls[-1]["error"] is not None


def test_connection_refused_is_unavailable(calls: CallLog) -> None:
    with ScriptedServer(lambda body, n: ok()) as server:
        url = server.url
    with ChatClient(url, "m", timeout_s=1.0, max_retries=1, backoff_s=0.05, logger=calls) as chat:
        with pytest.raises(Unavailable):
            chat.complete(HELLO, None, "t")
    assert len(calls) == 2 and "cannot reach" in calls[0]["error"]


def test_the_run_budget_is_shared_and_stops_calls(calls: CallLog) -> None:
    """Two clients on one budget: once it is spent the next call fails without touching the server."""
    budget = LlmBudget(seconds=0.8)
    with ScriptedServer(lambda body, n: Reply("{}", delay_s=2.0)) as server:
        with client(server, calls, budget=budget, timeout_s=5.0) as chat:
            started = time.monotonic()
            with pytest.raises(DeadlineExceeded):
                chat.complete(HELLO, None, "t")
            assert time.monotonic() - started < 1.3
        with client(server, calls, budget=budget) as other, pytest.raises(BudgetSpent):
            other.complete(HELLO, None, "t")
    assert len(server.requests) == 1


def test_token_budget(calls: CallLog) -> None:
    budget = LlmBudget(max_tokens=150)
    with ScriptedServer(lambda body, n: ok()) as server, client(server, calls, budget=budget) as chat:
        chat.complete(HELLO, None, "t")
        chat.complete(HELLO, None, "t")  # 120 used: still under
        with pytest.raises(BudgetSpent, match="tokens"):
            chat.complete(HELLO, None, "t")
    assert len(server.requests) == 2


def test_breaker_opens_after_consecutive_failures_and_half_opens(calls: CallLog) -> None:
    healthy = {"on": False}

    def script(body: dict, n: int) -> Reply:
        return ok() if healthy["on"] else Reply(status=503, body="{}")

    with ScriptedServer(script) as server:
        breaker = breaker_for(server.url, threshold=3, cooldown_s=0.3)
        with client(server, calls, max_retries=0) as chat:
            for _ in range(3):
                with pytest.raises(Unavailable):
                    chat.complete(HELLO, None, "t")
            assert breaker.state == "open"
            with pytest.raises(BreakerOpen):
                chat.complete(HELLO, None, "t")
            assert len(server.requests) == 3
        with client(server, calls, max_retries=0) as fresh, pytest.raises(BreakerOpen):
            fresh.complete(HELLO, None, "t")  # module-level: a new client sees the same breaker
        time.sleep(0.35)
        assert breaker.state == "half_open"
        healthy["on"] = True
        with client(server, calls, max_retries=0) as chat:
            chat.complete(HELLO, None, "t")
        assert breaker.state == "closed" and len(server.requests) == 4
