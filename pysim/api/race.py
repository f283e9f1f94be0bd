"""Races: several genomes towards one goal (the notebook's Race cell, web/src/cells/race.ts).

race_score (json): every racer re-simulated towards the 4 goals as evolution scores it
(rollout.evaluate): fitness (the product), fitness per goal, the reach time towards the
race goal, and whether the fitness matches the one the racer claims (a share link's or a
file's) to MATCH_RTOL. A racer that fails its checks is listed in `problems` with its
FieldError (field, allowed, got) and the others are still scored: one bad line of a class
race does not stop the race. Racers sharing a gene layout and engine parameters are
simulated as one batch.

race_trajectory (arrays): at most MAX_SWIMMERS racers' trials towards the race goal as one
protocol `Trajectory` of N fish. Fish i swims its own trial (its own genome, layout and
engine parameters) translated sideways into lane i: LANE m apart, across the line from
the start to the race goal, lanes centred on it (Choice, docs/choices.md "Race: lanes").
The water is the same everywhere, so a translated trial is the trial itself, goal
included. Racers with different time steps or trial lengths are sampled on the finest dt
over the longest trial; a finished trial holds its last frame.

Racer: {genome, groups, params (engine overrides), fitness (claimed, or null)}.
Request: {racers: [...], goal: race goal index (default 0)}.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeAlias

import numpy as np

from ..arrays import AnyArray, ComplexArray, FloatArray, Json, JsonValue
from ..engine import genome
from ..engine.model import N_GOALS, Model
from ..engine.network import N_HIDDEN, network_shape
from ..engine.rollout import controller_from_decoded, evaluate, fish_from_decoded
from ..engine.rollout import simulate as run_simulation
from ..errors import FieldError
from . import checks
from .files import MATCH_RTOL
from .simulate import _trajectory

# a checked racer: (layout, genome (n,), model, claimed fitness or None)
Racer: TypeAlias = tuple[genome.Layout, FloatArray, Model, float | None]

MAX_RACERS = 200  # lines of a class race scored in one request
MAX_SWIMMERS = 4  # fish in one race scene
LANE = 1.5  # m between lanes (Choice: about two fish lengths, so neighbours' tails do not touch)
RACER_FIELDS = ("genome", "groups", "params", "fitness")

# Each frame-major trajectory array's shape after (frames, fish), from (bodies, springs,
# pair slots): see simulate._trajectory.
_FRAME_SHAPES: dict[str, Callable[[int, int, int], tuple[int, ...]]] = {
    "pose": lambda B, S, n: (B, 3),
    "depth": lambda B, S, n: (),
    "head": lambda B, S, n: (2,),
    "tail": lambda B, S, n: (2,),
    "springEnds": lambda B, S, n: (S, 4),
    "springForce": lambda B, S, n: (S,),
    "springLength": lambda B, S, n: (S,),
    "jointAngle": lambda B, S, n: (B - 1,),
    "z": lambda B, S, n: (n,),
    "obs": lambda B, S, n: (network_shape(n)[0],),
    "hidden": lambda B, S, n: (N_HIDDEN,),
    "output": lambda B, S, n: (n,),
}
# racers of different body plans (3 or 6 pair slots) share one Trajectory of the most
# slots: a racer with fewer has its springs padded as absent (NaN ends, springOn False)
# and its z, obs and output padded with NaN (Choice, docs/choices.md "Race: body plans")
_PER_SPRING = ("springEnds", "springForce", "springLength")
_PER_PAIR = ("z", "obs", "output")


def _request(req: JsonValue, most: int) -> tuple[list[JsonValue], int]:
    req = checks.known_fields(checks.obj(req, "race"), "race", ("racers", "goal"))
    racers = req.get("racers")
    if not isinstance(racers, list) or not 1 <= len(racers) <= most:
        raise FieldError("race.racers", f"a list of 1 to {most} racers {{{', '.join(RACER_FIELDS)}}}", racers)
    goal = checks.integer(req, "goal", 0, 0, N_GOALS - 1, "race")
    return racers, goal


def _racer(r: JsonValue, i: int) -> Racer:
    """(layout, genome, model, claimed fitness or None) of racer i, or FieldError naming
    its field ("racers[2].genome[130]")."""
    where = f"racers[{i}]"
    r = checks.known_fields(checks.obj(r, where), where, RACER_FIELDS)
    lay, g = checks.checked_genome(r, f"{where}.")
    try:
        model = checks.model(r.get("params"))
    except FieldError as e:
        raise checks.renamed(e, f"{where}.params.{e.field}") from None
    claimed = r.get("fitness")
    if claimed is not None and (isinstance(claimed, bool) or not isinstance(claimed, (int, float)) or not np.isfinite(claimed)):
        raise FieldError(f"{where}.fitness", "a finite number or null", claimed)
    return lay, g, model, None if claimed is None else float(claimed)


def _batches(checked: dict[int, Racer]) -> dict[tuple[tuple[str, ...], tuple[tuple[str, str], ...]], list[int]]:
    """Racer indices grouped by (gene groups, engine parameters): one batch each."""
    out: dict[tuple[tuple[str, ...], tuple[tuple[str, str], ...]], list[int]] = {}
    for i, (lay, _g, model, _c) in checked.items():
        key = (lay.groups, tuple(sorted((k, repr(v)) for k, v in model.params.items())))
        out.setdefault(key, []).append(i)
    return out


def _decoded(checked: dict[int, Racer], idx: list[int]) -> tuple[Model, genome.Decoded]:
    lay, _g, model, _c = checked[idx[0]]
    values = np.stack([checked[i][1] for i in idx])
    return model, genome.decode(lay, values, genome.defaults_from_params(model.params))


def race_score(req: JsonValue) -> Json:
    """Score every racer (see the module docstring). Returns {goal, racers, problems, rank,
    order}: racers[k] = {index, fitness, perGoal, reachTime (s towards the race goal, null
    if not reached in the trial), diverged, claimed, verified (null: nothing claimed),
    relDiff}; problems[k] = {index, field, allowed, got, message}; rank = racer indices by
    fitness, best first (ties: the earlier finisher, then the input order); order = the
    finish order towards the race goal (those that reach it, earliest first)."""
    racers, goal = _request(req, MAX_RACERS)
    checked: dict[int, Racer] = {}
    problems: list[Json] = []
    for i, r in enumerate(racers):
        try:
            checked[i] = _racer(r, i)
        except FieldError as e:
            problems.append({"index": i, **e.to_json()})
    scored: dict[int, Json] = {}
    for idx in _batches(checked).values():
        model, decoded = _decoded(checked, idx)
        ev = evaluate(model, decoded)
        for k, i in enumerate(idx):
            claimed = checked[i][3]
            fitness = float(ev.fitness[k])
            step = int(ev.reached_step[k, goal])
            scored[i] = {
                "index": i,
                "fitness": fitness,
                "perGoal": [float(x) for x in ev.per_goal[k]],
                "reachTime": None if step < 0 else step * model.dt,
                "diverged": bool(ev.flags[k]),
                "claimed": claimed,
                "verified": None if claimed is None else bool(np.isclose(fitness, claimed, rtol=MATCH_RTOL, atol=0.0)),
                "relDiff": None if not claimed else abs(fitness / claimed - 1.0),
            }
    out = [scored[i] for i in sorted(scored)]

    def late(s: Json) -> float:
        return np.inf if s["reachTime"] is None else s["reachTime"]

    rank = sorted(out, key=lambda s: (-s["fitness"], late(s), s["index"]))
    order = sorted((s for s in out if s["reachTime"] is not None), key=lambda s: (s["reachTime"], -s["fitness"], s["index"]))
    return {
        "goal": goal,
        "racers": out,
        "problems": problems,
        "rank": [s["index"] for s in rank],
        "order": [s["index"] for s in order],
    }


def _padded(per: dict[str, AnyArray], n_p: int, n_pairs: int) -> dict[str, AnyArray]:
    """One racer's arrays (frames first) padded from n_p to n_pairs pair slots: the extra
    springs absent (left springs stay 0..n_p-1 of the left half, right ones of the right),
    z, obs and output padded with NaN at the end."""
    out = dict(per)
    extra = n_pairs - n_p

    def springs(a: AnyArray, fill: float | bool | int, ax: int = 1) -> AnyArray:  # ax: the springs' axis
        left, right = np.split(a, 2, axis=ax)
        pad = [(0, 0)] * a.ndim
        pad[ax] = (0, extra)
        return np.concatenate([np.pad(h, pad, constant_values=fill) for h in (left, right)], axis=ax)

    for name in _PER_SPRING:
        out[name] = springs(per[name], np.nan if name != "springForce" else 0.0)
    out["springOn"] = springs(per["springOn"], False, 0)
    out["springBodies"] = springs(per["springBodies"], 0, 0)
    for name in _PER_PAIR:
        a = per[name]
        if a.shape[1] == 0:
            continue
        want = network_shape(n_pairs)[0] if name == "obs" else n_pairs
        out[name] = np.pad(a, [(0, 0), (0, want - a.shape[1])], constant_values=np.nan)
    return out


def lane_offsets(model: Model, goal: int, n: int) -> ComplexArray:
    """(n,) complex: lane i's sideways offset (m), LANE apart across the start-goal line
    (to the left of it for positive), centred on it."""
    towards = model.goals[goal] / abs(model.goals[goal])
    out: ComplexArray = (np.arange(n) - (n - 1) / 2) * LANE * (1j * towards)
    return out


def race_trajectory(req: JsonValue) -> Json:
    """The racers' trials towards the race goal, one lane each, as one Trajectory of N
    fish (see the module docstring). Any bad racer refuses the whole race (FieldError
    naming it): race_score first lists which ones can swim."""
    racers, goal = _request(req, MAX_SWIMMERS)
    checked = {i: _racer(r, i) for i, r in enumerate(racers)}
    parts: dict[int, tuple[float, int, dict[str, AnyArray], int, int]] = {}  # racer -> (dt, frames, arrays, B, n)
    for idx in _batches(checked).values():
        model, decoded = _decoded(checked, idx)
        fish = fish_from_decoded(model, decoded)
        ctrl = controller_from_decoded(decoded)
        r = run_simulation(model, fish, ctrl, np.full(len(idx), goal), record=True)
        t = _trajectory(model, fish, r, ctrl)
        T1, F, B, S, n_p = t["frames"], t["fish"], t["bodies"], t["springs"], t["pairs"]
        shaped = {k: t[k].reshape((T1, F, *shape(B, S, n_p))) for k, shape in _FRAME_SHAPES.items()}
        for k, i in enumerate(idx):
            per = {name: a[:, k] for name, a in shaped.items()}
            per["goals"] = t["goals"].reshape(F, 2)[k]
            per["fitness"] = t["fitness"][k]
            per["springOn"] = np.reshape(t["springOn"], (F, S))[k]
            per["springBodies"] = np.reshape(t["springBodies"], (F, S, 2))[k]
            parts[i] = (float(t["dt"]), T1, per, B, n_p)
    n = len(racers)
    n_pairs = max(p[4] for p in parts.values())
    for i, (rdt, T1, per, B, n_p) in parts.items():
        if n_p < n_pairs:
            parts[i] = (rdt, T1, _padded(per, n_p, n_pairs), B, n_pairs)
    dt = min(p[0] for p in parts.values())
    length = max(p[0] * (p[1] - 1) for p in parts.values())  # s: the longest trial
    frames = round(length / dt) + 1
    times = np.arange(frames) * dt
    offsets = lane_offsets(checks.model(None), goal, n)
    shift = np.array([[o.real, o.imag] for o in offsets])  # (n, 2) m
    out: dict[str, AnyArray] = {}
    for name in _FRAME_SHAPES:
        rows = []
        for i in range(n):
            rdt, T1, per, _B, _n = parts[i]
            # frame of racer i shown at each common time: the last one at or before it
            at = np.minimum(np.floor(times / rdt + 1e-9).astype(int), T1 - 1)
            rows.append(per[name][at])
        a = np.stack(rows, axis=1)  # (frames, n, ...)
        if name in ("pose", "head", "tail"):
            a = a.copy()
            a[..., 0] += shift[:, 0].reshape((1, n) + (1,) * (a.ndim - 3))
            a[..., 1] += shift[:, 1].reshape((1, n) + (1,) * (a.ndim - 3))
        elif name == "springEnds":
            a = a.copy()
            for c in (0, 2):
                a[..., c] += shift[:, 0][None, :, None]
                a[..., c + 1] += shift[:, 1][None, :, None]
        out[name] = np.ascontiguousarray(a).ravel()
    _, _, first, B, _n = parts[0]
    goals = np.stack([parts[i][2]["goals"] for i in range(n)]) + shift
    return dict(
        dt=dt,
        frames=frames,
        fish=n,
        bodies=B,
        springs=2 * n_pairs,
        pairs=n_pairs,
        inputs=network_shape(n_pairs)[0],
        springOn=[bool(x) for i in range(n) for x in parts[i][2]["springOn"]],
        springBodies=[int(x) for i in range(n) for x in parts[i][2]["springBodies"].ravel()],
        goals=goals.ravel().astype(np.float64),
        fitness=np.array([parts[i][2]["fitness"] for i in range(n)], dtype=np.float64),
        **{k: out[k].astype(first[k].dtype) for k in _FRAME_SHAPES},
    )
