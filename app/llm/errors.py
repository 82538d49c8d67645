"""Why a model call failed, as types the interpreter can turn into one sentence for the user."""

from __future__ import annotations


class LlmError(Exception):
    """Any reason the model could not answer; the message is safe to show (it never holds the API key)."""


class Unavailable(LlmError):
    """The server did not answer usefully: connection refused, timeouts, 5xx or 429 past every retry."""


class Rejected(LlmError):
    """The server refused the request itself (a 4xx other than 429); retrying the same request cannot help."""

    def __init__(self, message: str, status: int, body: str) -> None:
        super().__init__(message)
        self.status = status
        self.body = body


class DeadlineExceeded(Unavailable):
    """The call's wall-clock deadline passed, retries included."""


class BudgetSpent(LlmError):
    """The run's total LLM budget (seconds or tokens) is used up; no more calls are made in this run."""


class BreakerOpen(LlmError):
    """Too many consecutive failures at this server; calls are refused until the cool-down has passed."""
