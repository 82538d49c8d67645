"""Fixtures for the LLM tests: a fresh breaker registry per test, a call logger that keeps every call, and
the in-process pipeline's model settings (ROUTEWRIGHT_LLM_*) pointed at a scripted server."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import pytest

from app.config import get_settings
from app.llm.breaker import reset_breakers

LLM_ENV = ("ROUTEWRIGHT_LLM_BASE_URL", "ROUTEWRIGHT_LLM_MODEL", "ROUTEWRIGHT_LLM_API_KEY", "ROUTEWRIGHT_LLM_BUDGET_S")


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


@pytest.fixture
def model_at(monkeypatch: pytest.MonkeyPatch) -> Iterator[Callable[..., None]]:
    """No model configured until the test calls `model_at(url, budget_s=...)`; settings are re-read both ways."""
    for name in LLM_ENV:
        monkeypatch.delenv(name, raising=False)
    get_settings.cache_clear()

    def configure(url: str, budget_s: float = 20.0) -> None:
        monkeypatch.setenv("ROUTEWRIGHT_LLM_BASE_URL", url)
        monkeypatch.setenv("ROUTEWRIGHT_LLM_MODEL", "scripted")
        monkeypatch.setenv("ROUTEWRIGHT_LLM_BUDGET_S", str(budget_s))
        get_settings.cache_clear()

    yield configure
    get_settings.cache_clear()
