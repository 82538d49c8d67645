"""The twin search in a child process: its proposals arrive and verify, it stops when asked or when its
time is up, a failure in it is logged and leaves the parent's search alone."""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from app.config import get_settings
from app.problem.spec import ProblemSpec
from app.solve import bounds, parallel
from app.solve.portfolio import solve
from app.solve.types import Budget, Proposal, SolveCallbacks
from app.verify import compile_spec, verify


@pytest.fixture(autouse=True)
def _settings_from_this_tests_env() -> Iterator[None]:
    """parallel.processes() reads the process's Settings, parsed once: each test's environment counts."""
    get_settings.cache_clear()
    yield
    get_settings.cache_clear()


def tour_spec(n: int, seed: int = 5) -> ProblemSpec:
    rng = np.random.default_rng(seed)
    xy = rng.integers(0, 1000, size=(n + 1, 2))
    labels = ["D"] + [f"S{i}" for i in range(n)]
    return ProblemSpec.model_validate(
        {
            "locations": [{"label": a, "x": float(x), "y": float(y)} for a, (x, y) in zip(labels, xy, strict=True)],
            "metric": "euc_2d",
            "routes": {"count": 1, "start": "D"},
        }
    )


def cvrp_spec(n: int, seed: int = 6) -> ProblemSpec:
    spec = tour_spec(n, seed)
    data: dict[str, Any] = spec.model_dump(mode="json")
    for loc in data["locations"][1:]:
        loc["demand"] = 10.0
    data["routes"] = {"count": None, "start": "D"}
    data["constraints"] = [{"kind": "capacity", "capacity": 50.0}]
    return ProblemSpec.model_validate(data)


def drain(twin: parallel.Twin, seconds: float) -> list[Proposal]:
    twin.wait(time.monotonic() + seconds)
    return twin.take()


@pytest.mark.parametrize(("engine", "spec"), [("tsp", tour_spec(300)), ("pyvrp", cvrp_spec(60))])
def test_the_twin_sends_proposals_that_verify(engine: str, spec: ProblemSpec) -> None:
    budget = Budget(time_limit_s=2.0)
    twin = parallel.Twin(engine, 11, spec, budget)
    found = drain(twin, 6.0)
    assert twin.finished.is_set()
    assert found, "the child sent nothing"
    problem = compile_spec(spec)
    for proposal in found:
        assert proposal.generator == engine
        assert verify(problem, proposal.routes).feasible
    assert twin._process is not None and twin._process.poll() is not None  # the child is gone


def test_a_cancelled_twin_is_killed_at_once() -> None:
    stop = threading.Event()
    budget = Budget(time_limit_s=30.0, should_stop=stop.is_set)
    twin = parallel.Twin("tsp", 3, tour_spec(2000), budget)
    deadline = time.monotonic() + 10
    while twin._process is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert twin._process is not None
    stop.set()
    twin.stop()
    assert twin._process.poll() is not None
    assert twin.finished.wait(5.0)  # the reader saw the pipe close and ended


def test_a_failing_twin_is_logged_and_sends_nothing(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.WARNING, logger="app.solve")
    twin = parallel.Twin("no-such-engine", 1, tour_spec(20), Budget(time_limit_s=2.0))
    assert drain(twin, 10.0) == []
    assert "no twin for engine 'no-such-engine'" in caplog.text


def test_too_little_time_starts_no_child() -> None:
    twin = parallel.Twin("tsp", 1, tour_spec(20), Budget(time_limit_s=parallel.MIN_SECONDS / 2))
    assert drain(twin, 2.0) == []
    assert twin._process is None


def test_with_twin_yields_the_parents_then_the_twins() -> None:
    spec = tour_spec(200)
    own = Proposal(routes=[[f"S{i}" for i in range(200)]], generator="tsp", iteration=0)
    merged = list(parallel.with_twin("tsp", iter([own]), spec, Budget(time_limit_s=1.5), seed=0))
    assert merged[0] is own
    assert len(merged) > 1 and all(p.generator == "tsp" for p in merged)


def test_first_runs_in_the_parent_while_the_twin_searches() -> None:
    """`first` (the portfolio's lower bound) runs before the parent's own search, with the twin already under
    way: it takes 1.1 s of a 1.5 s budget, and a twin started only after it would have less than MIN_SECONDS
    left and send nothing."""
    spec = tour_spec(200)
    calls: list[str] = []

    def own() -> Iterator[Proposal]:
        calls.append("own")
        yield Proposal(routes=[[f"S{i}" for i in range(200)]], generator="tsp", iteration=0)

    merged = list(
        parallel.with_twin(
            "tsp", own(), spec, Budget(time_limit_s=1.5), seed=0, first=lambda: (calls.append("first"), time.sleep(1.1))
        )
    )
    assert calls == ["first", "own"]
    assert len(merged) > 1 and all(verify(compile_spec(spec), p.routes).feasible for p in merged)


def test_a_twin_asked_for_the_route_bound_sends_it_then_searches() -> None:
    """With bound_s the child runs the route bound first and sends it (on_bound hears it from the reader
    thread); a 30-stop CVRP converges well within the second it gets, and the twin still searches after."""
    spec = cvrp_spec(30)
    heard: list[float] = []
    twin = parallel.Twin("pyvrp", 1, spec, Budget(time_limit_s=3.0), bound_s=1.0, on_bound=heard.append)
    found = drain(twin, 6.0)
    problem = compile_spec(spec)
    converged = bounds.route_lower_bound(problem, 30.0)
    assert converged is not None and converged.finished
    assert heard == [pytest.approx(converged.bound, rel=1e-6)]
    assert found and all(heard[0] <= verify(problem, p.routes).cost for p in found)


def test_the_portfolio_takes_the_twins_answers() -> None:
    spec = cvrp_spec(50)
    seen: list[str] = []
    result = solve(
        compile_spec(spec),
        2.0,
        SolveCallbacks(on_candidate=lambda c: seen.append(c.generator)),
        lambda: False,
        twins=True,
    )
    assert result.best is not None and result.best.verdict.feasible
    assert seen.count("pyvrp") >= 2


@pytest.mark.parametrize(("raw", "expected"), [("1", 1), ("3", 3), ("0", 1), ("two", 1)])
def test_processes_setting(monkeypatch: pytest.MonkeyPatch, raw: str, expected: int) -> None:
    monkeypatch.setenv(parallel.ENV, raw)
    assert parallel.processes() == expected


def test_processes_default_is_the_usable_cores_at_most_two(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(parallel.ENV, raising=False)
    assert parallel.processes() == max(1, min(2, len(__import__("os").sched_getaffinity(0))))


def test_a_cancelled_run_does_not_wait_for_its_twin() -> None:
    stop = threading.Event()
    budget = Budget(time_limit_s=20.0, should_stop=stop.is_set)
    spec = tour_spec(1500)

    def own() -> Iterator[Proposal]:
        time.sleep(1.5)  # the twin is running by now
        stop.set()
        yield Proposal(routes=[[f"S{i}" for i in range(1500)]], generator="tsp", iteration=0)

    started = time.monotonic()
    merged = parallel.with_twin("tsp", own(), spec, budget, seed=0)
    list(merged)
    assert time.monotonic() - started < 5.0  # not the 20 s of the budget


def test_a_warm_child_is_used_by_the_next_twin_and_started_again_after_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(parallel.ENV, "2")
    standby = parallel._Standby()
    monkeypatch.setattr(parallel, "_standby", standby)
    parallel.keep_warm(wait=True)
    warm = standby._process
    assert warm is not None and warm.poll() is None  # imports done, waiting for a request
    spec = tour_spec(200)
    own = Proposal(routes=[[f"S{i}" for i in range(200)]], generator="tsp", iteration=0)
    twins: list[parallel.Twin] = []
    real_twin = parallel.Twin
    monkeypatch.setattr(parallel, "Twin", lambda *a: twins.append(real_twin(*a)) or twins[-1])
    merged = list(parallel.with_twin("tsp", iter([own]), spec, Budget(time_limit_s=1.5), seed=0))
    assert len(merged) > 1  # the warm child searched and answered
    assert twins[0]._process is warm and warm.poll() is not None  # used once, then gone
    again = standby._process
    assert again is not None and again is not warm and again.poll() is None  # a new one for the next solve
    standby.close()
    assert again.poll() is not None


def test_a_warm_child_ends_quietly_when_its_parent_never_asks() -> None:
    import subprocess
    import sys

    child = subprocess.run(
        [sys.executable, "-m", "app.solve.parallel"], input="", capture_output=True, text=True, timeout=60
    )
    assert child.returncode == 0
    assert child.stdout.strip() == '{"ready": true}'


@pytest.mark.parametrize(("raw", "expected"), [("2", 2), (" 3 ", 3), ("-1", 1), ("", None), ("many", 1)])
def test_the_setting_is_read_by_settings(monkeypatch: pytest.MonkeyPatch, raw: str, expected: int | None) -> None:
    """ROUTEWRIGHT_SOLVER_PROCESSES is a field of Settings; a value that is no number does not stop a start."""
    from app.config import Settings

    monkeypatch.setenv(parallel.ENV, raw)
    assert Settings().solver_processes == expected
    assert Settings(solver_processes=0).solver_processes == 1


def test_the_portfolio_states_the_route_bound_its_twin_computed(monkeypatch: pytest.MonkeyPatch) -> None:
    """At 5 s a twin's child has the time for the route bound (even a fresh one, after its imports): this
    process runs only the trees, and the bound stated is the twin's, the converged route bound's value."""
    spec = cvrp_spec(30)
    problem = compile_spec(spec)
    here: list[float] = []
    real = bounds.route_lower_bound

    def counted(*args: Any, **kwargs: Any) -> Any:
        here.append(time.monotonic())
        return real(*args, **kwargs)

    monkeypatch.setattr(bounds, "route_lower_bound", counted)
    result = solve(problem, 5.0, SolveCallbacks(), lambda: False, twins=True)
    monkeypatch.undo()
    converged = bounds.route_lower_bound(problem, 30.0)
    trees = bounds.lower_bound(problem, 0.25, route_s=0.0)
    assert here == []  # not in this process
    assert result.best is not None and result.lower_bound is not None and trees is not None
    assert converged is not None and converged.finished
    assert trees < converged.bound - 1.0
    stated = min(bounds.rounded_up(problem, converged.bound), result.best.verdict.cost)  # integer legs: whole
    assert result.lower_bound == pytest.approx(stated, rel=1e-9)


def test_a_short_solve_starts_no_fresh_twin_but_warms_one_for_the_next(monkeypatch: pytest.MonkeyPatch) -> None:
    """Below COLD_START_S a fresh child would only import beside the parent's search: the portfolio searches
    alone, then starts a child for the next solve; with that child warm, the next short solve twins."""
    monkeypatch.setenv(parallel.ENV, "2")
    standby = parallel._Standby()
    monkeypatch.setattr(parallel, "_standby", standby)
    assert not parallel.starts_in_time(1.0) and parallel.starts_in_time(parallel.COLD_START_S)
    twins: list[parallel.Twin] = []
    real_twin = parallel.Twin
    monkeypatch.setattr(parallel, "Twin", lambda *a: twins.append(real_twin(*a)) or twins[-1])
    problem = compile_spec(cvrp_spec(30))
    result = solve(problem, 1.0, SolveCallbacks(), lambda: False, twins=True)
    assert result.best is not None and result.best.verdict.feasible
    assert twins == [] and standby.ready()
    assert parallel.starts_in_time(1.0)
    solve(problem, 1.0, SolveCallbacks(), lambda: False, twins=True)
    assert len(twins) == 1
    standby.close()
