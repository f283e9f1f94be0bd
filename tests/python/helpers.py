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


def bodyplan_values(plan=((0, 0, 3), (2, 1, 5)), steps=None):
    """(groups, values) of an experiment-4 genome with the given pairs (slot, front body,
    back body) and every other slot off: genes at their start ranges' middles, the
    attachments at the side centres (u 0.5, v 1), each plan gene at its interval's middle."""
    from pysim.engine import genome

    groups = genome.EXPERIMENTS[4]
    lay = genome.layout(groups)
    g = (lay.start_lo + lay.start_hi) / 2
    for j in range(lay.n_pairs):
        g[lay.index[f"on{j}"]] = 0.0
        for e in genome.ENDS:
            g[lay.index[f"u{j}{e}"]], g[lay.index[f"v{j}{e}"]] = 0.5, 1.0
    for j, a, c in plan:
        g[lay.index[f"on{j}"]] = 1.0
        g[lay.index[f"front{j}"]] = a + 0.5
        g[lay.index[f"span{j}"]] = c - a + 0.5
    return groups, g


def bodyplan_file(path, plan=((0, 0, 3), (2, 1, 5)), params=None):
    """Write a pysim-genome file of bodyplan_values(plan); returns its dict."""
    from pysim.results import files

    groups, g = bodyplan_values(plan)
    d = files.genome_to_dict(groups, g, params or {}, None, None)
    files.write_json(path, d)
    return d
