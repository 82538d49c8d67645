"""Interpreters: a conversation in, an Interpretation (spec, question or error) out.

`builtin` is rule-based, offline and deterministic: numbers, coordinates in many layouts, tables, CSV,
JSON/YAML, real place names from the installed gazetteer, depots, days, limits, capacities, windows,
precedence; it matches a library template or formulates from the constraint vocabulary.
"""

from app.interpret.types import Interpretation

__all__ = ["Interpretation"]
