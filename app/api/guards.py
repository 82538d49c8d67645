"""ASGI guards in front of every route: API key, request-body cap and a per-client rate limit.

They are plain ASGI middleware so they see chunked bodies as they stream and answer with problem+json
before any route runs.
"""

from __future__ import annotations

import hmac
import json
import math
import threading
import time
from collections.abc import Awaitable, Callable, MutableMapping
from http.cookies import CookieError, SimpleCookie
from typing import Any

from app.api.auth import COOKIE, session_valid

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]

OPEN_PATHS = ("/healthz", "/livez", "/readyz")
LOOPBACK_NAMES = ("127.0.0.1", "localhost", "::1")
KEYED_PREFIXES = ("/api/", "/openapi.json")  # the pages check the login cookie themselves (require_key)


async def send_problem(send: Send, status: int, title: str, detail: str, headers: dict[str, str] | None = None) -> None:
    body = json.dumps({"type": "about:blank", "title": title, "status": status, "detail": detail}).encode()
    raw = [(b"content-type", b"application/problem+json"), (b"content-length", str(len(body)).encode())]
    raw += [(k.lower().encode(), v.encode()) for k, v in (headers or {}).items()]
    await send({"type": "http.response.start", "status": status, "headers": raw})
    await send({"type": "http.response.body", "body": body})


class BodyLimit:
    """Refuses request bodies over `max_bytes` with 413, by Content-Length or while a chunked body streams.

    The body is read here (it is at most `max_bytes`) and replayed to the app, so the refusal comes before
    any route or body parser runs.
    """

    def __init__(self, app: ASGIApp, max_bytes: int) -> None:
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope.get("method") in ("GET", "HEAD", "OPTIONS", "DELETE"):
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.max_bytes:
            await self._refuse(send)
            return
        chunks: list[bytes] = []
        size = 0
        while True:
            message = await receive()
            if message["type"] != "http.request":
                return  # the client went away
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > self.max_bytes:
                await self._refuse(send)
                return
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": b"".join(chunks), "more_body": False}
            return await receive()

        await self.app(scope, replay, send)

    async def _refuse(self, send: Send) -> None:
        detail = f"the request body is over the limit of {self.max_bytes} bytes"
        await send_problem(send, 413, "Request too large", detail)


class RateLimit:
    """A token bucket per client address: bursts of `burst`, `rate` requests a second sustained."""

    def __init__(self, app: ASGIApp, burst: int, rate: float) -> None:
        self.app = app
        self.burst = burst
        self.rate = rate
        self._buckets: dict[str, tuple[float, float]] = {}
        self._lock = threading.Lock()

    def _take(self, client: str) -> float:
        """0 when a request may pass now, else the seconds until one may."""
        now = time.monotonic()
        with self._lock:
            tokens, last = self._buckets.get(client, (float(self.burst), now))
            tokens = min(float(self.burst), tokens + (now - last) * self.rate)
            if tokens >= 1.0:
                self._buckets[client] = (tokens - 1.0, now)
                return 0.0
            self._buckets[client] = (tokens, now)
            if len(self._buckets) > 100_000:
                self._buckets.clear()
            return (1.0 - tokens) / self.rate

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope.get("path", "") in OPEN_PATHS:
            await self.app(scope, receive, send)
            return
        client = (scope.get("client") or ("unknown", 0))[0]
        wait = self._take(client)
        if wait > 0:
            retry = str(max(1, math.ceil(wait)))
            detail = f"too many requests from {client}; retry after {retry} s"
            await send_problem(send, 429, "Too many requests", detail, {"Retry-After": retry})
            return
        await self.app(scope, receive, send)


class ApiKey:
    """With a key configured, every /api/ request and the OpenAPI schema must send `Authorization: Bearer <key>`
    (constant-time), or the login cookie the pages set (the browser's EventSource cannot send a header)."""

    def __init__(self, app: ASGIApp, key: str) -> None:
        self.app = app
        self.key = key
        self.expected = f"Bearer {key}".encode()

    def _cookie_ok(self, raw: bytes | None) -> bool:
        if not raw:
            return False
        jar = SimpleCookie()
        try:
            jar.load(raw.decode("latin-1"))
        except CookieError:
            return False
        morsel = jar.get(COOKIE)
        return session_valid(morsel.value if morsel is not None else None, self.key)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or not scope.get("path", "").startswith(KEYED_PREFIXES):
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        given = headers.get(b"authorization", b"")
        if not (hmac.compare_digest(given, self.expected) or self._cookie_ok(headers.get(b"cookie"))):
            detail = "send the API key as 'Authorization: Bearer <key>'"
            await send_problem(send, 401, "Unauthorized", detail, {"WWW-Authenticate": "Bearer"})
            return
        await self.app(scope, receive, send)


def host_name(raw: bytes | None) -> str | None:
    """The name in a Host header without its port ("[::1]:8000" -> "::1"), lower-cased; None if unreadable."""
    if not raw:
        return None
    try:
        text = raw.decode("ascii").strip().lower()
    except UnicodeDecodeError:
        return None
    if text.startswith("["):  # an IPv6 address
        name, _, after = text[1:].partition("]")
        if after and not after.startswith(":"):
            return None
        port = after.removeprefix(":")
    else:
        name, _, port = text.partition(":")
    return name if name and (not port or port.isdigit()) else None


class HostCheck:
    """Only requests whose Host header names this server: a page on another site that rebinds its own name
    to 127.0.0.1 (DNS rebinding) sends its own name as Host and gets a 421, so a server without a key on
    loopback cannot be read by whatever page its user has open. `names` are the configured host names."""

    def __init__(self, app: ASGIApp, names: tuple[str, ...]) -> None:
        self.app = app
        self.names = frozenset(name.lower() for name in names)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket") or scope.get("path", "") in OPEN_PATHS:
            await self.app(scope, receive, send)
            return
        name = host_name(dict(scope.get("headers") or []).get(b"host"))
        if name not in self.names:
            shown = name if name is not None else "(none)"
            detail = f"Host {shown} is not a name of this server; set ROUTEWRIGHT_ALLOWED_HOSTS to accept it"
            await send_problem(send, 421, "Misdirected request", detail)
            return
        await self.app(scope, receive, send)
