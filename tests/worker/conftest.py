"""Worker test set-up.

The worker imports app.pipeline (for RunInput and RunOutcome), which imports app.solve.portfolio. Until
that module exists, a placeholder whose `solve` refuses to run stands in for it, so these tests (which pass
their own execute function and never solve through the portfolio) can run. Once the real module exists the
placeholder is never installed.
"""

from __future__ import annotations

import importlib.util
import sys
import types
from typing import Any

if importlib.util.find_spec("app.solve.portfolio") is None:
    placeholder = types.ModuleType("app.solve.portfolio")

    class SolveResult:  # noqa: D101 - a stand-in type for the annotation in app.pipeline
        pass

    def solve(*args: Any, **kwargs: Any) -> Any:
        raise NotImplementedError("app.solve.portfolio is not written yet")

    placeholder.SolveResult = SolveResult  # type: ignore[attr-defined]
    placeholder.solve = solve  # type: ignore[attr-defined]
    sys.modules["app.solve.portfolio"] = placeholder
