"""The browser UI: chat, history and run-detail pages, their static files and a few page-support routes.

`install_web(app)` is the one entry point; app.main calls it after the JSON API is mounted.
"""

from app.web.pages import install_web

__all__ = ["install_web"]
