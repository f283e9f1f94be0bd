"""Goals, observations and the per-step fitness terms (SPEC §6, §9).

f = Σ_t (f_D^t + f_T^t) for one goal (eq. 10), with
  f_D = 1 after the goal is reached, else max(0, 1 − d_t/d_0)          (eq. 11)
  f_T = 1 after the goal is reached, else (1/2N) Σ_i (cos∠(f_i, t_i) + 1) (eq. 12, normalised)
d_t from the head tip; reached when d_t < goal_radius, and it stays reached.
The product over the 4 goals is the final fitness.
"""

from __future__ import annotations

import numpy as np

from .fish import Fish
from .model import N, Model
from .physics import spring_state
from .state import State


def sense(model: Model, fish: Fish, state: State, goal: np.ndarray):
    """Everything the network and the fitness need at one control step.

    Returns (obs (B, 10), d (B,) head-tip distance to goal, e (B, 6) = exp(iθ)).
    obs = [cos θ1, sin θ1, cos θ2, sin θ2, s_0..s_5]; θ1, θ2 the signed angles from the two
    vision vectors to the goal; s_i = clip((l_i − l0)/(σ l0), −1, 1) (SPEC §6 Choice).
    """
    e = np.exp(1j * state.th)
    to_goal = goal - (state.X + e @ model.head_tip)
    d = np.abs(to_goal)
    seen = ((to_goal * e[:, 0].conj() / d)[:, None] * model.eyes.conj()).view(np.float64)
    lengths = np.abs(spring_state(fish, e, e)[0])
    s = np.clip((lengths - fish.l0) / (model.params["sigma"] * fish.l0), -1.0, 1.0)
    return np.concatenate((seen, s), axis=1), d, e


def initial_distance(model: Model, goal: np.ndarray) -> np.ndarray:
    """d_0: head tip of the straight start pose to the goal (m)."""
    return np.abs(goal - model.head_tip.sum())


def step_terms(model: Model, state: State, goal, d, d0, e, reached):
    """(f_D, f_T, reached) after one step; `reached` (B,) bool is carried along."""
    reached = reached | (d < model.params["goal_radius"])
    fD = np.maximum(0.0, 1.0 - d / d0)
    to_goal = goal[:, None] - (state.X[:, None] + e @ model.D.T)
    cos = (to_goal * e.conj()).real / np.abs(to_goal)
    fT = (cos.sum(axis=1) + N) * (0.5 / N)
    return np.where(reached, 1.0, fD), np.where(reached, 1.0, fT), reached
