"""`python -m app bench exact`: is every small problem proven optimal within a second?

For each constraint kind, each objective and the key combinations, random instances of 12 stops besides
the depot (a few seeds) go through `app.pipeline.solve_problem` with a 1 s limit, as a user's request would;
the report gives, per case, how many were proven optimal and the wall time to the proof (median and max),
and goes to docs/benchmarks-exact.md. Instances are feasible by construction: windows are laid around the
schedule of a random reference plan, limits leave every stop reachable on its own.
"""

from __future__ import annotations

import argparse
import logging
import random
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from app.bench.environment import Environment, capture
from app.problem.spec import ProblemSpec

log = logging.getLogger("app.bench")

REPO_ROOT = Path(__file__).resolve().parents[2]
STOPS = 12
Spec = dict[str, Any]


@dataclass(frozen=True)
class Case:
    rules: str  # what the case exercises, in words
    build: Callable[[random.Random, int], Spec]


@dataclass(frozen=True)
class Record:
    case: str
    seed: int
    status: str
    proven: bool
    seconds: float
    generator: str | None
    cost: float | None


# --- instance builders ------------------------------------------------------------------------------------


def _locations(rng: random.Random, n: int, depots: Sequence[str] = ("D",)) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = [{"label": d, "x": 50.0 + 10 * i, "y": 50.0} for i, d in enumerate(depots)]
    out += [
        {"label": f"S{i}", "x": round(rng.uniform(0, 100), 1), "y": round(rng.uniform(0, 100), 1)} for i in range(n)
    ]
    return out


def _spec(rng: random.Random, n: int, routes: Spec, constraints: list[Spec] | None = None, **extra: Any) -> Spec:
    depots = extra.pop("depots", ("D",))
    return {
        "locations": _locations(rng, n, depots),
        "routes": routes,
        "constraints": constraints or [],
        **extra,
    }


def _with(spec: Spec, field: str, values: dict[str, Any]) -> Spec:
    for loc in spec["locations"]:
        if loc["label"] in values:
            loc[field] = values[loc["label"]]
    return spec


def _demands(spec: Spec, rng: random.Random) -> Spec:
    return _with(spec, "demand", {loc["label"]: rng.randint(1, 9) for loc in spec["locations"][1:]})


def _plan(rng: random.Random, n: int, routes: int) -> list[list[str]]:
    """A random reference plan: the stops shuffled and cut into `routes` non-empty routes."""
    stops = [f"S{i}" for i in range(n)]
    rng.shuffle(stops)
    cuts = sorted(rng.sample(range(1, n), routes - 1)) if routes > 1 else []
    bounds = [0, *cuts, n]
    return [stops[a:b] for a, b in zip(bounds, bounds[1:], strict=False)]


def _windows(
    spec: Spec,
    rng: random.Random,
    plan: list[list[str]],
    clocks: list[tuple[float, float]],
    slack: tuple[float, float] = (5, 40),
) -> Spec:
    """Windows around the reference plan's arrival times under every (speed, start) clock, so the plan
    meets them all, opening and closing `slack` (a random range) before and after; service times 0-5; each
    rule that asks for a return deadline gets one the plan meets. Wide windows keep many schedules open:
    the hard case for the labels."""
    where = {loc["label"]: (loc["x"], loc["y"]) for loc in spec["locations"]}
    service = {s: float(rng.randint(0, 5)) for route in plan for s in route}
    arrivals: dict[str, list[float]] = {}
    back: dict[tuple[float, float], float] = {}
    for speed, start in clocks:
        for route in plan:
            clock, here = start, where["D"]
            for s in [*route, "D"]:
                x, y = where[s]
                clock += ((x - here[0]) ** 2 + (y - here[1]) ** 2) ** 0.5 / speed
                if s == "D":
                    back[(speed, start)] = max(back.get((speed, start), clock), clock)
                    break
                arrivals.setdefault(s, []).append(clock)
                clock += service[s]
                here = (x, y)
    for rule in spec["constraints"]:
        if rule["kind"] == "time_windows" and "end_by" in rule:
            rule["end_by"] = round(back[(rule.get("speed", 1.0), rule.get("start_time", 0.0))] + 60, 1)
    windows = {
        s: (round(max(0.0, min(t) - rng.uniform(*slack)), 1), round(max(t) + rng.uniform(*slack), 1))
        for s, t in arrivals.items()
    }
    _with(spec, "service_time", service)
    return _with(spec, "window", windows)


def _tsp(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D"})


def _open_path(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D", "open_end": True})


def _far_end(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D", "end": "E"}, depots=("D", "E"))


def _capacity(rng: random.Random, n: int) -> Spec:
    return _demands(_spec(rng, n, {"start": "D", "count": None}, [{"kind": "capacity", "capacity": 25}]), rng)


def _capacity_fixed(rng: random.Random, n: int) -> Spec:
    return _demands(_spec(rng, n, {"start": "D", "count": 3}, [{"kind": "capacity", "capacity": 25}]), rng)


def _length(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D", "count": None}, [{"kind": "max_route_length", "limit": 180}])


def _stops(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D", "count": None}, [{"kind": "max_stops_per_route", "limit": 4}])


def _tw(rng: random.Random, n: int) -> Spec:
    spec = _spec(rng, n, {"start": "D"}, [{"kind": "time_windows"}])
    return _windows(spec, rng, _plan(rng, n, 1), [(1.0, 0.0)])


def _tw_wide(rng: random.Random, n: int) -> Spec:
    spec = _spec(rng, n, {"start": "D"}, [{"kind": "time_windows"}])
    return _windows(spec, rng, _plan(rng, n, 1), [(1.0, 0.0)], slack=(50, 250))


def _tw_fleet(rng: random.Random, n: int) -> Spec:
    rules: list[Spec] = [{"kind": "time_windows", "end_by": None}, {"kind": "capacity", "capacity": 30}]
    spec = _demands(_spec(rng, n, {"start": "D", "count": None}, rules), rng)
    return _windows(spec, rng, _plan(rng, n, 3), [(1.0, 0.0)])


def _tw_several(rng: random.Random, n: int) -> Spec:
    rules = [
        {"kind": "time_windows", "speed": 1.0, "start_time": 0.0},
        {"kind": "time_windows", "speed": 1.25, "start_time": 15.0, "end_by": None},
    ]
    spec = _spec(rng, n, {"start": "D", "count": 2, "empty_allowed": True}, rules)
    return _windows(spec, rng, _plan(rng, n, 2), [(1.0, 0.0), (1.25, 15.0)])


def _tw_several_wide(rng: random.Random, n: int) -> Spec:
    rules = [
        {"kind": "time_windows", "speed": 1.0, "start_time": 0.0},
        {"kind": "time_windows", "speed": 1.25, "start_time": 15.0, "end_by": None},
    ]
    spec = _spec(rng, n, {"start": "D", "count": None}, rules)
    return _windows(spec, rng, _plan(rng, n, 2), [(1.0, 0.0), (1.25, 15.0)], slack=(50, 250))


def _chains(n: int, same_route: bool) -> list[Spec]:
    pairs = [(0, 1), (2, 3), (4, 5), (1, 6)] if n >= 7 else [(0, 1)]
    return [{"kind": "precedence", "before": f"S{a}", "after": f"S{b}", "same_route": same_route} for a, b in pairs]


def _precedence_same(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D", "count": 2}, _chains(n, True))


def _precedence_days(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D", "count": 3}, _chains(n, False))


def _assignment(rng: random.Random, n: int) -> Spec:
    pins = [{"kind": "assignment", "stop": f"S{i}", "route": 1 + i % 3} for i in range(4)]
    return _spec(rng, n, {"start": "D", "count": 3, "empty_allowed": True}, pins)


def _visit_exactly(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D"}, [{"kind": "visit_exactly", "k": 7}])


def _groups(rng: random.Random, n: int) -> Spec:
    groups = [[f"S{i}", f"S{i + 1}", f"S{i + 2}"] for i in range(0, 9, 3)]
    return _spec(rng, n, {"start": "D"}, [{"kind": "one_per_group", "groups": groups}])


def _prizes(rng: random.Random, n: int) -> Spec:
    spec = _spec(rng, n, {"start": "D"})
    return _with(spec, "prize", {f"S{i}": float(rng.randint(20, 60)) for i in range(0, n, 2)})


def _depots_per_day(rng: random.Random, n: int) -> Spec:
    each = [{"start": "D", "end": "E"}, {"start": "E", "end": "F"}, {"start": "F", "end": None}]
    return _spec(rng, n, {"each": each}, depots=("D", "E", "F"))


def _numbered_free(rng: random.Random, n: int) -> Spec:
    rules: list[Spec] = [
        {"kind": "assignment", "stop": "S0", "route": 3},
        {"kind": "precedence", "before": "S1", "after": "S2"},
        {"kind": "max_stops_per_route", "limit": 5},
    ]
    return _spec(rng, n, {"start": "D", "count": None, "min_count": 2}, rules)


def _longest_route(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D", "count": 3}, objective="longest_route")


def _longest_leg(rng: random.Random, n: int) -> Spec:
    return _spec(rng, n, {"start": "D", "count": 3}, objective="longest_leg")


def _leg_windows(rng: random.Random, n: int) -> Spec:
    spec = _spec(rng, n, {"start": "D", "count": 2, "empty_allowed": True}, [{"kind": "time_windows"}])
    spec["objective"] = "longest_leg"
    return _windows(spec, rng, _plan(rng, n, 2), [(1.0, 0.0)])


def _leg_length(rng: random.Random, n: int) -> Spec:
    rules = [{"kind": "max_route_length", "limit": 200}]
    return _spec(rng, n, {"start": "D", "count": None, "max_count": 4}, rules, objective="longest_leg")


def _route_capacity(rng: random.Random, n: int) -> Spec:
    spec = _spec(rng, n, {"start": "D", "count": 3, "empty_allowed": True}, [{"kind": "capacity", "capacity": 25}])
    spec["objective"] = "longest_route"
    return _demands(spec, rng)


def _vrptw_length(rng: random.Random, n: int) -> Spec:
    rules: list[Spec] = [
        {"kind": "time_windows", "end_by": None},
        {"kind": "capacity", "capacity": 30},
        {"kind": "max_route_length", "limit": 260},
    ]
    spec = _demands(_spec(rng, n, {"start": "D", "count": None}, rules), rng)
    return _windows(spec, rng, _plan(rng, n, 4), [(1.0, 0.0)])


def _prize_capacity(rng: random.Random, n: int) -> Spec:
    spec = _demands(
        _spec(rng, n, {"start": "D", "count": None, "max_count": 2}, [{"kind": "capacity", "capacity": 20}]), rng
    )
    return _with(spec, "prize", {f"S{i}": float(rng.randint(20, 80)) for i in range(n)})


def _days_windows_pins(rng: random.Random, n: int) -> Spec:
    plan = _plan(rng, n, 3)
    pins = [{"kind": "assignment", "stop": route[0], "route": day} for day, route in enumerate(plan, start=1)]
    each = [{"start": "D", "end": "D"}] * 3
    spec = _spec(rng, n, {"each": each}, [{"kind": "time_windows"}, *pins])
    return _windows(spec, rng, plan, [(1.0, 0.0)])


CASES: dict[str, Case] = {
    "tsp": Case("one closed tour", _tsp),
    "open_path": Case("one open path", _open_path),
    "far_end": Case("one path to another depot", _far_end),
    "capacity": Case("capacity, free count", _capacity),
    "capacity_3": Case("capacity, exactly 3 routes", _capacity_fixed),
    "max_route_length": Case("route length limit, free count", _length),
    "max_stops": Case("at most 4 stops a route, free count", _stops),
    "time_windows": Case("time windows, one route", _tw),
    "time_windows_wide": Case("wide time windows, one route", _tw_wide),
    "time_windows_fleet": Case("time windows + capacity + return by, free count", _tw_fleet),
    "several_time_windows": Case("two time-window rules (speeds, departures), 2 routes", _tw_several),
    "several_time_windows_wide": Case("two time-window rules, wide windows, free count", _tw_several_wide),
    "precedence_same_route": Case("4 precedences on the same route, 2 routes", _precedence_same),
    "precedence_days": Case("4 precedences across days, 3 routes", _precedence_days),
    "assignment": Case("4 stops assigned to days, 3 routes", _assignment),
    "visit_exactly": Case("exactly 7 of 12 stops", _visit_exactly),
    "one_per_group": Case("one stop from each of 3 groups", _groups),
    "prizes": Case("6 optional stops with prizes", _prizes),
    "depots_per_day": Case("each day its own depots, open last day", _depots_per_day),
    "numbered_free_count": Case("free count >= 2, a stop on day 3, order across days", _numbered_free),
    "longest_route": Case("objective longest route, 3 routes", _longest_route),
    "longest_leg": Case("objective longest leg, 3 routes", _longest_leg),
    "longest_leg_windows": Case("longest leg + time windows, 2 routes", _leg_windows),
    "longest_leg_length": Case("longest leg + route length limit, up to 4 routes", _leg_length),
    "longest_route_capacity": Case("longest route + capacity, 3 routes", _route_capacity),
    "vrptw_length": Case("time windows + capacity + length limit, free count", _vrptw_length),
    "prize_capacity": Case("prize on every stop + capacity, at most 2 routes", _prize_capacity),
    "days_windows_assignment": Case("3 numbered days, windows, a stop pinned per day", _days_windows_pins),
}


def build(case: str, seed: int, stops: int = STOPS) -> ProblemSpec:
    """The instance of `case` for `seed` (the same on every machine)."""
    rng = random.Random(f"{case}:{seed}")
    spec = CASES[case].build(rng, stops)
    spec["name"] = f"{case}-{stops}-seed{seed}"
    return ProblemSpec.model_validate(spec)


# --- running and reporting ---------------------------------------------------------------------------------


def run_case(case: str, seed: int, stops: int, limit: float) -> Record:
    from app.pipeline import solve_problem

    spec = build(case, seed, stops)
    started = time.perf_counter()
    outcome = solve_problem(spec, time_limit_s=limit)
    seconds = time.perf_counter() - started
    best = outcome.best
    return Record(
        case=case,
        seed=seed,
        status=outcome.status,
        proven=bool(best and best.optimal),
        seconds=seconds,
        generator=best.generator if best else None,
        cost=best.total_cost if best else None,
    )


def run(cases: Sequence[str], seeds: Sequence[int], stops: int, limit: float) -> list[Record]:
    """Every case for every seed, after one untimed warm-up solve (imports and caches)."""
    run_case("tsp", 0, 5, limit)
    records = []
    for case in cases:
        for seed in seeds:
            record = run_case(case, seed, stops, limit)
            records.append(record)
            log.info(
                "%s seed %d: %s, %s in %.3f s",
                case,
                seed,
                record.status,
                "proven" if record.proven else "NOT proven",
                record.seconds,
            )
    return records


def render(env: Environment, records: Sequence[Record], stops: int, limit: float) -> str:
    seeds = max((r.seed for r in records), default=0)
    lines = [
        "# Exact proofs on small problems",
        "",
        f"Generated by `{env.command}` on {env.date}. Each case is solved by `app.pipeline.solve_problem` with a "
        f"{limit:g} s limit on random instances of {stops} stops besides the depot (seeds 1 to {seeds}); time is "
        "the wall time of the whole call (compile, infeasibility checks, the exact DP, verification), after one "
        "untimed warm-up solve. The portfolio gives the exact DP the first share of the limit (60 %); a proof "
        "ends the solve. Instances are feasible by construction (`app/bench/exact.py`).",
        "",
        f"Machine: {env.nproc} cores ({env.cpu}), load {env.load} at the start, Python {env.python}, "
        f"numpy {env.versions.get('numpy')}, git {env.git}.",
        "",
        "| case | rules | proven | time to proof, median (s) | max (s) | answered by |",
        "|---|---|---|---|---|---|",
    ]
    by_case: dict[str, list[Record]] = {}
    for r in records:
        by_case.setdefault(r.case, []).append(r)
    proven_all = 0
    for case, rs in by_case.items():
        proven = [r for r in rs if r.proven]
        proven_all += len(proven)
        times = [r.seconds for r in proven]
        median = f"{statistics.median(times):.3f}" if times else "—"
        most = f"{max(times):.3f}" if times else "—"
        generators = ", ".join(sorted({r.generator or r.status for r in rs}))
        lines.append(f"| {case} | {CASES[case].rules} | {len(proven)}/{len(rs)} | {median} | {most} | {generators} |")
    slow = [r for r in records if not r.proven or r.seconds >= 1.0]
    lines += ["", f"Proven: {proven_all} of {len(records)} runs."]
    if slow:
        lines += ["", "Not proven in under 1 s:", ""]
        lines += [f"- {r.case} seed {r.seed}: {r.status}, {r.seconds:.3f} s, answered by {r.generator}" for r in slow]
    else:
        lines += ["Every run was proven optimal in under 1 s."]
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str]) -> int:
    """Entry point for `python -m app bench exact ...`."""
    if not logging.getLogger().handlers:
        logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="%(asctime)s %(message)s")
    parser = argparse.ArgumentParser(prog="python -m app bench exact", description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default="all", help=f"'all' or comma-separated, from {', '.join(CASES)}")
    parser.add_argument("--seeds", type=int, default=3, help="seeds 1..N per case (default 3)")
    parser.add_argument("--stops", type=int, default=STOPS, help=f"stops besides the depot (default {STOPS})")
    parser.add_argument("--limit", type=float, default=1.0, help="time limit per solve in seconds (default 1)")
    parser.add_argument("--out", type=Path, default=REPO_ROOT / "docs" / "benchmarks-exact.md", help="the report")
    args = parser.parse_args(list(argv))
    cases = list(CASES) if args.cases == "all" else [c.strip() for c in args.cases.split(",") if c.strip()]
    unknown = [c for c in cases if c not in CASES]
    if unknown or args.seeds < 1 or args.stops < 2:
        print(f"error: unknown cases {unknown}, or --seeds < 1, or --stops < 2", file=sys.stderr)
        return 2
    env = capture(["exact", *argv], REPO_ROOT)
    records = run(cases, range(1, args.seeds + 1), args.stops, args.limit)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(render(env, records, args.stops, args.limit))
    log.info("wrote %s", args.out)
    return 0
