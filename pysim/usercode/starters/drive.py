"""A travelling wave down the body, steered towards the goal."""

import numpy as np


def drive(t, obs):
    """t: time in s. obs: what the fish senses (print(obs) lists it).
    Returns z: 3 numbers in [-1, 1], one per spring pair, head to tail."""
    frequency = 3.0  # Hz
    lag = 1.0  # rad, from each spring pair to the next
    wave = np.sin(2 * np.pi * frequency * t - lag * np.arange(3))
    # a positive z turns the fish clockwise (right): steer with minus the goal angle
    steer = -0.3 * np.asarray(obs.goal_angle)[..., None]
    return np.clip(wave + steer, -1, 1)
