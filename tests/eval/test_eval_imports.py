"""app/eval's modules import one another one way, function-level imports counted: cases -> harness and
ablation -> report -> cli, the command's one entry point (app/cli.py's `eval` hands it the arguments)."""

from __future__ import annotations

import ast

from tests.test_import_cycles import APP, cycles, module_names


def every_import_graph(package: str = "app.eval") -> dict[str, set[str]]:
    """module -> the modules of `package` that any import statement in it names, wherever the statement is."""
    known = {name: path for name, path in module_names().items() if name.startswith(package)}
    graph: dict[str, set[str]] = {}
    for module, path in known.items():
        edges: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
            if isinstance(node, ast.Import):
                named = {alias.name for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module is not None:
                named = {node.module, *(f"{node.module}.{alias.name}" for alias in node.names)}
            else:
                continue
            edges |= {name for name in named if name in known and name not in (module, package)}
        graph[module] = edges
    return graph


def test_no_cycle_in_app_eval_even_through_functions() -> None:
    graph = every_import_graph()
    assert "app.eval.cli" in graph and "app.eval.report" in graph["app.eval.cli"]  # the walk sees app/eval
    found = cycles(graph)
    assert not found, "\n".join(" -> ".join(chain) for chain in found)


def test_the_eval_command_has_one_entry_point() -> None:
    """`python -m app eval` only: no second `python -m app.eval` beside it."""
    assert not (APP / "eval" / "__main__.py").exists()
    cli = (APP / "cli.py").read_text(encoding="utf-8")
    assert "from app.eval.cli import main as eval_main" in cli
