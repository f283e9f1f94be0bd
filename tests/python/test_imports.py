"""pysim's import graph has no cycle (imports inside functions count too: a lazy import
that closes a cycle only hides it). The walk here is shared by test_layers.py."""

import ast
import graphlib
import subprocess
import sys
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


def function_level_imports(root: Path = PYSIM) -> Iterator[tuple[str, int, str]]:
    """(file, line, source line) of every import inside a function, at any depth."""
    for path in sorted(root.rglob("*.py")):
        lines = path.read_text().splitlines()

        def visit(node: ast.AST, in_function: bool) -> Iterator[ast.stmt]:
            for child in ast.iter_child_nodes(node):
                if in_function and isinstance(child, (ast.Import, ast.ImportFrom)):
                    yield child
                yield from visit(child, in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)))

        for node in visit(ast.parse("\n".join(lines), str(path)), False):
            yield str(path.relative_to(root.parent)), node.lineno, lines[node.lineno - 1]


def test_imports_sit_at_module_level_unless_a_comment_says_why_they_wait():
    """An import inside a function hides the module's dependencies; the few that must wait
    (an optional extra, a platform-only module) say so with `# lazy: <why>` on their line."""
    bare = [f"{f}:{n}: {text.strip()}" for f, n, text in function_level_imports() if "# lazy: " not in text]
    assert not bare, "imports inside functions without `# lazy: <why>`:\n" + "\n".join(bare)
    assert len(list(function_level_imports())) <= 5  # matplotlib (2), distributed (2), resource


def test_the_pages_boot_imports_only_the_engine_side():
    """The worker boots with `import pysim.api`: no command line, tools, process pool or
    optional extra comes with it (each costs Pyodide start-up time, or is not there)."""
    code = "import sys, pysim.api; print(' '.join(sorted(sys.modules)))"
    loaded = set(
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=PYSIM.parent).stdout.split()
    )
    assert "pysim.api" in loaded and "pysim.results.claims" in loaded
    unwanted = (
        "pysim.cli",
        "pysim.tools",
        "pysim.evolution.parallel",
        "multiprocessing",
        "concurrent",
        "threadpoolctl",
        "matplotlib",
        "distributed",
        "dask",
        "argparse",
    )
    assert not {m for m in loaded if m.split(".")[0] in unwanted or m.startswith(unwanted)}
