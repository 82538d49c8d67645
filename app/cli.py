"""`python -m app ...`: serve, worker, migrate, solve, eval, bench and roads."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

log = logging.getLogger("app")

LOOPBACK_HOSTS = {"127.0.0.1", "localhost", "::1"}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m app", description="Routewright: routes from plain language.")
    sub = parser.add_subparsers(dest="command", required=True)

    serve = sub.add_parser("serve", help="migrate, then serve the API and pages with in-process workers")
    serve.add_argument("--host", default="127.0.0.1")
    serve.add_argument("--port", type=int, default=8000)
    serve.add_argument("--workers", type=int, default=1, help="in-process workers (0 = the API alone)")

    sub.add_parser("worker", help="run one worker process (the database must be migrated)")
    sub.add_parser("migrate", help="apply pending database migrations")

    prune = sub.add_parser("prune", help="delete runs that ended more than N days ago (retention)")
    prune.add_argument("--older-than-days", type=float, required=True, metavar="N")
    prune.add_argument("--dry-run", action="store_true", help="count what would go, delete nothing")

    solve = sub.add_parser("solve", help="solve an instance file in-process and print the result as JSON")
    solve.add_argument("file", type=Path)
    solve.add_argument("--format", choices=["tsplib", "vrplib", "solomon"], default=None)
    solve.add_argument("--time-limit", type=float, default=10.0)
    solve.add_argument("--json", action="store_true", help="print the result document (the default)")

    evaluate = sub.add_parser(
        "eval", help="answer natural-language cases from a JSONL file (--ablation: the paper's ablation study)"
    )
    evaluate.add_argument("rest", nargs=argparse.REMAINDER)

    bench = sub.add_parser("bench", help="benchmarks against the peers")
    bench.add_argument("rest", nargs=argparse.REMAINDER)

    roads = sub.add_parser("roads", help="the road engine's data (app/roads)")
    roads_sub = roads.add_subparsers(dest="roads_command", required=True)
    build = roads_sub.add_parser("build", help="build routing tiles from an OpenStreetMap extract (.osm.pbf)")
    build.add_argument("extract", type=Path, metavar="FILE.osm.pbf")
    build.add_argument("--out", type=Path, required=True, metavar="DIR", help="the tile folder (created)")
    find = roads_sub.add_parser("find", help="the point an address or place name inside the tiles' area names")
    find.add_argument("text")
    find.add_argument("--tiles", type=Path, required=True, metavar="DIR", help="tiles built by `roads build`")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    logging.basicConfig(level=logging.INFO, stream=sys.stderr, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    words = list(sys.argv[1:] if argv is None else argv)
    if words[:1] == ["eval"]:  # its own parser takes every word: REMAINDER drops a leading option (--study)
        return _eval(argparse.Namespace(command="eval", rest=words[1:]))
    args = _parser().parse_args(words)
    handler = {
        "serve": _serve,
        "worker": _worker,
        "migrate": _migrate,
        "prune": _prune,
        "solve": _solve,
        "eval": _eval,
        "bench": _bench,
        "roads": _roads,
    }[args.command]
    return handler(args)


def _migrate(args: argparse.Namespace) -> int:
    from app.config import get_settings
    from app.store.db import migrate

    url = get_settings().database_url
    migrate(url)
    log.info("database at %s is migrated", _redacted(url))
    return 0


def _prune(args: argparse.Namespace) -> int:
    from datetime import timedelta

    from app.config import get_settings
    from app.store import repository as repo
    from app.store.db import make_engine, session_factory
    from app.store.models import utcnow

    if not args.older_than_days > 0:
        log.error("--older-than-days must be more than 0")
        return 2
    engine = make_engine(get_settings().database_url)
    try:
        before = utcnow() - timedelta(days=args.older_than_days)
        count = repo.prune_runs(session_factory(engine), before, dry_run=args.dry_run)
    finally:
        engine.dispose()
    verb = "would delete" if args.dry_run else "deleted"
    print(f"{verb} {count} runs that ended before {before.isoformat(timespec='seconds')}")
    return 0


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from app.config import get_settings
    from app.main import create_app

    if args.host not in LOOPBACK_HOSTS and not get_settings().api_key:
        log.error("serving on %s exposes the API beyond this machine: set ROUTEWRIGHT_API_KEY first", args.host)
        return 2
    _migrate(args)
    proxies = get_settings().trusted_proxies
    uvicorn.run(
        create_app(workers=args.workers),
        host=args.host,
        port=args.port,
        log_level="info",
        # X-Forwarded-For/-Proto only from the configured proxies (uvicorn's own default trusts 127.0.0.1)
        proxy_headers=bool(proxies),
        forwarded_allow_ips=proxies or "",
    )
    return 0


def _worker(args: argparse.Namespace) -> int:
    from app.config import get_settings
    from app.worker import run_worker_process

    settings = get_settings()
    if not _wait_for_migrations(settings.database_url, timeout_s=120.0):
        log.error("the database is not migrated; run `python -m app migrate` (or start the API) first")
        return 1
    run_worker_process(settings)
    return 0


def _wait_for_migrations(url: str, timeout_s: float) -> bool:
    """A worker started beside the API waits for the API's migration instead of racing it."""
    import time

    from app.store.db import make_engine, migrations_current

    engine = make_engine(url)
    try:
        deadline = time.monotonic() + timeout_s
        while not migrations_current(engine):
            if time.monotonic() > deadline:
                return False
            time.sleep(1.0)
        return True
    finally:
        engine.dispose()


def _solve(args: argparse.Namespace) -> int:
    from app.documents import run_document
    from app.pipeline import solve_problem
    from app.problem.instances import InstanceError, parse_instance_file

    try:
        problem = parse_instance_file(args.file, args.format)
    except (InstanceError, OSError) as exc:
        print(f"error: {args.file}: {exc}", file=sys.stderr)
        return 2
    log.info("solving %s (%d locations) for up to %.1f s", args.file, len(problem.locations), args.time_limit)
    outcome = solve_problem(problem, args.time_limit)
    document = run_document(
        id=None,
        status=outcome.status,
        problem=problem.model_dump(mode="json"),
        best=outcome.best,
        best_cost=outcome.best.total_cost if outcome.best is not None else None,
        candidates=outcome.candidates,
        elapsed_s=outcome.elapsed_s,
        time_limit_s=args.time_limit,
        cost_history=outcome.cost_history,
        error=outcome.error,
    )
    json.dump(document.as_json(), sys.stdout)
    sys.stdout.write("\n")
    return 0


def _eval(args: argparse.Namespace) -> int:
    from app.eval.cli import main as eval_main

    return eval_main(list(args.rest))


def _bench(args: argparse.Namespace) -> int:
    from app.bench.cli import main as bench_main

    return bench_main(list(args.rest))


def _roads(args: argparse.Namespace) -> int:
    if args.roads_command == "find":
        from app.roads.addresses import find

        found = find(args.text, args.tiles)
        if found is None:
            print(f"nothing in {args.tiles} is called {args.text!r}", file=sys.stderr)
            return 1
        print(json.dumps({"taken": found.taken, "lat": found.lat, "lon": found.lon}))
        return 0
    from app.roads.tiles import build_command

    return build_command(args.extract, args.out)


def _redacted(url: str) -> str:
    """A database URL without its password, for logs."""
    if "@" in url and "://" in url:
        scheme, rest = url.split("://", 1)
        credentials, host = rest.rsplit("@", 1)
        user = credentials.split(":", 1)[0]
        return f"{scheme}://{user}@{host}"
    return url
