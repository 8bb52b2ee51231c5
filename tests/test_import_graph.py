"""No import cycle between dynco modules, counting every import statement in a file:
top-level, inside functions and under `if TYPE_CHECKING:` alike."""
from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = {"dynco.dsl": ROOT / "dsl", "dynco.compiler": ROOT / "compiler",
            "dynco.features": ROOT / "features"}


def _modules() -> dict[str, Path]:
    """Every dynco module of dsl/, compiler/ and features/ by dotted name (a package by its __init__)."""
    modules = {}
    for package, folder in PACKAGES.items():
        for path in folder.rglob("*.py"):
            parts = list(path.relative_to(folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            modules[".".join([package, *parts])] = path
    return modules


def _imported(name: str, path: Path, tree: ast.AST, modules: dict[str, Path]) -> set[str]:
    """The dynco modules that the import statements of one module name."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{anchor}.{base}" if base else anchor
            for alias in node.names:
                submodule = f"{base}.{alias.name}"
                found.add(submodule if submodule in modules else base)
    return found & modules.keys()


def import_graph() -> nx.DiGraph:
    modules = _modules()
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for name, path in modules.items():
        tree = ast.parse(path.read_text(), str(path))
        graph.add_edges_from((name, target) for target in _imported(name, path, tree, modules)
                             if target != name)
    return graph


def test_the_graph_sees_every_module():
    graph = import_graph()
    assert "dynco.compiler.pipeline" in graph and "dynco.dsl.expr" in graph
    assert graph.number_of_edges() > graph.number_of_nodes()


def test_no_import_cycle():
    cycles = [" -> ".join(c + c[:1]) for c in nx.simple_cycles(import_graph())]
    assert not cycles, "import cycles:\n" + "\n".join(sorted(cycles))
