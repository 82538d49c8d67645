"""Put a parsed instance under the benchmark convention, and prove the convention right before any run.

Every system gets the same ProblemSpec: the parser's locations, metric and constraints, with the fleet
set by the data README (one tour for TSPLIB, at most k + max(2, ceil(0.1 k)) routes for CVRPLIB, at most
the file's vehicles for Solomon). The metric is checked, not changed: a parser that measured distances
differently would make every gap meaningless, so that is an error. Where the data has the best-known
routes (.sol), they are verified under the spec and must cost exactly the best-known value; that pins
the distance convention, the labels and the verifier together.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from app.bench.catalog import Instance, fleet_limit
from app.problem.spec import Metric, ProblemSpec
from app.verify import Compiled, compile_spec, verify

EXPECTED_METRIC = {"tsp": Metric.euc_2d, "cvrp": Metric.euc_2d, "vrptw": Metric.euclidean_trunc1}
_ROUTE_LINE = re.compile(r"^\s*Route\s*#?\s*\d+\s*:(.*)$", re.IGNORECASE)


class ConventionError(ValueError):
    """The parsed instance does not match the benchmark convention."""


@dataclass(frozen=True)
class Prepared:
    """The spec every system gets, compiled once for the verifier, and what was adjusted or checked."""

    instance: Instance
    spec: ProblemSpec
    compiled: Compiled
    notes: list[str] = field(default_factory=list)


def prepare(instance: Instance, spec: ProblemSpec) -> Prepared:
    """Apply the fleet rule, check the metric and the constraint kinds, re-check the BKS routes."""
    notes: list[str] = []
    expected = EXPECTED_METRIC[instance.family]
    if spec.metric is not expected:
        raise ConventionError(
            f"{instance.name}: parsed metric is {spec.metric.value}, the convention is {expected.value}"
        )
    kinds = {c.kind for c in spec.constraints}
    wanted = {"tsp": set(), "cvrp": {"capacity"}, "vrptw": {"capacity", "time_windows"}}[instance.family]
    if kinds != wanted:
        raise ConventionError(f"{instance.name}: parsed constraints {sorted(kinds)}, expected {sorted(wanted)}")
    spec = _with_fleet(instance, spec, notes)
    compiled = compile_spec(spec)
    if instance.solution is not None:
        _check_solution(instance, compiled)
        notes.append(f"{instance.name}: the .sol routes verify feasible at exactly the BKS {instance.bks:g}")
    return Prepared(instance, spec, compiled, notes)


def _with_fleet(instance: Instance, spec: ProblemSpec, notes: list[str]) -> ProblemSpec:
    """One closed tour for TSP; otherwise the parser's routes with max_count set to the fleet rule."""
    routes = spec.routes
    if len(spec.depot_labels()) != 1 or routes.each is not None or routes.open_end:
        raise ConventionError(f"{instance.name}: expected one depot with closed routes")
    if instance.family == "tsp":
        if routes.count != 1:
            raise ConventionError(f"{instance.name}: a TSPLIB tour is one route, the parser gave count={routes.count}")
        return spec
    fleet = fleet_limit(instance)
    if routes.count is None and routes.max_count == fleet:
        return spec
    notes.append(
        f"{instance.name}: routes set to at most {fleet} (parser: count={routes.count}, max_count={routes.max_count})"
    )
    updated = {**routes.model_dump(), "count": None, "max_count": fleet}
    return ProblemSpec.model_validate({**spec.model_dump(), "routes": updated})


def read_solution(instance: Instance, spec: ProblemSpec) -> list[list[str]]:
    """A CVRPLIB/Solomon .sol as stop labels: customer c is the c-th location after the depot in file
    order (node c+1 in a .vrp, CUST NO. c in a Solomon file)."""
    assert instance.solution is not None
    labels = [loc.label for loc in spec.locations]
    routes = []
    for line in instance.solution.read_text().splitlines():
        match = _ROUTE_LINE.match(line)
        if match:
            routes.append([labels[int(token)] for token in match.group(1).split()])
    return routes


def _check_solution(instance: Instance, compiled: Compiled) -> None:
    try:
        routes = read_solution(instance, compiled.spec)
    except (IndexError, ValueError) as exc:
        raise ConventionError(f"{instance.name}: the .sol does not fit the parsed locations ({exc})") from exc
    verdict = verify(compiled, routes)
    if not verdict.feasible:
        raise ConventionError(f"{instance.name}: the BKS routes are infeasible here: {verdict.messages()[:3]}")
    if abs(verdict.cost - instance.bks) > 1e-6 * max(1.0, instance.bks):
        raise ConventionError(
            f"{instance.name}: the BKS routes cost {verdict.cost:.6f} here, the file says {instance.bks:g}"
        )
