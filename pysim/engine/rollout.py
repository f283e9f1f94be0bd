"""Run fish through a trial and score them (SPEC §5, §9).

`simulate` is the one loop over control steps; `evaluate` scores a population of decoded
genomes on the 4 goals as one batch of 4P fish (fish index = goal * P + genome).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, fields, replace
from typing import Any, TypeVar

import numpy as np

from ..arrays import AnyArray, ArrayLike, BoolArray, FloatArray, IntArray
from . import fitness as fit
from . import genome
from .drives import Controller, Network
from .fish import Fish, make_fish
from .model import GOALS, Model
from .network import make_net
from .physics import guard, heave, step
from .state import State, initial_state

MAX_BATCH = 1024  # fish per simulated batch in `evaluate`: OpenBLAS splits larger products
# across threads, and then a fish's bits could depend on its batch (measured:
# some of the engine's products from ~1,600 rows on)
GUARD_EVERY = 10  # control steps between divergence checks (Choice: diverging fish grow
# exponentially, so a 1/6 s cadence catches them; the last step is checked too)


@dataclass(frozen=True, eq=False)
class Rollout:
    fitness: FloatArray  # (B,) Σ_t (f_D + f_T); 0 for a diverged fish
    reached_step: IntArray  # (B,) int: first step (1-based) the goal was reached, −1 if never
    bad: BoolArray  # (B,) bool: diverged (NaN, inf, too fast)
    final: State
    record: dict[str, AnyArray] | None  # per-step arrays (see trajectory.py) when record=True


def simulate(
    model: Model,
    fish: Fish,
    controller: Controller,
    goal_index: ArrayLike,
    steps: int | None = None,
    record: bool = False,
    state: State | None = None,
) -> Rollout:
    """Simulate B fish for `steps` control steps towards goals `goal_index` (int or (B,)).

    record=True keeps every step's state, controls, observations and fitness terms
    (record[...] arrays have the batch first, then time: T + 1 samples from t = 0).
    """
    if fish.batch % 2:  # an odd batch runs with a copy of its last fish (see _pad)
        B = fish.batch
        gi = np.broadcast_to(goal_index, (B,))
        r = simulate(
            model,
            _pad(fish),
            _OneMore(controller),
            np.concatenate((gi, gi[-1:])),
            steps,
            record,
            None if state is None else _pad(state),
        )
        return _unpad(r, B)
    B = fish.batch
    steps = int(model.params["steps"] if steps is None else steps)
    goal = np.broadcast_to(model.goals[np.asarray(goal_index)], (B,)).copy()
    goal_c = goal[:, None]
    inv_d0 = 1.0 / fit.initial_distance(model, goal)
    points = fit.points_matrix(model)
    s = initial_state(model, B) if state is None else state
    reached = np.zeros(B, dtype=bool)
    reached_step = np.full(B, -1)
    total = np.zeros(B)
    need = bool(controller.needs_obs) or record
    rec: Any = {k: [] for k in ("X", "Xd", "th", "thd", "acc", "z", "fD", "fT", "obs")} if record else None
    dt = model.dt
    see = getattr(controller, "see", None)  # a controller that reads the state (pysim.usercode.drive)
    with np.errstate(all="ignore"):
        obs, d, facing = fit.observe(model, fish, s, goal_c, points, need)
        if record:
            _keep(rec, s, obs)
        for t in range(steps):
            if see is not None:
                see(s)
            z = controller(t, obs, B, dt)
            s = step(model, fish, s, z)
            if (t + 1) % GUARD_EVERY == 0 or t + 1 == steps:
                s = guard(model, s)
            obs, d, facing = fit.observe(model, fish, s, goal_c, points, need)
            fD, fT, now = fit.step_terms(model, d, facing, inv_d0, reached)
            total = total + (fD + fT)
            if (now != reached).any():
                reached_step = np.where(now & ~reached, t + 1, reached_step)
            reached = now
            if record:
                _keep(rec, s, obs)
                rec["z"].append(np.array(np.broadcast_to(z, (B, fish.n_pairs)), dtype=float))
                rec["fD"].append(fD)
                rec["fT"].append(fT)
    total = np.where(s.bad, 0.0, total)
    if record:
        rec = {k: np.stack(v, axis=1) for k, v in rec.items()}
        depth, depth_d = heave(model, steps)
        rec["depth"] = np.broadcast_to(np.concatenate(([0.0], depth)), (B, steps + 1))
        rec["depth_d"] = np.broadcast_to(np.concatenate(([0.0], depth_d)), (B, steps + 1))
        rec["goal"] = goal
    return Rollout(fitness=total, reached_step=reached_step, bad=s.bad.copy(), final=s, record=rec)


_Batched = TypeVar("_Batched", Fish, State)


def _pad(obj: _Batched) -> _Batched:
    """An odd batch with a copy of its last fish appended: a real 2-D BLAS product takes
    another kernel for the last row of an odd number of rows (measured on AMD Zen and
    elsewhere for a single row), and a fish must give the same bits alone as in any batch.
    The batched fields are the arrays whose first axis is the batch (the shared matrices'
    first axes are even)."""
    B = obj.batch if isinstance(obj, Fish) else obj.X.shape[0]
    kw: dict[str, Any] = {}  # field -> its padded array (replace() checks each name's type)
    for f in fields(obj):
        a = getattr(obj, f.name)
        if isinstance(a, np.ndarray) and a.ndim and a.shape[0] == B:
            kw[f.name] = np.concatenate((a, a[-1:]))
    return replace(obj, **kw)


@dataclass(frozen=True)
class _OneMore:
    """The controller of a padded batch: the real one for the first B − 1 fish, and the
    last fish's controls again for its copy."""

    inner: Controller

    @property
    def needs_obs(self) -> bool:
        return self.inner.needs_obs

    def __call__(self, t: int, obs: FloatArray | None, batch: int, dt: float) -> FloatArray:
        z = self.inner(t, None if obs is None else obs[:-1], batch - 1, dt)
        return np.concatenate((z, z[-1:]))

    def see(self, s: State) -> None:
        """Pass the (padded) state on to a controller that reads it (pysim.usercode.drive)."""
        see = getattr(self.inner, "see", None)
        if see is not None:
            see(s)


def _unpad(r: Rollout, B: int) -> Rollout:
    """The first B fish of a padded batch's rollout."""
    return _rows(r, slice(None, B))


def _keep(rec: dict[str, list[AnyArray | None]], s: State, obs: FloatArray | None) -> None:
    for k in ("X", "Xd", "th", "thd", "acc"):
        rec[k].append(getattr(s, k))
    rec["obs"].append(obs)


@dataclass(frozen=True, eq=False)
class Evaluation:
    fitness: FloatArray  # (P,) product over the goals; 0 if any of its fish diverged
    per_goal: FloatArray  # (P, G)
    flags: BoolArray  # (P,) bool: some goal's fish diverged
    reached_step: IntArray  # (P, G)


def fish_from_decoded(model: Model, decoded: genome.Decoded, repeat: int = 1, per_fish: bool | None = None) -> Fish:
    """Fish for P decoded genomes, tiled `repeat` times along the batch.

    per_fish defaults to decoded.per_fish (whether attachments evolve).
    """
    P = decoded.population

    def tile(a: ArrayLike) -> FloatArray:
        out: FloatArray = np.concatenate([np.asarray(a, float)] * repeat, axis=0)
        return out

    return make_fish(
        model,
        P * repeat,
        k=tile(decoded.k),
        b=tile(decoded.b),
        u=tile(decoded.u),
        v=tile(decoded.v),
        front=tile(decoded.front).astype(int),
        back=tile(decoded.back).astype(int),
        on=tile(decoded.on).astype(bool),
        per_fish=decoded.per_fish if per_fish is None else per_fish,
    )


def controller_from_decoded(decoded: genome.Decoded, repeat: int = 1) -> Network:
    d = decoded
    return Network(make_net(d.W1, d.th1, d.a1, d.W2, d.th2, d.a2, repeat=repeat))


_EVALUATION = ("fitness", "per_goal", "flags", "reached_step")  # Evaluation's fields, in order


def evaluate(
    model: Model, decoded: genome.Decoded, goals: Sequence[int] = GOALS, steps: int | None = None, per_fish: bool | None = None
) -> Evaluation:
    """Score P decoded genomes (genome.Decoded) on the goals, as one batch."""
    P = decoded.population
    G = len(goals)
    if P * G > MAX_BATCH:  # in chunks of genomes: each genome's fish stay in one batch
        n = max(1, MAX_BATCH // G)
        parts = [evaluate(model, decoded.take(i, i + n), goals, steps, per_fish) for i in range(0, P, n)]
        return Evaluation(*(np.concatenate([getattr(e, f) for e in parts]) for f in _EVALUATION))
    fish = fish_from_decoded(model, decoded, repeat=G, per_fish=per_fish)
    goal_index = np.repeat(np.asarray(goals), P)
    r = simulate(model, fish, controller_from_decoded(decoded, repeat=G), goal_index, steps)
    return per_genome(r.fitness, r.bad, r.reached_step, G, P)


def evaluate_recorded(
    model: Model, decoded: genome.Decoded, rows: Sequence[int], goals: Sequence[int] = GOALS
) -> tuple[Evaluation, list[GenomeRun]]:
    """evaluate() of P decoded genomes, and for each genome in `rows` its recorded GenomeRun
    (its fish towards `goals`), from the same batch instead of a simulation of its own. A
    genome's fish give the same bits in any batch, so each GenomeRun is what
    simulate_genome gives for that genome alone (pysim.api.evaluate_genomes' `views`: an
    evolution's new best rides in the next iteration's batch, where its 4 fish cost little,
    since the cost per numpy call, not the batch, dominates). The genomes from the first of
    `rows` on are simulated with record=True, as one batch (at most MAX_BATCH fish)."""
    P, G = decoded.population, len(goals)
    if not rows:
        return evaluate(model, decoded, goals), []
    start = min(rows)
    if not 0 <= start <= max(rows) < P or (P - start) * G > MAX_BATCH:
        raise ValueError(f"evaluate_recorded: rows {list(rows)} of {P} genomes (at most {MAX_BATCH // G} recorded at the end)")
    tail = decoded.take(start, P)
    T = tail.population
    fish = fish_from_decoded(model, tail, repeat=G)
    r = simulate(model, fish, controller_from_decoded(tail, repeat=G), np.repeat(np.asarray(goals), T), record=True)
    ev = per_genome(r.fitness, r.bad, r.reached_step, G, T)
    if start:
        head = evaluate(model, decoded.take(0, start), goals)
        ev = Evaluation(*(np.concatenate([getattr(head, f), getattr(ev, f)]) for f in _EVALUATION))
    runs = []
    for j in rows:
        one = tail.take(j - start, j - start + 1)
        idx = np.arange(G) * T + (j - start)  # fish index = goal * T + genome
        fish_j, net_j = fish_from_decoded(model, one, repeat=G), controller_from_decoded(one, repeat=G)
        runs.append(GenomeRun(one, fish_j, net_j, _rows(r, idx), tuple(int(g) for g in goals)))
    return ev, runs


def _rows(r: Rollout, idx: IntArray | slice) -> Rollout:
    """The fish `idx` of a rollout (recorded or not), as a rollout of their own."""
    final = replace(r.final, **{f.name: getattr(r.final, f.name)[idx] for f in fields(r.final)})
    rec = None if r.record is None else {k: np.asarray(v)[idx] for k, v in r.record.items()}
    return Rollout(fitness=r.fitness[idx], reached_step=r.reached_step[idx], bad=r.bad[idx], final=final, record=rec)


def per_genome(fitness: ArrayLike, bad: ArrayLike, reached_step: ArrayLike, G: int, P: int) -> Evaluation:
    """A batch of G*P fish (fish index = goal * P + genome) -> each genome's Evaluation:
    the product of its goals' fitness (SPEC §9), 0 where any of its fish diverged."""
    per_goal = np.asarray(fitness).reshape(G, P).T
    flags = np.asarray(bad).reshape(G, P).any(axis=0)
    return Evaluation(
        fitness=np.where(flags, 0.0, per_goal.prod(axis=1)),
        per_goal=per_goal,
        flags=flags,
        reached_step=np.asarray(reached_step).reshape(G, P).T,
    )


@dataclass(frozen=True, eq=False)
class GenomeRun:
    """One genome simulated towards each of `goals` (fish i swims to goals[i])."""

    decoded: genome.Decoded
    fish: Fish
    controller: Network
    rollout: Rollout
    goals: tuple[int, ...]


def simulate_genome(
    model: Model,
    lay: genome.Layout,
    values: ArrayLike,
    goals: Iterable[int] = GOALS,
    steps: int | None = None,
    record: bool = True,
) -> GenomeRun:
    """The one path from a genome to simulated fish: decode `values` (n,) with `lay` (genes
    not evolved take the model's parameters), one fish per goal, as evolution evaluates
    them (the same per-fish spring path), so the fitness matches the evolved one."""
    decoded = genome.decode(lay, np.asarray(values, dtype=float)[None, :], genome.defaults_from_params(model.params))
    goal_tuple = tuple(int(g) for g in goals)
    fish = fish_from_decoded(model, decoded, repeat=len(goal_tuple))
    controller = controller_from_decoded(decoded, repeat=len(goal_tuple))
    r = simulate(model, fish, controller, np.asarray(goal_tuple), steps=steps, record=record)
    return GenomeRun(decoded, fish, controller, r, goal_tuple)
