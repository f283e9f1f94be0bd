"""A run: progress records, pause/stop, checkpoint and resume, a real fish run."""

import json
from types import SimpleNamespace

import numpy as np
import pytest

from pysim.evolution.run import ConfigError, Run, RunConfig


def stand_in(model, d):
    """Cheap evaluate: fitness >= 0 from the decoded arrays, shaped like rollout.evaluate."""
    per_goal = np.stack(
        [1.0 / (1.0 + np.sum((d.W1 - 0.1 * g) ** 2, axis=(1, 2))) + 1e-4 * d.k.sum(axis=1) / 5000 for g in range(4)], axis=1
    )
    return SimpleNamespace(fitness=per_goal.prod(axis=1), per_goal=per_goal, flags=np.zeros(len(per_goal), bool))


def _cfg(**kw):
    base = dict(experiment=2, population=10, iterations=30, seed=3, optimizer_params={"patience": 3})
    return RunConfig(**{**base, **kw})


def test_progress_records_and_history():
    run = Run(_cfg(), evaluate=stand_in)
    recs = list(run)
    assert [r["iteration"] for r in recs] == list(range(1, 31)) and run.done
    r = recs[-1]
    assert set(r) >= {"iteration", "phase", "best", "mean", "best_per_goal", "best_ever", "genome", "seconds"}
    assert r["phase"] in ("PSO", "GA") and len(r["genome"]) == 132
    assert r["best_ever"] == max(x["best"] for x in recs) == run.best_fitness
    assert np.prod(r["best_ever_per_goal"]) == pytest.approx(r["best_ever"], rel=1e-12)
    assert {x["phase"] for x in recs} == {"PSO", "GA"}  # patience 3 forces switches
    assert run.history["best"] == [x["best"] for x in recs]
    assert recs[-1]["best_ever"] > recs[0]["best"]


def test_each_iteration_evaluates_the_whole_population_once():
    calls = []

    def counting(model, d):
        calls.append(d.population)
        return stand_in(model, d)

    list(Run(_cfg(iterations=5, population=12), evaluate=counting))
    assert calls == [12] * 5


def test_stop_pauses_between_iterations_and_iteration_continues():
    run = Run(_cfg(), evaluate=stand_in)
    for rec in run:
        if rec["iteration"] == 7:
            run.stop()
    assert run.iteration == 7
    rest = list(run)
    assert rest[0]["iteration"] == 8 and run.iteration == 30


def _numbers(run):
    return run.history["best"], run.history["mean"], run.history["phase"], run.best_genome.tolist()


@pytest.mark.parametrize("optimiser", ["hybrid", "pso", "ga"])
def test_checkpoint_and_resume_equal_an_uninterrupted_run(optimiser):
    whole = Run(_cfg(optimizer=optimiser, optimizer_params={}), evaluate=stand_in)
    list(whole)
    part = Run(_cfg(optimizer=optimiser, optimizer_params={}), evaluate=stand_in)
    for rec in part:
        if rec["iteration"] == 13:
            part.stop()
    state = json.loads(json.dumps(part.state_dict(), allow_nan=False))
    resumed = Run.from_state(state, evaluate=stand_in)
    list(resumed)
    assert _numbers(resumed) == _numbers(whole)


def test_same_seed_same_numbers_other_seed_others():
    a, b, c = (Run(_cfg(seed=s), evaluate=stand_in) for s in (1, 1, 2))
    for r in (a, b, c):
        list(r)
    assert _numbers(a) == _numbers(b) and _numbers(a) != _numbers(c)


def test_config_stores_every_parameter_and_checks_ranges():
    cfg = _cfg()
    assert cfg.groups == ("network", "springs") and cfg.experiment == 2
    assert cfg.optimizer_params["patience"] == 3 and cfg.optimizer_params["ga"]["blx_alpha"] == 0.5
    assert cfg.model_params["k"] == 5000.0 and cfg.model_params["steps"] == 300
    assert RunConfig(experiment=1, groups=("network", "attachments")).experiment is None
    with pytest.raises(ConfigError, match=r"population = 1: allowed an integer in \[2, 10000\]"):
        _cfg(population=1)
    with pytest.raises(ConfigError, match=r"experiment = 5: allowed \[1, 2, 3, 4\]"):
        _cfg(experiment=5)
    with pytest.raises(ConfigError) as e:
        _cfg(model_params={"steps": 0})
    assert (e.value.field, e.value.allowed, e.value.got) == ("model_params.steps", "an integer in [1, 100000] steps", 0)


def test_a_30_iteration_fish_run_raises_the_best_fitness():
    # experiment 1, 8 genomes x 4 goals, 1 s trials (60 steps) to keep it quick
    run = Run(RunConfig(experiment=1, population=8, iterations=30, seed=0, model_params={"steps": 60}))
    recs = list(run)
    first, last = recs[0]["best"], recs[-1]["best_ever"]
    assert last > 1.3 * first, (first, last)
    assert all(r["flags"] == 0 for r in recs)


# --- command line: evolve / replay ----------------------------------------------------

from pysim.cli import evolve as cli_evolve  # noqa: E402
from pysim.cli import main  # noqa: E402
from pysim.evolution import run as evolution  # noqa: E402


def cli(argv):
    """Run one subcommand through pysim.cli.main (in this process, so stand-ins apply)."""
    try:
        return main(argv)
    except SystemExit as e:
        return e.code


@pytest.fixture
def cheap_engine(monkeypatch):
    monkeypatch.setattr(evolution, "default_evaluate", stand_in)


def test_cli_evolve_writes_a_run_file_and_resumes(tmp_path, cheap_engine, capsys):
    out = tmp_path / "run.json"
    args = [
        "evolve",
        "--experiment",
        "2",
        "--population",
        "6",
        "--iterations",
        "12",
        "--seed",
        "4",
        "--opt",
        "patience=3",
        "--out",
        str(out),
    ]
    assert cli(args) == 0
    err = capsys.readouterr().err
    assert "12/12" in err and "ETA" in err and "total time" in err
    from pysim.results.files import load_run

    whole = load_run(out)
    assert whole["iteration"] == 12 and whole["config"]["optimizer_params"]["patience"] == 3

    # Ctrl-C after 5 iterations writes a checkpoint; --resume finishes it identically
    calls = []

    def interrupted(model, d):
        calls.append(1)
        if len(calls) == 6:
            raise KeyboardInterrupt
        return stand_in(model, d)

    evolution.default_evaluate, saved = interrupted, evolution.default_evaluate
    part = tmp_path / "part.json"
    try:
        assert cli([*args[:-1], str(part)]) == 130
    finally:
        evolution.default_evaluate = saved
    assert "checkpoint written" in capsys.readouterr().err
    assert load_run(part)["iteration"] == 5
    assert cli(["evolve", "--resume", str(part)]) == 0
    resumed = load_run(part)
    assert resumed["history"]["best"] == whole["history"]["best"]
    assert resumed["best"] == whole["best"]
    assert resumed["optimizer_state"] == whole["optimizer_state"]


BAD_ARGS = [
    (["--experiment", "5"], "--experiment = 5: allowed [1, 2, 3, 4]"),
    (["--population", "1"], "--population = 1: allowed an integer in [2, 10000]"),
    (["--iterations", "0"], "--iterations = 0: allowed an integer in [1, 10000000]"),
    (["--seed", "-1"], "--seed = -1: allowed an integer in [0, "),
    (
        ["--evolve", "network,fins"],
        "--evolve = 'network,fins': allowed gene groups from ['network', 'springs', 'attachments', 'bodyplan']",
    ),
    (["--optimizer", "cma"], "--optimizer = 'cma': allowed one of ['ga', 'hybrid', 'pso']"),
    (["--opt", "pso.w=-1"], "--opt pso.w = -1: allowed a number in [0, 10]"),
    (["--opt", "inertia=1"], "--opt inertia = 1: allowed a HybridParams field: ['ga', 'min_improvement', "),
    (["--param", "sigma=2"], "--param sigma = 2: allowed a number in [0, 0.5]"),
    (["--param", "warp=1"], "--param warp = 'warp': allowed a known parameter: rho, g, "),
    (["--checkpoint-every", "-1"], "--checkpoint-every = -1: allowed"),
]


@pytest.mark.parametrize("extra, message", BAD_ARGS, ids=[b[0][0] + b[0][1] for b in BAD_ARGS])
def test_cli_bad_argument_names_the_flag(tmp_path, capsys, extra, message):
    assert cli(["evolve", "--out", str(tmp_path / "x.json"), *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "x.json").exists()


def test_cli_bad_files_and_resume_arguments(tmp_path, cheap_engine, capsys):
    assert cli(["evolve", "--experiment", "1"]) == 2
    assert "--out: required" in capsys.readouterr().err
    assert cli(["evolve", "--resume", str(tmp_path / "nope.json")]) == 2
    assert "nope.json: cannot read" in capsys.readouterr().err
    out = tmp_path / "r.json"
    assert cli(["evolve", "--population", "4", "--iterations", "3", "--out", str(out)]) == 0
    capsys.readouterr()
    assert cli(["evolve", "--resume", str(out), "--population", "8"]) == 2
    assert "--population: a resumed run keeps its configuration" in capsys.readouterr().err
    assert cli(["evolve", "--resume", str(out), "--iterations", "2"]) == 2
    assert "--iterations = 2: allowed an integer in [3, 10000000]" in capsys.readouterr().err
    assert cli(["evolve", "--resume", str(out), "--iterations", "5", "--quiet"]) == 0
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "pysim-run", "version": 9}')
    assert cli(["replay", str(bad)]) == 2
    assert "version = 9 is not supported; allowed: [1, 2]" in capsys.readouterr().err
    assert cli(["replay", str(out), "--goal", "4"]) == 2
    assert "--goal = 4: allowed an integer in [0, 3]" in capsys.readouterr().err
    assert cli(["evolve", "--population", "x", "--out", str(out)]) == 2  # argparse


def test_cli_replay_reproduces_the_stored_goal_fitness(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert (
        cli(
            [
                "evolve",
                "--experiment",
                "3",
                "--population",
                "4",
                "--iterations",
                "2",
                "--param",
                "steps=30",
                "--out",
                str(out),
                "--quiet",
            ]
        )
        == 0
    )
    traj = tmp_path / "t.json"
    assert cli(["replay", str(out), "--goal", "2", "--out", str(traj)]) == 0
    from pysim.results.files import load_genome, load_run

    stored = load_run(out)["best"]["per_goal"][2]
    _, fitness = cli_evolve.replay(load_genome(out), 2)
    assert fitness == pytest.approx(stored, rel=1e-9)
    assert json.loads(traj.read_text())  # written, plain JSON
