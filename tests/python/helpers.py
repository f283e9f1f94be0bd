"""Small shared helpers for the engine tests."""

import numpy as np

from pysim.engine.drives import Wave
from pysim.engine.fish import make_fish
from pysim.engine.model import build_model
from pysim.engine.rollout import simulate


def swim(params=None, drive=None, steps=None, goal=0, batch=1, state=None, **fish_kw):
    m = build_model(params)
    f = make_fish(m, batch, **fish_kw)
    return m, simulate(m, f, drive or Wave(1.0, 4.0, 1.0), goal, steps=steps, record=True, state=state)


def mean_speed(r, i=0):
    X = r.record["X"][i]
    return float((X[-1] - X[0]).real / ((len(X) - 1) / 60.0))


def max_joint_deg(r):
    th = r.record["th"]
    return float(np.rad2deg(np.abs(th[..., :-1] - th[..., 1:]).max()))
