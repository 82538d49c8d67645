"""/docs: Swagger UI for the JSON API, from the installed swagger-ui-py package, behind the API key.

FastAPI's own /docs loads Swagger UI from a CDN, without integrity, and stays open when a key is set. Here
its files come from this server, its start-up script is a static file (no inline script, so the pages' CSP
holds), and the page needs the login cookie when a key is configured; /openapi.json is behind the key too
(app.api.guards.ApiKey).
"""

from __future__ import annotations

from importlib.resources import files

from fastapi import APIRouter, Depends, FastAPI, Request
from fastapi.responses import Response
from fastapi.staticfiles import StaticFiles

from app.web.auth import require_key

ASSETS_URL = "/docs/assets"
# swagger-ui-py ships Swagger UI 5 (FastAPI writes OpenAPI 3.1, which Swagger UI 4 cannot draw); only its
# static files are used, not its framework glue
ASSETS_DIR = files("swagger_ui") / "static"

router = APIRouter(include_in_schema=False)


@router.get("/docs", dependencies=[Depends(require_key)])
def api_docs(request: Request) -> Response:
    from app.web.rendering import render

    return render(request, "apidocs.html", {"assets": ASSETS_URL}, title="API")


def install_api_docs(app: FastAPI) -> None:
    app.include_router(router)
    app.mount(ASSETS_URL, StaticFiles(directory=str(ASSETS_DIR)), name="swagger-ui")
