"""The fleet timeline's screenshot for docs/fleets.md: two vans with lunch (tests/web/fleet_problem.py).

`python -m tests.web.fleet_screenshot [OUT_DIR]` starts its own server on loopback over a throw-away SQLite
file, solves the day through the API, opens its run page in Debian's chromium with the network closed but
for the server, hovers over a service bar and saves OUT_DIR/fleet.png (default docs/screenshots).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import httpx

from tests.api.conftest import LiveServer, wait_for
from tests.web.browser import ARGS, CHROMIUM, NetworkGuard, missing
from tests.web.fleet_problem import two_vans_with_lunch


def take(out: Path) -> Path:
    from playwright.sync_api import sync_playwright

    out.mkdir(parents=True, exist_ok=True)
    path = out / "fleet.png"
    with tempfile.TemporaryDirectory() as folder, sync_playwright() as playwright:
        server = LiveServer(database_url=f"sqlite:///{Path(folder) / 'shots.db'}")
        server.start()
        try:
            with httpx.Client(base_url=server.url, timeout=60) as client:
                created = client.post(
                    "/api/v1/runs", json={"problem": two_vans_with_lunch(), "options": {"time_limit_s": 2}}
                )
                run_id = wait_for(client, created.json()["id"])["id"]
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            try:
                guard = NetworkGuard(server.url)
                context = browser.new_context(viewport={"width": 1100, "height": 900}, device_scale_factor=1)
                context.route("**/*", guard.handle)
                page = context.new_page()
                page.goto(f"{server.url}/runs/{run_id}")
                figure = page.locator("#timeline-figure")
                figure.locator(".barlayer .point").first.wait_for()
                days = page.locator("#fleet-days")
                days.scroll_into_view_if_needed()
                bar = figure.locator(".barlayer .trace").nth(2).locator(".point path").last  # a service
                box = bar.bounding_box()
                assert box is not None
                page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
                figure.locator(".hoverlayer .hovertext").first.wait_for()
                page.wait_for_timeout(300)
                days.screenshot(path=str(path))
                if guard.blocked:
                    raise SystemExit(f"the page asked for outside addresses: {guard.blocked}")
            finally:
                browser.close()
        finally:
            server.stop()
    return path


def main(argv: list[str]) -> int:
    reason = missing()
    if reason:
        print(f"cannot take the screenshot: {reason}", file=sys.stderr)
        return 1
    print(take(Path(argv[0]) if argv else Path("docs/screenshots")))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
