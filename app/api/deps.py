"""What routes need from the app: the session factory, set up once by the app factory."""

from __future__ import annotations

from fastapi import Request
from sqlalchemy.orm import Session, sessionmaker

Sessions = sessionmaker[Session]


def sessions_of(request: Request) -> Sessions:
    return request.app.state.sessions  # type: ignore[no-any-return]
