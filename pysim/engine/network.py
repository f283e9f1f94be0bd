"""The controller: a 10-8-3 feed-forward network, batched over genomes (SPEC §6).

Each hidden and output neuron computes z_j = ς(Σ_i w_ij y_i − θ_j) with its own gain a_j,
ς(x) = (1 − e^{−ax}) / (1 + e^{−ax}) = tanh(a x / 2)  (eqs. 6, 7).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

N_IN, N_HIDDEN, N_OUT = 10, 8, 3


@dataclass(frozen=True, eq=False)
class Net:
    """Weights folded with the half-gains: z = tanh(y·W' − c), W' = W a/2, c = θ a/2."""

    W1: np.ndarray  # (B, 10, 8)
    c1: np.ndarray  # (B, 8)
    W2: np.ndarray  # (B, 8, 3)
    c2: np.ndarray  # (B, 3)


def make_net(W1, th1, a1, W2, th2, a2, repeat: int = 1) -> Net:
    """Fold gains into weights; `repeat` tiles the batch (one copy per goal: fish g*P + i)."""
    h1, h2 = 0.5 * np.asarray(a1, float), 0.5 * np.asarray(a2, float)
    parts = (
        np.asarray(W1, float) * h1[:, None, :],
        h1 * np.asarray(th1, float),
        np.asarray(W2, float) * h2[:, None, :],
        h2 * np.asarray(th2, float),
    )
    # C-contiguous whatever the genome's layout: numpy takes a different product routine
    # (different bits) for strided operands, and a fish must compute the same alone or in any batch
    reps = [np.ascontiguousarray(np.concatenate([a] * repeat, axis=0)) for a in parts]
    return Net(*reps)


def forward_layers(net: Net, x: np.ndarray):
    """(hidden (B, 8), output (B, 3)) activations for inputs x (B, 10)."""
    # a (1, n) @ (n, m) product per fish: several times faster than a broadcast and a sum
    # over the middle axis, in CPython and in Pyodide alike
    hidden = np.tanh((x[:, None, :] @ net.W1)[:, 0] - net.c1)
    return hidden, np.tanh((hidden[:, None, :] @ net.W2)[:, 0] - net.c2)


def forward(net: Net, x: np.ndarray) -> np.ndarray:
    """Outputs z (B, 3) in (−1, 1) for inputs x (B, 10)."""
    return forward_layers(net, x)[1]
