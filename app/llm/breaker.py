"""A circuit breaker per server, shared by every client in the process: a server that keeps failing is left
alone for a cool-down instead of costing each new run its whole deadline."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import Literal

State = Literal["closed", "open", "half_open"]


@dataclass
class CircuitBreaker:
    """Opens after `threshold` consecutive failures; after `cooldown_s` lets one trial call through
    (half-open), which closes it on success and reopens it on failure."""

    threshold: int = 3
    cooldown_s: float = 30.0
    failures: int = 0
    opened_at: float | None = None
    _trial_out: bool = False
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    @property
    def state(self) -> State:
        if self.opened_at is None:
            return "closed"
        return "half_open" if time.monotonic() - self.opened_at >= self.cooldown_s else "open"

    def allow(self) -> bool:
        """May a call go out now? In half-open state only one trial call at a time."""
        with self._lock:
            state = self.state
            if state == "closed":
                return True
            if state == "half_open" and not self._trial_out:
                self._trial_out = True
                return True
            return False

    def success(self) -> None:
        with self._lock:
            self.failures, self.opened_at, self._trial_out = 0, None, False

    def release(self) -> None:
        """A call that ended without saying anything about the server (budget spent): free the trial slot."""
        with self._lock:
            self._trial_out = False

    def failure(self) -> None:
        with self._lock:
            self.failures += 1
            self._trial_out = False
            if self.opened_at is not None or self.failures >= self.threshold:
                self.opened_at = time.monotonic()


_BREAKERS: dict[str, CircuitBreaker] = {}
_REGISTRY_LOCK = threading.Lock()


def breaker_for(base_url: str, threshold: int = 3, cooldown_s: float = 30.0) -> CircuitBreaker:
    """The process's breaker for this server (created with these settings on first use)."""
    key = base_url.rstrip("/")
    with _REGISTRY_LOCK:
        if key not in _BREAKERS:
            _BREAKERS[key] = CircuitBreaker(threshold=threshold, cooldown_s=cooldown_s)
        return _BREAKERS[key]


def reset_breakers() -> None:
    """Forget every breaker (tests; or an operator who has fixed the server)."""
    with _REGISTRY_LOCK:
        _BREAKERS.clear()
