"""The controller: a 10-8-3 feed-forward network, batched over genomes (SPEC §6).

Each hidden and output neuron computes z_j = ς(Σ_i w_ij y_i − θ_j) with its own gain a_j,
ς(x) = (1 − e^{−ax}) / (1 + e^{−ax}) = tanh(a x / 2)  (eqs. 6, 7).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..arrays import ArrayLike, FloatArray

N_VISION = 4  # cos θ1, sin θ1, cos θ2, sin θ2
N_IN, N_HIDDEN, N_OUT = 10, 8, 3  # the paper's network: 3 spring pairs


def network_shape(n_pairs: int) -> tuple[int, int]:
    """(inputs, outputs) for n_pairs spring pair slots: the vision inputs and one stretch
    per spring (left and right), one output z per pair; (10, 3) for the paper's 3 pairs,
    (16, 6) for the body plan's 6 slots (experiment 4)."""
    return N_VISION + 2 * n_pairs, n_pairs


@dataclass(frozen=True, eq=False)
class Net:
    """Weights folded with the half-gains: z = tanh(y·W' − c), W' = W a/2, c = θ a/2."""

    W1: FloatArray  # (B, 10, 8) (16 inputs with the body plan)
    c1: FloatArray  # (B, 8)
    W2: FloatArray  # (B, 8, 3) (6 outputs with the body plan)
    c2: FloatArray  # (B, 3)


def make_net(W1: ArrayLike, th1: ArrayLike, a1: ArrayLike, W2: ArrayLike, th2: ArrayLike, a2: ArrayLike, repeat: int = 1) -> Net:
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


def forward_layers(net: Net, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(hidden (B, 8), output (B, 3)) activations for inputs x (B, 10)."""
    # a (1, n) @ (n, m) product per fish: several times faster than a broadcast and a sum
    # over the middle axis, in CPython and in Pyodide alike
    hidden: FloatArray = np.tanh((x[:, None, :] @ net.W1)[:, 0] - net.c1)
    out: FloatArray = np.tanh((hidden[:, None, :] @ net.W2)[:, 0] - net.c2)
    return hidden, out


def forward(net: Net, x: FloatArray) -> FloatArray:
    """Outputs z (B, 3) in (−1, 1) for inputs x (B, 10)."""
    return forward_layers(net, x)[1]
