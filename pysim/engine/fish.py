"""Per-fish spring parameters: stiffness, damping and attachment points (SPEC §3, §7).

Fish of one batch may differ in k, b and where the springs attach (experiments 2, 3).
`make_fish` turns those numbers into the arrays the integrator needs, once per batch.

Springs are ordered [left 0, left 1, left 2, right 0, right 1, right 2]; pair j joins
body j (front end) to body j + 3 (back end). An attachment is (u, v): u the fraction of
the body's length from its front end, v the lateral position as a fraction of the
half-width there; the left spring sits at +v, the right at −v (mirror pair).
The spring vector from the front to the back attachment is Δ_j = Σ_m C_jm e_{a_j + m},
m = 0..3 over the four bodies the spring spans.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import BACK_BODY, FRONT_BODY, N_PAIRS, Model

SPAN = 4  # bodies a spring spans (front body, two between, back body)
SPRING_FRONT = np.concatenate((FRONT_BODY, FRONT_BODY))  # (6,)
SPAN_INDEX = SPRING_FRONT[:, None] + np.arange(SPAN)  # (6, 4) bodies spanned by each spring


@dataclass(frozen=True, eq=False)
class Fish:
    """Batched spring constants: B fish, 6 springs."""

    k: np.ndarray  # (B, 6) N/m
    b: np.ndarray  # (B, 6) N s/m
    u: np.ndarray  # (B, 3, 2) attachment along the body [front end, back end]
    v: np.ndarray  # (B, 3, 2) lateral attachment, fraction of half-width (left spring)
    l0: np.ndarray  # (B, 6) basic natural length = length in the straight pose, m
    per_fish: bool  # attachments differ between fish: per-fish matrices (slower path)
    ET: np.ndarray  # (6, 6) or (B, 6, 6) complex: spring vectors Δ = e @ ET
    EcS: np.ndarray  # (6, 7) or (B, 6, 7) complex [conj(E) | 0]: spring generalised forces
    EDT: np.ndarray | None  # (6, 12) [ET | Dᵀ] (shared attachments only)
    GEN: np.ndarray | None  # (18, 7) [model.GEN; −EcS] (shared attachments only)
    inv_sigma_l0: np.ndarray  # (B, 6) 1/(σ l0), for the network's spring inputs

    @property
    def batch(self) -> int:
        return self.k.shape[0]


def _broadcast(x, shape, name):
    a = np.asarray(x, dtype=float)
    try:
        return np.broadcast_to(a, shape).copy()
    except ValueError:
        raise ValueError(f"{name}: expected shape broadcastable to {shape}, got {a.shape}") from None


def make_fish(model: Model, batch: int, k=None, b=None, u=None, v=None, per_fish=None) -> Fish:
    """Build B fish. k, b: per pair (B, 3) or scalars; u, v: (B, 3, 2) or scalars.

    Unset values take the model's parameters (k, b, attach_u, attach_v). `per_fish`
    selects the per-fish attachment path (default: when u or v has a batch axis); a
    fish gives the same numbers, bit for bit, alone or in any batch on the same path.
    """
    if per_fish is None:
        per_fish = any(x is not None and np.ndim(x) == 3 for x in (u, v))
    p = model.params
    k3 = _broadcast(p["k"] if k is None else k, (batch, N_PAIRS), "k")
    b3 = _broadcast(p["b"] if b is None else b, (batch, N_PAIRS), "b")
    u = _broadcast(p["attach_u"] if u is None else u, (batch, N_PAIRS, 2), "u")
    v = _broadcast(p["attach_v"] if v is None else v, (batch, N_PAIRS, 2), "v")

    bodies = np.stack((FRONT_BODY, BACK_BODY), axis=1)  # (3, 2)
    L = model.length[bodies]  # (3, 2)
    s = u * L  # from each body's front, m
    w = model.tab[bodies, 3] + (model.tab[bodies, 4] - model.tab[bodies, 3]) * u
    beta = 0.5 * w * v  # left spring's lateral offset, m
    # Δ = −((L_a − s_a) + iβ_a) e_a − Σ_{a<k<b} L_k e_k − (s_b − iβ_b) e_b  (see module doc)
    sides = []
    for sign in (1.0, -1.0):  # left, right
        C = np.empty((batch, N_PAIRS, SPAN), dtype=complex)
        C[:, :, 0] = -((L[:, 0] - s[:, :, 0]) + 1j * sign * beta[:, :, 0])
        C[:, :, 1] = -model.length[FRONT_BODY + 1]
        C[:, :, 2] = -model.length[FRONT_BODY + 2]
        C[:, :, 3] = -(s[:, :, 1] - 1j * sign * beta[:, :, 1])
        sides.append(C)
    C = np.concatenate(sides, axis=1)  # (B, 6, 4)
    for a in (k3, b3, u, v):
        a.setflags(write=False)
    E = np.zeros((batch, 6, model.length.size), dtype=complex)  # Δ_j = Σ_k E_jk e_k
    np.put_along_axis(E, np.broadcast_to(SPAN_INDEX, (batch, 6, SPAN)), C, axis=2)
    EcS = np.concatenate((E.conj(), np.zeros((batch, 6, 1))), axis=2)  # a zero column: no Σ fw part
    if per_fish:
        ET, EDT, GEN = E.transpose(0, 2, 1).copy(), None, None
    else:
        E0, EcS = E[0], EcS[0]
        ET = E0.T.copy()
        EDT = np.concatenate((ET, model.DTc), axis=1)
        GEN = np.concatenate((model.GEN, -EcS))
    # l0 by the very product the integrator uses, so that a straight fish at z = 0 feels
    # exactly no force (not a round-off's worth)
    one = np.ones((batch, model.length.size), dtype=complex)
    l0 = np.abs(spring_kinematics(per_fish, ET, EDT, one, one * 0)[0])
    l0.setflags(write=False)
    return Fish(
        k=np.concatenate((k3, k3), 1),
        b=np.concatenate((b3, b3), 1),
        u=u,
        v=v,
        l0=l0,
        per_fish=bool(per_fish),
        ET=ET,
        EcS=EcS,
        EDT=EDT,
        GEN=GEN,
        inv_sigma_l0=1.0 / (p["sigma"] * l0) if p["sigma"] > 0 else np.zeros_like(l0),
    )


def spring_kinematics(per_fish: bool, ET, EDT, e, w):
    """Spring vectors d, their rates dv (B, 6) and, with shared attachments, the body
    velocities relative to Ẋ, pv (B, 6), from e = exp(iθ) and w = iθ̇e — in one product.

    (The 2-D product is computed for 2B rows at once; a 2-D BLAS product gives every row
    the same bits whatever the number of rows, as long as there are at least two.)
    """
    B = e.shape[0]
    if per_fish:
        dd = np.stack((e, w), axis=1) @ ET  # (B, 2, 6), a product per fish
        return dd[:, 0], dd[:, 1], None
    dd = np.concatenate((e, w)) @ EDT  # (2B, 12)
    return dd[:B, :6], dd[B:, :6], dd[B:, 6:]


def attachment_offsets(model: Model, fish: Fish) -> np.ndarray:
    """Local offsets of the 12 attachment points from their body's centre of mass.

    Returns complex (B, 6 springs, 2 ends) α + iβ in the body frame (α ahead of the
    centre of mass, β to the left), for drawing the springs.
    """
    bodies = np.stack((FRONT_BODY, BACK_BODY), axis=1)
    L = model.length[bodies]
    s = fish.u * L
    w = model.tab[bodies, 3] + (model.tab[bodies, 4] - model.tab[bodies, 3]) * fish.u
    beta = 0.5 * w * fish.v
    alpha = model.com[bodies] - s
    left = alpha + 1j * beta
    right = alpha - 1j * beta
    return np.concatenate((left, right), axis=1)
