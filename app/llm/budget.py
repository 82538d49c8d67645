"""One budget shared by every model call in a run, so retries and repairs cannot stretch a run past it."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from app.llm.errors import BudgetSpent


@dataclass
class LlmBudget:
    """Seconds (wall clock from creation) and, optionally, tokens for all LLM work in one run."""

    seconds: float = 20.0
    max_tokens: int | None = None
    started: float = field(default_factory=time.monotonic)
    tokens_used: int = 0

    def remaining_s(self) -> float:
        return max(0.0, self.seconds - (time.monotonic() - self.started))

    def check(self) -> None:
        """Raise BudgetSpent when no time or no tokens are left; called before every attempt."""
        if self.remaining_s() <= 0.0:
            raise BudgetSpent(f"the LLM budget of {self.seconds:g} s for this run is spent")
        if self.max_tokens is not None and self.tokens_used >= self.max_tokens:
            raise BudgetSpent(f"the LLM budget of {self.max_tokens} tokens for this run is spent")

    def spend_tokens(self, count: int) -> None:
        self.tokens_used += max(0, count)
