"""The history page's query: newest first, filtered by status, template, date and request text.

Every filter is the store's (one query a page, whatever the filter); dates are UTC days, inclusive.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import UTC, date, datetime, time, timedelta
from typing import Any

from app.api.deps import Sessions
from app.result import RunStatus
from app.store import repository as repo


@dataclass(frozen=True)
class HistoryQuery:
    """What the filter form asks for; every field optional."""

    status: RunStatus | None = None
    template: str | None = None
    since: date | None = None
    until: date | None = None
    q: str | None = None
    cursor: str | None = None
    limit: int = 25

    @classmethod
    def from_params(cls, params: dict[str, str]) -> HistoryQuery:
        """Read the query string, ignoring values that do not parse (the form shows them cleared)."""
        status = params.get("status") or ""
        return cls(
            status=RunStatus(status) if status in tuple(RunStatus) else None,
            template=(params.get("template") or "").strip() or None,
            since=_day(params.get("since")),
            until=_day(params.get("until")),
            q=(params.get("q") or "").strip()[:200] or None,
            cursor=params.get("cursor") or None,
            limit=_limit(params.get("limit")),
        )

    def params(self, **changes: Any) -> dict[str, str]:
        """The query string for this filter (with changes), for pagination links."""
        values = {
            "status": self.status,
            "template": self.template,
            "since": self.since.isoformat() if self.since else None,
            "until": self.until.isoformat() if self.until else None,
            "q": self.q,
            "limit": str(self.limit) if self.limit != 25 else None,
            **changes,
        }
        return {k: v for k, v in values.items() if v}


def _day(value: str | None) -> date | None:
    try:
        return date.fromisoformat(value) if value else None
    except ValueError:
        return None


def _limit(value: str | None) -> int:
    try:
        return max(1, min(100, int(value))) if value else 25
    except ValueError:
        return 25


@dataclass(frozen=True)
class HistoryRow:
    """One line of the history table."""

    id: str
    request: str
    template: str | None
    pathway: str | None
    stops: int | None
    best_cost: float | None
    status: RunStatus
    created_at: datetime
    elapsed_s: float


def _row(run: repo.RunRecord) -> HistoryRow:
    problem = run.problem or {}
    locations = problem.get("locations") or []
    return HistoryRow(
        id=run.id,
        request=(run.request_text or "").strip() or "(no request text)",
        template=run.template,
        pathway=run.pathway,
        stops=len(locations) - len(_depots(problem)) if locations else None,
        best_cost=run.best_cost,
        status=run.status,
        created_at=run.created_at,
        elapsed_s=run.elapsed_s,
    )


def _depots(problem: dict[str, Any]) -> set[str]:
    routes = problem.get("routes") or {}
    ends = routes.get("each") or [{"start": routes.get("start"), "end": routes.get("end")}]
    return {label for e in ends for label in (e.get("start"), e.get("end")) if label}


def history_page(sessions: Sessions, query: HistoryQuery) -> tuple[list[HistoryRow], str | None]:
    """One page of rows and the cursor of the next page (None when there is none); a cursor that is not
    ours starts from the newest."""
    filters: dict[str, Any] = {
        "status": query.status,
        "search": query.q,
        "template": query.template,
        "since": datetime.combine(query.since, time(), UTC) if query.since else None,
        "before": datetime.combine(query.until + timedelta(days=1), time(), UTC) if query.until else None,
    }
    try:
        runs, cursor = repo.list_runs(sessions, cursor=query.cursor, limit=query.limit, **filters)
    except ValueError:
        runs, cursor = repo.list_runs(sessions, cursor=None, limit=query.limit, **filters)
    return [_row(run) for run in runs], cursor
