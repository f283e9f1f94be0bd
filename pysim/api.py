"""The functions the web worker calls (web/src/worker/worker.ts).

Plain data in (dicts, lists, numbers, strings: what pyodide's toPy makes of a JS object),
plain data out: dicts, lists, floats and 1-D numpy arrays, which pyodide turns into
typed arrays. Field names here are the protocol's (web/src/protocol.ts), camelCase,
because this module is the web's side of the engine; the engine's own names stay in
the engine. Every bad input raises ValueError (or a subclass) naming the field and the
allowed range; the worker sends the message to the page.
"""
from __future__ import annotations

import itertools
import time

import numpy as np

from . import __version__, genome
from .drives import Constant, Table, Wave
from .fish import make_fish
from .model import BACK_BODY, FRONT_BODY, Model, build_model, describe_model
from .network import N_HIDDEN, N_IN, N_OUT, forward_layers
from .params import params_json
from . import trajectory
from .rollout import controller_from_decoded, fish_from_decoded, simulate as _simulate
from .state import initial_state

VERSION = __version__
N_GOALS = 4
MAX_STEPS = 3600  # 60 s of 1/60 s steps: the page plays trajectories, not long runs


class ApiError(ValueError):
    """A request field out of range; the message names the field."""


# ---------------------------------------------------------------- helpers

def _dict(x, what: str) -> dict:
    if x is None:
        return {}
    if not isinstance(x, dict):
        raise ApiError(f"{what}: expected an object, got {type(x).__name__}")
    return x


def _number(d: dict, key: str, default: float, lo: float, hi: float, what: str) -> float:
    v = d.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or not lo <= v <= hi:
        raise ApiError(f"{what}.{key}: {v!r} is not allowed; allowed: a number in [{lo:g}, {hi:g}]")
    return float(v)


def _integer(d: dict, key: str, default: int, lo: int, hi: int, what: str) -> int:
    v = d.get(key, default)
    if isinstance(v, float) and v.is_integer():
        v = int(v)
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise ApiError(f"{what}.{key}: {v!r} is not allowed; allowed: an integer in [{lo}, {hi}]")
    return v


_MODELS: dict = {}


def _model(params) -> Model:
    """Models are immutable and cheap to key: cache the last few by their overrides."""
    params = _dict(params, "params")
    key = tuple(sorted((str(k), repr(v)) for k, v in params.items()))
    if key not in _MODELS:
        if len(_MODELS) > 8:
            _MODELS.clear()
        _MODELS[key] = build_model(params)
    return _MODELS[key]


def checked_genome(d: dict, where: str = "") -> tuple:
    """(layout, genome (n,)) from a request's `groups` and `genome`, or ApiError naming the
    field: unknown groups, a wrong length, or a gene outside its bounds."""
    try:
        lay = genome.layout(d.get("groups", ["network"]))
    except (TypeError, ValueError) as e:
        raise ApiError(f"{where}groups: {e}") from None
    try:
        g = np.asarray(d.get("genome", []), dtype=float)
    except (TypeError, ValueError):
        raise ApiError(f"{where}genome: expected a list of {lay.n} numbers") from None
    if g.shape != (lay.n,):
        raise ApiError(f"{where}genome: expected {lay.n} numbers for groups {list(lay.groups)}, got shape {g.shape}")
    bad = ~((g >= lay.lo) & (g <= lay.hi))
    if bad.any():
        i = int(np.argmax(bad))
        gene = lay.genes[i]
        raise ApiError(f"{where}genome[{i}] ({gene.name}) = {float(g[i])!r}: allowed [{gene.lo:g}, {gene.hi:g}]")
    return lay, g


# ---------------------------------------------------------------- describe

def describe(params=None) -> dict:
    """The model, every named parameter and the genome layouts, for the page."""
    model = _model(params)
    raw = describe_model(model)
    bodies = [dict(length=float(b["length"]),
                   height=[float(b["height_front"]), float(b["height_back"])],
                   width=[float(b["width_front"]), float(b["width_back"])],
                   comFromFront=float(b["com_from_front"]), mass=float(b["mass"]))
              for b in raw["bodies"]]
    s0 = initial_state(model, 1)
    rest = _poses(model, s0)[0, 0]                           # (bodies, 3)
    e0 = np.exp(1j * s0.th)[:, None]
    ends = trajectory.spring_ends(model, make_fish(model, 1), (s0.X[:, None] + e0[:, 0] @ model.D.T)[:, None], e0)[0, 0]
    return dict(
        pysimVersion=VERSION,
        model=dict(bodies=bodies, nSprings=2 * len(FRONT_BODY),
                   jointLimitDeg=float(raw["joint_limit_deg"]),
                   goals=[[float(x), float(y)] for x, y in raw["goals"]],
                   goalRadius=float(model.params["goal_radius"]),
                   restPose=[float(v) for v in rest.ravel()],
                   restSpringEnds=[float(v) for v in np.stack((ends.real, ends.imag), -1).ravel()],
                   dt=float(model.dt), steps=int(model.params["steps"]), raw=_plain(raw)),
        params=params_json(),
        drives=drive_fields(),
        network=dict(inputs=["cos θ1", "sin θ1", "cos θ2", "sin θ2"] + [f"spring {i + 1}" for i in range(2 * len(FRONT_BODY))],
                     hidden=N_HIDDEN, outputs=[f"z{j + 1}" for j in range(N_OUT)],
                     inputsDoc="θ1, θ2: signed angles from the forward-left and forward-right vision vectors to the goal; "
                               "spring i: (l_i − l0)/(σ l0) clipped to [−1, 1], springs [left 1-3, right 1-3]"),
        genomeLayouts={str(k): genome.layout_json(v) for k, v in genome.EXPERIMENTS.items()},
        # every mix of gene groups ("network,attachments" too) and Table 2's optimiser
        # parameters (defaults and paper|choice), for the evolution cell and share links
        genomeLayoutsByGroups=layouts_by_groups(),
        optimisers=optim_params_json(),
    )


def _plain(x):
    """numpy scalars and arrays inside describe_model's dict -> plain Python."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    return x


# ---------------------------------------------------------------- simulate

def drive_fields() -> list[dict]:
    """The prescribed drives' settings, in params_json's shape (for the page's controls).

    The wave is our teaching tool (the paper drives the springs only by the network);
    z's range (−1, 1) is the paper's.
    """
    d = Wave()
    f = lambda name, default, unit, lo, hi, source, doc: dict(
        name=name, default=float(default), unit=unit, lo=float(lo), hi=float(hi), source=source, doc=doc,
        integer=False, group="drive")
    return [
        f("z", 0.0, "1", -1.0, 1.0, "paper", "controller value of a spring pair"),
        f("amplitude", d.amplitude, "1", 0.0, 1.0, "choice", "travelling wave: amplitude of z"),
        f("frequency", d.frequency, "Hz", 0.0, 30.0, "choice", "travelling wave: frequency"),
        f("phaseLag", d.phase_lag, "rad", -2 * np.pi, 2 * np.pi, "choice",
          "travelling wave: phase lag from each spring pair to the next, head to tail"),
    ]


def _drive(spec: dict, steps: int):
    spec = _dict(spec, "drive")
    kind = spec.get("kind")
    fields = {f["name"]: f for f in drive_fields()}
    if kind == "wave":
        get = lambda k: _number(spec, k, fields[k]["default"], fields[k]["lo"], fields[k]["hi"], "drive")
        return Wave(amplitude=get("amplitude"), frequency=get("frequency"), phase_lag=get("phaseLag"))
    if kind == "constant":
        z = np.asarray(spec.get("z", [0.0, 0.0, 0.0]), dtype=float)
        if z.shape != (3,) or not np.all(np.abs(z) <= 1.0):
            raise ApiError("drive.z: expected 3 numbers in [-1, 1] (one per spring pair)")
        return Constant(z)
    if kind == "table":
        z = np.asarray(spec.get("z", []), dtype=float)
        if z.ndim != 2 or z.shape[1] != 3 or len(z) == 0 or not np.all(np.abs(z) <= 1.0):
            raise ApiError(f"drive.z: expected a table of rows of 3 numbers in [-1, 1], got shape {z.shape}")
        return Table(z)
    raise ApiError(f"drive.kind: {kind!r} is not allowed; allowed: 'wave', 'constant', 'table'")


def simulate(req) -> dict:
    """One trajectory (protocol `Trajectory`): a prescribed drive, or a genome on goals."""
    req = _dict(req, "simulate")
    model = _model(req.get("params"))
    steps = _integer(req, "steps", int(model.params["steps"]), 1, MAX_STEPS, "simulate")
    source = _dict(req.get("source"), "source")
    kind = source.get("kind")
    if kind == "drive":
        fish = make_fish(model, 1)
        controller = _drive(source.get("drive"), steps)
        goals = np.array([0])
    elif kind == "genome":
        lay, g = checked_genome(source, "source.")
        goals = np.asarray(source.get("goals", list(range(N_GOALS))))
        if goals.ndim != 1 or len(goals) == 0 or not np.all(np.isin(goals, np.arange(N_GOALS))):
            raise ApiError("source.goals: expected a list of goal indices in [0, 3]")
        decoded = genome.decode(lay, g[None], genome.defaults_from_params(model.params))
        fish = fish_from_decoded(model, decoded, repeat=len(goals))
        controller = controller_from_decoded(decoded, repeat=len(goals))
    else:
        raise ApiError(f"source.kind: {kind!r} is not allowed; allowed: 'drive', 'genome'")
    r = _simulate(model, fish, controller, goals, steps, record=True)
    return _trajectory(model, fish, r, goals, controller if kind == "genome" else None)


def _poses(model: Model, state) -> np.ndarray:
    """(B, 1, bodies, 3): x, y, θ of each body's centre of mass for one state."""
    p = state.X[:, None] + np.exp(1j * state.th) @ model.D.T
    return np.stack((p.real, p.imag, state.th), axis=-1)[:, None]


def _trajectory(model: Model, fish, r, goals, network=None) -> dict:
    d = trajectory.derive(model, fish, r.record)
    pos, th, ends = d["body_pos"], d["body_heading"], d["spring_ends"]
    F, T1 = d["com"].shape
    frame_major = lambda a: np.ascontiguousarray(np.swapaxes(a, 0, 1))  # (T+1, F, ...)
    pose = np.stack((pos.real, pos.imag, th), axis=-1)
    xy = lambda c: np.stack((c.real, c.imag), axis=-1)
    ends_xy = np.stack((ends[..., 0].real, ends[..., 0].imag, ends[..., 1].real, ends[..., 1].imag), axis=-1)
    goal = d["goal"]
    fitness = np.where(r.bad, np.nan, r.fitness)
    return dict(
        dt=float(model.dt), frames=int(T1), fish=int(F), bodies=int(pos.shape[2]),
        springs=int(ends.shape[2]),
        pose=frame_major(pose).ravel().astype(np.float64),
        depth=frame_major(d["depth"]).ravel().astype(np.float64),
        head=frame_major(xy(d["head"])).ravel().astype(np.float64),
        tail=frame_major(xy(d["tail"])).ravel().astype(np.float64),
        springEnds=frame_major(ends_xy).ravel().astype(np.float32),
        springForce=frame_major(d["spring_force"]).ravel().astype(np.float32),
        goals=np.stack((goal.real, goal.imag), axis=-1).ravel().astype(np.float64),
        fitness=np.asarray(fitness, dtype=np.float64).ravel(),
        springLength=frame_major(d["spring_length"]).ravel().astype(np.float32),
        jointAngle=frame_major(d["joint_angle"]).ravel().astype(np.float32),
        z=frame_major(np.concatenate((np.zeros((F, 1, 3)), d["z"]), axis=1)).ravel().astype(np.float32),
        obs=frame_major(d["obs"]).ravel().astype(np.float32),
        **_activations(network, d["obs"]),
    )


def _activations(network, obs) -> dict:
    """Hidden and output activations of the network at every frame (what it computes
    seeing frame t; its output drives the step after), or empty arrays for a drive."""
    if network is None:
        return dict(hidden=np.zeros(0, np.float32), output=np.zeros(0, np.float32))
    F, T1, n_in = obs.shape
    net = network.net
    tile = lambda a: np.repeat(a, T1, axis=0)  # fish f's weights for each of its T1 frames
    from .network import Net
    hidden, output = forward_layers(Net(tile(net.W1), tile(net.c1), tile(net.W2), tile(net.c2)),
                                    obs.reshape(F * T1, n_in))
    fm = lambda a: np.ascontiguousarray(np.swapaxes(a.reshape(F, T1, -1), 0, 1)).ravel().astype(np.float32)
    return dict(hidden=fm(hidden), output=fm(output))


# ---------------------------------------------------------------- evolution

_RUNS: dict = {}
_IDS = itertools.count(1)


def evolution_start(config) -> dict:
    """Create a run from a protocol EvolutionConfig; the worker steps it."""
    from .evolution import Run, RunConfig  # imported on use: evolution is optional for the page

    c = _dict(config, "config")
    opt_params = _dict(c.get("optimiserParams"), "config.optimiserParams")
    run = Run(RunConfig(
        experiment=None, groups=tuple(c.get("groups", ["network"])),
        optimizer=str(c.get("optimiser", "hybrid")),
        population=_integer(c, "population", 50, 2, 10000, "config"),
        iterations=_integer(c, "iterations", 500, 1, 10**7, "config"),
        seed=_integer(c, "seed", 0, 0, 2**53, "config"),
        optimizer_params=dict(opt_params),
        model_params=dict(_dict(c.get("params"), "config.params"))))
    run_id = f"run-{next(_IDS)}"
    _RUNS[run_id] = run
    return dict(runId=run_id, genomeLength=int(run.layout.n))


def _run(d) -> object:
    run_id = _dict(d, "request").get("runId")
    if run_id not in _RUNS:
        raise ApiError(f"runId: no evolution run {run_id!r}; known: {sorted(_RUNS)}")
    return _RUNS[run_id]


def evolution_step(d) -> dict:
    """One iteration; the protocol's ProgressRecord, with pysim's own record as `raw`."""
    run = _run(d)
    if run.done:
        raise ApiError(f"runId: the run has finished its {run.config.iterations} iterations")
    rec = run.step()
    return dict(iteration=int(rec["iteration"]), phase=str(rec["phase"]),
                best=float(rec["best_ever"]), iterationBest=float(rec["best"]),
                mean=float(rec["mean"]), seconds=float(rec["seconds"]), done=bool(run.done),
                raw=_plain(rec))


def evolution_best(d) -> dict:
    run = _run(d)
    if run.best_genome is None:
        raise ApiError("runId: the run has no best genome yet (step it first)")
    return dict(genome=[float(x) for x in run.best_genome], fitness=float(run.best_fitness),
                groups=list(run.layout.groups))


def evolution_stop(d) -> dict:
    _RUNS.pop(_dict(d, "request").get("runId"), None)
    return dict(state="stopped")


# ---------------------------------------------------------------- benchmark

def bench_iteration(d=None) -> dict:
    """Seconds for one paper-scale evaluation (P random genomes x 4 goals x steps)."""
    from .rollout import evaluate

    d = _dict(d, "bench")
    P = _integer(d, "population", 50, 1, 1000, "bench")
    steps = _integer(d, "steps", 300, 1, MAX_STEPS, "bench")
    repeats = _integer(d, "repeats", 1, 1, 20, "bench")
    model = _model(None)
    lay = genome.layout(("network",))
    decoded = genome.decode(lay, genome.random_genomes(lay, P, np.random.default_rng(0)),
                            genome.defaults_from_params(model.params))
    seconds = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        evaluate(model, decoded, steps=steps)
        seconds.append(time.perf_counter() - t0)
    return dict(seconds=seconds, fishSteps=P * N_GOALS * steps)


# ---------------------------------------------------------------- run files (pysim/api_runs.py)
# checkpoint / restore / check a configuration / validate an imported file
from .api_runs import (as_json, evolution_check, evolution_checkpoint,  # noqa: E402
                       evolution_restore, file_check, genome_analyse, genome_file,
                       layouts_by_groups)
from .optim import params_json as optim_params_json  # noqa: E402
