"""The page's files: validate an imported run or genome file, write a genome file, and
re-simulate a genome to measure it (the gallery and imported genomes), or to show and
measure it from one simulation (genome_view: the trajectory and the analysis).

Files are validated by pysim.results.files (its errors name the field inside the file).
"""

from __future__ import annotations

import numpy as np

from ..arrays import FloatArray, Json, JsonValue
from ..engine import genome
from ..engine.model import GOALS, Model
from ..engine.params import make_model_params
from ..engine.rollout import Evaluation, GenomeRun, evaluate_recorded, simulate_genome
from ..errors import FieldError
from ..evolution.run import Run
from ..results import analysis, claims, files, realfish
from ..usercode.load import MAX_CODE_CHARS
from . import checks
from .names import camel
from .runs import _overrides, evaluate_genomes, experiment_of, run_summary
from .simulate import _trajectory

# How close a re-simulation must come to a stored fitness to "match". Measured on the
# experiment-1 gallery genome (300 steps, 4 goals): CPython and Pyodide under Node agree
# to 4e-15 (tests/python/test_pyodide.py), but Pyodide in Chromium's worker lands 5.3e-8
# away (the browser's engine computes some libm results in other last bits, and the
# chaotic trial grows them). 1e-6 accepts that and still flags a genome that is not the
# stored one.
MATCH_RTOL = 1e-6


def file_check(d: JsonValue) -> Json:
    """Validate an imported run or genome file (a parsed JSON value) with pysim.results.files.

    Returns {kind: "run", config, iteration, experiment, history, best} or
    {kind: "genome", groups, params, experiment, genome, fitness, perGoal, and fitnessCode
    when the genome was evolved with a student's fitness}.
    """
    f = checks.obj(d, "request").get("file")
    if not isinstance(f, dict):
        raise FieldError("file", "a JSON object (a pysim-run or pysim-genome file)", f)
    fmt = f.get("format")
    if fmt == "pysim-run":
        return run_summary(files.validate_run(f))
    if fmt == "pysim-genome":
        files.validate_genome(f)
        groups = genome.normalise_groups(f["groups"])
        return dict(
            kind="genome",
            groups=list(groups),
            experiment=experiment_of(groups),
            params=_overrides(make_model_params(f["model_params"])),
            genome=[float(v) for v in f["values"]],
            fitness=None if f["fitness"] is None else float(f["fitness"]),
            perGoal=None if f["per_goal"] is None else [float(v) for v in f["per_goal"]],
            # evolved with a student's fitness: `fitness` is of that code, not SPEC §9's
            **({"fitnessCode": f["fitness_code"]} if "fitness_code" in f else {}),
        )
    raise FieldError("file.format", f"one of {list(files.FORMATS)}", fmt)


def genome_file(d: JsonValue) -> Json:
    """A pysim-genome file for a genome the page holds (export of the best)."""
    d = checks.obj(d, "request")
    lay, g = checks.checked_genome(d)
    code = d.get("fitnessCode")  # the student's fitness the genome was evolved with, or None
    if code is not None and (not isinstance(code, str) or len(code) > MAX_CODE_CHARS):
        raise FieldError("fitnessCode", f"null or Python source text of at most {MAX_CODE_CHARS} characters", code)
    params = checks.obj(d.get("params"), "params")
    out = files.genome_to_dict(lay.groups, g, params, d.get("fitness"), d.get("perGoal"), fitness_code=code)
    return files.validate_genome(out)


def genome_analyse(d: JsonValue) -> Json:
    """Re-simulate a genome towards the 4 goals (pysim.results.analysis.replay, as evolution
    evaluates it) and measure it (pysim.results.analysis.analyse: per-goal fitness, reach times,
    head and tail amplitudes, the joint wave, the spring genes).

    d = {groups, genome, params (overrides), fitness (the stored one, or None)}.
    The result adds `fitnessMatches`: whether the re-simulated fitness equals the stored
    one to a relative MATCH_RTOL (None when nothing was stored), `fitnessRelDiff`, the
    genome's `experiment` (None for a mix of groups no experiment uses) and `claims`
    (pysim.results.claims.for_genome: each claim one genome can show, its test, reason, evidence
    and verdict, `indicative` when the claim is another experiment's) and `realFish`
    (pysim.results.realfish.for_genome: each real-fish measure beside its published range,
    with the range's source and where the value lies).
    """
    lay, g, stored, params = _genome_request(d)
    return _analysis(lay, stored, analysis.analyse(_genome_json(lay, g, stored, params)))


def genome_view(d: JsonValue) -> Json:
    """A genome's 4-goal trajectory and its analysis from ONE simulation: {trajectory, analysis},
    `trajectory` what simulate returns for {source: {kind: "genome", genome, groups}, params}
    and `analysis` what genome_analyse returns for d, bit for bit (the same rollout, recorded
    once, measured by pysim.results.analysis.analyse). d = genome_analyse's argument.
    """
    lay, g, stored, params = _genome_request(d)
    model = checks.model(params)  # simulate's model (cached), built from the same overrides
    return _view(model, lay, g, stored, params, simulate_genome(model, lay, g, GOALS, int(model.params["steps"]), record=True))


def _view(model: Model, lay: genome.Layout, g: FloatArray, stored: float | None, params: Json, run: GenomeRun) -> Json:
    """genome_view's answer from a recorded GenomeRun of genome g towards the 4 goals."""
    rep = analysis.replay_of(model, run)
    return {
        "trajectory": _trajectory(model, run.fish, run.rollout, run.controller, rep.traj),
        "analysis": _analysis(lay, stored, analysis.analyse(_genome_json(lay, g, stored, params), rep)),
    }


def evaluate_genomes_riding(d: JsonValue) -> Json:
    """pysim.api's evaluate_genomes (pysim.api.runs.evaluate_genomes), its `views` riding
    through riding_views."""
    return evaluate_genomes(d, riding_views)


def riding_views(run: Run, x: FloatArray, views: JsonValue) -> tuple[Evaluation, list[Json | None]]:
    """Evaluate a run's genomes x (P, n) with genome_view requests riding in the same batch:
    (x's Evaluation, each request's genome_view answer, bit for bit, or None for one that
    cannot ride: another layout or engine parameters than the run's, a student's fitness,
    or a request genome_view would refuse, which the caller then sends as it is)."""
    if not isinstance(views, list) or not views:
        raise FieldError("views", "a non-empty list of genome_view requests", views)
    riders: list[tuple[int, tuple[genome.Layout, FloatArray, float | None, Json]]] = []
    for i, v in enumerate(views):
        try:
            req = _genome_request(v)
            fits = req[0].groups == run.layout.groups and checks.model(req[3]).params == run.model.params
        except FieldError:
            fits = False
        if fits and not run.config.custom_fitness:
            riders.append((i, req))
    if not riders:
        return run.evaluate(run.model, run.decode(x)), [None] * len(views)
    P = len(x)
    batch = np.vstack([x, *[req[1][None, :] for _, req in riders]])
    ev, runs = evaluate_recorded(run.model, run.decode(batch), range(P, P + len(riders)))
    out: list[Json | None] = [None] * len(views)
    for (i, (lay, g, stored, params)), one in zip(riders, runs):
        out[i] = _view(run.model, lay, g, stored, params, one)
    return Evaluation(ev.fitness[:P], ev.per_goal[:P], ev.flags[:P], ev.reached_step[:P]), out


def _genome_request(d: JsonValue) -> tuple[genome.Layout, FloatArray, float | None, Json]:
    """genome_analyse's and genome_view's argument, checked: layout, genome, stored fitness, overrides."""
    d = checks.obj(d, "request")
    lay, g = checks.checked_genome(d)
    stored = d.get("fitness")
    if stored is not None and (isinstance(stored, bool) or not isinstance(stored, (int, float))):
        raise FieldError("fitness", "a number or null", stored)
    return lay, g, stored, checks.obj(d.get("params"), "params")


def _genome_json(lay: genome.Layout, g: FloatArray, stored: float | None, params: Json) -> Json:
    """The genome as pysim.results.files.load_genome gives it (what analysis.analyse reads)."""
    return {"groups": lay.groups, "values": g, "fitness": stored, "model_params": make_model_params(params)}


def _analysis(lay: genome.Layout, stored: float | None, m: Json) -> Json:
    """analysis.analyse's measures in the protocol's names, judged against the stored fitness."""
    # the protocol's names are camelCase (per_goal -> perGoal, reach_time -> reachTime, ...)
    out = {camel(k): v for k, v in checks.plain(m).items()}
    out["fitnessMatches"] = None if stored is None else bool(np.isclose(m["fitness"], float(stored), rtol=MATCH_RTOL, atol=0.0))
    out["fitnessRelDiff"] = None if not stored else float(abs(m["fitness"] / float(stored) - 1.0))
    # the paper's claims judged on this genome (pysim.results.claims, which docs/results.md reads too)
    out["experiment"] = experiment_of(lay.groups)
    out["claims"] = claims.for_genome(m, out["experiment"])
    # its real-fish measures beside the published ranges (pysim.results.realfish, as docs/results.md)
    out["realFish"] = realfish.for_genome(m)
    return out
