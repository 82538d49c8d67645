"""No module of app/ imports, directly or through others, a module that imports it back.

The graph is built from the source with ast, not by importing: an edge is an import statement that runs when
the module is imported (at module level, also inside a module-level try, if or with; not inside a function,
and not under `if TYPE_CHECKING:`, which never runs). Importing app.a.b also runs the packages' __init__.py
files (app.a), so those are edges too, except a module's own packages, which Python has imported before it.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

APP = Path(__file__).resolve().parents[1] / "app"
ROOT = APP.name


def module_names(root: Path = APP) -> dict[str, Path]:
    """Every module and package of app/, by dotted name (a package by its __init__.py)."""
    found: dict[str, Path] = {}
    for path in sorted(root.rglob("*.py")):
        parts = path.relative_to(root.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        found[".".join(parts)] = path
    return found


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _run_at_import(body: list[ast.stmt]) -> Iterator[ast.Import | ast.ImportFrom]:
    """The import statements a module runs when it is imported (functions' bodies run later, if ever)."""
    for node in body:
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        elif isinstance(node, ast.If):
            if not _is_type_checking(node.test):
                yield from _run_at_import(node.body)
            yield from _run_at_import(node.orelse)
        elif isinstance(node, ast.Try | ast.TryStar):
            for block in (node.body, node.orelse, node.finalbody, *(h.body for h in node.handlers)):
                yield from _run_at_import(block)
        elif isinstance(node, ast.With | ast.AsyncWith | ast.For | ast.AsyncFor | ast.While):
            yield from _run_at_import(node.body)
            yield from _run_at_import(getattr(node, "orelse", []))
        elif isinstance(node, ast.ClassDef):  # a class body runs at import
            yield from _run_at_import(node.body)


def _ancestors(name: str) -> list[str]:
    parts = name.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts))]


def _targets(module: str, is_package: bool, node: ast.Import | ast.ImportFrom, known: dict[str, Path]) -> set[str]:
    """The app modules one import statement runs (not yet counting their packages)."""
    if isinstance(node, ast.Import):
        return {alias.name for alias in node.names}
    if node.level:
        package = module if is_package else module.rpartition(".")[0]
        for _ in range(node.level - 1):
            package = package.rpartition(".")[0]
        base = f"{package}.{node.module}" if node.module else package
    else:
        base = node.module or ""
    found = {base}
    for alias in node.names:
        if f"{base}.{alias.name}" in known:  # `from package import submodule`
            found.add(f"{base}.{alias.name}")
    return found


def import_graph(root: Path = APP) -> dict[str, set[str]]:
    """module -> the app modules it runs when imported, packages' __init__ included."""
    known = module_names(root)
    graph: dict[str, set[str]] = {}
    for module, path in known.items():
        is_package = path.name == "__init__.py"
        own = set(_ancestors(module))
        edges: set[str] = set()
        for node in _run_at_import(ast.parse(path.read_text(encoding="utf-8"), filename=str(path)).body):
            for target in _targets(module, is_package, node, known):
                for name in [*_ancestors(target), target]:
                    if name in known and name != module and name not in own:
                        edges.add(name)
        graph[module] = edges
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle (a module chain back to its start) for each strongly connected group of modules."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    groups: list[set[str]] = []

    def connect(node: str) -> None:  # Tarjan's algorithm; app/ is small enough for recursion
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in sorted(graph.get(node, ())):
            if nxt not in index:
                connect(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            group = set()
            while True:
                member = stack.pop()
                on_stack.discard(member)
                group.add(member)
                if member == node:
                    break
            if len(group) > 1 or node in graph.get(node, ()):
                groups.append(group)

    for node in sorted(graph):
        if node not in index:
            connect(node)
    return [_chain(graph, group) for group in groups]


def _chain(graph: dict[str, set[str]], group: set[str]) -> list[str]:
    """The shortest cycle through the group's first module (breadth first, inside the group)."""
    start = min(group)
    parent: dict[str, str] = {}
    frontier = [start]
    while frontier:
        following: list[str] = []
        for node in frontier:
            for nxt in sorted(graph[node] & group):
                if nxt == start:
                    chain = [node]
                    while chain[-1] != start:
                        chain.append(parent[chain[-1]])
                    return [*reversed(chain), start]
                if nxt not in parent:
                    parent[nxt] = node
                    following.append(nxt)
        frontier = following
    raise AssertionError(f"no cycle in {sorted(group)}")  # pragma: no cover - Tarjan found one


def test_no_import_cycle() -> None:
    found = cycles(import_graph())
    assert not found, "import cycles in app/:\n" + "\n".join(" -> ".join(chain) for chain in found)


def test_the_graph_sees_app() -> None:
    """A broken walk (no modules, no edges) would pass the test above for nothing."""
    graph = import_graph()
    assert "app.pipeline" in graph and "app.config" in graph and "app.library.loader" in graph
    assert "app.config" in graph["app.library.loader"]


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "app"
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


@pytest.mark.parametrize(
    ("files", "expected"),
    [
        ({"__init__.py": "", "a.py": "import app.b\n", "b.py": "from app import a\n"}, [["app.a", "app.b", "app.a"]]),
        ({"__init__.py": "", "a.py": "from . import b\n", "b.py": "from .a import x\n"}, [["app.a", "app.b", "app.a"]]),
        (  # through a package's __init__.py: importing app.p.m runs app/p/__init__.py
            {
                "__init__.py": "",
                "p/__init__.py": "from app import a\n",
                "p/m.py": "",
                "a.py": "from app.p.m import f\n",
            },
            [["app.a", "app.p", "app.a"]],
        ),
        ({"__init__.py": "", "a.py": "def f():\n    import app.b\n", "b.py": "import app.a\n"}, []),
        (
            {
                "__init__.py": "",
                "a.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import app.b\n",
                "b.py": "import app.a\n",
            },
            [],
        ),
        (
            {
                "__init__.py": "",
                "a.py": "try:\n    import app.b\nexcept ImportError:\n    pass\n",
                "b.py": "import app.a\n",
            },
            [["app.a", "app.b", "app.a"]],
        ),
        (
            {
                "__init__.py": "",
                "p/__init__.py": "from app.p import m\n",
                "p/m.py": "from app.p import n\n",
                "p/n.py": "",
            },
            [],
        ),
    ],
    ids=["absolute", "relative", "package-init", "in-function", "type-checking", "in-try", "own-package"],
)
def test_cycles_found_as_python_runs_imports(tmp_path: Path, files: dict[str, str], expected: list[list[str]]) -> None:
    assert cycles(import_graph(_tree(tmp_path, files))) == expected
