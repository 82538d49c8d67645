"""A run's notes on its page in Debian's chromium: under the answer, as text, whatever markup the model wrote.

The server here has no worker, so the run stored into its database through the repository (as a worker would
finish it) is never claimed from under the test.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from app.store.db import make_engine, session_factory
from tests.api.conftest import LiveServer, serving
from tests.web.browser import missing
from tests.web.fixtures import XSS, store_finished_run, two_routes

pytestmark = pytest.mark.skipif(missing() is not None, reason=missing() or "")

NOTES = [
    "I took D as the depot (start and end).",
    f'The model\'s own claim, NOT verified mathematically: the routes meet the requirement "{XSS}" (<b>yes</b>).',
]


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    with serving(tmp_path_factory.mktemp("notes") / "rw.db", workers=0) as live:
        yield live


def _stored_run(server: LiveServer, notes: list[str]) -> str:
    engine = make_engine(server.database_url)
    try:
        return store_finished_run(
            session_factory(engine), two_routes("noted run"), [[["A", "B"], ["C", "E"]]], notes=notes
        )
    finally:
        engine.dispose()


def test_the_run_page_shows_the_model_s_notes_as_text(page: Any, server: LiveServer) -> None:
    run_id = _stored_run(server, NOTES)
    page.goto(f"{server.url}/runs/{run_id}")
    notes = page.locator("#run-notes li")
    assert notes.all_text_contents() == NOTES
    assert page.locator("#run-notes li *").count() == 0  # no <b>, <img> or <script> came of the text
    page.locator("#routes-figure svg.main-svg").first.wait_for()  # the page's scripts have run
    assert page.evaluate("window.__xss") is None and page.locator("img[src='x']").count() == 0
    answer, shown = page.locator(".route-list").bounding_box(), page.locator("#run-notes").bounding_box()
    assert answer is not None and shown is not None and shown["y"] > answer["y"]  # under the result
