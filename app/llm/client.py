"""ChatClient: one OpenAI-compatible `POST {base_url}/chat/completions`, the protocol OpenAI, Ollama, vLLM,
llama.cpp's server and LM Studio all speak.

Why each piece is here:
- the deadline is wall clock over the whole call (retries, backoff and a slowly dripping body included),
  because httpx's timeouts are per read and a server sending one byte a second never trips them;
- retries only where a retry can help (429, 5xx, timeouts, refused connections), never on other 4xx;
- structured output (`response_format: json_schema`) when the server has it, JSON-in-text when it says no;
- every HTTP attempt goes to the injected logger, so llm_calls shows retries and failures too; the API key is
  sent in a header only and never reaches the logger or an error message.
"""

from __future__ import annotations

import json
import logging
import random
import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import httpx

from app.llm.breaker import CircuitBreaker, breaker_for
from app.llm.budget import LlmBudget
from app.llm.errors import BreakerOpen, BudgetSpent, DeadlineExceeded, Rejected, Unavailable

_log = logging.getLogger(__name__)
MAX_RESPONSE_BYTES = 4_000_000
JSON_IN_TEXT = (
    "Answer with one JSON object only, no prose and no code fences. It must validate against this JSON schema:\n"
)


class CallLogger(Protocol):
    """Stores one HTTP attempt; the lead connects it to repository.record_llm_call."""

    def __call__(
        self,
        purpose: str,
        model: str,
        messages: list[dict[str, str]],
        response: str | None,
        prompt_tokens: int | None,
        completion_tokens: int | None,
        latency_s: float,
        error: str | None,
        temperature: float | None = None,
    ) -> None: ...


def _no_log(*args: Any, **kwargs: Any) -> None:
    return None


@dataclass(frozen=True)
class ChatResult:
    """The assistant's text and what it cost; `structured` says whether the server enforced the schema."""

    text: str
    prompt_tokens: int | None
    completion_tokens: int | None
    latency_s: float
    structured: bool = False


class _Retryable(Exception):
    """One attempt failed in a way a later attempt may not; `wait_s` is the server's Retry-After, if any."""

    def __init__(self, message: str, wait_s: float | None = None) -> None:
        super().__init__(message)
        self.wait_s = wait_s


def _retry_after(value: str | None) -> float | None:
    """Retry-After in seconds (the HTTP-date form is rare from model servers and is treated as absent)."""
    try:
        return max(0.0, float(value)) if value is not None else None
    except ValueError:
        return None


def _rejects_response_format(status: int, body: str) -> bool:
    """A server saying it lacks structured output: a 400/422 that names response_format or json_schema."""
    lowered = body.lower()
    return status in (400, 422) and any(w in lowered for w in ("response_format", "json_schema", "response format"))


class ChatClient:
    """A chat-completions client with a per-call deadline, bounded retries, a run budget and a breaker."""

    def __init__(
        self,
        base_url: str,
        model: str,
        api_key: str | None = None,
        timeout_s: float = 15.0,
        max_retries: int = 2,
        max_tokens_per_call: int | None = 2048,
        logger: CallLogger | Callable[..., None] | None = None,
        budget: LlmBudget | None = None,
        breaker: CircuitBreaker | None = None,
        backoff_s: float = 0.25,
        transport: httpx.BaseTransport | None = None,
    ) -> None:
        self.base_url = base_url.rstrip("/")
        self.model = model
        self.timeout_s = timeout_s
        self.max_retries = max_retries
        self.max_tokens_per_call = max_tokens_per_call
        self.logger = logger if logger is not None else _no_log
        self.budget = budget or LlmBudget()
        self.breaker = breaker or breaker_for(self.base_url)
        self.backoff_s = backoff_s
        self.supports_json_schema = True  # until the server says otherwise
        self._last_retry_after: str | None = None
        self._temperature: float | None = None  # the current call's, for its payload and its log entry
        headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        self._http = httpx.Client(headers=headers, transport=transport, follow_redirects=False)

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> ChatClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # --- the one public call ------------------------------------------------------------------------------

    def complete(
        self,
        messages: list[dict[str, str]],
        schema: dict[str, Any] | None = None,
        purpose: str = "chat",
        temperature: float | None = None,
    ) -> ChatResult:
        """Send `messages`; with `schema`, ask for a JSON object that validates against it; with `temperature`,
        sample at it (else the server's default), and the call log gets it with the prompt.

        Raises an LlmError subclass: BudgetSpent, BreakerOpen, DeadlineExceeded, Unavailable or Rejected.
        """
        self.budget.check()
        if not self.breaker.allow():
            raise BreakerOpen(f"the circuit breaker for {self.base_url} is open after repeated failures")
        deadline = time.monotonic() + min(self.timeout_s, self.budget.remaining_s())
        self._temperature = temperature
        try:
            result = self._with_retries(messages, schema, purpose, deadline)
        except (Unavailable, Rejected):
            self.breaker.failure()
            raise
        except BudgetSpent:
            self.breaker.release()  # a spent budget says nothing about the server
            raise
        self.breaker.success()
        return result

    # --- retries -------------------------------------------------------------------------------------------

    def _with_retries(
        self, messages: list[dict[str, str]], schema: dict[str, Any] | None, purpose: str, deadline: float
    ) -> ChatResult:
        attempt = 0
        while True:
            try:
                return self._attempt(messages, schema, purpose, deadline)
            except _Retryable as exc:
                attempt += 1
                left = deadline - time.monotonic()
                if attempt > self.max_retries:
                    raise Unavailable(f"{exc} (gave up after {attempt} attempts)") from None
                wait = exc.wait_s if exc.wait_s is not None else self.backoff_s * 2 ** (attempt - 1)
                wait *= 1.0 if exc.wait_s is not None else random.uniform(0.8, 1.2)
                if wait >= left:
                    raise DeadlineExceeded(f"{exc}; no time left for a retry within the deadline") from None
                time.sleep(wait)
                self.budget.check()

    def _attempt(
        self, messages: list[dict[str, str]], schema: dict[str, Any] | None, purpose: str, deadline: float
    ) -> ChatResult:
        structured = schema is not None and self.supports_json_schema
        sent = messages if schema is None or structured else _with_json_instructions(messages, schema)
        payload: dict[str, Any] = {"model": self.model, "messages": sent}
        if self._temperature is not None:
            payload["temperature"] = self._temperature
        if self.max_tokens_per_call is not None:
            payload["max_tokens"] = self.max_tokens_per_call
        if structured:
            assert schema is not None
            name = re.sub(r"[^A-Za-z0-9_-]", "_", str(schema.get("title") or "answer"))[:64]
            payload["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": name, "schema": schema, "strict": False},
            }
        started = time.monotonic()
        status, body, error = self._post(payload, deadline)
        latency = time.monotonic() - started
        if error is not None:
            self._log(purpose, sent, body or None, None, None, latency, error.args[0])
            raise error
        assert status is not None
        if 200 <= status < 300:
            return self._parse(purpose, sent, body, latency, structured)
        message = f"HTTP {status} from the model server: {body[:300]}"
        self._log(purpose, sent, body, None, None, latency, message)
        if structured and _rejects_response_format(status, body):
            self.supports_json_schema = False
            return self._attempt(messages, schema, purpose, deadline)
        if status == 429:
            raise _Retryable(message, _retry_after(self._last_retry_after))
        if status >= 500:
            raise _Retryable(message)
        raise Rejected(message, status, body)

    def _post(self, payload: dict[str, Any], deadline: float) -> tuple[int | None, str, Exception | None]:
        """Stream the response, checking the wall-clock deadline between chunks."""
        self._last_retry_after = None
        left = deadline - time.monotonic()
        if left <= 0:
            return None, "", DeadlineExceeded("the call's deadline passed before the request was sent")
        timeout = httpx.Timeout(left, connect=min(left, 5.0))
        chunks: list[bytes] = []
        try:
            with self._http.stream("POST", f"{self.base_url}/chat/completions", json=payload, timeout=timeout) as reply:
                self._last_retry_after = reply.headers.get("retry-after")
                size = 0
                for chunk in reply.iter_bytes():  # each chunk as it arrives, so a drip is seen
                    chunks.append(chunk)
                    size += len(chunk)
                    if time.monotonic() > deadline:
                        return (
                            None,
                            "",
                            DeadlineExceeded("the model server did not finish answering within the deadline"),
                        )
                    if size > MAX_RESPONSE_BYTES:
                        return None, "", Unavailable("the model server's answer is too large")
                status = reply.status_code
        except httpx.TimeoutException:
            if time.monotonic() >= deadline - 0.01:
                return None, "", DeadlineExceeded("the model server did not answer within the deadline")
            return None, "", _Retryable("the model server timed out")
        except httpx.TransportError as exc:
            return None, "", _Retryable(f"cannot reach the model server: {type(exc).__name__}")
        return status, b"".join(chunks).decode("utf-8", errors="replace"), None

    def _parse(
        self, purpose: str, sent: list[dict[str, str]], body: str, latency: float, structured: bool
    ) -> ChatResult:
        try:
            data = json.loads(body)
            text = data["choices"][0]["message"]["content"]
            if not isinstance(text, str):
                raise TypeError("content is not text")
        except (ValueError, KeyError, IndexError, TypeError) as exc:
            message = f"the model server's answer is not a chat completion: {exc}"
            self._log(purpose, sent, body[:2000], None, None, latency, message)
            raise _Retryable(message) from None
        usage = data.get("usage") or {}
        prompt, completion = usage.get("prompt_tokens"), usage.get("completion_tokens")
        self.budget.spend_tokens((prompt or 0) + (completion or 0))
        self._log(purpose, sent, text, prompt, completion, latency, None)
        return ChatResult(text, prompt, completion, latency, structured)

    def _log(
        self,
        purpose: str,
        sent: list[dict[str, str]],
        response: str | None,
        prompt_tokens: int | None,
        completion_tokens: int | None,
        latency: float,
        error: str | None,
    ) -> None:
        """Hand one attempt to the logger; a broken logger must not turn an answer into a failure. A call with a
        temperature hands it on as a ninth argument (loggers of calls without one keep their eight)."""
        extra = () if self._temperature is None else (self._temperature,)
        try:
            self.logger(purpose, self.model, sent, response, prompt_tokens, completion_tokens, latency, error, *extra)
        except Exception:  # noqa: BLE001
            _log.exception("the LLM call logger failed")


def _with_json_instructions(messages: list[dict[str, str]], schema: dict[str, Any]) -> list[dict[str, str]]:
    """JSON-in-text for servers without structured output: the schema goes into a system message."""
    instruction = JSON_IN_TEXT + json.dumps(schema, separators=(",", ":"))
    if messages and messages[0]["role"] == "system":
        first = {"role": "system", "content": messages[0]["content"] + "\n\n" + instruction}
        return [first, *messages[1:]]
    return [{"role": "system", "content": instruction}, *messages]


def make_client(
    settings: Any, logger: Callable[..., None] | None = None, budget: LlmBudget | None = None
) -> ChatClient | None:
    """A client from Settings, or None when no model is configured (base URL and model are both needed)."""
    if not getattr(settings, "llm_base_url", None) or not getattr(settings, "llm_model", None):
        return None
    return ChatClient(
        settings.llm_base_url,
        settings.llm_model,
        api_key=settings.llm_api_key,
        logger=logger,
        budget=budget or LlmBudget(seconds=settings.llm_budget_s),
    )


__all__ = ["BudgetSpent", "ChatClient", "ChatResult", "make_client"]
