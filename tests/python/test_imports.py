"""pysim's import graph has no cycle (imports inside functions count too: a lazy import
that closes a cycle only hides it), and the subpackages sit on top of the engine."""

import ast
import graphlib
from pathlib import Path

PYSIM = Path(__file__).resolve().parents[2] / "pysim"


def module_name(path: Path) -> str:
    parts = path.relative_to(PYSIM.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """module -> the pysim modules it imports (anywhere in its source)."""
    modules = {module_name(p): p for p in PYSIM.rglob("*.py")}
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, path in modules.items():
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
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
            else:
                continue
            graph[name] |= {t for t in targets if t in modules and t != name}
    return graph


def test_the_import_graph_of_pysim_has_no_cycle():
    graph = import_graph()
    assert len(graph) > 30 and "pysim.api.runs" in graph  # the walk found the tree
    assert "pysim.evolution.run" in graph["pysim.api.runs"]  # and its edges
    try:
        list(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as e:
        raise AssertionError(f"import cycle: {' -> '.join(e.args[1])}") from None


def test_the_engine_does_not_import_the_edges():
    """api, cli and tools use the engine; the engine never imports them."""
    edges = ("pysim.api", "pysim.cli", "pysim.tools")
    for name, deps in import_graph().items():
        if not name.startswith(edges) and name != "pysim.__main__":
            assert not {d for d in deps if d.startswith(edges)}, name
