"""A uniform random TSPLIB instance made from a seed: the benchmark's 5,000-stop tour (issue 19).

The shared data stops at 1,002 stops, so the larger tour is generated, not downloaded: `n` cities with
integer coordinates drawn uniformly from 0-100,000 by numpy's `default_rng(seed)`, written as EUC_2D
TSPLIB text. The same n and seed give the same bytes on every machine (numpy's PCG64 stream is stable),
so a figure in docs/benchmarks.md can be re-measured against the very same cities.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

COORD_MAX = 100_000
DEFAULT_SEED = 5000  # the seed the first figures used (rand5000: LKH 5054577 with TIME_LIMIT = 60)


def name(n: int) -> str:
    return f"rand{n}"


def random_tsp_text(n: int, seed: int = DEFAULT_SEED) -> str:
    """The instance as TSPLIB text; n cities, coordinates 0-100,000 inclusive."""
    if n < 3:
        raise ValueError(f"a random tour needs at least 3 stops, got {n}")
    xy = np.random.default_rng(seed).integers(0, COORD_MAX + 1, size=(n, 2))
    header = (
        f"NAME : {name(n)}\n"
        f"COMMENT : uniform random, coordinates 0-{COORD_MAX}, numpy default_rng({seed})\n"
        "TYPE : TSP\n"
        f"DIMENSION : {n}\n"
        "EDGE_WEIGHT_TYPE : EUC_2D\n"
        "NODE_COORD_SECTION\n"
    )
    body = "".join(f"{i} {x} {y}\n" for i, (x, y) in enumerate(xy.tolist(), 1))
    return header + body + "EOF\n"


def write_random_tsp(directory: Path, n: int, seed: int = DEFAULT_SEED) -> Path:
    """Write `rand<n>.tsp` into `directory` and return its path."""
    path = directory / f"{name(n)}.tsp"
    path.write_text(random_tsp_text(n, seed), encoding="ascii")
    return path
