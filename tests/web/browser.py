"""Debian's chromium driven by Playwright, with every request that is not for the server aborted and kept.

Never downloads a browser: the tests skip, saying why, when /usr/bin/chromium or playwright is missing.
"""

from __future__ import annotations

import importlib.util
import shutil
from dataclasses import dataclass, field
from typing import Any
from urllib.parse import urlsplit

CHROMIUM = "/usr/bin/chromium"
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def missing() -> str | None:
    """Why the browser tests cannot run here, or None when they can."""
    if importlib.util.find_spec("playwright") is None:
        return "playwright is not installed (pip install playwright; the browser is Debian's chromium)"
    if shutil.which(CHROMIUM) is None:
        return f"{CHROMIUM} is missing (apt-get install chromium)"
    return None


@dataclass
class NetworkGuard:
    """Routes every request of a browser context: the server's own origin passes, anything else is aborted
    and remembered, so a test can assert that a page asked for nothing outside."""

    origin: str
    blocked: list[str] = field(default_factory=list)
    seen: list[str] = field(default_factory=list)

    def handle(self, route: Any) -> None:
        url = route.request.url
        self.seen.append(url)
        parts = urlsplit(url)
        if f"{parts.scheme}://{parts.netloc}" == self.origin:
            route.continue_()
        else:
            self.blocked.append(url)
            route.abort()


def csp_listener_script() -> str:
    """Recorded before any page script runs: every CSP violation the page reports, by directive."""
    return (
        "window.__csp = [];"
        "document.addEventListener('securitypolicyviolation', function (e) {"
        " window.__csp.push({directive: e.effectiveDirective, source: e.sourceFile, sample: e.sample}); });"
    )
