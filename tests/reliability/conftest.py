"""Processes for the reliability tests: start `python -m ...` with the given env, always reaped."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]


def spawn(args: list[str], log: Path, **env: str) -> subprocess.Popen[bytes]:
    """A child Python process in the repo root, its stderr appended to `log`."""
    with log.open("ab") as err:
        return subprocess.Popen(
            [sys.executable, *args], cwd=REPO_ROOT, env={**os.environ, **env}, stdout=subprocess.DEVNULL, stderr=err
        )


def reap(process: subprocess.Popen[bytes], timeout_s: float = 15.0) -> int:
    """Wait for a process (killing it after `timeout_s`); its exit code."""
    try:
        return process.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        process.kill()
        return process.wait()
