"""`python -m pysim sweep` on Dask: a killed worker loses nothing, a rerun skips complete
run files and resumes partial ones, the summaries hold one row per run."""
import csv
import json
import os
import signal
import subprocess
import sys
import time
from argparse import Namespace
from pathlib import Path

import pytest

from pysim import files
from pysim.cli.sweep import grid, int_list
from pysim.errors import FieldError
from pysim.evolution import Run, RunConfig

ROOT = Path(__file__).resolve().parents[2]
TINY = ["--population", "4", "--param", "steps=30"]


def sweep(*args):
    return subprocess.run([sys.executable, "-m", "pysim", "sweep", "--quiet", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)


def summary(out):
    with open(out / "summary.csv", newline="") as fh:
        return {r["run"]: r for r in csv.DictReader(fh)}


def without_seconds(d):
    d = {k: v for k, v in d.items() if k not in ("format", "version", "pysim_version")}
    d["history"] = {k: v for k, v in d["history"].items() if k != "seconds"}
    return d


def test_a_worker_killed_mid_sweep_loses_nothing(tmp_path):
    from distributed import Client, LocalCluster
    out = tmp_path / "sweep"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        proc = subprocess.Popen([sys.executable, "-m", "pysim", "sweep", "--quiet", "--experiments", "3",
                                 "--seeds", "0-2", "--iterations", "24", "--checkpoint-every", "1", *TINY,
                                 "--out", str(out), "--scheduler", cluster.scheduler_address],
                                cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # wait (minutes on a loaded machine) until both workers have a run half done
        deadline = time.monotonic() + 300
        while True:
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            partial = []
            for f in out.glob("exp*.json"):
                try:
                    partial += [f] if 0 < json.loads(f.read_text())["iteration"] < 24 else []
                except (OSError, ValueError):
                    pass                      # being replaced right now
            if len(partial) >= 2:
                break
            time.sleep(0.05)
        pids = client.run(os.getpid)
        busy = sorted(w for w, keys in client.processing().items() if keys)
        os.kill(pids[busy[0]], signal.SIGKILL)          # a lost worker, mid-run
        _, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err
    rows = summary(out)
    assert sorted(rows) == ["exp3-seed0", "exp3-seed1", "exp3-seed2"]
    assert all(r["iteration"] == "24" and float(r["fitness"]) > 0 for r in rows.values())
    resumed = [name for name, r in rows.items() if r["status"] == "resumed"]
    assert resumed, rows                                # Dask re-ran the lost task on its checkpoint
    # ... and it ends as an uninterrupted run does, bit for bit
    d = files.load_run(out / f"{resumed[0]}.json")
    cfg = {**d["config"], "groups": tuple(d["config"]["groups"])}
    run = Run(RunConfig(**cfg))
    for _ in run:
        pass
    assert without_seconds(d) == without_seconds(json.loads(json.dumps(files.run_to_dict(run))))
    assert float(rows[resumed[0]]["fitness"]) == run.best_fitness


def test_a_rerun_skips_complete_runs_and_resumes_partial_ones(tmp_path):
    out = tmp_path / "sweep"
    args = ["--experiments", "2", "--iterations", "3", "--workers", "1", *TINY, "--out", str(out)]
    first = sweep(*args, "--seeds", "0")
    assert first.returncode == 0, first.stderr
    worker = summary(out)["exp2-seed0"]["worker"]
    assert worker.startswith("tcp://")
    evolve = subprocess.run([sys.executable, "-m", "pysim", "evolve", "--experiment", "2", "--seed", "1",
                             "--iterations", "2", "--population", "4", "--param", "steps=30", "--quiet",
                             "--out", str(out / "exp2-seed1.json")], cwd=ROOT, capture_output=True, text=True)
    assert evolve.returncode == 0, evolve.stderr
    again = sweep(*args, "--seeds", "0-1")
    assert again.returncode == 0, again.stderr
    assert "2 run(s) (1 complete, 1 to resume, 0 to start)" in again.stderr
    rows = summary(out)
    assert rows["exp2-seed0"]["status"] == "complete" and rows["exp2-seed0"]["worker"] == worker
    assert rows["exp2-seed1"]["status"] == "resumed" and rows["exp2-seed1"]["iteration"] == "3"
    r = rows["exp2-seed1"]
    d = files.load_run(out / "exp2-seed1.json")
    assert float(r["fitness"]) == d["best"]["fitness"]
    assert [float(r[f"fitness_goal{i}"]) for i in range(4)] == d["best"]["per_goal"]
    names = d["best"]["names"]
    assert [float(r[f"k{j}"]) for j in range(3)] == [d["best"]["values"][names.index(f"k{j}")] for j in range(3)]
    assert float(r["evolve_seconds"]) == pytest.approx(sum(d["history"]["seconds"]))
    assert r["steps"] == "30" and r["optimizer"] == "hybrid" and r["population"] == "4"
    md = (out / "summary.md").read_text()
    assert md.startswith("# Sweep: 2 of 2 runs") and "| exp2-seed1 | 2 | 1 | hybrid | 4 | 3 | 30 | resumed |" in md
    # the same folder with another configuration: refused before anything runs
    other = sweep(*args[:-6], "--population", "5", "--param", "steps=30", "--out", str(out), "--seeds", "0")
    assert other.returncode == 2 and "Traceback" not in other.stderr
    assert "exp2-seed0.json: config.population = 4 but this sweep asks for 5" in other.stderr


def flags(**kw):
    a = dict(experiments="1", seeds="0", optimizer="hybrid", param=[], population=4, iterations=2,
             out="/nonexistent", checkpoint_every=10)
    return Namespace(**{**a, **kw})


def test_the_grid_names_its_runs_by_the_axes_that_vary():
    pts = grid(flags(experiments="1-2", seeds="0,3", optimizer="hybrid,pso", param=["k=2500,5000", "steps=60"]))
    assert len(pts) == 2 * 2 * 2 * 2
    names = [p["name"] for p in pts]
    assert names[:3] == ["exp1-seed0-k=2500", "exp1-seed0-k=5000", "exp1-seed0-pso-k=2500"]
    assert pts[0]["config"]["model_params"]["steps"] == 60 and pts[1]["config"]["model_params"]["k"] == 5000
    assert int_list("0-2,7,1", "--seeds", 0, 9) == [0, 1, 2, 7]


@pytest.mark.parametrize("kw,message", [
    (dict(experiments="4"), "--experiments: '4' is not allowed; allowed: integers in [1, 3]"),
    (dict(seeds="3-1"), "--seeds: '3-1' is not allowed"),
    (dict(optimizer="pso,cmaes"), "--optimizer: 'pso,cmaes' is not allowed"),
    (dict(param=["k=1,x"]), "--param k: '1,x' is not allowed; allowed: comma-separated numbers"),
    (dict(param=["k=-5"]), "--param k: -5 is not allowed"),
    (dict(population=1), "--population: 1 is not allowed"),
])
def test_bad_sweep_flags_name_the_flag(kw, message):
    with pytest.raises(FieldError) as e:
        grid(flags(**kw))
    assert message in str(e.value)
