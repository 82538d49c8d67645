"""Screenshots for the README: the chat with an answer, the history and a run's detail, desktop and phone.

`python -m tests.web.screenshots [OUT_DIR]` (the Makefile's `screenshots` target) starts its own server on
loopback over a throw-away SQLite file, asks it a few things the way a person would, and saves PNGs to
OUT_DIR (default docs/screenshots). The browser is Debian's chromium; no request leaves the machine.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path
from typing import Any

import httpx

from tests.api.conftest import LiveServer, wait_for
from tests.web.browser import ARGS, CHROMIUM, NetworkGuard, missing
from tests.web.fixtures import geo_trip, two_routes

REQUEST = (
    "Two vans leave the depot D at (0,0). Visit A (3,4), B (6,0), C (-2,5), E (-4,-1), F (2,-3) and G (7,5). "
    "No van may drive more than 30."
)


def _ask(page: Any) -> None:
    """One request through the chat, in words."""
    page.fill("#time-limit", "3")
    page.fill("#message", REQUEST)
    page.keyboard.press("Enter")
    page.locator(".run-card .answer, .run-card .question").last.wait_for(timeout=60_000)
    page.locator(".run-card").last.locator("svg.main-svg").first.wait_for()
    page.wait_for_timeout(800)
    page.locator("#messages").evaluate("m => { m.scrollTop = m.scrollHeight; }")


def take(out: Path) -> list[Path]:
    from playwright.sync_api import sync_playwright

    out.mkdir(parents=True, exist_ok=True)
    saved: list[Path] = []
    with tempfile.TemporaryDirectory() as folder, sync_playwright() as playwright:
        server = LiveServer(database_url=f"sqlite:///{Path(folder) / 'shots.db'}")
        server.start()
        with httpx.Client(base_url=server.url, timeout=30) as client:
            for problem in (geo_trip(), two_routes("Two vans from the depot, at most 40 each, capacity 5")):
                created = client.post("/api/v1/runs", json={"problem": problem, "options": {"time_limit_s": 2}})
                wait_for(client, created.json()["id"])
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        try:
            guard = NetworkGuard(server.url)
            context = browser.new_context(viewport={"width": 1280, "height": 1000}, device_scale_factor=1)
            context.route("**/*", guard.handle)
            page = context.new_page()
            page.goto(server.url + "/")
            _ask(page)
            saved.append(_shot(page, out / "chat.png"))
            run_link = page.locator(".run-card .details-link").last.get_attribute("href")
            page.goto(server.url + "/runs")
            saved.append(_shot(page, out / "history.png"))
            page.goto(server.url + str(run_link))
            page.locator("#routes-figure svg.main-svg").first.wait_for()
            page.locator("#history-figure svg.main-svg").first.wait_for()
            page.wait_for_timeout(500)
            saved.append(_shot(page, out / "run.png", full=True))
            phone = browser.new_context(viewport={"width": 390, "height": 844}, device_scale_factor=1)
            phone.route("**/*", guard.handle)
            small = phone.new_page()
            small.goto(page.url.replace(str(run_link), "/"))
            small.locator("#conversation-list a").first.click()
            small.locator(".run-card svg.main-svg").first.wait_for()
            small.wait_for_timeout(500)
            saved.append(_shot(small, out / "chat-phone.png"))
            if guard.blocked:
                raise SystemExit(f"pages asked for outside addresses: {guard.blocked}")
        finally:
            browser.close()
            server.stop()
    return saved


def _shot(page: Any, path: Path, full: bool = False) -> Path:
    page.screenshot(path=str(path), full_page=full)
    return path


def main(argv: list[str]) -> int:
    reason = missing()
    if reason:
        print(f"cannot take screenshots: {reason}", file=sys.stderr)
        return 1
    for path in take(Path(argv[0]) if argv else Path("docs/screenshots")):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
