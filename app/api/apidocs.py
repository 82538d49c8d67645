"""/docs: Swagger UI for the JSON API, from the installed swagger-ui-py package, behind the API key.

FastAPI's own /docs loads Swagger UI from a CDN, without integrity, and stays open when a key is set. Here
its files come from this server, its start-up script is a static file (no inline script, so the pages' CSP
holds), and the page needs the login cookie when a key is configured; /openapi.json is behind the key too
(app.api.guards.ApiKey). The page itself is drawn by the pages' renderer (app/web), which the app factory
hands to `install_api_docs`, so the API never imports the pages.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib.resources import files

from fastapi import APIRouter, Depends, FastAPI, Request
from fastapi.responses import Response
from fastapi.staticfiles import StaticFiles

from app.api.auth import require_key

ASSETS_URL = "/docs/assets"
# swagger-ui-py ships Swagger UI 5 (FastAPI writes OpenAPI 3.1, which Swagger UI 4 cannot draw); only its
# static files are used, not its framework glue
ASSETS_DIR = files("swagger_ui") / "static"

DocsPage = Callable[[Request, str], Response]  # (the request, where Swagger UI's files are) -> the page


def install_api_docs(app: FastAPI, page: DocsPage) -> None:
    """GET /docs (the cookie required when a key is set) answered by `page`, and Swagger UI's files."""
    router = APIRouter(include_in_schema=False)

    @router.get("/docs", dependencies=[Depends(require_key)])
    def api_docs(request: Request) -> Response:
        return page(request, ASSETS_URL)

    app.include_router(router)
    app.mount(ASSETS_URL, StaticFiles(directory=str(ASSETS_DIR)), name="swagger-ui")
