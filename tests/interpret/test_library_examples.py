"""Every template's example request, read by the built-in interpreter, gives that template's example spec.

The library's examples are the requests the product shows first, so a fact the interpreter drops from one
of them (a limit, a window, the objective) would be dropped for every user who clicks it. Parametrized over
the templates found in the library, so a template added later is covered without touching this file.

"Equal" is on the facts a reading decides: the places (labels ignoring case, as the product compares them),
their coordinates and per-place values, the metric, the routes (count, ends, empty routes), the constraints
with their parameters, and the objective. The spec's name is the template author's and is not compared.
"""

from __future__ import annotations

from typing import Any

import pytest

from app.interpret.builtin import interpret
from app.interpret.unread import NOT_READ
from app.library.loader import BUILTIN_DIR, Template, load_template_file
from app.problem.spec import Location, ProblemSpec

TEMPLATES = [load_template_file(path) for path in sorted(BUILTIN_DIR.glob("*.json"))]
_LABEL_FIELDS = ("before", "after", "stop")


def _number(value: float | None) -> float | None:
    return None if value is None else round(float(value), 6)


def _place(loc: Location) -> tuple[Any, ...]:
    window = None if loc.window is None else tuple(_number(v) for v in loc.window)
    coords = tuple(_number(v) for v in (loc.x, loc.y, loc.lat, loc.lon))
    return coords, _number(loc.demand), _number(loc.service_time), window, _number(loc.prize)


def _constraint(data: dict[str, Any]) -> tuple[tuple[str, Any], ...]:
    """One constraint's parameters, labels case-folded and numbers rounded, as a sortable tuple."""
    out = []
    for name, value in sorted(data.items()):
        if name in _LABEL_FIELDS and isinstance(value, str):
            value = value.casefold()
        elif name == "groups":
            value = sorted(sorted(label.casefold() for label in group) for group in value)
        elif isinstance(value, float | int) and not isinstance(value, bool):
            value = _number(value)
        out.append((name, repr(value)))
    return tuple(out)


def facts(spec: ProblemSpec) -> dict[str, Any]:
    """The facts of a spec that a reading of the request decides."""
    routes = spec.routes
    fixed = routes.count is not None
    ends = [routes.ends(i) for i in range(spec.route_slots())]
    return {
        "places": {loc.label.casefold(): _place(loc) for loc in spec.locations},
        "metric": spec.metric.value,
        "count": routes.count,
        "bounds": None if fixed else (routes.min_count, routes.max_count),
        "empty_allowed": routes.empty_allowed if fixed else None,  # a free count never uses an empty route
        "ends": [(e.start.casefold(), e.end.casefold() if e.end else None) for e in ends],
        "order_matters": routes.route_order_matters,
        "constraints": sorted(_constraint(c.model_dump(mode="json")) for c in spec.constraints),
        "objective": spec.objective.value,
    }


def differences(got: ProblemSpec, want: ProblemSpec) -> dict[str, tuple[Any, Any]]:
    """{fact: (read, expected)} for every fact on which the two specs differ."""
    a, b = facts(got), facts(want)
    return {name: (a[name], b[name]) for name in b if a[name] != b[name]}


@pytest.mark.parametrize("template", TEMPLATES, ids=lambda t: t.id)
def test_example_request_reads_as_its_example_spec(template: Template) -> None:
    result = interpret([template.example_request])
    assert result.error is None and result.question is None, result.error or result.question
    assert result.spec is not None
    assert differences(result.spec, template.example_spec) == {}
    assert (result.pathway, result.template) == ("matched", template.id)
    assert not [note for note in result.notes if note.startswith(NOT_READ)]


def test_the_comparison_sees_a_dropped_constraint() -> None:
    """The check itself: a spec without one of the example's constraints is reported as different."""
    template = next(t for t in TEMPLATES if t.example_spec.constraints)
    spec = template.example_spec
    dropped = spec.model_copy(update={"constraints": spec.constraints[1:]})
    assert "constraints" in differences(dropped, spec)
    assert differences(spec, spec) == {}
