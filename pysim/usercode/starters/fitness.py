"""Speed only: reward how fast the head tip got away from its start, in any direction."""

import numpy as np


def fitness(trace):
    """trace: one goal's trial (print(trace) lists its fields).
    Returns the mean speed of the head tip over the trial, in m/s."""
    start = trace.head[..., 0, :]
    end = trace.head[..., -1, :]
    return np.linalg.norm(end - start, axis=-1) / (trace.steps * trace.dt)
