"""The state of B fish: plain arrays with a leading batch axis."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .model import N, Model


@dataclass(frozen=True, eq=False)
class State:
    X: np.ndarray  # (B,) complex centre of mass of the whole fish, m
    Xd: np.ndarray  # (B,) complex its velocity, m/s
    th: np.ndarray  # (B, 6) body headings, rad
    thd: np.ndarray  # (B, 6) their rates, rad/s
    bad: np.ndarray  # (B,) bool: diverged (NaN, inf or too fast); frozen at rest since
    acc: np.ndarray  # (B, 6) last θ̈, rad/s^2 (the leapfrog integrator's velocity estimate)

    @property
    def batch(self) -> int:
        return self.th.shape[0]

    def replace(self, **kw) -> "State":
        return replace(self, **kw)


def initial_state(model: Model, batch: int) -> State:
    """Straight, at rest, centre of mass at the origin, heading +x (SPEC §5)."""
    z = np.zeros(batch)
    return State(
        X=z.astype(complex),
        Xd=z.astype(complex),
        th=np.zeros((batch, N)),
        thd=np.zeros((batch, N)),
        bad=np.zeros(batch, dtype=bool),
        acc=np.zeros((batch, N)),
    )
