"""Jinja2 set-up: one environment, autoescaped, with the helpers every template uses."""

from __future__ import annotations

import math
from datetime import datetime
from functools import lru_cache
from typing import Any

from fastapi import Request
from fastapi.templating import Jinja2Templates
from starlette.responses import Response

from app.web import assets
from app.web.security import page_headers, webgl_allowed

templates = Jinja2Templates(directory=str(assets.TEMPLATES_DIR))


@lru_cache(maxsize=256)
def _version(path: str) -> str:
    file = assets.STATIC_DIR / path
    return str(int(file.stat().st_mtime)) if file.is_file() else "0"


def static_url(path: str) -> str:
    """/static/<path> with its modification time, so a changed file is never served stale from cache."""
    return f"/static/{path}?v={_version(path)}"


def number(value: Any, digits: int = 6) -> str:
    """A cost as people read it: up to `digits` significant figures, '—' when there is none."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "—"
    return f"{float(value):.{digits}g}"


def clock(value: Any) -> str:
    """A time on a request's clock as the timeline's hover writes it: whole past 1,000 (VROOM's seconds),
    else 4 significant figures."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "—"
    return str(int(round(float(value)))) if abs(float(value)) >= 1000 else number(value, 4)


def when(value: Any) -> str:
    """An ISO time or datetime as 'YYYY-MM-DD HH:MM UTC'."""
    if value is None:
        return ""
    moment = datetime.fromisoformat(value) if isinstance(value, str) else value
    return moment.strftime("%Y-%m-%d %H:%M UTC")


templates.env.globals.update(static_url=static_url, topojson_url=assets.TOPOJSON_URL)
templates.env.filters.update(number=number, when=when, clock=clock)


def render(request: Request, name: str, page: Any, title: str, status_code: int = 200) -> Response:
    """A page with its context object as `page`, sent with the strict CSP."""
    context = {"page": page, "title": title, "topojson": assets.topojson_available(), "webgl": webgl_allowed()}
    return templates.TemplateResponse(request, name, context, status_code=status_code, headers=page_headers())
