"""The engine gives the same numbers in Pyodide (Node, npm `pyodide` 0.27.7, numpy 2.0.2)
as in CPython: the fixed workload of pysim.tools.crosscheck, compared number by number.

Measured: relative differences up to ~3e-15 over 120 steps (libm's last bits differ);
the test allows 1e-9. `npm test` installs Pyodide and its numpy wheel before pytest runs.
"""

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np

from pysim.tools import crosscheck

ROOT = Path(__file__).resolve().parents[2]
READY = (
    shutil.which("node")
    and (ROOT / "node_modules/pyodide/pyodide.asm.wasm").exists()
    and any((ROOT / "public/pyodide").glob("numpy-*.whl"))
)


def test_pyodide_and_cpython_agree_on_the_same_input():
    # never a skip: without the assets this test fails and says how to get them
    assert READY, "node, node_modules/pyodide or public/pyodide/numpy-*.whl missing: run `npm run setup`"
    p = subprocess.run(
        ["node", str(ROOT / "scripts/pyodide_run.mjs"), "tools.crosscheck.run"], capture_output=True, text=True, timeout=300
    )
    assert p.returncode == 0, p.stderr[-2000:]
    web = json.loads(p.stdout)
    here = crosscheck.run()
    assert web["numpy"] == here["numpy"] == "2.0.2"
    assert web["flags"] == here["flags"]
    for key in ("wave_x", "wave_y", "wave_th", "wave_fitness", "per_goal", "fitness"):
        a, b = np.asarray(here[key], float), np.asarray(web[key], float)
        assert a.shape == b.shape
        assert np.allclose(a, b, rtol=1e-9, atol=1e-9), key
    assert here["wave_x"][-1] > 1.0  # the workload really swims
