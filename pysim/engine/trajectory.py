"""Trajectories: everything a plot or a replay shows, derived from a recorded rollout.

`derive` turns `Rollout.record` (states per step) into per-step quantities of every
fish; `to_json` writes one fish as the documented JSON trajectory
(docs/trajectory-schema.md, schema "pysim.engine.trajectory/1").
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import __version__
from .fish import Fish, attachment_offsets, spring_kinematics
from .model import BACK_BODY, FRONT_BODY, Model
from .physics import natural_lengths, unit

SCHEMA = "pysim.engine.trajectory/1"
_END_BODIES = np.stack((np.concatenate((FRONT_BODY,) * 2), np.concatenate((BACK_BODY,) * 2)), axis=1)  # (6, 2)


def spring_forces(model: Model, fish: Fish, e, w, z):
    """Spring lengths (m), tensions (N, eq. 1: k x + b ẋ, positive when stretched) for
    headings e = exp(iθ) and their rates w = iθ̇e, each (B, 6), and controls z (B, 3)."""
    d, dv, _ = spring_kinematics(fish.per_fish, fish.ET, fish.EDT, e, w)
    length = np.abs(d)
    rate = (d.conj() * dv).real / length
    return length, fish.k * (length - natural_lengths(model, fish, z)) + fish.b * rate


def body_positions(model: Model, X, e):
    """Centre of mass of each body, complex (..., 6), m, from the fish's centre of mass
    X (...) and the body headings e = exp(iθ) (..., 6)."""
    return X[..., None] + e @ model.D.T


def joint_angles(th):
    """φ_j = θ_j − θ_{j+1} (rad), (..., 5) from headings (..., 6): positive when the part
    behind turns clockwise."""
    return th[..., :-1] - th[..., 1:]


def body_poses(model: Model, X, th) -> np.ndarray:
    """(..., 6, 3): x, y (m) and heading θ (rad) of each body's centre of mass."""
    p = body_positions(model, X, unit(th))
    return np.stack((p.real, p.imag, th), axis=-1)


def derive(model: Model, fish: Fish, record: dict) -> dict:
    """Per-step arrays of every fish (batch first, then T + 1 samples from t = 0).

    Positions are complex x + iy (m); angles in rad; z, f_D and f_T have T samples
    (step 1..T), the rest T + 1.
    """
    X, th, thd = record["X"], record["th"], record["thd"]  # (B, T+1), (B, T+1, 6)
    B, T1 = X.shape
    e = unit(th)
    pos = body_positions(model, X, e)
    z_in = np.concatenate((np.zeros((B, 1, 3)), record["z"]), axis=1)  # z acting into each sample
    flat = lambda a: a.reshape(B * T1, *a.shape[2:])
    frames = _repeat_fish(fish, T1)
    length, force = spring_forces(model, frames, flat(e), flat(1j * thd * e), flat(z_in))
    ends = spring_ends(model, fish, pos, e)
    return dict(
        t=np.arange(T1) * model.dt,
        com=X,
        body_pos=pos,
        body_heading=th,
        head=X + e @ model.head_tip,
        tail=X + e @ model.tail_tip,
        joint_angle=joint_angles(th),
        spring_length=length.reshape(B, T1, -1),
        spring_force=force.reshape(B, T1, -1),
        spring_ends=ends,
        depth=record["depth"],
        z=record["z"],
        f_D=record["fD"],
        f_T=record["fT"],
        obs=record["obs"],
        goal=record["goal"],
    )


def spring_ends(model: Model, fish: Fish, pos, e) -> np.ndarray:
    """Attachment points in the plane, complex (B, T, 6 springs, 2 ends [front, back]),
    from body centres `pos` and headings e = exp(iθ), each (B, T, 6)."""
    return pos[:, :, _END_BODIES] + attachment_offsets(model, fish)[:, None] * e[:, :, _END_BODIES]


def _repeat_fish(fish: Fish, T: int) -> Fish:
    """The fish with each repeated T times (so all frames go through one batched call)."""
    from dataclasses import replace

    rep = lambda a: None if a is None else np.repeat(a, T, axis=0)
    kw: dict[str, Any] = dict(k=rep(fish.k), b=rep(fish.b), l0=rep(fish.l0))
    if fish.per_fish:
        kw.update(ET=rep(fish.ET), EcS=rep(fish.EcS))
    return replace(fish, **kw)


def _xy(c) -> list:
    return np.stack((np.real(c), np.imag(c)), axis=-1).round(6).tolist()


def to_json(model: Model, fish: Fish, rollout, index: int = 0, meta: dict | None = None) -> dict:
    """One fish's trajectory as JSON-able data (schema docs/trajectory-schema.md)."""
    d = derive(model, fish, rollout.record)
    i = index
    r6 = lambda a: np.round(np.asarray(a, dtype=float), 6).tolist()
    return dict(
        schema=SCHEMA,
        pysim_version=__version__,
        meta=meta or {},
        dt=model.dt,
        steps=int(d["z"].shape[1]),
        goal=_xy(d["goal"][i]),
        units=dict(time="s", position="m", angle="rad", length="m", force="N", depth="m (down positive)"),
        t=r6(d["t"]),
        com=_xy(d["com"][i]),
        head=_xy(d["head"][i]),
        tail=_xy(d["tail"][i]),
        body_pos=_xy(d["body_pos"][i]),
        body_heading=r6(d["body_heading"][i]),
        joint_angle=r6(d["joint_angle"][i]),
        spring_length=r6(d["spring_length"][i]),
        spring_force=r6(d["spring_force"][i]),
        depth=r6(d["depth"][i]),
        z=r6(d["z"][i]),
        f_D=r6(d["f_D"][i]),
        f_T=r6(d["f_T"][i]),
        fitness=float(rollout.fitness[i]),
        reached_step=int(rollout.reached_step[i]),
        flags=dict(diverged=bool(rollout.bad[i])),
    )
