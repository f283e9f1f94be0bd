"""A student's fitness(trace) -> float per goal, in place of SPEC §9's, for evolution.

`CustomFitness(code)` is an evaluate for pysim.evolution.run.Run: it simulates the
population on the 4 goals as rollout.evaluate does, but recording every step, builds
the trace of each fish (TRACE_FIELDS, with units) and scores each goal by the student's
function; a genome's fitness is the product over its goals, as in SPEC §9. The built-in
path (rollout.evaluate) records nothing and is unchanged.

Vectorised first: fitness is called once with the whole batch (every per-fish field gets
a leading batch axis) and must return an array (batch,). If it raises or returns another
shape, it is called per fish from then on (fields without the batch axis, one number
back). A NaN or a non-number is a UserCodeError kind "return"; a negative value is
clipped to 0 (the product over goals needs f >= 0), and the notes say so. A fish that
diverged scores 0, as in the built-in fitness, whatever the function returns for it.
The code is compiled when the first population is evaluated, never before (a run file
or a link that carries code does not run it by being opened).
"""

from __future__ import annotations

import time

import numpy as np

from ..engine import genome, trajectory
from ..errors import UserCodeError
from ..engine.model import GOALS, Model
from ..engine.rollout import MAX_BATCH, Evaluation, controller_from_decoded, evaluate, fish_from_decoded, per_genome, simulate
from .load import CELL, Fields, UserFunction, load_fitness

# name -> (shape per fish, unit, meaning); T control steps, T + 1 samples from t = 0
TRACE_FIELDS = {
    "dt": ("()", "s", "one control step (1/60 s); shared, no batch axis"),
    "steps": ("()", "1", "T, control steps in the trial; shared, no batch axis"),
    "goal_index": ("()", "1", "which goal: 0 ahead, 1 left, 2 behind, 3 right"),
    "goal": ("(2,)", "m", "goal x, y"),
    "t": ("(T+1,)", "s", "time of each sample"),
    "head": ("(T+1, 2)", "m", "head tip x, y"),
    "com": ("(T+1, 2)", "m", "centre of mass x, y"),
    "velocity": ("(T+1, 2)", "m/s", "centre-of-mass velocity x, y"),
    "heading": ("(T+1,)", "rad", "the head body's heading (0: +x)"),
    "headings": ("(T+1, 6)", "rad", "every body's heading, head to tail"),
    "distance": ("(T+1,)", "m", "head tip to goal, d_t of SPEC §9 (distance[0] = d_0)"),
    "reached": ("(T,)", "1", "True from the step the goal is reached (d_t < goal_radius) on"),
    "f_D": ("(T,)", "1", "SPEC §9 eq. 11 at steps 1..T (1 once reached)"),
    "f_T": ("(T,)", "1", "SPEC §9 eq. 12, normalised to [0, 1], at steps 1..T (1 once reached)"),
    "builtin": ("()", "1", "SPEC §9's fitness of this goal: Σ_t (f_D + f_T)"),
    "joint_angles": ("(T+1, 5)", "rad", "φ_j = θ_j − θ_{j+1}, head to tail"),
    "spring_forces": ("(T+1, 6)", "N", "spring tensions k x + b ẋ (positive: stretched), left 1-3, right 1-3"),
    "spring_lengths": ("(T+1, 6)", "m", "spring lengths"),
    "z": ("(T, 3)", "1", "the controls of steps 1..T, one per spring pair"),
    "inputs": ("(T+1, 10)", "1", "the network's inputs at each sample (SPEC §6)"),
    "diverged": ("()", "1", "True if the simulation blew up (the fish then scores 0)"),
}
SHARED = ("dt", "steps")
XY = lambda c: np.stack((c.real, c.imag), axis=-1)  # noqa: E731 - complex (...) -> (..., 2)


def traces(model: Model, fish, rollout, goal_index) -> dict:
    """The batched trace fields (TRACE_FIELDS) of a recorded rollout."""
    with np.errstate(all="ignore"):  # a diverged fish's numbers are inf or NaN
        d = trajectory.derive(model, fish, rollout.record)
        B, T1 = d["com"].shape
        goal = d["goal"]
        dist = np.abs(goal[:, None] - d["head"])
        radius = float(model.params["goal_radius"])
        return dict(
            dt=float(model.dt),
            steps=T1 - 1,
            goal_index=np.asarray(goal_index, dtype=int),
            goal=XY(goal),
            t=np.broadcast_to(d["t"], (B, T1)),
            head=XY(d["head"]),
            com=XY(d["com"]),
            velocity=XY(rollout.record["Xd"]),
            heading=d["body_heading"][:, :, 0],
            headings=d["body_heading"],
            distance=dist,
            reached=np.logical_or.accumulate(dist[:, 1:] < radius, axis=1),
            f_D=d["f_D"],
            f_T=d["f_T"],
            builtin=np.where(rollout.bad, 0.0, rollout.fitness),
            joint_angles=d["joint_angle"],
            spring_forces=d["spring_force"],
            spring_lengths=d["spring_length"],
            z=d["z"],
            inputs=d["obs"],
            diverged=rollout.bad.copy(),
        )


def padded(fields: dict, B: int) -> dict:
    """The batch shown to a vectorised fitness: B fish, or more (copies of fish 0, their
    values dropped) when B equals another axis of a trace (T, T + 1, 2, 3, 5, 6, 10), so
    a per-fish `trace.distance[-1]` returning (T + 1,) is never taken for (B,)."""
    T = int(fields["steps"])
    axes = {T, T + 1, 2, 3, 5, 6, 10}
    extra = 0
    while B + extra in axes:
        extra += 1
    if not extra:
        return fields
    take = np.r_[np.arange(B), np.zeros(extra, dtype=int)]
    return {k: (v if k in SHARED else np.asarray(v)[take]) for k, v in fields.items()}


def one_fish(fields: dict, i: int) -> dict:
    return {k: (v if k in SHARED else v[i]) for k, v in fields.items()}


class CustomFitness:
    """An evaluate for pysim.evolution.run.Run scoring each goal with the student's fitness."""

    def __init__(self, code: str, filename: str = CELL, field: str = "code"):
        self.code, self.filename, self.field = code, filename, field
        self.fn: UserFunction | None = None
        self.vectorised: bool | None = None  # decided at the first batch
        self.seconds = dict(simulate=0.0, trace=0.0, fitness=0.0)
        self.clipped = 0

    def load(self) -> UserFunction:
        if self.fn is None:
            self.fn = load_fitness(self.code, self.filename, self.field)
        return self.fn

    def __call__(self, model: Model, decoded: genome.Decoded, goals=GOALS, steps: int | None = None) -> Evaluation:
        fn = self.load()
        P, G = decoded.population, len(goals)
        if P * G > MAX_BATCH:  # chunks of whole genomes, as rollout.evaluate does
            n = max(1, MAX_BATCH // G)
            parts = [self(model, decoded.take(i, i + n), goals, steps) for i in range(0, P, n)]
            return Evaluation(
                *(np.concatenate([getattr(e, f) for e in parts]) for f in ("fitness", "per_goal", "flags", "reached_step"))
            )
        t0 = time.perf_counter()
        fish = fish_from_decoded(model, decoded, repeat=G)
        goal_index = np.repeat(np.asarray(goals), P)
        r = simulate(model, fish, controller_from_decoded(decoded, repeat=G), goal_index, steps, record=True)
        t1 = time.perf_counter()
        fields = traces(model, fish, r, goal_index)
        t2 = time.perf_counter()
        f = self.score(fn, fields, r.bad)
        self.seconds["simulate"] += t1 - t0
        self.seconds["trace"] += t2 - t1
        self.seconds["fitness"] += time.perf_counter() - t2
        return per_genome(f, r.bad, r.reached_step, G, P)

    def score_rollout(self, model: Model, fish, rollout, goal_index) -> np.ndarray:
        """(B,) the student's fitness of each fish of a recorded rollout (a replay)."""
        return self.score(self.load(), traces(model, fish, rollout, goal_index), rollout.bad)

    def score(self, fn: UserFunction, fields: dict, bad: np.ndarray) -> np.ndarray:
        """(B,) per-fish fitness: vectorised if the function takes the batch, else per fish."""
        B = len(bad)
        f = None
        if self.vectorised is not False:
            shown = padded(fields, B)
            n = len(shown["diverged"])
            try:
                f = np.asarray(fn.call(Fields(shown)), dtype=float)
            except (UserCodeError, TypeError, ValueError):
                if self.vectorised:  # it took the batch before: this failure is the student's
                    raise
                f = None
            if f is not None and f.shape != (n,):
                if self.vectorised:
                    raise fn.return_error(f"an array of shape ({n},), one number per fish", f, f"shape {f.shape}") from None
                f = None
            if f is not None:
                self.vectorised = True
                f = f[:B]
        if f is None:
            if self.vectorised is None:
                fn.output.take()  # the failed batch try's output: the per-fish calls print it again
            self.vectorised = False
            f = np.zeros(B)
            for i in np.flatnonzero(~bad):
                f[i] = self._number(fn, fn.call(Fields(one_fish(fields, int(i)))), int(i))
        f = np.where(bad, 0.0, f)
        if not np.isfinite(f).all():
            i = int(np.flatnonzero(~np.isfinite(f))[0])
            raise fn.return_error("a finite number >= 0 per goal", float(f[i]), f"{f[i]} for fish {i}")
        if (f < 0).any():
            self.clipped += int((f < 0).sum())
            f = np.maximum(f, 0.0)
        return f

    def _number(self, fn: UserFunction, value, i: int) -> float:
        try:
            v = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise fn.return_error("one finite number >= 0", value, f"{type(value).__name__} for fish {i}") from None
        if v.size != 1:
            raise fn.return_error("one finite number >= 0", value, f"an array of shape {v.shape} for fish {i}")
        return float(v.reshape(()))

    def report(self) -> dict:
        """What the last evaluations printed, noted and cost (then reset)."""
        out, err = self.fn.output.take() if self.fn is not None else ("", "")
        notes = []
        if self.clipped:
            notes.append(f"fitness clipped to 0: {self.clipped} negative value(s) (a genome's fitness is a product over goals)")
        if self.vectorised is not None:
            notes.append(
                "fitness ran " + ("vectorised: one call per batch" if self.vectorised else "per fish: one call per fish")
            )
        rep = dict(stdout=out, stderr=err, notes=notes, vectorised=bool(self.vectorised), seconds=dict(self.seconds))
        self.clipped = 0
        self.seconds = dict.fromkeys(self.seconds, 0.0)
        return rep


def bench(
    model: Model,
    code: str,
    population: int = 10,
    steps: int | None = None,
    seed: int = 0,
    filename: str = CELL,
    repeats: int = 1,
) -> dict:
    """Seconds of one evaluation of `population` random genomes on the 4 goals with the
    built-in fitness and with the student's (same genomes), and their ratio. One untimed
    evaluation of each first (caches warm; the student's decides vectorised or per
    fish), then `repeats` timed pairs; the fastest of each counts."""
    lay = genome.layout(("network",))
    decoded = genome.decode(
        lay, genome.random_genomes(lay, population, np.random.default_rng(seed)), genome.defaults_from_params(model.params)
    )
    custom = CustomFitness(code, filename)
    evaluate(model, decoded, steps=steps)
    custom(model, decoded, steps=steps)
    custom.report()
    builtin, mine, parts = [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        evaluate(model, decoded, steps=steps)
        builtin.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        custom(model, decoded, steps=steps)
        mine.append(time.perf_counter() - t0)
        parts.append(custom.report())
    best = int(np.argmin(mine))
    return dict(
        population=population,
        builtin_seconds=min(builtin),
        custom_seconds=mine[best],
        slowdown=mine[best] / min(builtin) if min(builtin) > 0 else float("nan"),
        vectorised=parts[best]["vectorised"],
        parts=parts[best]["seconds"],
    )
