"""One system on one spec, in its own process: `python -m app.bench.worker MODULE SPEC LIMIT SEED OUT`.

MODULE is the runner's module, or `module:function` (the harness resolves system names to these, so
tests can add systems).

The harness starts this with a hard timeout, so a peer that hangs or crashes costs one row, not the
benchmark. The answer goes to the OUT file as JSON (stdout is left to the solvers' own chatter).
"""

from __future__ import annotations

import json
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
        },
    )
    return 0


def _write(path: str, payload: dict[str, object]) -> None:
    Path(path).write_text(json.dumps(payload, default=str))


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
