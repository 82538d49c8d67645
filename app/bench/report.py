"""docs/benchmarks.md from the run records: medians over seeds, the best peer, and Routewright's ratio.

Gaps are always our verifier's cost against the best-known cost. An infeasible, timed-out or failed run
counts as an infinite gap in the median, so a system that is feasible in only one seed of three does not
get that seed's gap as its median.
"""

from __future__ import annotations

import math
import os
import statistics
from collections.abc import Sequence
from dataclasses import dataclass

from app.bench.catalog import Instance
from app.bench.environment import Environment
from app.bench.harness import RunRecord

OURS = "routewright"
OURS_TOO = ("routewright-1p",)  # our own variants: shown, never counted as a peer
TIE = 1e-6  # percent: gaps closer than this are equal (floating sums of one-decimal legs)
SETTINGS = {
    "routewright": "`app.pipeline.solve_problem(spec, time_limit_s=limit)`, the app's own entry point, as it "
    "ships: two searches at once on a 2-core machine (PyVRP or the TSP engine, a second seed in a child process; "
    "that child is started, its imports done, before the clock, as a worker keeps one after its first twin)",
    "routewright-1p": "the same with `ROUTEWRIGHT_SOLVER_PROCESSES=1`: one search at a time, like the "
    "single-threaded peers (not counted as a peer)",
    "pyvrp": "`pyvrp.solve(ProblemData, stop=MaxRuntime(limit), seed=seed)` on the integer matrices",
    "ortools": "routing, PATH_CHEAPEST_ARC (LOCAL_CHEAPEST_INSERTION with time windows, where "
    "PATH_CHEAPEST_ARC finds no first solution on R101/RC101) then GUIDED_LOCAL_SEARCH, `time_limit = limit`; "
    "capacity and time dimensions (transit = travel + service at the origin)",
    "vroom": "pyvroom `Input.solve(exploration_level=5, nb_threads=2, timeout=limit)` with a custom cost "
    "and duration matrix; one answer, so time to first feasible = its solve time",
    "lkh": "elkai `DistanceMatrix(m).solve_tsp(runs=1)` to time one run, then one call with as many runs as "
    "fit in the rest of the limit; LKH's seed is fixed inside elkai",
}


@dataclass(frozen=True)
class Cell:
    """All runs of one system on one instance at one limit."""

    runs: list[RunRecord]

    @property
    def gaps(self) -> list[float]:
        return [r.gap if r.status == "feasible" and r.gap is not None else math.inf for r in self.runs]

    @property
    def median_gap(self) -> float:
        return statistics.median(self.gaps) if self.runs else math.inf

    @property
    def feasible(self) -> int:
        return sum(1 for r in self.runs if r.status == "feasible")

    @property
    def first_feasible(self) -> float | None:
        times = [r.first_feasible_s for r in self.runs if r.status == "feasible" and r.first_feasible_s is not None]
        return statistics.median(times) if times else None

    @property
    def wall(self) -> float | None:
        times = [r.wall_s for r in self.runs if r.wall_s is not None]
        return statistics.median(times) if times else None

    @property
    def bound_gaps(self) -> list[float]:
        """(cost - lower bound) / cost in percent, for each feasible run whose answer stated a bound."""
        out = []
        for r in self.runs:
            bound = r.notes.get("lower_bound")
            if r.status == "feasible" and r.cost and bound is not None:
                out.append(100.0 * (r.cost - float(bound)) / r.cost)
        return out

    def bound_text(self) -> str:
        """The median bound gap: the most the answer can be above the optimum, by its own stated bound."""
        gaps = self.bound_gaps
        if not gaps:
            return "—"
        out = f"{statistics.median(gaps):.2f} %"
        return out if len(gaps) == len(self.runs) else out + f" ({len(gaps)}/{len(self.runs)} stated)"

    def over_limit(self, limit: float) -> bool:
        """The system's own call took clearly longer than the limit (VROOM and LKH have no hard limit)."""
        wall = self.wall
        return wall is not None and wall > 1.1 * limit + 0.1

    def text(self, limit: float) -> str:
        if not self.runs:
            return "—"
        gap = self.median_gap
        if math.isinf(gap):
            statuses = sorted({r.status for r in self.runs})
            return "/".join(statuses)
        ttff = self.first_feasible
        out = f"{gap:.2f} % · {ttff:.2f} s" if ttff is not None else f"{gap:.2f} %"
        if self.feasible < len(self.runs):
            out += f" ({self.feasible}/{len(self.runs)} feasible)"
        if self.over_limit(limit):
            out += " †"
        return out


def cells(records: Sequence[RunRecord]) -> dict[tuple[str, float, str], Cell]:
    grouped: dict[tuple[str, float, str], list[RunRecord]] = {}
    for r in records:
        grouped.setdefault((r.instance, r.limit, r.system), []).append(r)
    return {key: Cell(runs) for key, runs in grouped.items()}


def comparison(ours: Cell | None, peers: list[tuple[str, Cell]], limit: float) -> tuple[str, str, bool | None]:
    """(best peer text, ratio text, Routewright no worse than the best peer?).

    The best peer is the best that answered within the limit (no †); a better late answer is named
    beside it, so the table never hides it.
    """
    finite = [(c.median_gap, name, c.over_limit(limit)) for name, c in peers if not math.isinf(c.median_gap)]
    timely = [(gap, name) for gap, name, late in finite if not late]
    late = [(gap, name) for gap, name, late in finite if late]
    if not timely:
        text = "no feasible peer in time" + (f" ({min(late)[1]} {min(late)[0]:.2f} % †)" if late else "")
        return text, "—", None
    best_gap, best_name = min(timely)
    best_text = f"{best_name} {best_gap:.2f} %"
    if late and min(late)[0] < best_gap - TIE:
        best_text += f" ({min(late)[1]} {min(late)[0]:.2f} % †)"
    if ours is None or not ours.runs:
        return best_text, "not run", None
    gap = ours.median_gap
    if math.isinf(gap):
        return best_text, "Routewright not feasible", False
    ok = gap <= best_gap + TIE
    if best_gap <= TIE:
        ratio = "tie at 0" if gap <= TIE else "∞"
    else:
        ratio = f"{gap / best_gap:.2f}"
    if ours.over_limit(limit):  # the same rule as for the peers: a late answer does not count
        return best_text, ratio + " (late †)", False
    return best_text, ratio, ok


def render(
    env: Environment,
    instances: Sequence[Instance],
    systems: Sequence[str],
    limits: Sequence[float],
    seeds: Sequence[int],
    records: Sequence[RunRecord],
    notes: Sequence[str],
    unseeded: Sequence[str],
    complete: bool = True,
) -> str:
    """The whole Markdown document."""
    table = cells(records)
    lines = [
        "# Benchmarks: Routewright and the peers",
        "",
        f"Generated by `{env.command}` — do not edit by hand; rerun the command.",
        "",
    ]
    if not complete:
        lines += ["**Partial: the run was still going (or was stopped) when this was written.**", ""]
    now = " / ".join(f"{v:.2f}" for v in os.getloadavg())
    lines += [
        "## Setup",
        "",
        f"- Date: {env.date}; repository at {env.git}",
        f"- Machine: {env.nproc} cores (`nproc`), {env.cpu}; load average (1/5/15 min) {env.load} at the start, "
        f"{now} when written",
        f"- Python {env.python} on {env.platform}",
        f"- Limits: {', '.join(f'{x:g} s' for x in limits)}; seeds {', '.join(map(str, seeds))}"
        + (f" ({', '.join(unseeded)} do not take a seed and run once per instance and limit)" if unseeded else ""),
        *_carried_lines(records),
        "",
        "| package | version | licence (ours from pyproject.toml, the others' from their installed metadata) |",
        "|---|---|---|",
        *[f"| {p} | {env.versions[p]} | {env.licences[p]} |" for p in env.versions],
        "",
        "How each system is run (each in its own process, killed at the limit plus a slack):",
        "",
        *[f"- **{s}**: {SETTINGS.get(s, '')}" for s in systems],
        "",
        "Conventions (from `../shared/benchmarks/README.md`): TSPLIB and CVRPLIB use `nint` Euclidean distances; "
        "CVRPLIB X allows at most k + max(2, ⌈0.1k⌉) vehicles; Solomon uses the DIMACS one-decimal truncation "
        "`floor(10 d)/10` for distance and travel time, distance-only objective, at most the file's 25 vehicles "
        "(integer solvers get the ×10 matrix). Every answer, Routewright's included, is re-costed and checked by "
        "`app.verify.verify` on the same ProblemSpec; a system's own cost or feasibility claim is never used.",
        "",
        "Cells: median gap to the best-known cost over the seeds · median time to first feasible answer. "
        "An infeasible, timed-out or failed run counts as an infinite gap. † = the system's call took more than "
        "1.1 × the limit + 0.1 s (VROOM's timeout and LKH's runs are not hard limits); the best peer is the best "
        "answer that came within the limit, and a better late one is named beside it in brackets. Peers get the "
        "limit for their search, their model building is on top (solve s in the last table); Routewright's limit "
        "covers everything. Bound gap: Routewright's median over the seeds of (cost − the lower bound its answer "
        "states) / cost, the most its answer can be above the optimum by its own account (— where it stated none). "
        "Load before (last table): the 1-minute load average when the run started; the machine is shared.",
        "",
    ]
    for limit in limits:
        lines += _limit_table(table, instances, systems, limit)
    lines += _runs_table(records, f"{env.date} at {env.git.split()[0]}")
    if notes:
        lines += ["## Convention checks", "", *[f"- {n}" for n in notes], ""]
    return "\n".join(lines).rstrip() + "\n"


def _limit_table(
    table: dict[tuple[str, float, str], Cell], instances: Sequence[Instance], systems: Sequence[str], limit: float
) -> list[str]:
    peers = [s for s in systems if s != OURS and s not in OURS_TOO]
    header = ["instance", "n", "BKS", *systems, "bound gap", "best peer", "RW gap / best peer's", "RW ≤ best?"]
    lines = [f"## Gap to best-known at {limit:g} s", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    wins = total = 0
    for inst in instances:
        row_cells = {s: table.get((inst.name, limit, s)) for s in systems}
        if not any(c is not None for c in row_cells.values()):
            continue
        peer_cells = [(s, c) for s in peers if (c := row_cells[s]) is not None]
        best, ratio, ok = comparison(row_cells.get(OURS), peer_cells, limit)
        if ok is not None:
            total += 1
            wins += ok
        mark = {True: "✓", False: "✗", None: "—"}[ok]
        bks = f"{inst.bks:g}" + ("" if inst.optimal else " (BKS)")
        texts = [c.text(limit) if c is not None else "—" for c in row_cells.values()]
        ours = row_cells.get(OURS)
        bound = ours.bound_text() if ours is not None else "—"
        lines.append("| " + " | ".join([inst.name, str(inst.size), bks, *texts, bound, best, ratio, mark]) + " |")
    lines += ["", f"Routewright is no worse than the best peer on {wins} of {total} instances at {limit:g} s.", ""]
    return lines


def _carried_lines(records: Sequence[RunRecord]) -> list[str]:
    """The Setup's line on runs kept from an earlier report (`--keep-others`): whose, and from when."""
    carried = [r for r in records if r.measured]
    if not carried:
        return []
    fresh = sorted({r.system for r in records if not r.measured})
    by_when: dict[str, set[str]] = {}
    for r in carried:
        by_when.setdefault(r.measured, set()).add(r.system)
    kept = "; ".join(f"{', '.join(sorted(names))} measured {when}" for when, names in sorted(by_when.items()))
    return [
        f"- Re-measured by this command: {', '.join(fresh) or 'nothing'}. Kept from the earlier report "
        f"(`--keep-others`, the machine too busy for the whole table): {kept}. The measured column of the last "
        "table says which run is from when; a comparison across the two dates is across two machine loads."
    ]


def _runs_table(records: Sequence[RunRecord], now: str) -> list[str]:
    header = [
        "instance",
        "limit s",
        "system",
        "seed",
        "status",
        "cost (verifier)",
        "gap %",
        "first feasible s",
        "solve s",
        "process s",
        "load before",
        "measured",
        "details",
    ]
    lines = ["## Every run", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in records:
        details = r.message or ", ".join(f"{k}={v}" for k, v in r.notes.items() if v is not None)
        lines.append(
            "| "
            + " | ".join(
                [
                    r.instance,
                    f"{r.limit:g}",
                    r.system,
                    str(r.seed),
                    r.status,
                    _num(r.cost, 6),
                    _num(r.gap, 3),
                    _num(r.first_feasible_s, 3),
                    _num(r.wall_s, 2),
                    _num(r.process_s, 2),
                    _num(r.load, 2),
                    r.measured or now,
                    details.replace("|", "/").replace("\n", " ")[:300],
                ]
            )
            + " |"
        )
    return lines + [""]


def _num(value: float | None, digits: int) -> str:
    if value is None:
        return ""
    return f"{value:.{digits}g}" if digits == 6 else f"{value:.{digits}f}"
