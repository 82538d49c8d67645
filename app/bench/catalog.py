"""Which benchmark instances exist, where their files are, and what their best-known cost is.

The data lives outside the repo (../shared/benchmarks); this module only finds it and reads the
best-known costs (TSPLIB `solutions.txt`, the `Cost` line of CVRPLIB/Solomon `.sol` files), so the
report never carries a hand-copied number.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

Family = Literal["tsp", "cvrp", "vrptw"]
Format = Literal["tsplib", "vrplib", "solomon"]

FAMILY_FORMAT: dict[Family, Format] = {"tsp": "tsplib", "cvrp": "vrplib", "vrptw": "solomon"}
FAMILY_DIR: dict[Family, tuple[str, str]] = {
    "tsp": ("tsplib", ".tsp"),
    "cvrp": ("cvrp", ".vrp"),
    "vrptw": ("vrptw", ".txt"),
}

# Named sets for --instances ("all" is every instance with a best-known cost: 19, ~25 min at 1 s and 5 s
# with 3 seeds on 2 cores). "quick" is a smoke test (small instances of each family plus a harder CVRP);
# "done" is the acceptance list (~11 min with 3 seeds).
QUICK = ("eil51", "A-n32-k5", "X-n101-k25", "R101")
DONE = ("eil51", "kroA100", "ch150", "pr1002", "A-n32-k5", "X-n101-k25", "X-n200-k36", "C101", "R101")
NAMED_SETS: dict[str, tuple[str, ...]] = {"quick": QUICK, "done": DONE}


@dataclass(frozen=True)
class Instance:
    """One benchmark file with its best-known cost (and whether that cost is a proven optimum)."""

    name: str
    family: Family
    path: Path
    bks: float
    optimal: bool | None  # None when the data README does not say
    solution: Path | None = None  # the BKS routes (.sol), when the data has them

    @property
    def fmt(self) -> Format:
        return FAMILY_FORMAT[self.family]

    @property
    def size(self) -> int:
        """Nodes including the depot, from the name or the file (used only to order the report)."""
        match = re.search(r"(\d+)", self.name)
        return int(match.group(1)) if match else 0


class CatalogError(ValueError):
    """The data directory is missing something the benchmark needs."""


def default_data_dir() -> Path:
    """../shared/benchmarks next to the repo root."""
    return Path(__file__).resolve().parents[2].parent / "shared" / "benchmarks"


def discover(data_dir: Path) -> list[Instance]:
    """Every instance under data_dir that has a best-known cost, TSP first, then CVRP, then VRPTW."""
    if not data_dir.is_dir():
        raise CatalogError(f"benchmark data directory {data_dir} does not exist")
    flags = _optimality_flags(data_dir / "README.md")
    tsp_bks = _tsplib_solutions(data_dir / "tsplib" / "solutions.txt")
    found: list[Instance] = []
    for family, (sub, suffix) in FAMILY_DIR.items():
        for path in sorted((data_dir / sub).glob(f"*{suffix}")):
            name = path.stem
            sol = path.with_suffix(".sol")
            if family == "tsp":
                if name not in tsp_bks:
                    continue
                bks: float = tsp_bks[name]
                solution = None
            else:
                if not sol.is_file():
                    continue
                bks = _sol_cost(sol)
                solution = sol
            found.append(Instance(name, family, path, bks, flags.get(name), solution))
    family_rank = {f: i for i, f in enumerate(FAMILY_DIR)}
    return sorted(found, key=lambda i: (family_rank[i.family], i.size, i.name))


def select(instances: list[Instance], spec: str) -> list[Instance]:
    """Resolve --instances: 'all', a named set, or comma-separated names (unknown names are an error)."""
    if spec == "all":
        return instances
    wanted = NAMED_SETS.get(spec) or tuple(part.strip() for part in spec.split(",") if part.strip())
    by_name = {i.name: i for i in instances}
    unknown = [name for name in wanted if name not in by_name]
    if unknown:
        raise CatalogError(f"unknown instances: {', '.join(unknown)} (known: {', '.join(by_name)})")
    chosen = set(wanted)
    return [i for i in instances if i.name in chosen]


def fleet_limit(instance: Instance) -> int | None:
    """The most vehicles the convention allows: k + max(2, ceil(0.1 k)) for CVRPLIB, the file's count
    for Solomon, None (one tour) for TSP."""
    if instance.family == "cvrp":
        match = re.search(r"-k(\d+)", instance.name)
        if not match:
            raise CatalogError(f"{instance.name}: no -k<vehicles> in the name")
        k = int(match.group(1))
        return k + max(2, math.ceil(0.1 * k))
    if instance.family == "vrptw":
        return _solomon_vehicles(instance.path)
    return None


def _tsplib_solutions(path: Path) -> dict[str, float]:
    """`name : cost` lines."""
    if not path.is_file():
        return {}
    out = {}
    for line in path.read_text().splitlines():
        name, sep, value = line.partition(":")
        if sep and value.strip():
            try:
                out[name.strip()] = float(value.strip())
            except ValueError:
                continue
    return out


def _sol_cost(path: Path) -> float:
    match = re.search(r"^\s*Cost\s+([0-9.]+)", path.read_text(), flags=re.MULTILINE | re.IGNORECASE)
    if not match:
        raise CatalogError(f"{path}: no 'Cost' line")
    return float(match.group(1))


def _solomon_vehicles(path: Path) -> int:
    """The NUMBER under VEHICLE in a Solomon file."""
    lines = [line.split() for line in path.read_text().splitlines()]
    for i, tokens in enumerate(lines):
        if tokens[:1] == ["NUMBER"]:
            for later in lines[i + 1 :]:
                if later:
                    return int(later[0])
    raise CatalogError(f"{path}: no VEHICLE NUMBER")


def _optimality_flags(readme: Path) -> dict[str, bool]:
    """From the data README's instance table: the last column says 'yes' or 'no (...)'."""
    if not readme.is_file():
        return {}
    flags: dict[str, bool] = {}
    for line in readme.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or "/" not in cells[0]:
            continue
        stem = cells[0].split("/")[-1].split(".")[0]
        last = cells[-1].lower()
        if last.startswith("yes"):
            flags[stem] = True
        elif last.startswith("no"):
            flags[stem] = False
    return flags
