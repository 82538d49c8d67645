"""Settings from the environment (prefix ROUTEWRIGHT_), read once per process.

Everything tunable lives here so the API, the worker and the CLI agree on one set of values; tests build a
`Settings(...)` directly instead of patching the environment.
"""

from __future__ import annotations

import logging
from functools import lru_cache
from typing import Literal

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

log = logging.getLogger("app.config")


class Settings(BaseSettings):
    """Every setting, with the default that suits a laptop; override with ROUTEWRIGHT_<NAME>."""

    model_config = SettingsConfigDict(env_prefix="ROUTEWRIGHT_", extra="ignore")

    database_url: str = Field(
        default="sqlite:///./data/routewright.db",
        description="SQLAlchemy URL; plain postgresql:// means psycopg 3. A SQLite file's folder is created.",
    )
    lease_s: float = Field(default=30.0, gt=0, description="how long a claimed run stays ours without a heartbeat")
    heartbeat_s: float = Field(default=5.0, gt=0, description="how often a worker extends its lease")
    sweep_interval_s: float = Field(
        default=10.0, gt=0, description="how often each API and worker process requeues expired leases"
    )
    max_attempts: int = Field(default=3, ge=1, description="claims per run before an abandoned run fails")
    idempotency_takeover_s: float = Field(
        default=30.0, gt=0, description="after this long, a POST's unfinished Idempotency-Key reservation is taken over"
    )
    isolate_runs: bool = Field(
        default=True,
        description="run each pipeline in a child process, killed when it overruns its limit or ignores a cancel",
    )
    default_time_limit_s: float = Field(default=10.0, gt=0)
    solve_wait_s: float | None = Field(
        default=None,
        gt=0,
        description="most seconds POST /solve holds a request before answering 202 (default: time limit + 30 s)",
    )
    api_key: str | None = Field(default=None, repr=False, description="when set, the API requires it")
    allowed_hosts: str | None = Field(
        default=None,
        description="comma-separated Host names this server answers to; unset: loopback names only, unless "
        "an API key is set (the key then guards every request, whatever name it was sent to)",
    )
    trusted_proxies: str | None = Field(
        default=None,
        description="comma-separated addresses of reverse proxies whose X-Forwarded-For and X-Forwarded-Proto are "
        "believed (the client address the rate limit keys on; https for the Secure cookie); unset: none",
    )
    llm_base_url: str | None = None
    llm_model: str | None = None
    llm_api_key: str | None = Field(default=None, repr=False)
    llm_budget_s: float = Field(default=20.0, gt=0)
    max_body_bytes: int = Field(default=2 * 1024 * 1024, ge=1024, description="request bodies over this get 413")
    event_streams_per_client: int = Field(
        default=16, ge=1, description="server-sent event streams one client address may hold open at once"
    )
    rate_burst: int = Field(default=100, ge=1, description="requests a client may send at once")
    rate_per_s: float = Field(default=20.0, gt=0, description="requests a second a client may sustain")
    template_dir: str | None = Field(
        default=None,
        description="a directory of template files that join the built-in library (app/library); empty: none",
    )
    topojson_dir: str | None = Field(
        default=None,
        description="where the offline maps' topojson files are; unset: vendor/ as the Makefile installs it",
    )
    solver_processes: int | None = Field(
        default=None,
        description="searches at once per run: 2 runs a second seed of PyVRP or the TSP engine in a child process "
        "(app/solve/parallel.py), 1 turns that off; unset: the cores this process may use, at most 2",
    )
    roads_tiles: str | None = Field(
        default=None,
        description="a folder of Valhalla routing tiles (`python -m app roads build`, or valhalla_build_tiles' "
        "folder or tar): the embedded road engine for specs with metric 'road'; unset: no embedded engine",
    )
    roads_url: str | None = Field(
        default=None,
        description="a routing server's base URL (Valhalla or OSRM, ROUTEWRIGHT_ROADS_ENGINE) for metric 'road'; "
        "when set it is asked instead of the embedded tiles",
    )
    roads_engine: Literal["valhalla", "osrm"] = Field(default="valhalla", description="what serves roads_url")
    roads_timeout_s: float = Field(
        default=10.0, gt=0, le=300, description="most seconds one road question may take, retries included"
    )
    roads_retries: int = Field(default=2, ge=0, le=10, description="retries of a road question that got no answer")
    roads_fallback_kmh: float = Field(
        default=40.0,
        gt=0,
        le=200,
        description="with no road engine answering, metric 'road' is great-circle km driven at this speed (noted)",
    )
    web_webgl: bool = Field(
        default=False,
        description="pages allow eval for Plotly's WebGL traces, drawn for runs of 1,000+ stops (1, true or yes)",
    )

    def model_configured(self) -> bool:
        """A model can be asked: base URL and model both set (what app.llm.client.make_client needs)."""
        return bool(self.llm_base_url and self.llm_model)

    @field_validator("web_webgl", mode="before")
    @classmethod
    def _flag(cls, value: object) -> object:
        """As it was read before it lived here: on for exactly 1, true or yes; any other text is off."""
        return value in ("1", "true", "yes") if isinstance(value, str) else value

    @field_validator("solver_processes", mode="before")
    @classmethod
    def _processes(cls, value: object) -> object:
        """As it was read before it lived here: blank is unset, below 1 is 1, and text that is not a whole
        number is 1 with a warning (the process still starts)."""
        if isinstance(value, str):
            value = value.strip()
            if not value:
                return None
            try:
                value = int(value)
            except ValueError:
                log.warning("ROUTEWRIGHT_SOLVER_PROCESSES=%r is not a whole number; using 1", value)
                return 1
        return max(1, value) if isinstance(value, int) else value


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """The process's settings, parsed once (call `get_settings.cache_clear()` after changing the env)."""
    return Settings()
