"""The hostile corpus as requests: reads tests/data/hostile/corpus.jsonl and builds each case's body.

Kept apart from the test so the corpus can be replayed by hand (`python -m tests.reliability.hostile URL`).
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

CORPUS = Path(__file__).resolve().parents[1] / "data" / "hostile" / "corpus.jsonl"
OPTIONS = {"time_limit_s": 0.5}


@dataclass(frozen=True)
class Case:
    """One hostile request: the bytes to POST (or an iterator of chunks, sent chunked) and what must come back."""

    id: str
    category: str
    body: bytes | None
    chunks: list[bytes] | None
    headers: dict[str, str] = field(default_factory=dict)
    expect: str | None = None

    def content(self) -> bytes | Iterator[bytes]:
        return iter(self.chunks) if self.chunks is not None else (self.body or b"")


def _compact(value: Any) -> bytes:
    return json.dumps(value, separators=(",", ":")).encode()


def _generated(spec: dict[str, Any]) -> tuple[bytes | None, list[bytes] | None]:
    """Bodies too big for the corpus file, built the same way every time."""
    kind = spec["kind"]
    if kind == "message":
        unit = spec.get("unit", "a")
        text = (unit * (spec["chars"] // len(unit) + 1))[: spec["chars"]]
        return _compact({"message": text, "options": OPTIONS}), None
    if kind == "instance":
        return _compact({"instance": {"format": "tsplib", "text": "x" * spec["chars"]}, "options": OPTIONS}), None
    if kind == "chunked":
        body = _compact({"message": "a" * spec["chars"], "options": OPTIONS})
        return None, [body[i : i + 65536] for i in range(0, len(body), 65536)]
    if kind in ("label", "name"):
        locations = [{"label": "D", "x": 0, "y": 0}, {"label": "A", "x": 3, "y": 4}]
        problem: dict[str, Any] = {"locations": locations, "routes": {"count": 1, "start": "D"}}
        if kind == "label":
            locations[1]["label"] = "A" * spec["chars"]
        else:
            problem["name"] = "N" * spec["chars"]
        return _compact({"problem": problem, "options": OPTIONS}), None
    if kind == "stops":
        same = spec.get("same_label", False)
        locations = [{"label": "S" if same else str(i), "x": i % 997, "y": i // 997} for i in range(spec["count"])]
        start = locations[0]["label"]
        return _compact({"problem": {"locations": locations, "routes": {"count": 1, "start": start}}}), None
    if kind == "nesting":
        depth = spec["depth"]
        if spec["shape"] == "list":
            return ("[" * depth + "]" * depth).encode(), None
        if spec["shape"] == "problem":
            return ('{"problem": ' + '{"a": ' * depth + "1" + "}" * depth + "}").encode(), None
        return ('{"message": "x", "options": ' + '{"o": ' * depth + "{}" + "}" * depth + "}").encode(), None
    raise ValueError(f"unknown generator {kind!r}")


def load_cases(path: Path = CORPUS) -> list[Case]:
    cases = []
    for line in path.read_text(encoding="utf-8").splitlines():
        raw = json.loads(line)
        headers = {"content-type": raw.get("content_type", "application/json"), **raw.get("headers", {})}
        chunks = None
        if "json" in raw:
            body: bytes | None = json.dumps(raw["json"]).encode()
        elif "raw" in raw:
            body = raw["raw"].encode(raw.get("encoding", "utf-8"))
        else:
            body, chunks = _generated(raw["gen"])
        cases.append(Case(raw["id"], raw["category"], body, chunks, headers, raw.get("expect")))
    return cases


def problem_violation(case: Case, status: int, content_type: str, payload: Any) -> str | None:
    """Why a refusal breaks the contract (a 4xx problem+json, with the expected status), or None."""
    if status >= 500:
        return f"server error {status}: {payload!r:.300}"
    if case.expect is not None:
        if case.expect == "4xx" and not 400 <= status < 500:
            return f"expected a 4xx, got {status}"
        if case.expect.isdigit() and status != int(case.expect):
            return f"expected {case.expect}, got {status}: {payload!r:.300}"
    if status == 202:
        return None
    if not 400 <= status < 500:
        return f"unexpected status {status}"
    if not content_type.startswith("application/problem+json"):
        return f"{status} is not problem+json but {content_type!r}"
    if not isinstance(payload, dict) or payload.get("status") != status or not payload.get("detail"):
        return f"{status} problem without status/detail: {payload!r:.300}"
    return None


def main(argv: list[str]) -> int:
    """Replay the corpus against a running server and print each status."""
    import httpx

    with httpx.Client(base_url=argv[0], timeout=60) as client:
        for case in load_cases():
            response = client.post("/api/v1/runs", content=case.content(), headers=case.headers)
            print(case.id, response.status_code, response.text[:120].replace("\n", " "))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
