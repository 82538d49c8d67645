"""One system on one spec, in its own process: `python -m app.bench.worker MODULE SPEC LIMIT SEED OUT`.

MODULE is the runner's module, or `module:function` (the harness resolves system names to these, so
tests can add systems).

The harness starts this with a hard timeout, so a peer that hangs or crashes costs one row, not the
benchmark. The answer goes to the OUT file as JSON (stdout is left to the solvers' own chatter).
"""

from __future__ import annotations

import json
import resource
import sys
import time
import traceback
from pathlib import Path

from app.bench.peers.base import load_runner
from app.bench.problem import Unsupported
from app.problem.spec import ProblemSpec


def main(argv: list[str]) -> int:
    module, spec_path, limit, seed, out = argv
    spec = ProblemSpec.model_validate_json(Path(spec_path).read_text())
    runner = load_runner(module)
    started = time.perf_counter()
    try:
        answer = runner(spec, float(limit), int(seed))
    except Unsupported as exc:
        _write(out, {"status": "unsupported", "error": str(exc)})
        return 0
    except Exception as exc:  # noqa: BLE001 - any peer failure is one row of the report
        _write(out, {"status": "error", "error": f"{type(exc).__name__}: {exc}", "trace": traceback.format_exc()})
        return 1
    wall = answer.solve_s if answer.solve_s is not None else time.perf_counter() - started
    _write(
        out,
        {
            "status": "answered",
            "routes": answer.routes,
            "first_feasible_s": answer.first_feasible_s,
            "wall_s": wall,
            "notes": answer.notes,
            "peak_mb": peak_mb(),
        },
    )
    return 0


def peak_mb() -> float:
    """Peak resident memory of this process plus its child processes (Routewright's twin), in MB: each one's
    own peak, summed, so an upper bound on what they held at once. Live children are read from /proc
    (VmHWM), children already waited for from getrusage (the largest of them)."""
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss + resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    for task in Path("/proc/self/task").glob("*/children"):
        for pid in task.read_text().split():
            try:
                status = Path(f"/proc/{pid}/status").read_text()
            except OSError:
                continue  # it ended meanwhile (and was counted by getrusage if it was waited for)
            for line in status.splitlines():
                if line.startswith("VmHWM:"):
                    kb += int(line.split()[1])
    return round(kb / 1024, 1)


def _write(path: str, payload: dict[str, object]) -> None:
    Path(path).write_text(json.dumps(payload, default=str))


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
