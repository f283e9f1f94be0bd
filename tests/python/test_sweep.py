"""`python -m pysim sweep` on Dask: a killed worker loses nothing, a rerun skips complete
run files and resumes partial ones, the summaries hold one row per run."""

import contextlib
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

from pysim.cli.sweep import grid, int_list
from pysim.errors import FieldError
from pysim.evolution.run import Run, RunConfig
from pysim.results import files

ROOT = Path(__file__).resolve().parents[2]
TINY = ["--population", "4", "--param", "steps=30"]


def summary(out):
    with open(out / "summary.csv", newline="") as fh:
        return {r["run"]: r for r in csv.DictReader(fh)}


def without_seconds(d):
    d = {k: v for k, v in d.items() if k not in ("format", "version", "pysim_version")}
    d["history"] = {k: v for k, v in d["history"].items() if k != "seconds"}
    return d


@pytest.fixture(scope="module")
def cluster():
    """A 2-worker LocalCluster (processes, one thread each) for this module's sweeps."""
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as c, Client(c) as client:
        yield c, client


def test_a_worker_killed_mid_sweep_loses_nothing(tmp_path, cluster):
    cluster, client = cluster
    out = tmp_path / "sweep"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "pysim",
            "sweep",
            "--quiet",
            "--experiments",
            "3",
            "--seeds",
            "0-2",
            "--iterations",
            "24",
            "--checkpoint-every",
            "1",
            *TINY,
            "--out",
            str(out),
            "--scheduler",
            cluster.scheduler_address,
        ],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # wait (minutes on a loaded machine) until both workers have a run half done
    deadline = time.monotonic() + 300
    while True:
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        partial = []
        for f in out.glob("exp*.json"):
            with contextlib.suppress(OSError, ValueError):  # being replaced right now
                partial += [f] if 0 < json.loads(f.read_text())["iteration"] < 24 else []
        if len(partial) >= 2:
            break
        time.sleep(0.05)
    pids = client.run(os.getpid)
    busy = sorted(w for w, keys in client.processing().items() if keys)
    os.kill(pids[busy[0]], signal.SIGKILL)  # a lost worker, mid-run
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    rows = summary(out)
    assert sorted(rows) == ["exp3-seed0", "exp3-seed1", "exp3-seed2"]
    assert all(r["iteration"] == "24" and float(r["fitness"]) > 0 for r in rows.values())
    resumed = [name for name, r in rows.items() if r["status"] == "resumed"]
    assert resumed, rows  # Dask re-ran the lost task on its checkpoint
    # ... and it ends as an uninterrupted run does, bit for bit
    d = files.load_run(out / f"{resumed[0]}.json")
    cfg = {**d["config"], "groups": tuple(d["config"]["groups"])}
    run = Run(RunConfig(**cfg))
    for _ in run:
        pass
    assert without_seconds(d) == without_seconds(json.loads(json.dumps(files.run_to_dict(run))))
    assert float(rows[resumed[0]]["fitness"]) == run.best_fitness


def test_a_rerun_skips_complete_runs_and_resumes_partial_ones(tmp_path, cluster, capsys):
    from pysim.cli import build_parser
    from pysim.cli.sweep import cmd_sweep

    out = tmp_path / "sweep"
    args = [
        "sweep",
        "--quiet",
        "--experiments",
        "2",
        "--iterations",
        "3",
        *TINY,
        "--out",
        str(out),
        "--scheduler",
        cluster[0].scheduler_address,
    ]
    assert cmd_sweep(build_parser().parse_args([*args, "--seeds", "0"])) == 0
    worker = summary(out)["exp2-seed0"]["worker"]
    assert worker.startswith("tcp://")
    partial = Run(RunConfig(experiment=2, seed=1, population=4, iterations=2, model_params={"steps": 30}))
    for _ in partial:
        pass
    files.save_run(out / "exp2-seed1.json", partial)  # as a Ctrl-C'd evolve leaves it
    capsys.readouterr()
    assert cmd_sweep(build_parser().parse_args([*args, "--seeds", "0-1"])) == 0
    assert "2 run(s) (1 complete, 1 to resume, 0 to start)" in capsys.readouterr().err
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
    with pytest.raises(FieldError) as e:
        cmd_sweep(build_parser().parse_args([*args, "--seeds", "0", "--population", "5"]))
    assert "exp2-seed0.json: config.population = 4 but this sweep asks for 5" in str(e.value)


def test_only_the_sweep_imports_dask():
    """Dask is an optional extra: neither the engine nor the page's api imports it."""
    from test_imports import PYSIM, module_name

    users = set()
    for path in PYSIM.rglob("*.py"):
        text = path.read_text()
        if any(f"import {m}" in text or f"from {m}" in text for m in ("dask", "distributed")):
            users.add(module_name(path))
    assert users == {"pysim.cli.sweep", "pysim.cli.sweep_run"}


def flags(**kw):
    a = dict(
        experiments="1",
        seeds="0",
        optimizer="hybrid",
        param=[],
        population=4,
        iterations=2,
        out="/nonexistent",
        checkpoint_every=10,
    )
    return Namespace(**{**a, **kw})


def test_the_grid_names_its_runs_by_the_axes_that_vary():
    pts = grid(flags(experiments="1-2", seeds="0,3", optimizer="hybrid,pso", param=["k=2500,5000", "steps=60"]))
    assert len(pts) == 2 * 2 * 2 * 2
    names = [p["name"] for p in pts]
    assert names[:3] == ["exp1-seed0-k=2500", "exp1-seed0-k=5000", "exp1-seed0-pso-k=2500"]
    assert pts[0]["config"]["model_params"]["steps"] == 60 and pts[1]["config"]["model_params"]["k"] == 5000
    assert int_list("0-2,7,1", "--seeds", 0, 9) == [0, 1, 2, 7]


@pytest.mark.parametrize(
    "kw,message",
    [
        (dict(experiments="5"), "--experiments = '5': allowed integers in [1, 4]"),
        (dict(seeds="3-1"), "--seeds = '3-1': allowed"),
        (dict(optimizer="pso,cmaes"), "--optimizer = 'pso,cmaes': allowed"),
        (dict(param=["k=1,x"]), "--param k = '1,x': allowed comma-separated numbers"),
        (dict(param=["k=-5"]), "--param k = -5: allowed"),
        (dict(population=1), "--population = 1: allowed"),
    ],
)
def test_bad_sweep_flags_name_the_flag(kw, message):
    with pytest.raises(FieldError) as e:
        grid(flags(**kw))
    assert message in str(e.value)
