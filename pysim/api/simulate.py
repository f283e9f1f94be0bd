"""simulate (one trajectory: a prescribed drive or a genome on goals) and bench_iteration.

simulate's result holds the trajectory as flat, frame-major numpy arrays (the "arrays"
transport: the worker turns them into typed arrays); everything else is plain data.
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

from ..arrays import AnyArray, ComplexArray, FloatArray, Json, JsonValue
from ..engine import genome, trajectory
from ..engine.drives import WAVE, Constant, Network, Table, Wave, Z
from ..engine.fish import Fish, make_fish
from ..engine.model import GOALS, N_GOALS, N_PAIRS, Model
from ..engine.network import Net, forward_layers
from ..engine.rollout import Rollout, evaluate, simulate_genome
from ..engine.rollout import simulate as run_simulation
from ..errors import FieldError
from . import checks
from .describe import WAVE_NAMES

MAX_STEPS = 3600  # 60 s of 1/60 s steps: the page plays trajectories, not long runs
DRIVE_KINDS = ("wave", "constant", "table")
SOURCE_KINDS = ("drive", "genome")


def _z_rows(value: JsonValue, field: str, table: bool) -> FloatArray:
    """z for every spring pair: N_PAIRS numbers, or (table) rows of them, each in Z's range."""
    shape = f"rows of {N_PAIRS} numbers" if table else f"{N_PAIRS} numbers"
    allowed = f"{shape} in [{Z.lo:g}, {Z.hi:g}] (one per spring pair)"
    try:
        z = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise FieldError(field, allowed, value) from None
    ok = z.ndim == 2 and len(z) > 0 and z.shape[1] == N_PAIRS if table else z.shape == (N_PAIRS,)
    if not ok or not np.all((z >= Z.lo) & (z <= Z.hi)):
        raise FieldError(field, allowed, value)
    return z


def _drive(spec: JsonValue) -> Wave | Constant | Table:
    spec = checks.obj(spec, "drive")
    kind = checks.string(spec, "kind", None, DRIVE_KINDS, "drive")
    if kind == "wave":
        get = {
            k: checks.number(
                spec, name, WAVE[k].default, WAVE[k].lo, WAVE[k].hi, "drive", unit="" if WAVE[k].unit == "1" else WAVE[k].unit
            )
            for k, name in WAVE_NAMES.items()
        }
        return Wave(**get)
    if kind == "constant":
        return Constant(_z_rows(spec.get("z", [0.0] * N_PAIRS), "drive.z", table=False))
    return Table(_z_rows(spec.get("z", []), "drive.z", table=True))


def simulate(req: JsonValue) -> Json:
    """One trajectory (protocol `Trajectory`): a prescribed drive, or a genome on goals."""
    req = checks.obj(req, "simulate")
    model = checks.model(req.get("params"))
    steps = checks.integer(req, "steps", int(model.params["steps"]), 1, MAX_STEPS, "simulate")
    source = checks.obj(req.get("source"), "source")
    kind = checks.string(source, "kind", None, SOURCE_KINDS, "source")
    if kind == "drive":
        fish = make_fish(model, 1)
        r = run_simulation(model, fish, _drive(source.get("drive")), np.array([0]), steps, record=True)
        return _trajectory(model, fish, r, None)
    lay, g = checks.checked_genome(source, "source.")
    goals = checks.goals(source.get("goals", list(GOALS)), "source.goals", N_GOALS)
    run = simulate_genome(model, lay, g, goals, steps, record=True)
    return _trajectory(model, run.fish, run.rollout, run.controller)


def _trajectory(
    model: Model, fish: Fish, r: Rollout, network: Network | None = None, derived: dict[str, AnyArray] | None = None
) -> Json:
    """The protocol's Trajectory of a recorded rollout (`derived`: its trajectory.derive,
    when the caller has it already)."""
    d = trajectory.derive(model, fish, r.record) if derived is None else derived
    pos, th, ends = d["body_pos"], d["body_heading"], d["spring_ends"]
    F, T1 = d["com"].shape

    def frame_major(a: AnyArray) -> AnyArray:  # (T+1, F, ...)
        return np.ascontiguousarray(np.swapaxes(a, 0, 1))

    pose = np.stack((pos.real, pos.imag, th), axis=-1)

    def xy(c: ComplexArray) -> FloatArray:
        return np.stack((c.real, c.imag), axis=-1)

    ends_xy = np.stack((ends[..., 0].real, ends[..., 0].imag, ends[..., 1].real, ends[..., 1].imag), axis=-1)
    # an absent spring of a body plan is built as SAFE_PAIR (fish.py): its ends and length
    # are NaN here, so nothing can draw or plot the placeholder (its force is 0 anyway)
    on = fish.on[:, None, :]  # (F, 1, S)
    ends_xy = np.where(on[..., None], ends_xy, np.nan)
    length = np.where(on, d["spring_length"], np.nan)
    goal = d["goal"]
    fitness = np.where(r.bad, np.nan, r.fitness)
    return dict(
        dt=float(model.dt),
        frames=int(T1),
        fish=int(F),
        bodies=int(pos.shape[2]),
        springs=int(ends.shape[2]),
        pairs=int(fish.n_pairs),
        inputs=int(d["obs"].shape[2]),
        springOn=[bool(x) for x in fish.on.ravel()],
        springBodies=[int(x) for x in fish.ends.ravel()],
        pose=frame_major(pose).ravel().astype(np.float64),
        depth=frame_major(d["depth"]).ravel().astype(np.float64),
        head=frame_major(xy(d["head"])).ravel().astype(np.float64),
        tail=frame_major(xy(d["tail"])).ravel().astype(np.float64),
        springEnds=frame_major(ends_xy).ravel().astype(np.float32),
        springForce=frame_major(d["spring_force"]).ravel().astype(np.float32),
        goals=np.stack((goal.real, goal.imag), axis=-1).ravel().astype(np.float64),
        fitness=np.asarray(fitness, dtype=np.float64).ravel(),
        springLength=frame_major(length).ravel().astype(np.float32),
        jointAngle=frame_major(d["joint_angle"]).ravel().astype(np.float32),
        z=frame_major(np.concatenate((np.zeros((F, 1, fish.n_pairs)), d["z"]), axis=1)).ravel().astype(np.float32),
        obs=frame_major(d["obs"]).ravel().astype(np.float32),
        **_activations(network, d["obs"]),
    )


def _activations(network: Network | None, obs: FloatArray) -> Json:
    """Hidden and output activations of the network at every frame (what it computes
    seeing frame t; its output drives the step after), or empty arrays for a drive."""
    if network is None:
        return dict(hidden=np.zeros(0, np.float32), output=np.zeros(0, np.float32))
    F, T1, n_in = obs.shape
    net = network.net

    def tile(a: FloatArray) -> FloatArray:  # fish f's weights for each of its T1 frames
        return np.repeat(a, T1, axis=0)

    hidden, output = forward_layers(Net(tile(net.W1), tile(net.c1), tile(net.W2), tile(net.c2)), obs.reshape(F * T1, n_in))

    def fm(a: FloatArray) -> NDArray[np.float32]:
        return np.ascontiguousarray(np.swapaxes(a.reshape(F, T1, -1), 0, 1)).ravel().astype(np.float32)

    return dict(hidden=fm(hidden), output=fm(output))


def bench_iteration(d: JsonValue = None) -> Json:
    """Seconds for one paper-scale evaluation (P random genomes x 4 goals x steps)."""
    d = checks.obj(d, "bench")
    P = checks.integer(d, "population", 50, 1, 1000, "bench")
    steps = checks.integer(d, "steps", 300, 1, MAX_STEPS, "bench")
    repeats = checks.integer(d, "repeats", 1, 1, 20, "bench")
    model = checks.model(None)
    lay = genome.layout(("network",))
    decoded = genome.decode(
        lay, genome.random_genomes(lay, P, np.random.default_rng(0)), genome.defaults_from_params(model.params)
    )
    seconds = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        evaluate(model, decoded, steps=steps)
        seconds.append(time.perf_counter() - t0)
    return dict(seconds=seconds, fishSteps=P * N_GOALS * steps)
