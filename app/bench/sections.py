"""One `## ` section of docs/benchmarks.md read or rewritten in place: each bench command owns its section,
and `bench solvers` (which rewrites the whole file) keeps the others'."""

from __future__ import annotations

import re
from pathlib import Path


def _pattern(heading: str) -> re.Pattern[str]:
    return re.compile(rf"^{re.escape(heading)}\n.*?(?=^## |\Z)", re.MULTILINE | re.DOTALL)


def read_section(path: Path, heading: str) -> str | None:
    """The section under `heading` in `path` (up to the next '## ' heading), if it has one."""
    if not path.exists():
        return None
    found = _pattern(heading).search(path.read_text(encoding="utf-8"))
    return found.group(0).rstrip("\n") if found else None


def write_section(path: Path, heading: str, section: str) -> None:
    """Replace the section under `heading` in `path`, or append it; the rest stays as is."""
    text = path.read_text(encoding="utf-8") if path.exists() else "# Benchmarks\n"
    pattern = _pattern(heading)
    if pattern.search(text):
        text = pattern.sub(lambda _: section.rstrip("\n") + "\n\n", text, count=1)
    else:
        text = text.rstrip("\n") + "\n\n" + section
    path.write_text(text.rstrip("\n") + "\n", encoding="utf-8")
