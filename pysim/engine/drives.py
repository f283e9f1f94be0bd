"""Prescribed drives (for teaching and testing) and the network controller.

A controller maps (step index t, observation) to z (B, 3). Drives ignore the
observation; `needs_obs` tells the rollout whether to compute it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .network import Net, forward
from .params import Param

# The prescribed drives' settings, defined once (the API's describe and the CLI's --z and
# --wave read them). z's range (−1, 1) is the paper's; the wave is our teaching tool (the
# paper drives the springs only by the network).
Z = Param("z", 0.0, "1", -1.0, 1.0, "paper", "controller value of a spring pair", group="drive")
WAVE = {
    p.name: p
    for p in (
        Param("amplitude", 1.0, "1", 0.0, 1.0, "choice", "travelling wave: amplitude of z", group="drive"),
        Param("frequency", 3.0, "Hz", 0.0, 30.0, "choice", "travelling wave: frequency", group="drive"),
        Param(
            "phase_lag",
            1.0,
            "rad",
            -2 * np.pi,
            2 * np.pi,
            "choice",
            "travelling wave: phase lag from each spring pair to the next, head to tail",
            group="drive",
        ),
    )
}


@dataclass(frozen=True)
class Constant:
    """z_j = value for every pair and step (value per pair or a scalar)."""

    value: object = 0.0
    needs_obs = False

    def __call__(self, t, obs, batch, dt):
        return np.broadcast_to(np.asarray(self.value, float), (batch, 3))


@dataclass(frozen=True)
class Wave:
    """Travelling wave z_j = A sin(2π f t − j φ): amplitude A ≤ 1, f in Hz, phase lag φ
    (rad) from each pair to the next, head to tail."""

    amplitude: float = WAVE["amplitude"].default
    frequency: float = WAVE["frequency"].default
    phase_lag: float = WAVE["phase_lag"].default
    needs_obs = False

    def __call__(self, t, obs, batch, dt):
        z = self.amplitude * np.sin(2 * np.pi * self.frequency * t * dt - self.phase_lag * np.arange(3))
        return np.broadcast_to(z, (batch, 3))


@dataclass(frozen=True)
class Table:
    """An explicit table of z, shape (steps, 3) or (steps, B, 3); the last row repeats."""

    z: np.ndarray
    needs_obs = False

    def __call__(self, t, obs, batch, dt):
        row = self.z[min(t, len(self.z) - 1)]
        return np.broadcast_to(row, (batch, 3))


@dataclass(frozen=True)
class Network:
    """The evolved brain: z = network(observation)."""

    net: Net
    needs_obs = True

    def __call__(self, t, obs, batch, dt):
        return forward(self.net, obs)
