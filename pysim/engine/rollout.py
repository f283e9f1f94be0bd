"""Run fish through a trial and score them (SPEC §5, §9).

`simulate` is the one loop over control steps; `evaluate` scores a population of decoded
genomes on the 4 goals as one batch of 4P fish (fish index = goal * P + genome).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import fitness as fit
from . import genome
from .drives import Network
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
    fitness: np.ndarray  # (B,) Σ_t (f_D + f_T); 0 for a diverged fish
    reached_step: np.ndarray  # (B,) int: first step (1-based) the goal was reached, −1 if never
    bad: np.ndarray  # (B,) bool: diverged (NaN, inf, too fast)
    final: State
    record: dict | None  # per-step arrays (see trajectory.py) when record=True


def simulate(
    model: Model, fish: Fish, controller, goal_index, steps: int | None = None, record: bool = False, state: State | None = None
) -> Rollout:
    """Simulate B fish for `steps` control steps towards goals `goal_index` (int or (B,)).

    record=True keeps every step's state, controls, observations and fitness terms
    (record[...] arrays have the batch first, then time: T + 1 samples from t = 0).
    """
    if fish.batch == 1:
        return _unpad(
            simulate(
                model,
                _pad(fish),
                controller,
                np.broadcast_to(goal_index, (2,)),
                steps,
                record,
                None if state is None else _pad(state),
            )
        )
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
                rec["z"].append(np.array(np.broadcast_to(z, (B, 3)), dtype=float))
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


def _pad(obj):
    """A batch of one as a batch of two equal fish: a 2-D BLAS product takes a different
    kernel for a single row, and a fish must give the same bits alone as in any batch."""
    from dataclasses import fields, replace

    kw = {}
    for f in fields(obj):
        a = getattr(obj, f.name)
        if isinstance(a, np.ndarray) and a.ndim and a.shape[0] == 1:
            kw[f.name] = np.concatenate((a, a))
    return replace(obj, **kw)


def _unpad(r: "Rollout") -> "Rollout":
    from dataclasses import fields, replace

    final = replace(r.final, **{f.name: getattr(r.final, f.name)[:1] for f in fields(r.final)})
    rec = None if r.record is None else {k: v[:1] for k, v in r.record.items()}
    return Rollout(fitness=r.fitness[:1], reached_step=r.reached_step[:1], bad=r.bad[:1], final=final, record=rec)


def _keep(rec, s, obs):
    for k in ("X", "Xd", "th", "thd", "acc"):
        rec[k].append(getattr(s, k))
    rec["obs"].append(obs)


@dataclass(frozen=True, eq=False)
class Evaluation:
    fitness: np.ndarray  # (P,) product over the goals; 0 if any of its fish diverged
    per_goal: np.ndarray  # (P, G)
    flags: np.ndarray  # (P,) bool: some goal's fish diverged
    reached_step: np.ndarray  # (P, G)


def fish_from_decoded(model: Model, decoded: genome.Decoded, repeat: int = 1, per_fish: bool | None = None) -> Fish:
    """Fish for P decoded genomes, tiled `repeat` times along the batch.

    per_fish defaults to decoded.per_fish (whether attachments evolve).
    """
    P = decoded.population
    tile = lambda a: np.concatenate([np.asarray(a, float)] * repeat, axis=0)
    return make_fish(
        model,
        P * repeat,
        k=tile(decoded.k),
        b=tile(decoded.b),
        u=tile(decoded.u),
        v=tile(decoded.v),
        per_fish=decoded.per_fish if per_fish is None else per_fish,
    )


def controller_from_decoded(decoded: genome.Decoded, repeat: int = 1) -> Network:
    d = decoded
    return Network(make_net(d.W1, d.th1, d.a1, d.W2, d.th2, d.a2, repeat=repeat))


def evaluate(
    model: Model, decoded: genome.Decoded, goals=GOALS, steps: int | None = None, per_fish: bool | None = None
) -> Evaluation:
    """Score P decoded genomes (genome.Decoded) on the goals, as one batch."""
    P = decoded.population
    G = len(goals)
    if P * G > MAX_BATCH:  # in chunks of genomes: each genome's fish stay in one batch
        n = max(1, MAX_BATCH // G)
        parts = [evaluate(model, decoded.take(i, i + n), goals, steps, per_fish) for i in range(0, P, n)]
        return Evaluation(
            *(np.concatenate([getattr(e, f) for e in parts]) for f in ("fitness", "per_goal", "flags", "reached_step"))
        )
    fish = fish_from_decoded(model, decoded, repeat=G, per_fish=per_fish)
    goal_index = np.repeat(np.asarray(goals), P)
    r = simulate(model, fish, controller_from_decoded(decoded, repeat=G), goal_index, steps)
    return per_genome(r.fitness, r.bad, r.reached_step, G, P)


def per_genome(fitness, bad, reached_step, G: int, P: int) -> "Evaluation":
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
    goals: tuple


def simulate_genome(
    model: Model, lay: "genome.Layout", values, goals=GOALS, steps: int | None = None, record: bool = True
) -> GenomeRun:
    """The one path from a genome to simulated fish: decode `values` (n,) with `lay` (genes
    not evolved take the model's parameters), one fish per goal, as evolution evaluates
    them (the same per-fish spring path), so the fitness matches the evolved one."""
    decoded = genome.decode(lay, np.asarray(values, dtype=float)[None, :], genome.defaults_from_params(model.params))
    goals = tuple(int(g) for g in goals)
    fish = fish_from_decoded(model, decoded, repeat=len(goals))
    controller = controller_from_decoded(decoded, repeat=len(goals))
    r = simulate(model, fish, controller, np.asarray(goals), steps=steps, record=record)
    return GenomeRun(decoded, fish, controller, r, goals)
