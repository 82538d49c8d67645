"""The evaluation's input: cases from a JSONL file, and the user's turns of one case.

Each line is {"id", "text"} or {"id", "turns": [...]} (other fields are ignored). The harness and the
ablation both read cases through here, so neither imports the other.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any


def read_cases(path: Path) -> Iterator[dict[str, Any]]:
    """Case objects from a JSONL file; unreadable lines become cases with an empty text."""
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            case = json.loads(line)
        except ValueError:
            case = {"id": f"line-{number}", "text": ""}
        yield case if isinstance(case, dict) else {"id": f"line-{number}", "text": ""}


def turns_of(case: dict[str, Any]) -> list[str]:
    """The user's messages, oldest first."""
    turns = case.get("turns")
    if isinstance(turns, list) and turns:
        return [t if isinstance(t, str) else "" for t in turns]
    text = case.get("text")
    return [text if isinstance(text, str) else ""]
