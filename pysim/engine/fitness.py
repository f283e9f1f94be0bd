"""Goals, observations and the per-step fitness terms (SPEC §6, §9).

f = Σ_t (f_D^t + f_T^t) for one goal (eq. 10), with
  f_D = 1 after the goal is reached, else max(0, 1 − d_t/d_0)          (eq. 11)
  f_T = 1 after the goal is reached, else (1/2N) Σ_i (cos∠(f_i, t_i) + 1) (eq. 12, normalised)
d_t from the head tip; reached when d_t < goal_radius, and it stays reached.
The product over the 4 goals is the final fitness.
"""

from __future__ import annotations

import numpy as np

from ..arrays import BoolArray, ComplexArray, FloatArray
from .cproduct import cmatmul, real_form
from .fish import Fish, spring_vectors
from .model import Model, N
from .physics import unit
from .state import State


def points_matrix(model: Model) -> FloatArray:
    """(12, 14): the real form (cproduct.real_form) of the (6, 7) complex matrix that takes
    e to the 6 body centres and the head tip, relative to X."""
    return real_form(np.concatenate((model.D.T, model.head_tip[:, None]), axis=1))


# columns of `observe`'s product: the 6 bodies, then the head tip (seen from body 0's frame)
_FRAME = np.r_[np.arange(N), 0]
# f_T before the reached rule: (1/2N) Σ_i (cos_i + 1) = FACING · cos + 1/2 (the tip not counted)
FACING = np.r_[np.full(N, 0.5 / N), 0.0]


def observe(
    model: Model, fish: Fish, s: State, goal: ComplexArray, points: FloatArray, need_obs: bool
) -> tuple[FloatArray | None, FloatArray, FloatArray]:
    """What the network and the fitness need after a control step.

    goal (B, 1) complex. Returns (obs (B, 10) or None, d (B,) head-tip distance to the
    goal, facing (B,) = (1/2N) Σ_i (cos∠(f_i, t_i) + 1), each body's forward vector
    against its vector to the goal: f_T of eq. 12 before the reached rule).
    obs = [cos θ1, sin θ1, cos θ2, sin θ2, s_0..s_5]: θ1, θ2 the signed angles from the two
    vision vectors to the goal; s_i = clip((l_i − l0)/(σ l0), −1, 1) (SPEC §6 Choice).
    """
    e = unit(s.th)
    to_goal = goal - (s.X[:, None] + cmatmul(e, points))  # (B, 7): bodies, head tip
    dist: FloatArray = np.abs(to_goal)
    u = to_goal * e.conj()[:, _FRAME] / dist  # unit goal directions, each in its body's frame
    facing: FloatArray = u.real @ FACING + 0.5
    d = dist[:, N]
    if not need_obs:
        return None, d, facing
    # the goal's direction in the head frame, seen from each vision vector
    seen = (u[:, N:] * model.eyes.conj()).view(np.float64)
    springs = spring_vectors(fish, e)
    stretch = np.clip((np.abs(springs) - fish.l0) * fish.inv_sigma_l0, -1.0, 1.0)
    obs: FloatArray = np.concatenate((seen, stretch), axis=1)
    return obs, d, facing


def initial_distance(model: Model, goal: ComplexArray) -> FloatArray:
    """d_0: head tip of the straight start pose to the goal (m)."""
    out: FloatArray = np.abs(goal - model.head_tip.sum())
    return out


def step_terms(
    model: Model, d: FloatArray, facing: FloatArray, inv_d0: FloatArray, reached: BoolArray
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """(f_D, f_T, reached) after one step; `reached` (B,) bool is carried along."""
    reached = reached | (d < model.params["goal_radius"])
    fD = np.maximum(0.0, 1.0 - d * inv_d0)
    f_D: FloatArray = np.where(reached, 1.0, fD)
    f_T: FloatArray = np.where(reached, 1.0, facing)
    return f_D, f_T, reached
