"""scripts/reproduce.py end to end on a tiny run (seconds), and its claim checks."""
import json
import pathlib
import subprocess
import sys

import pytest

from pysim import files

import results_md  # scripts/: on sys.path through pytest's pythonpath (pyproject.toml)

ROOT = pathlib.Path(__file__).resolve().parents[2]

TINY = ["--only", "1,2", "--seeds", "1", "--population", "4", "--iterations", "2",
        "--param", "steps=60", "--no-figures"]


def reproduce(*args):
    return subprocess.run([sys.executable, str(ROOT / "scripts" / "reproduce.py"), *args],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)


def test_tiny_reproduce_writes_runs_results_and_genomes(tmp_path):
    r = reproduce(*TINY, "--root", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "reproduce: total time" in r.stdout
    runs = {e: files.load_run(tmp_path / "docs" / "runs" / f"exp{e}-seed0.json") for e in (1, 2)}
    for e, d in runs.items():
        assert d["iteration"] == 2 and d["config"]["population"] == 4
        assert d["config"]["experiment"] == e and d["config"]["model_params"]["steps"] == 60
    # the best genome of each experiment, in the gallery format, with the index
    index = json.loads((tmp_path / "public" / "genomes" / "index.json").read_text())
    assert index["format"] == "pysim-gallery" and index["version"] == 1
    assert [e["file"] for e in index["genomes"]] == ["exp1.json", "exp2.json"]
    assert index["genomes"][1]["title"] == "Experiment 2" and index["genomes"][1]["seed"] == 0
    assert index["genomes"][1]["description"].startswith("Experiment 2: network and spring")
    for e in (1, 2):
        g = files.load_genome(tmp_path / "public" / "genomes" / f"exp{e}.json")
        assert g["fitness"] == runs[e]["best"]["fitness"] == index["genomes"][e - 1]["fitness"]
        assert g["values"].tolist() == runs[e]["best"]["values"]
    md = (tmp_path / "docs" / "results.md").read_text()
    assert "**Not the paper's scale**: population 4, 2 iterations, 1 seed(s)" in md
    assert "| measure | experiment 1 | experiment 2 |" in md
    f1, f2 = runs[1]["best"]["fitness"], runs[2]["best"]["fitness"]
    verdict = "**holds**" if f2 > f1 else "**does not hold**"
    assert f"1. Experiment 2 beats experiment 1 on every seed: {verdict}. " in md
    assert f"seed 0: {f2:.4g} vs {f1:.4g}" in md
    assert "2. Experiment 3 beats experiment 2 on every seed: not checked." in md
    assert "7. The head swings less in experiment 3: not checked." in md
    assert "largest relative difference from its stored fitness: 0.0e+00" in md
    # a second call finds both runs complete and only rewrites the results
    again = reproduce(*TINY, "--root", str(tmp_path))
    assert again.returncode == 0 and "2 run(s) complete, 0 to do" in again.stdout
    # asking for another population with the same files is refused, naming the field
    other = reproduce(*TINY[:4], "--population", "5", *TINY[6:], "--root", str(tmp_path))
    assert other.returncode == 2 and "Traceback" not in other.stderr
    assert "exp1-seed0.json: config.population = 4 but this command asks for 5" in other.stderr


@pytest.mark.parametrize("args, message", [
    (["--only", "4"], "--only: '4': allowed experiments 1, 2, 3"),
    (["--seeds", "0"], "--seeds: '0': allowed a count in [1, 1000]"),
    (["--param", "steps=0"], "--param: steps: 0 is not allowed; allowed: an integer in [1, 100000] steps"),
    (["--jobs", "0"], "--jobs: 0 is not allowed"),
])
def test_bad_arguments_exit_2_naming_the_flag(tmp_path, args, message):
    r = reproduce(*args, "--root", str(tmp_path))
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "docs").exists()


def _row(e, seed, fitness, k=None, b=None, head=0.1, lag=1.0, ratio=2.0, period=0.3, reach=4.0):
    return {"experiment": e, "seed": seed, "stored_fitness": fitness, "k": k, "b": b,
            "head_amplitude": head, "tail_amplitude": 0.5, "phase_lag": lag,
            "amplitude_ratio": ratio, "period": period, "reach_time": [reach, None, None, None],
            "trial": 5.0}


def test_claim_checks_on_made_up_runs():
    rows = [_row(1, 0, 1e8, head=0.3, period=0.40, reach=None),
            _row(1, 1, 2e8, head=0.3, period=0.40, reach=None),
            _row(2, 0, 3e8, k=[9000, 10500, 11000], b=[0.5, 3, 9], head=0.25, period=0.35),
            _row(2, 1, 1.5e8, k=[9500, 10000, 12500], b=[40, 60, 20], head=0.25, period=0.36),
            _row(3, 0, 5e8, head=0.1, lag=-0.5), _row(3, 1, 6e8, head=0.12, ratio=0.5)]
    v, ev = results_md.claim_2_beats_1(rows)
    assert v is False and "higher on 1 of 2 seeds" in ev and "seed 1: 1.5e+08 vs 2e+08 (×0.75)" in ev
    assert results_md.claim_3_beats_2(rows)[0] is True
    v, ev = results_md.claim_k_twice(rows)                       # median of 6 k values: 10250
    assert v is True and "10250 N/m = 2.05 × 5000" in ev
    v, ev = results_md.claim_b_differs(rows)                     # mean b 4.17 vs 40
    assert v is True and "4.17 to 40 N s/m" in ev
    v, ev = results_md.claim_wave(rows)                          # experiment 3: median lag 0.25
    assert v is True and "experiment 3: median phase lag joint 1→5 0.25 rad" in ev
    assert "head to tail in 1 of 2 runs" in ev
    v, ev = results_md.claim_reach(rows)
    assert v is True and "experiment 2: reached in 2 of 2 runs" in ev
    assert results_md.claim_head(rows) == (
        True, "median peak-to-peak lateral amplitude towards goal 0 — experiment 1: head 0.300 m, "
              "tail 0.500 m; experiment 2: head 0.250 m, tail 0.500 m; experiment 3: head "
              "0.110 m, tail 0.500 m")
    assert results_md.claim_period(rows)[0] is True              # 0.355 s < 0.40 s
    rows[-1]["reach_time"] = [None] * 4
    assert results_md.claim_reach(rows)[0] is False
    assert results_md.claim_k_twice([r for r in rows if r["experiment"] != 2])[0] is None
