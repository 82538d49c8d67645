"""Fixtures for the LLM tests: a fresh breaker registry per test and a call logger that keeps every call."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from app.llm.breaker import reset_breakers


@pytest.fixture(autouse=True)
def _fresh_breakers() -> Iterator[None]:
    reset_breakers()
    yield
    reset_breakers()


class CallLog(list[dict[str, Any]]):
    """A logger with the ChatClient's signature, keeping each call's fields as a dict."""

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
    ) -> None:
        self.append(
            {
                "purpose": purpose,
                "model": model,
                "messages": messages,
                "response": response,
                "prompt_tokens": prompt_tokens,
                "completion_tokens": completion_tokens,
                "latency_s": latency_s,
                "error": error,
            }
        )


@pytest.fixture
def calls() -> CallLog:
    return CallLog()
