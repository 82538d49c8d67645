"""When ROUTEWRIGHT_API_KEY is set, the pages ask for it once and keep a session token in a cookie.

Without a key nothing changes. With one, every page, download and page-support route needs the cookie that
/login sets (HttpOnly, SameSite=Strict, so other sites can neither read it nor send it: no CSRF; Secure when
the request came over TLS, as a trusted proxy reports it). The token, its check and the `require_key`
dependency are the API's (app/api/auth.py), which the API guard shares; here are the login form and the
redirect to it.
"""

from __future__ import annotations

import hmac
from urllib.parse import quote, urlsplit

from fastapi import APIRouter, Form, Request
from fastapi.responses import RedirectResponse, Response

from app.api.auth import COOKIE, SESSION_DAYS, LoginRequired, configured_key, issue_session

router = APIRouter(include_in_schema=False)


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
