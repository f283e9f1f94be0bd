"""pysim's import graph has no cycle (imports inside functions count too: a lazy import
that closes a cycle only hides it). The walk here is shared by test_layers.py."""

import ast
import graphlib
from collections.abc import Iterator
from pathlib import Path

PYSIM = Path(__file__).resolve().parents[2] / "pysim"


def module_name(path: Path, root: Path = PYSIM) -> str:
    parts = path.relative_to(root.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules(root: Path = PYSIM) -> dict[str, Path]:
    return {module_name(p, root): p for p in root.rglob("*.py")}


def import_edges(root: Path = PYSIM) -> Iterator[tuple[str, int, str]]:
    """(module, line, pysim module it imports) for every import in the tree, at any depth."""
    found = modules(root)
    for name, path in sorted(found.items()):
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - node.level + 1]
                    base = ".".join(base + ([node.module] if node.module else []))
                else:
                    base = node.module or ""
                # `from pkg import sub` imports the submodule pkg.sub when there is one
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in found else base for a in node.names]
            else:
                continue
            for t in targets:
                if t in found and t != name:
                    yield name, node.lineno, t


def import_graph() -> dict[str, set[str]]:
    """module -> the pysim modules it imports (anywhere in its source)."""
    graph: dict[str, set[str]] = {m: set() for m in modules()}
    for name, _, target in import_edges():
        graph[name].add(target)
    return graph


def test_the_import_graph_of_pysim_has_no_cycle():
    graph = import_graph()
    assert len(graph) > 30 and "pysim.api.runs" in graph  # the walk found the tree
    assert "pysim.evolution.run" in graph["pysim.api.runs"]  # and its edges
    try:
        list(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as e:
        raise AssertionError(f"import cycle: {' -> '.join(e.args[1])}") from None
