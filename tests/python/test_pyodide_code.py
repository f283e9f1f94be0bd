"""The code cell's Python runs the same in Pyodide (Node, as the page's worker runs it) as
in CPython: pysim.tools.codecheck's drive, custom-fitness evolution step and errors."""

import json
import subprocess
from pathlib import Path

import numpy as np

from pysim.tools import codecheck
from test_pyodide import READY

ROOT = Path(__file__).resolve().parents[2]


def test_the_code_cell_gives_the_same_numbers_and_errors_in_pyodide():
    assert READY, "node, node_modules/pyodide or public/pyodide/numpy-*.whl missing: run `npm run setup`"
    p = subprocess.run(
        ["node", str(ROOT / "scripts/pyodide_run.mjs"), "tools.codecheck.run"], capture_output=True, text=True, timeout=600
    )
    assert p.returncode == 0, p.stderr[-2000:]
    web, here = json.loads(p.stdout), codecheck.run()
    assert np.allclose(web["head"], here["head"], rtol=1e-9, atol=1e-9)
    assert np.allclose(web["per_goal"], here["per_goal"], rtol=1e-9, atol=0)
    for key in ("vectorised", "notes", "fitness_notes", "syntax", "runtime"):
        assert web[key] == here[key], key
    assert here["syntax"] == {
        "type": "UserCodeError",
        "kind": "syntax",
        "line": 2,
        "message": "line 2: SyntaxError: '[' was never closed",
    }
    assert here["runtime"]["line"] == 3 and here["runtime"]["stdout"] == "x\n"
