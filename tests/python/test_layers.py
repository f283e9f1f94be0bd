"""pysim is built in layers, and imports point down only: a module imports its own layer
or a lower one, never a higher one (imports inside functions count too).

    base       pysim (the version), pysim.errors, pysim.arrays (array types), pysim.spec (ranges): what every layer uses
    engine     pysim.engine: model, fish, physics, network, drives, fitness, genome, rollout
    usercode   pysim.usercode: the student's code, run against the engine
    evolution  pysim.evolution: optimisers and the run, whose fitness may be the student's
    results    pysim.results: files, export, analysis and claims of runs and genomes
    edges      pysim.api (the page), pysim.cli, pysim.tools, pysim.__main__
"""

from pathlib import Path

from test_imports import PYSIM, import_edges, module_name

LAYERS = (
    ("base", ("pysim", "pysim.errors", "pysim.arrays", "pysim.spec")),
    ("engine", ("pysim.engine",)),
    ("usercode", ("pysim.usercode",)),
    ("evolution", ("pysim.evolution",)),
    ("results", ("pysim.results",)),
    ("edges", ("pysim.api", "pysim.cli", "pysim.tools", "pysim.__main__")),
)


def layer_of(module: str) -> int | None:
    """The index in LAYERS of a pysim module (the package pysim itself is base only as
    itself: a new module at the top must be put in a layer)."""
    for i, (_, prefixes) in enumerate(LAYERS):
        for p in prefixes:
            if module == p or (p != "pysim" and module.startswith(p + ".")):
                return i
    return None


def violations(root: Path = PYSIM) -> list[str]:
    out = [
        f"{path.relative_to(root.parent)}: {module_name(path, root)} is in no layer (put it in a subpackage of LAYERS)"
        for path in sorted(root.rglob("*.py"))
        if layer_of(module_name(path, root)) is None
    ]
    for name, line, target in import_edges(root):
        mine, theirs = layer_of(name), layer_of(target)
        if mine is not None and theirs is not None and theirs > mine:
            where = Path(*name.split(".")).with_suffix(".py")
            if not (root.parent / where).exists():
                where = Path(*name.split("."), "__init__.py")
            out.append(f"{where}:{line}: {name} ({LAYERS[mine][0]}) imports {target} ({LAYERS[theirs][0]})")
    return out


def test_every_pysim_import_points_to_its_own_layer_or_a_lower_one():
    bad = violations()
    assert not bad, "a lower layer imports a higher one:\n" + "\n".join(bad)


def test_every_layer_has_modules():
    found = {layer_of(module_name(p)) for p in PYSIM.rglob("*.py")}
    assert found == set(range(len(LAYERS)))


def test_a_planted_upward_import_is_reported_with_its_file_and_line(tmp_path):
    """The check itself, on a small tree: an upward import inside a function, and a
    module at the top that no layer holds."""
    tree = tmp_path / "pysim"
    (tree / "engine").mkdir(parents=True)
    (tree / "results").mkdir()
    for f in ("__init__.py", "errors.py", "engine/__init__.py", "results/__init__.py", "results/files.py", "stray.py"):
        (tree / f).write_text("")
    (tree / "engine" / "model.py").write_text("from .. import errors\n\n\ndef f():\n    from ..results import files\n")
    assert violations(tree) == [
        "pysim/stray.py: pysim.stray is in no layer (put it in a subpackage of LAYERS)",
        "pysim/engine/model.py:5: pysim.engine.model (engine) imports pysim.results.files (results)",
    ]
