"""A real server on loopback: `python -m app serve` in a subprocess over a real SQLite file."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


@dataclass
class LiveServer:
    """One `python -m app serve` process; `restart()` stops it and starts it again on the same database."""

    database_url: str
    workers: int = 1
    env: dict[str, str] | None = None
    process: subprocess.Popen[bytes] | None = None
    port: int = 0

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self) -> None:
        self.port = _free_port()
        env = {**os.environ, "ROUTEWRIGHT_DATABASE_URL": self.database_url, **(self.env or {})}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "app", "serve", "--port", str(self.port), "--workers", str(self.workers)],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            try:
                if httpx.get(f"{self.url}/healthz", timeout=1).status_code == 200:
                    return
            except httpx.HTTPError:
                time.sleep(0.1)
        raise RuntimeError("server did not start within 30 s")

    def stop(self) -> None:
        if self.process is not None:
            self.process.terminate()
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
            self.process = None

    def restart(self) -> None:
        self.stop()
        self.start()


@contextmanager
def serving(database: Path, env: dict[str, str] | None = None, workers: int = 1) -> Iterator[LiveServer]:
    """A started server over the SQLite file `database`, with these settings, stopped afterwards."""
    server = LiveServer(database_url=f"sqlite:///{database}", env=env, workers=workers)
    server.start()
    try:
        yield server
    finally:
        server.stop()


@pytest.fixture
def live_server(tmp_path: Path) -> Iterator[LiveServer]:
    with serving(tmp_path / "routewright.db") as server:
        yield server


def wait_for(client: httpx.Client, run_id: str, timeout: float = 60.0) -> dict:
    """Poll a run until it leaves queued/running."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        document = client.get(f"/api/v1/runs/{run_id}").json()
        if document["status"] not in ("queued", "running"):
            return document
        time.sleep(0.1)
    raise AssertionError(f"run {run_id} still {document['status']} after {timeout} s")
