"""The login cookie's session token, and the route dependency that asks for it when a key is configured.

The cookie never holds the key: it holds a token that expires in SESSION_DAYS and is signed with a secret
derived from the key (HMAC-SHA256), so a new key ends every session. The pages set it at /login
(app/web/auth.py); the API guard (app.api.guards.ApiKey) accepts it for the chat's own /api/ calls, because
the browser's EventSource cannot send an Authorization header, and `require_key` guards the pages, their
JSON routes and /docs.
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import secrets
import time

from fastapi import Request

from app.api.errors import ApiProblem

COOKIE = "routewright_session"
SESSION_DAYS = 7


def configured_key(request: Request) -> str | None:
    return getattr(request.app.state.settings, "api_key", None) or None


def _signature(key: str, payload: str) -> str:
    secret = hashlib.sha256(b"routewright session secret\0" + key.encode()).digest()  # never the key itself
    digest = hmac.new(secret, payload.encode(), hashlib.sha256).digest()
    return base64.urlsafe_b64encode(digest).decode().rstrip("=")


def issue_session(key: str, now: float | None = None, days: float = SESSION_DAYS) -> str:
    """A session token: its expiry, a random nonce and their signature."""
    expires = int((now if now is not None else time.time()) + days * 86400)
    payload = f"{expires}.{secrets.token_urlsafe(12)}"
    return f"{payload}.{_signature(key, payload)}"


def session_valid(token: str | None, key: str, now: float | None = None) -> bool:
    """The token was issued under this key and has not expired (the signature compared in constant time)."""
    if not token or token.count(".") != 2:
        return False
    expires, nonce, signature = token.split(".")
    if not expires.isdigit() or not hmac.compare_digest(
        signature.encode(), _signature(key, f"{expires}.{nonce}").encode()
    ):
        return False
    return int(expires) > (now if now is not None else time.time())


class LoginRequired(Exception):
    """Raised by require_key for a page; the pages answer it with a redirect to /login (app/web/auth.py)."""

    def __init__(self, target: str) -> None:
        super().__init__(target)
        self.target = target


def require_key(request: Request) -> None:
    """A route dependency: pass when no key is configured or the cookie holds it; else login (pages) or 401."""
    key = configured_key(request)
    if key is None or session_valid(request.cookies.get(COOKIE), key):
        return
    if request.method == "GET" and "text/html" in request.headers.get("accept", ""):
        raise LoginRequired(request.url.path + (f"?{request.url.query}" if request.url.query else ""))
    raise ApiProblem(401, "Unauthorized", "sign in at /login with the API key", field="cookie")
