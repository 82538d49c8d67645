"""`python -m app bench solvers ...`: Routewright and the peers side by side, written to docs/benchmarks.md
(`bench fleet`: against VROOM on generated fleet inputs, app/bench/fleet.py; `bench bounds`: the lower bounds
answers state, app/bench/bounds.py).

Runs go instance by instance, and within an instance limit by limit, seed by seed, system by system,
so a change in the machine's load hits every system alike. The report is rewritten after each instance,
so a stopped run still leaves its numbers (marked partial).
"""

from __future__ import annotations

import argparse
import logging
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from app.bench.big_tour import read_section as read_tour_section
from app.bench.big_tour import write_section as write_tour_section
from app.bench.bounds import read_section as read_bounds_section
from app.bench.bounds import write_section as write_bounds_section
from app.bench.carried import read_runs
from app.bench.catalog import NAMED_SETS, CatalogError, Instance, default_data_dir, discover, select
from app.bench.convention import Prepared, prepare
from app.bench.environment import capture
from app.bench.fleet import read_section as read_fleet_section
from app.bench.fleet import write_section as write_fleet_section
from app.bench.harness import REPO_ROOT, RunRecord, run_system
from app.bench.load import read_section, write_section
from app.bench.peers.base import SYSTEMS
from app.bench.report import render
from app.problem.spec import ProblemSpec

log = logging.getLogger("app.bench")

Loader = Callable[[Instance], ProblemSpec]


@dataclass(frozen=True)
class Options:
    limits: list[float]
    instances: str
    seeds: list[int]
    out: Path
    systems: list[str]
    data: Path
    slack: float
    plan: bool
    keep_others: bool = False  # keep the report's runs of what this command does not run (app/bench/carried.py)
    random_tsp: int | None = None  # run only the random tour's row (app/bench/big_tour.py)
    random_seed: int = 5000
    random_limit: float = 10.0
    lkh_limit: float = 60.0
    lkh_seeds: list[int] | None = None


def load_spec(instance: Instance) -> ProblemSpec:
    """The app's own reader, so Routewright and the peers read the file exactly as users' uploads are read."""
    from app.problem.instances import parse_instance_file

    return parse_instance_file(instance.path, instance.fmt)


def main(argv: list[str], loader: Loader = load_spec) -> int:
    """Entry point; argv is what follows `python -m app bench` (`solvers ...` or `load ...`)."""
    if list(argv[:1]) == ["load"]:
        from app.bench.load import main as load_main

        return load_main(list(argv[1:]))
    if list(argv[:1]) == ["fleet"]:
        from app.bench.fleet import main as fleet_main

        return fleet_main(list(argv[1:]))
    if list(argv[:1]) == ["bounds"]:
        from app.bench.bounds import main as bounds_main

        return bounds_main(list(argv[1:]))
    if list(argv[:1]) == ["exact"]:
        from app.bench.exact import main as exact_main

        return exact_main(list(argv[1:]))
    if not logging.getLogger().handlers:
        logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="%(asctime)s %(message)s")
    try:
        options = _parse(argv)
        if options.random_tsp is not None:
            return _random_tour(options, list(argv))
        instances = select(discover(options.data), options.instances)
    except (CatalogError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    jobs = planned_jobs(instances, options)
    estimate = estimated_seconds(jobs)
    log.info("%d instances, %d runs, about %.0f min", len(instances), len(jobs), estimate / 60)
    if options.plan:
        for inst, system, limit, seed in jobs:
            print(f"{inst.name}\t{system}\t{limit:g}\t{seed}")
        print(f"{len(jobs)} runs, about {estimate / 60:.1f} min", file=sys.stderr)
        return 0
    run_benchmark(options, instances, ["bench", *argv], loader)
    return 0


def _random_tour(options: Options, argv: list[str]) -> int:
    """Only the random tour beside LKH: its own section, the rest of the report as it is."""
    from app.bench.big_tour import TourOptions, run_tour

    assert options.random_tsp is not None
    tour = TourOptions(
        stops=options.random_tsp,
        seed=options.random_seed,
        limit=options.random_limit,
        lkh_limit=options.lkh_limit,
        seeds=options.seeds,
        lkh_seeds=options.lkh_seeds or [1],
        out=options.out,
        slack=options.slack,
    )
    # LKH's TIME_LIMIT is CPU time after its ascent: TIME_LIMIT = 60 at 5,000 stops took 248 s wall at load 5
    runs = len(tour.seeds) * (tour.limit + 2 + 1.2 * tour.stops / 1000) + len(tour.lkh_seeds) * 4 * tour.lkh_limit
    if options.plan:
        print(f"{len(tour.lkh_seeds)} LKH runs and {len(tour.seeds)} Routewright runs, about {runs / 60:.1f} min")
        return 0
    log.info("random tour of %d stops, about %.0f min", tour.stops, runs / 60)
    run_tour(tour, argv)
    log.info("wrote %s", options.out)
    return 0


def planned_jobs(instances: Sequence[Instance], options: Options) -> list[tuple[Instance, str, float, int]]:
    """Every (instance, system, limit, seed) to run: seedless systems only for the first seed, and each
    system only on the families it solves."""
    jobs = []
    for inst in instances:
        for limit in options.limits:
            for position, seed in enumerate(options.seeds):
                for name in options.systems:
                    system = SYSTEMS[name]
                    if inst.family in system.families and (system.seeded or position == 0):
                        jobs.append((inst, name, limit, seed))
    return jobs


def estimated_seconds(jobs: Sequence[tuple[Instance, str, float, int]]) -> float:
    """The limit plus what a run costs around it on this kind of machine: ~0.8 s to start the process
    and import, and ~2 s per 1,000 stops of model building (measured on the 2-core machine)."""
    return sum(limit + 0.8 + 2.0 * inst.size / 1000 for inst, _, limit, _ in jobs)


def run_benchmark(options: Options, instances: Sequence[Instance], argv: list[str], loader: Loader) -> list[RunRecord]:
    """Run everything and write the report; returns the records (the tests read them)."""
    env = capture(argv[1:] if argv[:1] == ["bench"] else argv, REPO_ROOT)
    records: list[RunRecord] = []
    notes: list[str] = []
    shown_instances, shown_systems, shown_limits = list(instances), list(options.systems), list(options.limits)
    unseeded = [s for s in options.systems if not SYSTEMS[s].seeded and len(options.seeds) > 1]
    jobs = planned_jobs(instances, options)
    load_section = read_section(options.out)  # written by `bench load`; this report keeps it
    fleet_section = read_fleet_section(options.out)  # and `bench fleet`'s
    bounds_section = read_bounds_section(options.out)  # and `bench bounds`'
    if options.keep_others:
        planned = {(inst.name, limit, system) for inst, system, limit, _ in jobs}
        records = [r for r in read_runs(options.out) if (r.instance, r.limit, r.system) not in planned]
        shown_instances, shown_systems, shown_limits = _shown(options, instances, records)
        log.info("kept %d runs from %s", len(records), options.out)
    tour_section = read_tour_section(options.out)  # and the random tour's

    def write(complete: bool) -> None:
        ordered = _in_order(records, shown_instances, shown_systems)
        text = render(
            env, shown_instances, shown_systems, shown_limits, options.seeds, ordered, notes, unseeded, complete
        )
        options.out.parent.mkdir(parents=True, exist_ok=True)
        options.out.write_text(text)
        if load_section is not None:
            write_section(options.out, load_section)
        if fleet_section is not None:
            write_fleet_section(options.out, fleet_section)
        if bounds_section is not None:
            write_bounds_section(options.out, bounds_section)
        if tour_section is not None:
            write_tour_section(options.out, tour_section)

    with tempfile.TemporaryDirectory(prefix="rw-bench-specs-") as tmp:
        for inst in instances:
            prepared = _prepare(inst, loader, notes)
            if prepared is None:
                continue
            spec_path = Path(tmp) / f"{inst.name}.json"
            spec_path.write_text(prepared.spec.model_dump_json())
            for _, system, limit, seed in (job for job in jobs if job[0] is inst):
                record = run_system(prepared, spec_path, system, limit, seed, options.slack)
                records.append(record)
                _log(record)
            write(complete=False)
    write(complete=True)
    log.info("wrote %s", options.out)
    return records


def _shown(
    options: Options, instances: Sequence[Instance], carried: Sequence[RunRecord]
) -> tuple[list[Instance], list[str], list[float]]:
    """The report's rows, columns and limits when earlier runs are kept: what is run now and what was kept."""
    names = {i.name for i in instances} | {r.instance for r in carried}
    try:
        shown = [i for i in discover(options.data) if i.name in names]
    except CatalogError:
        shown = list(instances)
    systems = [s for s in SYSTEMS if s in options.systems or any(r.system == s for r in carried)]
    limits = sorted(set(options.limits) | {r.limit for r in carried})
    return shown, systems, limits


def _in_order(records: Sequence[RunRecord], instances: Sequence[Instance], systems: Sequence[str]) -> list[RunRecord]:
    """Runs by instance, limit, seed and system, as a whole run lists them, kept and new ones together."""
    row = {inst.name: n for n, inst in enumerate(instances)}
    column = {s: n for n, s in enumerate(systems)}
    return sorted(records, key=lambda r: (row.get(r.instance, len(row)), r.limit, r.seed, column.get(r.system, 99)))


def _prepare(inst: Instance, loader: Loader, notes: list[str]) -> Prepared | None:
    """Parse and check one instance; a failure skips it with a note instead of stopping the run."""
    try:
        prepared = prepare(inst, loader(inst))
    except Exception as exc:  # noqa: BLE001 - the parser's or the convention's complaint, reported per instance
        notes.append(f"{inst.name}: skipped, {type(exc).__name__}: {exc}")
        log.error("%s skipped: %s", inst.name, exc)
        return None
    notes.extend(prepared.notes)
    return prepared


def _log(r: RunRecord) -> None:
    gap = f"gap {r.gap:.2f}%" if r.gap is not None else r.message[:120]
    log.info(
        "%s %gs %s seed %d: %s %s (process %.1f s)",
        r.instance,
        r.limit,
        r.system,
        r.seed,
        r.status,
        gap,
        r.process_s or 0.0,
    )


def _parse(argv: Sequence[str]) -> Options:
    parser = argparse.ArgumentParser(prog="python -m app bench", description="Benchmarks against the peers.")
    sub = parser.add_subparsers(dest="command", required=True)
    solvers = sub.add_parser("solvers", help="Routewright, PyVRP, OR-Tools, VROOM and LKH on the shared benchmarks")
    solvers.add_argument("--limits", default="1,5", help="time limits in seconds, comma-separated (default 1,5)")
    solvers.add_argument(
        "--instances",
        default="all",
        help=f"'all', a named set ({', '.join(NAMED_SETS)}) or comma-separated names (default: all)",
    )
    solvers.add_argument(
        "--seeds", default="3", help="N for seeds 1..N, or a comma-separated list (default 3: medians of three)"
    )
    solvers.add_argument("--out", type=Path, default=REPO_ROOT / "docs" / "benchmarks.md", help="the report")
    listed = [name for name, system in SYSTEMS.items() if system.listed]
    solvers.add_argument("--systems", default=",".join(listed), help=f"comma-separated, from {', '.join(SYSTEMS)}")
    solvers.add_argument("--data", type=Path, default=default_data_dir(), help="the benchmarks directory")
    solvers.add_argument("--slack", type=float, default=30.0, help="seconds past the limit before a run is killed")
    solvers.add_argument("--plan", action="store_true", help="list the runs and the estimated time, run nothing")
    solvers.add_argument(
        "--keep-others",
        action="store_true",
        help="keep the report's runs of the instances, limits and systems this command does not run",
    )
    solvers.add_argument(
        "--random-tsp",
        type=int,
        default=None,
        metavar="N",
        help="run only a generated uniform random tour of N stops beside LKH, into its own section",
    )
    solvers.add_argument("--random-seed", type=int, default=5000, help="the random tour's instance seed")
    solvers.add_argument("--random-limit", type=float, default=10.0, help="Routewright's limit on it (default 10)")
    solvers.add_argument("--lkh-limit", type=float, default=60.0, help="LKH's TIME_LIMIT on it (default 60)")
    solvers.add_argument("--lkh-seeds", default="1", help="LKH's seeds on it, as --seeds (default 1: one run)")
    args = parser.parse_args(list(argv))
    systems = [s.strip() for s in args.systems.split(",") if s.strip()]
    unknown = [s for s in systems if s not in SYSTEMS]
    if unknown or not systems:
        raise ValueError(f"unknown systems: {', '.join(unknown) or '(none given)'} (known: {', '.join(SYSTEMS)})")
    limits = [float(x) for x in args.limits.split(",") if x.strip()]
    if not limits or any(x <= 0 for x in limits):
        raise ValueError("--limits must be positive seconds")
    if args.random_tsp is not None and args.random_tsp < 3:
        raise ValueError("--random-tsp must be at least 3 stops")
    if args.random_limit <= 0 or args.lkh_limit <= 0:
        raise ValueError("--random-limit and --lkh-limit must be positive seconds")
    return Options(
        limits=limits,
        instances=args.instances,
        seeds=_seeds(args.seeds),
        out=args.out,
        systems=systems,
        data=args.data,
        slack=args.slack,
        plan=args.plan,
        keep_others=args.keep_others,
        random_tsp=args.random_tsp,
        random_seed=args.random_seed,
        random_limit=args.random_limit,
        lkh_limit=args.lkh_limit,
        lkh_seeds=_seeds(args.lkh_seeds),
    )


def _seeds(text: str) -> list[int]:
    parts = [p.strip() for p in text.split(",") if p.strip()]
    if len(parts) == 1:
        count = int(parts[0])
        if count < 1:
            raise ValueError("--seeds must be at least 1")
        return list(range(1, count + 1))
    return [int(p) for p in parts]
