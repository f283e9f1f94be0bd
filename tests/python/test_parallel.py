"""`evolve --workers N` (pysim/evolution/parallel.py): a pool of evaluation processes gives the same
run file as one process, bit for bit; each process has one BLAS thread."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pysim.engine import genome
from pysim.engine.model import build_model
from pysim.evolution.parallel import EvaluationPool, chunks
from pysim.engine.rollout import evaluate

ROOT = Path(__file__).resolve().parents[2]


def evolve(tmp_path, workers, *extra):
    out = tmp_path / f"w{workers}.json"
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "pysim",
            "evolve",
            "--experiment",
            "3",
            "--population",
            "7",
            "--iterations",
            "6",
            "--param",
            "steps=40",
            "--seed",
            "5",
            "--quiet",
            "--workers",
            str(workers),
            "--out",
            str(out),
            *extra,
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stderr
    return json.loads(out.read_text())


def test_evolve_with_two_workers_writes_the_same_run_file_as_one(tmp_path):
    one, two = evolve(tmp_path, 1), evolve(tmp_path, 2)
    for d in (one, two):
        assert len(d["history"].pop("seconds")) == 6  # wall-clock times differ, nothing else
    assert one["history"]["best"] == two["history"]["best"]
    assert one["history"]["mean"] == two["history"]["mean"]
    assert one["best"] == two["best"] and one["best"]["fitness"] > 0
    assert one == two  # optimiser state and RNG included


def test_the_pool_splits_whole_genomes_and_each_process_has_one_blas_thread():
    assert chunks(7, 2) == [(0, 4), (4, 7)]
    assert chunks(3, 8) == [(0, 1), (1, 2), (2, 3)]  # never an empty chunk
    m = build_model(dict(steps=30))
    lay = genome.layout(genome.EXPERIMENTS[2])
    dec = genome.decode(lay, genome.random_genomes(lay, 5, np.random.default_rng(1)), genome.defaults_from_params(m.params))
    whole = evaluate(m, dec)
    with EvaluationPool(m.params, 2) as pool:
        assert pool.warm_up() == [1, 1]
        got = pool(m, dec)
        assert len(pool.last_cpu_seconds) == 2 and min(pool.last_cpu_seconds) > 0  # bench reads them
    for f in ("fitness", "per_goal", "flags", "reached_step"):
        assert np.array_equal(getattr(got, f), getattr(whole, f)), f


@pytest.mark.parametrize(
    "value,needle",
    [
        ("0", "--workers: 0 is not allowed; allowed: an integer in [1, 64]"),
        ("65", "--workers: 65 is not allowed"),
        ("x", "argument --workers: invalid int value: 'x'"),
    ],
)
def test_a_bad_worker_count_is_refused_naming_the_flag(tmp_path, capsys, value, needle):
    from pysim.cli import build_parser
    from pysim.cli.evolve import cmd_evolve
    from pysim.errors import FieldError

    try:
        a = build_parser().parse_args(["evolve", "--workers", value, "--out", str(tmp_path / "r.json")])
        with pytest.raises(FieldError) as e:
            cmd_evolve(a)
        message = str(e.value)
    except SystemExit as e:
        assert e.code == 2
        message = capsys.readouterr().err
    assert needle in message and not (tmp_path / "r.json").exists()
