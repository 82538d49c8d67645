"""Where the instance fixtures live, and small helpers the instance tests share."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.problem.instances import InstanceError, parse_instance

DATA = Path(__file__).resolve().parents[1] / "data"
SHARED = Path(__file__).resolve().parents[2] / ".." / "shared" / "benchmarks"


def data(name: str) -> str:
    return (DATA / name).read_text()


def shared_dir(kind: str) -> Path:
    """A folder of the shared benchmarks, or skip: the repo may be checked out without ../shared."""
    folder = SHARED / kind
    if not folder.is_dir():
        pytest.skip(f"shared benchmarks not found at {SHARED.resolve()} (they live outside the repo)")
    return folder


def optima(text: str) -> dict[str, int]:
    """TSPLIB solutions list `name : length` (some lines add a note such as '(CEIL_2D)')."""
    found = {}
    for line in text.splitlines():
        if ":" in line:
            name, value = line.split(":", 1)
            found[name.strip()] = int(value.split()[0])
    return found


def read_error(fmt: str, text: str) -> InstanceError:
    with pytest.raises(InstanceError) as caught:
        parse_instance(fmt, text)  # type: ignore[arg-type]
    return caught.value
