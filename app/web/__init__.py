"""The browser UI: chat, history and run-detail pages, their static files and a few page-support routes.

`install_web(app)` is the one entry point; app.main calls it after the JSON API is mounted, and hands
`api_docs_page` to app.api.apidocs to draw /docs.
"""

from app.web.pages import api_docs_page, install_web

__all__ = ["api_docs_page", "install_web"]
