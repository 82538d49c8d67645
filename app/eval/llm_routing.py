"""The LLM_Routing benchmark (Huang et al., "Can Large Language Models Solve Robot Routing?"): 85 tasks in
plain text, their harness input, and a scorer against the benchmark's oracle.

The scorer reads each task's own data (coordinates, groups, k, robots, capacity, demands) from its text with
patterns fixed to this benchmark's format, independent of the interpreter it judges, and applies the task's
rules: labels are city indices, tours are closed at their depot (mTSPMD_non_fix: robot i starts at depot i
and may end at any city), every robot visits at least one city, depots appear only at route ends. An answer
passes when it is feasible and its objective is at most the oracle's reference × (1 + 1e-6); the two tasks
without a reference pass when feasible.

    python -m app.eval.llm_routing convert ROOT OUT.jsonl
    python -m app.eval.llm_routing score ROOT ANSWERS.jsonl [-v]
"""

from __future__ import annotations

import ast
import json
import math
import re
import sys
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

TOLERANCE = 1e-6
FAMILIES = ("TSP", "BTSP", "GTSP", "KTSP", "mTSP", "mTSP_MinMax", "mTSPMD", "mTSPMD_non_fix", "CVRP")
_CITY = re.compile(r"^\s*(Depot city|City)\s+(\d+):\s*\((-?\d+(?:\.\d+)?),\s*(-?\d+(?:\.\d+)?)\)", re.MULTILINE)
_GROUP = re.compile(r"^\s*Group\s+\d+:\s*\[([^\]]*)\]", re.MULTILINE)


@dataclass
class Task:
    """One benchmark task: its id, family, text and the data its rules need."""

    id: str
    family: str
    text: str
    coords: dict[int, tuple[float, float]] = field(default_factory=dict)
    depots: list[int] = field(default_factory=list)
    robots: int = 1
    groups: list[list[int]] = field(default_factory=list)
    k: int | None = None  # cities visited, depot included
    capacity: float | None = None
    demand: dict[int, float] = field(default_factory=dict)

    @property
    def cities(self) -> list[int]:
        return [c for c in self.coords if c not in self.depots]


def task_root(root: Path) -> Path:
    return root / "llm" / "task" / "zero"


def task_files(root: Path) -> list[tuple[str, str, Path]]:
    """(id, family, path) of every zero-context task, in a stable order."""
    out = []
    base = task_root(root)
    for path in sorted(base.glob("*/*/*.txt")):
        family = path.parent.name
        if family in FAMILIES:
            out.append((f"{path.parent.parent.name}/{family}/{path.stem}", family, path))
    return out


def parse_task(task_id: str, family: str, text: str) -> Task:
    """The task's data, read with this benchmark's fixed patterns."""
    task = Task(id=task_id, family=family, text=text)
    for kind, index, x, y in _CITY.findall(text):
        task.coords[int(index)] = (float(x), float(y))
        if kind == "Depot city":
            task.depots.append(int(index))
    robots = re.search(r"Number of robots:\s*(\d+)", text)
    task.robots = int(robots.group(1)) if robots else 1
    task.groups = [[int(v) for v in re.findall(r"\d+", g)] for g in _GROUP.findall(text)]
    k = re.search(r"exactly\s+(\d+)\s+cities,\s*including the depot", text)
    task.k = int(k.group(1)) if k else None
    capacity = re.search(r"capacity of each robot:\s*(\d+(?:\.\d+)?)", text, re.IGNORECASE)
    task.capacity = float(capacity.group(1)) if capacity else None
    demand = re.search(r"Demand list:\s*\n(.*?)(?:\n\s*\n|###)", text, re.DOTALL)
    if demand:
        for index, value in re.findall(r"City\s+(\d+):\s*(\d+(?:\.\d+)?)", demand.group(1)):
            task.demand[int(index)] = float(value)
    return task


def load_tasks(root: Path) -> list[Task]:
    return [parse_task(i, f, p.read_text(encoding="utf-8")) for i, f, p in task_files(root)]


def load_oracle(root: Path) -> dict[str, float]:
    """Reference objective per task id, from oracle/results/txt/{single,multiple}/<FAMILY>_result.txt."""
    refs: dict[str, float] = {}
    base = root / "oracle" / "results" / "txt"
    for scope in ("single", "multiple"):
        for path in sorted((base / scope).glob("*_result.txt")):
            family = path.name[: -len("_result.txt")]
            body = path.read_text(encoding="utf-8").split("=", 1)[1]
            data = ast.literal_eval(body.strip())
            for name, value in data.items():
                refs[f"{scope}/{family}/{Path(name).stem}"] = float(value[0])
    return refs


def convert(root: Path, out: Path) -> int:
    """Harness input lines: each task's text verbatim under its id."""
    tasks = task_files(root)
    with out.open("w", encoding="utf-8") as sink:
        for task_id, _, path in tasks:
            sink.write(json.dumps({"id": task_id, "text": path.read_text(encoding="utf-8")}) + "\n")
    return len(tasks)


def _labels(route: list[object]) -> list[int] | None:
    try:
        return [int(str(v).strip()) for v in route]
    except ValueError:
        return None


def check(task: Task, routes: list[list[int]]) -> tuple[bool, float | None, str]:
    """(feasible, objective, message) of an answer under the task's rules."""

    def dist(a: int, b: int) -> float:
        return math.dist(task.coords[a], task.coords[b])

    multi = task.family in ("mTSP", "mTSP_MinMax", "mTSPMD", "mTSPMD_non_fix", "CVRP")
    if len(routes) != (task.robots if multi else 1):
        return False, None, f"{len(routes)} routes, expected {task.robots if multi else 1}"
    depots = task.depots or [0]
    visited: list[int] = []
    lengths: list[float] = []
    legs: list[float] = []
    for number, route in enumerate(routes):
        if any(c not in task.coords for c in route):
            return False, None, f"route {number}: unknown city"
        start = depots[number] if task.family in ("mTSPMD", "mTSPMD_non_fix") else depots[0]
        if len(route) < 2 or route[0] != start:
            return False, None, f"route {number} must start at depot {start}"
        inner = route[1:] if task.family == "mTSPMD_non_fix" else route[1:-1]
        if task.family == "mTSPMD_non_fix" and inner and inner[-1] == start:
            inner = inner[:-1]
        elif task.family != "mTSPMD_non_fix" and route[-1] != start:
            return False, None, f"route {number} must end at depot {start}"
        if not inner:
            return False, None, f"route {number} visits no city"
        if any(c in depots for c in inner):
            return False, None, f"route {number} passes through a depot"
        visited += inner
        pairs = list(zip(route, route[1:], strict=False))
        legs += [dist(a, b) for a, b in pairs]
        lengths.append(sum(dist(a, b) for a, b in pairs))
        if task.capacity is not None and sum(task.demand.get(c, 0.0) for c in inner) > task.capacity + 1e-9:
            return False, None, f"route {number} is over capacity"
    if len(set(visited)) != len(visited):
        return False, None, "a city is visited twice"
    if task.family == "GTSP":
        if (
            sorted(visited) != sorted(visited)
            or any(sum(1 for c in g if c in visited) != 1 for g in task.groups)
            or any(not any(c in g for g in task.groups) for c in visited)
        ):
            return False, None, "not exactly one city per group"
    elif task.family == "KTSP":
        if task.k is not None and len(visited) + 1 != task.k:
            return False, None, f"{len(visited) + 1} cities visited, expected {task.k}"
    elif set(visited) != set(task.cities):
        return False, None, "not every city is visited"
    if task.family == "BTSP":
        return True, max(legs), "ok"
    if task.family == "mTSP_MinMax":
        return True, max(lengths), "ok"
    return True, sum(lengths), "ok"


def score(root: Path, answers: Path, verbose: bool = False) -> tuple[int, int, dict[str, list[int]]]:
    """(passed, total, per-family [passed, total]) for an answers file; prints failures (or all, verbose)."""
    tasks = {t.id: t for t in load_tasks(root)}
    refs = load_oracle(root)
    given = {}
    for line in answers.read_text(encoding="utf-8").splitlines():
        if line.strip():
            row = json.loads(line)
            given[row.get("id")] = row
    per: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    passed = 0
    for task_id, task in tasks.items():
        row = given.get(task_id)
        ok, message = False, "no answer"
        if row is not None and row.get("outcome") != "solved":
            message = f"outcome {row.get('outcome')}: {row.get('message', '')}"
        elif row is not None:
            routes = [_labels(r) for r in row.get("routes") or []]
            if any(r is None for r in routes):
                message = "labels are not city indices"
            else:
                feasible, cost, message = check(task, [r for r in routes if r is not None])
                ref = refs.get(task_id)
                if feasible and cost is not None:
                    ok = ref is None or cost <= ref * (1 + TOLERANCE)
                    message = (
                        f"cost {cost:.4f} vs reference {ref:.4f}"
                        if ref is not None
                        else f"cost {cost:.4f} (no reference)"
                    )
        per[task.family][1] += 1
        per[task.family][0] += int(ok)
        passed += int(ok)
        if verbose or not ok:
            print(f"{task_id:45s} {'PASS' if ok else 'FAIL'}  {message}")
    return passed, len(tasks), dict(per)


def main(argv: list[str]) -> int:
    if len(argv) < 3 or argv[0] not in ("convert", "score"):
        print(__doc__)
        return 2
    root = Path(argv[1])
    if argv[0] == "convert":
        print(f"wrote {convert(root, Path(argv[2]))} tasks to {argv[2]}")
        return 0
    passed, total, per = score(root, Path(argv[2]), "-v" in argv)
    print()
    for family in FAMILIES:
        if family in per:
            p, t = per[family]
            print(f"{family:16s} {p:3d}/{t:<3d} {100.0 * p / t:5.1f}%")
    print(f"{passed} passed, {total - passed} failed")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
