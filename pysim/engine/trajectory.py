"""Trajectories: everything a plot or a replay shows, derived from a recorded rollout.

`derive` turns `Rollout.record` (states per step) into per-step quantities of every
fish; `to_json` writes one fish as the documented JSON trajectory
(docs/trajectory-schema.md, schema "pysim.trajectory/1").
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from .. import __version__
from ..arrays import AnyArray, ArrayLike, ComplexArray, FloatArray, Json
from .fish import Fish, attachment_offsets, spring_kinematics
from .model import Model
from .physics import natural_lengths, unit
from .rollout import Rollout

SCHEMA = "pysim.trajectory/1"  # a file format's name, not a module path


def spring_forces(model: Model, fish: Fish, e: ComplexArray, w: ComplexArray, z: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Spring lengths (m), tensions (N, eq. 1: k x + b ẋ, positive when stretched) for
    headings e = exp(iθ) and their rates w = iθ̇e, each (B, 6), and controls z (B, n pairs)."""
    d, dv, _ = spring_kinematics(fish, e, w)
    length: FloatArray = np.abs(d)
    rate = (d.conj() * dv).real / length
    force: FloatArray = fish.k * (length - natural_lengths(model, fish, z)) + fish.b * rate
    return length, force


def body_positions(model: Model, X: ComplexArray, e: ComplexArray) -> ComplexArray:
    """Centre of mass of each body, complex (..., 6), m, from the fish's centre of mass
    X (...) and the body headings e = exp(iθ) (..., 6)."""
    out: ComplexArray = X[..., None] + e @ model.D.T
    return out


def joint_angles(th: FloatArray) -> FloatArray:
    """φ_j = θ_j − θ_{j+1} (rad), (..., 5) from headings (..., 6): positive when the part
    behind turns clockwise."""
    out: FloatArray = th[..., :-1] - th[..., 1:]
    return out


def body_poses(model: Model, X: ComplexArray, th: FloatArray) -> FloatArray:
    """(..., 6, 3): x, y (m) and heading θ (rad) of each body's centre of mass."""
    p = body_positions(model, X, unit(th))
    out: FloatArray = np.stack((p.real, p.imag, th), axis=-1)
    return out


def derive(model: Model, fish: Fish, record: Mapping[str, AnyArray] | None) -> dict[str, AnyArray]:
    """Per-step arrays of every fish (batch first, then T + 1 samples from t = 0).

    Positions are complex x + iy (m); angles in rad; z, f_D and f_T have T samples
    (step 1..T), the rest T + 1.
    """
    assert record is not None, "derive needs a rollout simulated with record=True"
    X, th, thd = record["X"], record["th"], record["thd"]  # (B, T+1), (B, T+1, 6)
    B, T1 = X.shape
    e = unit(th)
    pos = body_positions(model, X, e)
    z_in = np.concatenate((np.zeros((B, 1, fish.n_pairs)), record["z"]), axis=1)  # z acting into each sample

    def flat(a: AnyArray) -> AnyArray:
        return a.reshape(B * T1, *a.shape[2:])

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


def spring_ends(model: Model, fish: Fish, pos: ComplexArray, e: ComplexArray) -> ComplexArray:
    """Attachment points in the plane, complex (B, T, S springs, 2 ends [front, back]),
    from body centres `pos` and headings e = exp(iθ), each (B, T, 6). (An absent spring
    of a body plan, fish.on False, gets SAFE_PAIR's points: not to be drawn.)"""
    B, T = pos.shape[:2]
    ix = fish.ends.reshape(B, 1, -1)  # (B, 1, 2S) bodies of every end
    at = np.take_along_axis(pos, ix, axis=2), np.take_along_axis(e, ix, axis=2)
    shape = (B, T, *fish.ends.shape[1:])
    out: ComplexArray = at[0].reshape(shape) + attachment_offsets(model, fish)[:, None] * at[1].reshape(shape)
    return out


def _repeat_fish(fish: Fish, T: int) -> Fish:
    """The fish with each repeated T times (so all frames go through one batched call)."""

    def rep(a: AnyArray | None) -> AnyArray | None:
        return None if a is None else np.repeat(a, T, axis=0)

    kw: dict[str, Any] = dict(k=rep(fish.k), b=rep(fish.b), l0=rep(fish.l0))
    if fish.per_fish:
        kw.update(ET=rep(fish.ET), EcS=rep(fish.EcS))
    return replace(fish, **kw)


def _xy(c: ComplexArray) -> list[Any]:
    out: list[Any] = np.stack((np.real(c), np.imag(c)), axis=-1).round(6).tolist()
    return out


def to_json(model: Model, fish: Fish, rollout: Rollout, index: int = 0, meta: Json | None = None) -> Json:
    """One fish's trajectory as JSON-able data (schema docs/trajectory-schema.md)."""
    d = derive(model, fish, rollout.record)
    i = index

    def r6(a: ArrayLike) -> list[Any]:
        out: list[Any] = np.round(np.asarray(a, dtype=float), 6).tolist()
        return out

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
