"""Settings come from ROUTEWRIGHT_* variables, with defaults that suit a laptop."""

from __future__ import annotations

import os

import pytest

from app.config import Settings, get_settings


def test_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in [n for n in os.environ if n.startswith("ROUTEWRIGHT_")]:
        monkeypatch.delenv(name)
    settings = Settings()
    assert settings.database_url == "sqlite:///./data/routewright.db"
    assert (settings.lease_s, settings.heartbeat_s, settings.sweep_interval_s) == (30, 5, 10)
    assert (settings.max_attempts, settings.default_time_limit_s, settings.llm_budget_s) == (3, 10, 20)
    assert settings.api_key is None and settings.llm_base_url is None


def test_environment_overrides_and_secrets_stay_out_of_repr(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROUTEWRIGHT_DATABASE_URL", "postgresql://root@127.0.0.1/test")
    monkeypatch.setenv("ROUTEWRIGHT_LEASE_S", "12.5")
    monkeypatch.setenv("ROUTEWRIGHT_LLM_API_KEY", "sk-secret")
    settings = Settings()
    assert settings.database_url == "postgresql://root@127.0.0.1/test"
    assert settings.lease_s == 12.5
    assert settings.llm_api_key == "sk-secret" and "sk-secret" not in repr(settings)


def test_get_settings_is_parsed_once(monkeypatch: pytest.MonkeyPatch) -> None:
    get_settings.cache_clear()
    monkeypatch.setenv("ROUTEWRIGHT_MAX_ATTEMPTS", "7")
    try:
        assert get_settings() is get_settings()
        assert get_settings().max_attempts == 7
    finally:
        get_settings.cache_clear()
