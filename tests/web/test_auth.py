"""With an API key configured, the pages ask for it once (a cookie); without one they are open."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from app.api.auth import COOKIE
from app.config import Settings
from app.main import create_app
from app.store.db import migrate
from tests.loopback import LOOPBACK
from tests.web.conftest import TestClient

HTML = {"accept": "text/html"}


@pytest.fixture
def keyed(tmp_path: Path) -> Iterator[TestClient]:
    url = f"sqlite:///{tmp_path / 'keyed.db'}"
    migrate(url)
    with TestClient(create_app(Settings(database_url=url, api_key="s3cret"), workers=0), base_url=LOOPBACK) as client:
        yield client


def test_pages_redirect_to_login_and_data_routes_refuse(keyed: TestClient) -> None:
    response = keyed.get("/runs?q=x", headers=HTML, follow_redirects=False)
    assert response.status_code == 303 and response.headers["location"] == "/login?next=%2Fruns%3Fq%3Dx"
    assert keyed.get("/runs/abc/view.json").status_code == 401
    assert keyed.get("/runs/abc/download.csv").status_code == 401
    assert keyed.get("/vendor/plotly.css").status_code == 200  # assets hold no data
    form = keyed.get("/login?next=/runs")
    assert form.status_code == 200 and 'name="key"' in form.text
    assert form.headers["content-security-policy"].startswith("default-src 'none'")


def test_the_right_key_signs_in_and_the_wrong_one_does_not(keyed: TestClient) -> None:
    wrong = keyed.post("/login", data={"key": "nope", "next": "/runs"}, follow_redirects=False)
    assert wrong.status_code == 303 and "failed=1" in wrong.headers["location"]
    assert COOKIE not in keyed.cookies
    right = keyed.post("/login", data={"key": "s3cret", "next": "//elsewhere.example/x"}, follow_redirects=False)
    assert right.status_code == 303 and right.headers["location"] == "/"
    cookie = right.headers["set-cookie"].lower()
    assert "httponly" in cookie and "samesite=strict" in cookie
    assert keyed.get("/runs", headers=HTML).status_code == 200


def test_without_a_key_the_pages_are_open(web: tuple[TestClient, object]) -> None:
    client, _ = web
    assert client.get("/runs", headers=HTML).status_code == 200
    assert (
        client.post("/login", data={"key": "x", "next": "/runs"}, follow_redirects=False).headers["location"] == "/runs"
    )
