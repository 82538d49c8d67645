"""The API sits under the pages: no module of app/api imports app/web, at module level or in a function.

The pages build on the API (its sessions, errors, serialised documents and the login cookie), so an import
the other way would make the two one tangle again. Every import statement counts here, wherever it is.
"""

from __future__ import annotations

import ast
from pathlib import Path

APP = Path(__file__).resolve().parents[1] / "app"


def imported_modules(path: Path) -> set[str]:
    """Every module an import statement anywhere in the file names (absolute imports; app/ uses no others)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module is not None:
            found.add(node.module)
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
    return found


def _is_web(module: str) -> bool:
    return module == "app.web" or module.startswith("app.web.")


def test_no_module_of_app_api_imports_app_web() -> None:
    offenders = {
        str(path.relative_to(APP.parent)): sorted(m for m in imported_modules(path) if _is_web(m))
        for path in sorted((APP / "api").rglob("*.py"))
    }
    assert {path: found for path, found in offenders.items() if found} == {}


def test_the_walk_sees_function_level_imports(tmp_path: Path) -> None:
    """A walk that missed imports inside functions would pass the test above for nothing."""
    module = tmp_path / "m.py"
    module.write_text("def f():\n    from app.web.rendering import render\n\n\ndef g():\n    import app.web\n")
    assert {m for m in imported_modules(module) if _is_web(m)} == {
        "app.web.rendering",
        "app.web.rendering.render",
        "app.web",
    }
    assert imported_modules(APP / "api" / "guards.py")  # the real files parse and have imports
