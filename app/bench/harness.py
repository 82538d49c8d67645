"""Run one system on one prepared instance in a subprocess with a hard timeout, and judge its answer.

The subprocess (app.bench.worker) returns routes only; the cost, the feasibility and hence the gap come
from our verifier on the benchmark spec. Wall time is measured twice: inside the worker around the
system's call (model building included, interpreter start and imports not), and around the process.
"""

from __future__ import annotations

import json
import logging
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from app.bench.convention import Prepared
from app.bench.peers.base import SYSTEMS
from app.verify import verify

log = logging.getLogger("app.bench")

REPO_ROOT = Path(__file__).resolve().parents[2]


@dataclass
class RunRecord:
    """One system's run on one instance at one limit and seed, as judged by our verifier."""

    instance: str
    system: str
    limit: float
    seed: int
    status: str  # feasible | infeasible | no answer | timeout | error | unsupported
    cost: float | None = None
    gap: float | None = None  # percent over the best-known cost, feasible answers only
    first_feasible_s: float | None = None
    wall_s: float | None = None  # the system's call, inside the worker
    process_s: float | None = None  # the whole subprocess
    peak_mb: float | None = None  # the worker's peak resident memory plus its children's (app.bench.worker)
    load: float | None = None  # the 1-minute load average just before the run
    measured: str = ""  # when, if not by the run writing the report (app.bench.carried)
    message: str = ""
    notes: dict[str, Any] = field(default_factory=dict)
    routes: list[list[str]] = field(default_factory=list)  # as answered (not in the report; tests re-verify)


def gap_percent(cost: float, bks: float) -> float:
    return 100.0 * (cost - bks) / bks


def run_system(prepared: Prepared, spec_path: Path, system: str, limit: float, seed: int, slack: float) -> RunRecord:
    """Start the worker, wait at most limit + slack, then verify whatever it answered."""
    name = prepared.instance.name
    record = RunRecord(instance=name, system=system, limit=limit, seed=seed, status="error")
    with tempfile.TemporaryDirectory(prefix="rw-bench-") as tmp:
        out = Path(tmp) / "answer.json"
        err_path = Path(tmp) / "stderr.txt"
        module = SYSTEMS[system].module
        cmd = [sys.executable, "-m", "app.bench.worker", module, str(spec_path), repr(limit), str(seed), str(out)]
        # the worker's import path, not a setting of ours: it must find this checkout's app/ first
        path = os.pathsep.join(filter(None, [str(REPO_ROOT), os.environ.get("PYTHONPATH")]))
        env = {**os.environ, "PYTHONPATH": path}
        record.load = os.getloadavg()[0]
        started = time.perf_counter()
        with err_path.open("w") as err:
            proc = subprocess.Popen(
                cmd, cwd=REPO_ROOT, env=env, stdout=subprocess.DEVNULL, stderr=err, start_new_session=True
            )
            try:
                proc.wait(timeout=limit + slack)
            except BaseException as exc:  # the timeout, or Ctrl-C: the worker has its own session, so kill it
                _kill_group(proc)
                if not isinstance(exc, subprocess.TimeoutExpired):
                    raise
                record.status = "timeout"
                record.process_s = time.perf_counter() - started
                record.message = f"no answer within {limit + slack:g} s (limit {limit:g} + slack {slack:g}); killed"
                return record
        record.process_s = time.perf_counter() - started
        if not out.is_file():
            tail = err_path.read_text()[-400:].strip()
            record.message = f"worker exited with {proc.returncode} and no answer: {tail}"
            return record
        payload = json.loads(out.read_text())
    if payload["status"] != "answered":
        record.status = payload["status"]
        record.message = payload.get("error", "")
        return record
    return _judge(prepared, record, payload)


def _judge(prepared: Prepared, record: RunRecord, payload: dict[str, Any]) -> RunRecord:
    """Our verifier's cost and feasibility for the routes; the system's own claims stay in the notes."""
    record.routes = payload["routes"]
    verdict = verify(prepared.compiled, record.routes)
    record.cost = verdict.cost
    record.wall_s = payload["wall_s"]
    record.notes = payload.get("notes", {})
    record.peak_mb = payload.get("peak_mb")
    if not any(payload["routes"]) and prepared.compiled.stops:
        record.status = "no answer"
        record.message = "no routes returned; " + ", ".join(f"{k}={v}" for k, v in record.notes.items())
    elif verdict.feasible:
        record.status = "feasible"
        record.gap = gap_percent(verdict.cost, prepared.instance.bks)
        record.first_feasible_s = payload.get("first_feasible_s")
    else:
        record.status = "infeasible"
        shown = "; ".join(verdict.messages()[:2])
        record.message = f"{len(verdict.violations)} violations: {shown}"
    return record


def _kill_group(proc: subprocess.Popen[bytes]) -> None:
    """Kill the worker and anything it started (it leads its own session)."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()
