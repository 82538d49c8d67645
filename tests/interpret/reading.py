"""The reading the interpreter tests assert on: the spec of a message (or of turns), failing with the
question or error the interpreter answered instead."""

from __future__ import annotations

from app.interpret.builtin import interpret
from app.problem.spec import ProblemSpec


def spec_of(turns: str | list[str]) -> ProblemSpec:
    """The spec the built-in interpreter reads from one message or a conversation."""
    result = interpret([turns] if isinstance(turns, str) else turns)
    assert result.spec is not None, result.question or result.error
    return result.spec


def labels_of(spec: ProblemSpec) -> set[str]:
    return {loc.label for loc in spec.locations}
