"""Which template a spec is an instance of: the paper's "matched" pathway, decided by structure alone.

A spec's signature is the set of facts that make it one problem type rather than another: the route
shape (one route or several; a fixed or free number), where routes start (one shared depot or one per
route) and end (back at the start, at a fixed other place, or open), whether some stops are optional
(prizes), which constraint kinds it uses and what it minimises. Numbers (capacities, limits, how many
days, coordinates) are parameters, not structure. A spec whose signature equals a template's is matched
to it; any other combination is formulated, and closest_template names the most similar template.
"""

from __future__ import annotations

from collections.abc import Iterable

from app.library.loader import Template, load_templates
from app.problem.spec import ProblemSpec

# How far apart two signatures are: the facts a problem type is named after (route shape, depots, ends,
# optional stops, each constraint kind) weigh 2; a fixed or free number of routes and the objective are
# variations of one type and weigh 1. So "VRPTW plus precedence" sits next to VRPTW, and "days as needed
# under a distance limit" next to the distance-limited days, not next to CVRP.
_LIGHT = {"count": 1, "objective": 1}


def template_signature(spec: ProblemSpec) -> frozenset[str]:
    """The structural description of `spec`, as "aspect:value" strings."""
    routes = spec.routes
    ends = [routes.ends(i) for i in range(spec.route_slots())]
    single = routes.upper_count == 1
    facts = {"shape:single" if single else "shape:multi"}
    if not single:
        facts.add("count:fixed" if routes.count is not None else "count:free")
    facts.add("depots:shared" if len({e.start for e in ends}) == 1 else "depots:per_route")
    if all(e.end is None for e in ends):
        facts.add("end:open")
    elif all(e.end == e.start for e in ends):
        facts.add("end:return")
    elif all(e.end is not None and e.end != e.start for e in ends):
        facts.add("end:fixed")
    else:
        facts.add("end:mixed")
    depots = set(spec.depot_labels())
    if any(loc.prize is not None and loc.label not in depots for loc in spec.locations):
        facts.add("stops:optional")
    facts.update(f"constraint:{c.kind}" for c in spec.constraints)
    facts.add(f"objective:{spec.objective.value}")
    return frozenset(facts)


def _distance(a: frozenset[str], b: frozenset[str]) -> int:
    """Weighted count of the facts in one signature and not the other."""
    return sum(_LIGHT.get(fact.split(":", 1)[0], 2) for fact in a ^ b)


def match_template(spec: ProblemSpec, templates: Iterable[Template] | None = None) -> Template | None:
    """The template whose structure is exactly the spec's, None when no template has it."""
    signature = template_signature(spec)
    for template in load_templates() if templates is None else sorted(templates, key=lambda t: t.id):
        if template_signature(template.example_spec) == signature:
            return template
    return None


def closest_template(spec: ProblemSpec, templates: Iterable[Template] | None = None) -> Template | None:
    """The most similar template: fewest weighted differences, then most facts shared, then by id.

    None only for an empty library; an exact match is its own closest template.
    """
    signature = template_signature(spec)
    candidates = load_templates() if templates is None else list(templates)

    def rank(template: Template) -> tuple[int, int, str]:
        other = template_signature(template.example_spec)
        return _distance(signature, other), -len(signature & other), template.id

    return min(candidates, key=rank, default=None)
