"""Every file and folder docs/architecture.md names exists, so the map cannot drift from the tree unseen.

A name in backticks with a slash is a path from the repository's root (`app/store/`); a bare file name
(`dp.py`) is in the folder of the last path named before it on the same line, as the table writes them
(`app/solve/exact/` | ... (`dp.py`) and (`routes.py`)).
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "architecture.md"
FILE = re.compile(r"^[\w.-]+\.(py|c|md|json|jsonl|toml|html|js|css|ini|yml)$")


def named_paths(text: str) -> list[str]:
    """The repository paths a markdown text names, in order (bare names resolved as said above)."""
    found: list[str] = []
    for line in text.splitlines():
        folder: str | None = None
        for name in re.findall(r"`([^`\s]+)`", line):
            if "/" in name and re.match(r"^(app|tests|docs|templates|static|migrations)/", name):
                found.append(name)
                folder = name if name.endswith("/") else name.rsplit("/", 1)[0] + "/"
            elif FILE.match(name):
                found.append(f"{folder}{name}" if folder is not None else name)
    return found


def test_every_path_the_architecture_names_exists() -> None:
    names = named_paths(DOC.read_text(encoding="utf-8"))
    assert len(names) > 40 and "app/verify/verifier.py" in names  # the walk reads the table
    assert [name for name in names if not (ROOT / name).exists()] == []


def test_bare_names_are_read_in_the_folder_named_before_them() -> None:
    line = "| `app/solve/exact/` | the DP (`dp.py`), `x.c`; `app/eval/generated.py`, `generalisation.py` |"
    assert named_paths(line) == [
        "app/solve/exact/",
        "app/solve/exact/dp.py",
        "app/solve/exact/x.c",
        "app/eval/generated.py",
        "app/eval/generalisation.py",
    ]
