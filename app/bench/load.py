"""`python -m app bench load`: POST /api/v1/runs and GET /api/v1/runs/{id} at a fixed rate against a running
server, with latency percentiles and errors written to a 'Load' section of docs/benchmarks.md.

Open loop: request i is sent at start + i / rate whatever earlier requests are doing (a pool of threads
sends them), so a slow server shows up as latency and errors rather than as a lower request rate. POSTs and
GETs alternate; each GET reads a run an earlier POST created.
"""

from __future__ import annotations

import argparse
import math
import platform
import random
import sys
import threading
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

import httpx

from app.bench import sections

REPO_ROOT = Path(__file__).resolve().parents[2]
SECTION = "## Load"


@dataclass
class Sample:
    kind: str  # "POST" or "GET"
    latency_s: float
    status: int  # 0 for a transport error
    late_s: float  # how far behind its schedule the request went out


@dataclass
class Results:
    url: str
    rate: float
    duration_s: float
    samples: list[Sample] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def add(self, sample: Sample) -> None:
        with self.lock:
            self.samples.append(sample)


def percentile(values: Sequence[float], q: float) -> float:
    """The q-th percentile (0-100), nearest rank: a latency some request actually had."""
    if not values:
        return math.nan
    ordered = sorted(values)
    return ordered[max(0, math.ceil(q / 100 * len(ordered)) - 1)]


def _body(rng: random.Random) -> dict[str, object]:
    stops = [{"label": f"S{i}", "x": rng.randint(0, 100), "y": rng.randint(0, 100)} for i in range(6)]
    problem = {"locations": [{"label": "D", "x": 50, "y": 50}, *stops], "routes": {"count": 1, "start": "D"}}
    return {"problem": problem, "options": {"time_limit_s": 0.5}}


def run_load(url: str, duration_s: float, rate: float, api_key: str | None = None, seed: int = 1) -> Results:
    """Send alternating POSTs and GETs at `rate` requests a second for `duration_s`; every sample."""
    results = Results(url, rate, duration_s)
    headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
    created: list[str] = []
    rng = random.Random(seed)
    limits = httpx.Limits(max_connections=64, max_keepalive_connections=64)
    with (
        httpx.Client(base_url=url, headers=headers, timeout=30.0, limits=limits) as client,
        ThreadPoolExecutor(max_workers=64) as pool,
    ):
        first = client.post("/api/v1/runs", json=_body(rng))  # a run for the first GET, and a connection check
        first.raise_for_status()
        created.append(first.json()["id"])

        def send(kind: str, due: float, body: dict[str, object] | None, run_id: str | None) -> None:
            started = time.perf_counter()
            try:
                if kind == "POST":
                    response = client.post("/api/v1/runs", json=body)
                    if response.status_code == 202:
                        created.append(response.json()["id"])
                else:
                    response = client.get(f"/api/v1/runs/{run_id}")
                status = response.status_code
            except httpx.HTTPError:
                status = 0
            results.add(Sample(kind, time.perf_counter() - started, status, started - due))

        start = time.perf_counter() + 0.1
        total = int(duration_s * rate)
        for i in range(total):
            due = start + i / rate
            time.sleep(max(0.0, due - time.perf_counter()))
            if i % 2 == 0:
                pool.submit(send, "POST", due, _body(rng), None)
            else:
                pool.submit(send, "GET", due, None, rng.choice(created[-50:]))
    return results


def summary_rows(results: Results) -> list[tuple[str, int, int, float, float, float, float]]:
    """(kind, requests, errors, p50, p90, p99, max) in milliseconds, per kind and for all requests."""
    rows = []
    for kind in ("POST", "GET", "all"):
        picked = [s for s in results.samples if kind in ("all", s.kind)]
        ok = {"POST": (202,), "GET": (200,)}
        errors = sum(1 for s in picked if s.status not in ok[s.kind])
        ms = [s.latency_s * 1000 for s in picked]
        rows.append(
            (
                kind,
                len(picked),
                errors,
                percentile(ms, 50),
                percentile(ms, 90),
                percentile(ms, 99),
                max(ms, default=math.nan),
            )
        )
    return rows


def render(results: Results, notes: str = "") -> str:
    """The 'Load' section in Markdown."""
    statuses: dict[int, int] = {}
    for s in results.samples:
        statuses[s.status] = statuses.get(s.status, 0) + 1
    late = percentile([s.late_s * 1000 for s in results.samples], 99)
    lines = [
        SECTION,
        "",
        f"`python -m app bench load --url {results.url} --duration {results.duration_s:g} --rate {results.rate:g}`"
        f" on {datetime.now(UTC):%Y-%m-%d %H:%M} UTC, {platform.python_implementation()} {platform.python_version()}"
        f" on {platform.machine()}: POST /api/v1/runs and GET /api/v1/runs/{{id}} alternating, "
        f"{results.rate:g} requests a second in all, sent open-loop from a second process over loopback.",
        "",
        "| request | count | errors | p50 ms | p90 ms | p99 ms | max ms |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for kind, count, errors, p50, p90, p99, worst in summary_rows(results):
        lines.append(f"| {kind} | {count} | {errors} | {p50:.1f} | {p90:.1f} | {p99:.1f} | {worst:.1f} |")
    codes = ", ".join(f"{code or 'transport error'}: {n}" for code, n in sorted(statuses.items()))
    lines += ["", f"Status codes: {codes}. p99 send delay behind schedule: {late:.1f} ms."]
    if notes:
        lines += ["", notes]
    return "\n".join(lines) + "\n"


def read_section(path: Path) -> str | None:
    """This command's section of `path` (`bench solvers` rewrites the file and keeps it)."""
    return sections.read_section(path, SECTION)


def write_section(path: Path, section: str) -> None:
    """Replace this command's section of `path`, or append it."""
    sections.write_section(path, SECTION, section)


def main(argv: Sequence[str]) -> int:
    """Entry point; argv is what follows `python -m app bench load`."""
    parser = argparse.ArgumentParser(prog="python -m app bench load", description=__doc__.splitlines()[0])
    parser.add_argument("--url", required=True, help="the running server, e.g. http://127.0.0.1:8000")
    parser.add_argument("--duration", type=float, default=60.0, help="seconds of load (default 60)")
    parser.add_argument("--rate", type=float, default=20.0, help="requests a second, POST and GET together")
    parser.add_argument("--api-key", default=None, help="sent as 'Authorization: Bearer <key>'")
    parser.add_argument("--out", type=Path, default=REPO_ROOT / "docs" / "benchmarks.md")
    parser.add_argument("--note", default="", help="a line to add under the table (e.g. the server's settings)")
    parser.add_argument("--no-write", action="store_true", help="print the section only")
    args = parser.parse_args(list(argv))
    if args.rate <= 0 or args.duration <= 0:
        parser.error("--rate and --duration must be positive")
    try:
        results = run_load(args.url.rstrip("/"), args.duration, args.rate, args.api_key)
    except httpx.HTTPError as exc:
        print(f"error: {args.url}: {exc}", file=sys.stderr)
        return 2
    section = render(results, args.note)
    print(section)
    if not args.no_write:
        write_section(args.out, section)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
