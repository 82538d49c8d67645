"""Match or formulate: a spec whose constraints are exactly a library template's is 'matched' with that
template's id; any other combination is 'formulated', with the closest template as its relative.

The library is another package; it is imported when first needed, and its absence (during development)
only means every spec is 'formulated' without a relative.
"""

from __future__ import annotations

from typing import Any, Literal

from app.problem.spec import ProblemSpec


def _template_id(template: Any) -> str | None:
    if template is None:
        return None
    return str(getattr(template, "id", template))


def pathway(spec: ProblemSpec) -> tuple[Literal["matched", "formulated"], str | None]:
    """('matched', id) when a template fits exactly, else ('formulated', closest id or None)."""
    from app.library import match as library

    try:
        exact = library.match_template(spec)
    except Exception:  # a library bug must not fail the interpretation  # noqa: BLE001
        exact = None
    if exact is not None:
        return "matched", _template_id(exact)
    closest = getattr(library, "closest_template", None)
    try:
        relative = closest(spec) if closest is not None else None
    except Exception:  # noqa: BLE001
        relative = None
    return "formulated", _template_id(relative)
