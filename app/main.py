"""The FastAPI app factory: JSON API, pages, error handlers, the lease sweeper and in-process workers."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

from fastapi import FastAPI

from app.api import chat, meta, runs, vroom
from app.api.apidocs import install_api_docs
from app.api.errors import install_error_handlers
from app.api.guards import LOOPBACK_NAMES, ApiKey, BodyLimit, HostCheck, RateLimit
from app.config import Settings, get_settings
from app.store.db import make_engine, session_factory
from app.store.sweeper import Sweeper
from app.web import api_docs_page, install_web

DESCRIPTION = """Routewright plans verified routes. POST a ProblemSpec, a TSPLIB/VRPLIB/Solomon file's text
or a plain-language message to `/api/v1/runs`; a worker solves it, and `/api/v1/runs/{id}` shows progress
and the verified best answer. Errors are RFC 9457 problem+json naming the field or line at fault."""


def create_app(settings: Settings | None = None, workers: int = 0) -> FastAPI:
    """Build the app; `workers` in-process workers start with it and stop with it."""
    settings = settings or get_settings()
    engine = make_engine(settings.database_url)
    sessions = session_factory(engine)
    handle: dict[str, Any] = {"workers": None, "sweeper": None}

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        # Every process sweeps on a timer, so a dead worker's run is requeued even with --workers 0 here
        # and every worker elsewhere busy in a long solve.
        from app.worker import best_of_stored

        sweeper = Sweeper(sessions, settings.sweep_interval_s, settings.max_attempts, best_of_stored)
        handle["sweeper"] = sweeper.start()
        if workers > 0:
            from app.worker import start_in_process_workers

            handle["workers"] = start_in_process_workers(workers, sessions, settings)
        try:
            yield
        finally:
            if handle["workers"] is not None:
                handle["workers"].stop()
            sweeper.stop()
            engine.dispose()

    # FastAPI's /docs would load Swagger UI from a CDN: app/api/apidocs.py serves it from a package instead
    app = FastAPI(
        title="Routewright", version="0.1.0", description=DESCRIPTION, lifespan=lifespan, docs_url=None, redoc_url=None
    )
    app.state.settings = settings
    app.state.sessions = sessions
    app.state.worker_status = lambda: {
        "in_process": workers,
        "alive": handle["workers"].alive() if handle["workers"] is not None else 0,
        "sweeper": handle["sweeper"] is not None and handle["sweeper"].alive(),
    }
    install_error_handlers(app)
    app.include_router(meta.router)
    app.include_router(runs.router)
    app.include_router(chat.router)
    app.include_router(vroom.router)
    install_web(app)
    install_api_docs(app, api_docs_page)
    install_guards(app, settings)
    return app


def install_guards(app: FastAPI, settings: Settings) -> None:
    """Outermost first: the Host check, the body cap, then the rate limit, then the API key."""
    if settings.api_key:
        app.add_middleware(ApiKey, key=settings.api_key)
    app.add_middleware(RateLimit, burst=settings.rate_burst, rate=settings.rate_per_s)
    app.add_middleware(BodyLimit, max_bytes=settings.max_body_bytes)
    names = allowed_host_names(settings)
    if names is not None:
        app.add_middleware(HostCheck, names=names)


def allowed_host_names(settings: Settings) -> tuple[str, ...] | None:
    """The Host names to accept: the configured ones; without, loopback names when no key is set (a keyless
    server is only safe on loopback, and only if other sites' names are refused); None: accept any."""
    if settings.allowed_hosts:
        return tuple(name.strip() for name in settings.allowed_hosts.split(",") if name.strip())
    return None if settings.api_key else LOOPBACK_NAMES
