"""A student's drive(t, obs) -> z as a controller of pysim.engine.rollout.simulate.

obs holds the network's inputs as SPEC §6 defines them (obs.inputs, the 10 numbers the
evolved network sees; obs[i] and np.asarray(obs) read them too), by name, and a few
quantities a hand-written controller wants (goal angle and distance, joint angles).
Every field is listed with its unit in OBS_FIELDS (docs/python-cell.md shows them).

Vectorised first: drive is called once per step with the whole batch (every field gets
a leading batch axis) and must return an array (batch, 3). If the first call raises or
returns another shape, the drive is called per fish from then on (fields without the
batch axis, 3 numbers back). A wrong shape or a NaN is a UserCodeError kind "return";
values outside [−1, 1] are clipped, and `notes` says so.
"""

from __future__ import annotations

import numpy as np

from ..engine.drives import Z
from ..errors import UserCodeError
from ..engine.fish import make_fish
from ..engine.model import N_PAIRS, Model
from ..engine.physics import unit
from ..engine.rollout import Rollout, simulate
from .load import Fields, Output, UserFunction

# name -> (shape per fish, unit, meaning): the one list of what `obs` holds
OBS_FIELDS = {
    "inputs": ("(10,)", "1", "the network's inputs (SPEC §6): cos θ1, sin θ1, cos θ2, sin θ2, springs 1-6"),
    "cos_theta1": ("()", "1", "cos θ1: θ1 the signed angle from the forward-left vision vector to the goal"),
    "sin_theta1": ("()", "1", "sin θ1"),
    "cos_theta2": ("()", "1", "cos θ2: θ2 the signed angle from the forward-right vision vector to the goal"),
    "sin_theta2": ("()", "1", "sin θ2"),
    "theta1": ("()", "rad", "θ1 itself, in (−π, π], positive: the goal is counter-clockwise (left) of that eye"),
    "theta2": ("()", "rad", "θ2 itself"),
    "springs": ("(6,)", "1", "spring inputs (l_i − l0)/(σ l0) clipped to [−1, 1]: left 1-3, right 1-3"),
    "goal_angle": ("()", "rad", "signed angle from the head's axis to the goal, seen from the head tip (positive: left)"),
    "goal_distance": ("()", "m", "head tip to goal (d_t of SPEC §9)"),
    "joint_angles": ("(5,)", "rad", "φ_j = θ_j − θ_{j+1}, head to tail (positive: the part behind turns clockwise)"),
    "heading": ("()", "rad", "the head body's heading (0: +x, the start heading)"),
    "position": ("(2,)", "m", "head tip x, y"),
    "velocity": ("(2,)", "m/s", "centre-of-mass velocity x, y"),
    "step": ("()", "1", "control step index (t = step · dt)"),
}


class UserDrive:
    """The controller simulate calls: controller(t, obs, B, dt) -> z (B, 3).

    `n` fish (simulate pads a single fish to a batch of 2; the padding copy is driven
    like fish 0). `see(s)` is called by simulate before each control step.
    """

    needs_obs = True

    def __init__(self, model: Model, fn: UserFunction, goals: np.ndarray, n: int):
        self.model, self.fn, self.n = model, fn, n
        # the rows the student sees: with 3 fish a batch (3, 3) returned for (pairs, fish)
        # would pass unnoticed, so 3 fish are shown as 4 (fish 0 twice; the copy is dropped)
        self.rows = np.r_[np.arange(n), 0] if n == N_PAIRS else np.arange(n)
        self.m = len(self.rows)
        self.goal = np.broadcast_to(model.goals[goals], (n,))[self.rows]
        self.vectorised: bool | None = None  # decided at the first call
        self.clipped = 0
        self.first_clip: tuple | None = None
        self.state = None

    def see(self, s) -> None:
        self.state = s

    def observation(self, t: int, obs: np.ndarray) -> dict:
        rows, s = self.rows, self.state
        assert s is not None, "simulate calls see(s) before the controller"
        inputs = obs[rows]
        th = s.th[rows]
        e = unit(th)
        head = s.X[rows] + e @ self.model.head_tip
        to_goal = self.goal - head
        return dict(
            inputs=inputs,
            cos_theta1=inputs[:, 0],
            sin_theta1=inputs[:, 1],
            cos_theta2=inputs[:, 2],
            sin_theta2=inputs[:, 3],
            theta1=np.arctan2(inputs[:, 1], inputs[:, 0]),
            theta2=np.arctan2(inputs[:, 3], inputs[:, 2]),
            springs=inputs[:, 4:],
            goal_angle=np.angle(to_goal * e[:, 0].conj()),
            goal_distance=np.abs(to_goal),
            joint_angles=th[:, :-1] - th[:, 1:],
            heading=th[:, 0],
            position=np.stack((head.real, head.imag), axis=-1),
            velocity=np.stack((s.Xd[rows].real, s.Xd[rows].imag), axis=-1),
            step=np.full(self.m, t),
        )

    def __call__(self, t, obs, B, dt):
        fields = self.observation(t, obs)
        seconds = float(t * dt)
        if self.vectorised is None:
            z = self._try_batch(seconds, fields)
            self.vectorised = z is not None
            if z is not None:
                return self._rows(z, B)
        if self.vectorised:
            z = self._checked(self.fn.call(seconds, Fields(fields, "inputs")), (self.m, N_PAIRS), seconds, None)
        else:
            z = np.stack(
                [
                    self._checked(
                        self.fn.call(seconds, Fields({k: v[i] for k, v in fields.items()}, "inputs")), (N_PAIRS,), seconds, i
                    )
                    for i in range(self.n)
                ]
            )
        return self._rows(z, B)

    def _try_batch(self, seconds, fields):
        """z (n, 3) if drive takes the whole batch at once, else None (its output of the
        trial is dropped: the per-fish calls print it again)."""
        trial = Output()
        try:
            z = self.fn.call(seconds, Fields(fields, "inputs"), output=trial)
            z = np.asarray(z, dtype=float)
        except (UserCodeError, TypeError, ValueError):
            return None
        if z.shape != (self.m, N_PAIRS):
            return None
        self.fn.output.add(*trial.take())
        return self._checked(z, (self.m, N_PAIRS), seconds, None)

    def _rows(self, z, B):
        z = np.asarray(z, dtype=float)
        return z if B == self.n else np.repeat(z, B // self.n, axis=0)

    def _checked(self, value, shape, seconds, fish) -> np.ndarray:
        who = f"at t = {seconds:g} s" + ("" if fish is None else f" for fish {fish}")
        expected = f"{N_PAIRS} numbers in [{Z.lo:g}, {Z.hi:g}]" + (f", an array of shape {shape}" if len(shape) > 1 else "")
        try:
            z = np.asarray(value, dtype=float)
            if value is None or isinstance(value, str):
                raise TypeError
        except (TypeError, ValueError):
            raise self.fn.return_error(expected, value, f"{'None' if value is None else type(value).__name__} {who}") from None
        if z.shape != shape:
            raise self.fn.return_error(expected, value, f"an array of shape {z.shape} {who}")
        if len(shape) > 1:
            z = z[: self.n]  # the rows of the fish (see `rows`)
        if not np.isfinite(z).all():
            raise self.fn.return_error(expected, value, f"a value that is not a finite number {who}")
        out = (z < Z.lo) | (z > Z.hi)
        if out.any():
            if self.first_clip is None:
                self.first_clip = (seconds, float(z[out].flat[0]))
            self.clipped += int(out.sum())
            z = np.clip(z, Z.lo, Z.hi)
        return z

    def notes(self) -> list[str]:
        out = []
        if self.clipped and self.first_clip is not None:
            t, v = self.first_clip
            out.append(f"z clipped to [{Z.lo:g}, {Z.hi:g}]: {self.clipped} value(s) were outside, the first {v:g} at t = {t:g} s")
        mode = "vectorised: one call per step for all fish" if self.vectorised else "per fish: one call per fish and step"
        out.append(f"drive ran {mode}")
        return out


def simulate_drive(model: Model, fn: UserFunction, goals=(0,), steps: int | None = None):
    """Fish driven by the student's drive, one per goal in `goals`, recorded.

    Returns (fish, rollout, info) with info = {stdout, stderr, notes, vectorised}.
    """
    goals = np.asarray(goals, dtype=int).reshape(-1)
    n = len(goals)
    fish = make_fish(model, n)
    ctrl = UserDrive(model, fn, goals, n)
    r: Rollout = simulate(model, fish, ctrl, goals, steps, record=True)
    out, err = fn.output.take()
    info = dict(stdout=out, stderr=err, notes=ctrl.notes(), vectorised=bool(ctrl.vectorised))
    return fish, r, info
