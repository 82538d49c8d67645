"""When ROUTEWRIGHT_API_KEY is set, the pages ask for it once and keep a session token in a cookie.

Without a key nothing changes. With one, every page, download and page-support route needs the cookie that
/login sets (HttpOnly, SameSite=Strict, so other sites can neither read it nor send it: no CSRF; Secure when
the request came over TLS, as a trusted proxy reports it). The cookie never holds the key: it holds a token
that expires in SESSION_DAYS and is signed with a secret derived from the key (HMAC-SHA256), so a new key
ends every session. The API guard (app.api.guards.ApiKey) accepts the same cookie for the chat's own /api/
calls, because the browser's EventSource cannot send an Authorization header; `session_valid` is the check
it shares.
"""

from __future__ import annotations

import base64
import hashlib
import hmac
import secrets
import time
from urllib.parse import quote, urlsplit

from fastapi import APIRouter, Form, Request
from fastapi.responses import RedirectResponse, Response

from app.api.errors import ApiProblem

COOKIE = "routewright_session"
SESSION_DAYS = 7

router = APIRouter(include_in_schema=False)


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


def require_key(request: Request) -> None:
    """A route dependency: pass when no key is configured or the cookie holds it; else login (pages) or 401."""
    key = configured_key(request)
    if key is None or session_valid(request.cookies.get(COOKIE), key):
        return
    if request.method == "GET" and "text/html" in request.headers.get("accept", ""):
        raise LoginRequired(request.url.path + (f"?{request.url.query}" if request.url.query else ""))
    raise ApiProblem(401, "Unauthorized", "sign in at /login with the API key", field="cookie")


class LoginRequired(Exception):
    """Raised by require_key for a page; the app answers with a redirect to /login."""

    def __init__(self, target: str) -> None:
        super().__init__(target)
        self.target = target


async def on_login_required(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, LoginRequired)
    return RedirectResponse(f"/login?next={quote(exc.target, safe='')}", status_code=303)


def _safe_next(target: str | None) -> str:
    """Only a path on this site, so the login cannot send anyone elsewhere. Browsers drop tabs and newlines
    from a URL and read a backslash as a slash ("/<tab>/evil.com" is //evil.com, another host), so any control
    character, space or backslash refuses the target, and what is left must be a path: "/" and no "//"."""
    if not target or any(ch <= " " or ch in "\\\x7f" for ch in target):
        return "/"
    parts = urlsplit(target)
    if not target.startswith("/") or target.startswith("//") or parts.scheme or parts.netloc:
        return "/"
    return target


@router.get("/login")
def login_form(request: Request, next: str | None = None, failed: int = 0) -> Response:
    from app.web.rendering import render

    page = {"next": _safe_next(next), "failed": bool(failed), "needed": configured_key(request) is not None}
    return render(request, "login.html", page, title="Sign in", status_code=401 if failed else 200)


@router.post("/login")
def login(request: Request, key: str = Form(max_length=500), next: str = Form(default="/")) -> Response:
    expected = configured_key(request)
    target = _safe_next(next)
    if expected is None:
        return RedirectResponse(target, status_code=303)
    if not hmac.compare_digest(key.encode(), expected.encode()):
        return RedirectResponse(f"/login?failed=1&next={quote(target, safe='')}", status_code=303)
    response = RedirectResponse(target, status_code=303)
    secure = request.url.scheme == "https"
    response.set_cookie(
        COOKIE, issue_session(expected), httponly=True, samesite="strict", secure=secure, max_age=SESSION_DAYS * 86400
    )
    return response


@router.post("/logout")
def logout() -> Response:
    response = RedirectResponse("/login", status_code=303)
    response.delete_cookie(COOKIE)
    return response
