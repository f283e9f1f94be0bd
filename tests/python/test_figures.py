"""`python -m pysim figures`: PNGs of a tiny run (when matplotlib is installed), the message
when it is not, and bad input."""

import pathlib
import subprocess
import sys

import numpy as np
import pytest

from pysim.engine import genome
from pysim.results import files

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pysim(*args, pre=""):
    code = pre + "import sys; from pysim.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=ROOT, timeout=120)


@pytest.fixture(scope="module")
def genome_file(tmp_path_factory):
    lay = genome.layout(genome.EXPERIMENTS[3])
    g = genome.random_genomes(lay, 1, np.random.default_rng(3))[0]
    p = tmp_path_factory.mktemp("g") / "tiny.json"
    files.write_json(p, files.genome_to_dict(lay.groups, g, {"steps": 200}))
    return p


def test_figures_written(tmp_path, genome_file):
    # matplotlib is in the test venv (requirements-dev.txt pulls in constraints-figures.txt)
    r = pysim("figures", str(genome_file), str(genome_file), "--out", str(tmp_path), "--label", "a", "--label", "b")
    assert r.returncode == 0, r.stderr
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["compare-head.png", "tiny-joints.png", "tiny-path.png", "tiny-springs.png"]
    for p in tmp_path.iterdir():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000


def test_missing_matplotlib_is_a_clear_message(tmp_path, genome_file):
    r = pysim("figures", str(genome_file), "--out", str(tmp_path), pre="import sys; sys.modules['matplotlib'] = None; ")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert 'matplotlib is not installed; it is the optional extra "figures"' in r.stderr
    assert "constraints-figures.txt" in r.stderr and not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    "args, message",
    [
        (["--name", "x", "a.json", "b.json"], "--name: only with one input file (got 2)"),
        (["--dpi", "5"], "--dpi = 5: allowed"),
        (["--label", "a", "--label", "b"], "--label: give one per file (1), got 2"),
    ],
)
def test_bad_arguments(genome_file, args, message):
    files_ = [a for a in args if a.endswith(".json")] or [str(genome_file)]
    rest = [a for a in args if not a.endswith(".json")]
    r = pysim("figures", *files_, *rest)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr


def test_bad_run_file_names_the_field(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "pysim-run", "version": 3, "pysim_version": "x"}')
    r = pysim("figures", str(bad), "--out", str(tmp_path))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "bad.json: version = 3 is not supported; allowed: [1, 2]" in r.stderr
