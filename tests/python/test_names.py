"""One name per concept in pysim's code.

The spelling is "optimiser" (as in the prose and the page's wire names: `optimiser`,
`optimiserParams`). Three run-file keys keep "optimizer", and with them the RunConfig
fields that are those keys and the CLI flag `--optimizer`: files and command lines made
before stay valid (docs/run-file-schema.md). No other identifier may spell it so.
"""

import ast
import io
import re
import tokenize
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOURCES = [*(ROOT / "pysim").rglob("*.py"), *(ROOT / "tests/python").glob("*.py"), *(ROOT / "scripts").glob("*.py")]
FORMAT_NAMES = {"optimizer", "optimizer_params", "optimizer_state"}  # run-file keys (config.optimizer, ...)


def other_spelling(paths=SOURCES, root: Path = ROOT) -> list[str]:
    """file:line: name for every identifier spelling "optimiz..." that is not a format name."""
    out = []
    for path in paths:
        for tok in tokenize.generate_tokens(io.StringIO(path.read_text()).readline):
            if tok.type == tokenize.NAME and re.search("optimiz", tok.string, re.I) and tok.string not in FORMAT_NAMES:
                out.append(f"{path.relative_to(root)}:{tok.start[0]}: {tok.string}")
    return out


def test_identifiers_spell_optimiser_except_the_run_files_keys(tmp_path):
    bad = other_spelling()
    assert not bad, "spell it optimiser (only the run files' keys keep optimizer):\n" + "\n".join(bad)
    planted = tmp_path / "x.py"  # the check itself: a format name passes, another name is found
    planted.write_text("def make_optimizer(optimizer_params):\n    return optimizer_params\n")
    assert other_spelling([planted], tmp_path) == ["x.py:1: make_optimizer"]


def test_no_two_pysim_functions_make_under_one_name():
    """A maker (make_*) has one home: make_model_params and make_optimiser_params were
    both make_params."""
    makers = Counter(
        node.name
        for path in (ROOT / "pysim").rglob("*.py")
        for node in ast.parse(path.read_text()).body
        if isinstance(node, ast.FunctionDef) and node.name.startswith("make_")
    )
    assert makers and {n for n, c in makers.items() if c > 1} == set()
