"""Per-fish spring parameters: stiffness, damping and attachment points (SPEC §3, §7).

Fish of one batch may differ in k, b and where the springs attach (experiments 2, 3).
`make_fish` turns those numbers into the arrays the integrator needs, once per batch.

Springs are ordered [left 0, left 1, left 2, right 0, right 1, right 2]; in the paper
pair j joins body j (front end) to body j + 3 (back end). An evolved body plan
(experiment 4) has 6 pair slots, each joining any front body a to any back body c > a,
or absent. An attachment is (u, v): u the fraction of the body's length from its front
end, v the lateral position as a fraction of the half-width there; the left spring sits
at +v, the right at −v (mirror pair). The spring vector from the front to the back
attachment is Δ_j = Σ_k E_jk e_k over the bodies a..c the spring spans.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..arrays import ArrayLike, BoolArray, ComplexArray, FloatArray, IntArray
from .cproduct import cmatmul, real_form
from .model import BACK_BODY, FRONT_BODY, MIN_SPRING_LENGTH, N_PAIRS, Model, N

# an absent pair's springs are built as this harmless pair (head to tail, mid-body, at the
# edge) with k = b = 0: it exerts nothing, and its length never vanishes (no 0/0)
SAFE_PAIR = (0, N - 1, 0.5, 1.0)  # front body, back body, u, v


@dataclass(frozen=True, eq=False)
class Fish:
    """Batched spring constants: B fish, S = 2n springs (n pair slots: 3, or 6 with a body plan)."""

    k: FloatArray  # (B, S) N/m (0 for an absent spring)
    b: FloatArray  # (B, S) N s/m (0 for an absent spring)
    u: FloatArray  # (B, n, 2) attachment along the body [front end, back end] (absent: SAFE_PAIR's)
    v: FloatArray  # (B, n, 2) lateral attachment, fraction of half-width (left spring)
    ends: IntArray  # (B, S, 2) the bodies each spring joins [front, back] (an absent one: SAFE_PAIR's)
    on: BoolArray  # (B, S) the spring exists (is built): drawn, felt and sensed
    l0: FloatArray  # (B, S) basic natural length = length in the straight pose, m
    per_fish: bool  # attachments differ between fish: per-fish matrices (slower path)
    ET: ComplexArray  # (6, S) or (B, 6, S) complex: spring vectors Δ = e @ ET
    EcS: ComplexArray  # (S, 7) or (B, S, 7) complex [conj(E) | 0]: spring generalised forces
    # shared attachments only, as real forms (cproduct.real_form: bits independent of the batch):
    ET_real: FloatArray | None  # (12, 12) ET
    EDT_real: FloatArray | None  # (12, 24) [ET | Dᵀ]
    GEN_real: FloatArray | None  # (36, 14) [model's GEN; −EcS]
    inv_sigma_l0: FloatArray  # (B, S) 1/(σ l0), for the network's spring inputs (0: absent)

    @property
    def batch(self) -> int:
        return self.k.shape[0]

    @property
    def n_pairs(self) -> int:
        return self.k.shape[1] // 2


def _broadcast(x: ArrayLike, shape: tuple[int, ...], name: str) -> FloatArray:
    a = np.asarray(x, dtype=float)
    try:
        out: FloatArray = np.broadcast_to(a, shape).copy()
        return out
    except ValueError:
        raise ValueError(f"{name}: expected shape broadcastable to {shape}, got {a.shape}") from None


def make_fish(
    model: Model,
    batch: int,
    k: ArrayLike | None = None,
    b: ArrayLike | None = None,
    u: ArrayLike | None = None,
    v: ArrayLike | None = None,
    per_fish: bool | None = None,
    front: ArrayLike | None = None,
    back: ArrayLike | None = None,
    on: ArrayLike | None = None,
) -> Fish:
    """Build B fish. k, b: per pair (B, n) or scalars; u, v: (B, n, 2) or scalars;
    front, back: (B, n) body indices with front < back, on: (B, n) bool (a body plan).

    n is 3 (the paper's pairs) unless a body plan gives another. Unset values take the
    model's parameters (k, b, attach_u, attach_v) and the paper's plan. `per_fish`
    selects the per-fish attachment path (default: when u, v or the plan has a batch
    axis); a fish gives the same numbers, bit for bit, alone or in any batch on the same path.
    A pair that is off, or shorter than MIN_SPRING_LENGTH in the straight pose, is built
    as SAFE_PAIR with k = b = 0 and on = False.
    """
    if per_fish is None:
        per_fish = any(x is not None and np.ndim(x) == 3 for x in (u, v)) or any(
            x is not None and np.ndim(x) == 2 for x in (front, back, on)
        )
    p = model.params
    n = N_PAIRS if front is None else int(np.shape(front)[-1])
    # a body plan's fish differ in their pairs: the per-fish path (a product per fish; as
    # element-wise sums it measured 1.4x slower in CPU time at batch 200)
    per_fish = bool(per_fish or n != N_PAIRS)
    fr = _broadcast(FRONT_BODY if front is None else front, (batch, n), "front").astype(int)
    bk = _broadcast(BACK_BODY if back is None else back, (batch, n), "back").astype(int)
    on_p = np.broadcast_to(np.asarray(True if on is None else on, dtype=bool), (batch, n))
    k3 = _broadcast(p["k"] if k is None else k, (batch, n), "k")
    b3 = _broadcast(p["b"] if b is None else b, (batch, n), "b")
    u = _broadcast(p["attach_u"] if u is None else u, (batch, n, 2), "u")
    v = _broadcast(p["attach_v"] if v is None else v, (batch, n, 2), "v")
    E = _spring_matrix(model, fr, bk, u, v)
    if on is not None:  # a body plan: absent and too-short pairs become SAFE_PAIR
        l_straight = np.abs(E.sum(axis=2))  # e = 1: the straight pose
        on_p = on_p & (l_straight[:, :n] >= MIN_SPRING_LENGTH)
        a, c, su, sv = SAFE_PAIR
        fr, bk = np.where(on_p, fr, a), np.where(on_p, bk, c)
        u, v = np.where(on_p[..., None], u, su), np.where(on_p[..., None], v, sv)
        E = _spring_matrix(model, fr, bk, u, v)
        k3, b3 = np.where(on_p, k3, 0.0), np.where(on_p, b3, 0.0)
    for x in (k3, b3, u, v):
        x.setflags(write=False)
    EcS: ComplexArray = np.concatenate((E.conj(), np.zeros((batch, 2 * n, 1), dtype=complex)), axis=2)  # no Σ fw part
    if per_fish:
        ET, ET_real, EDT_real, GEN_real = E.transpose(0, 2, 1).copy(), None, None, None
    else:
        E0, EcS = E[0], EcS[0]
        ET = E0.T.copy()
        ET_real = real_form(ET)
        EDT_real = np.concatenate((ET_real, model.DT_real), axis=1)
        GEN_real = np.concatenate((model.GEN_real, real_form(-EcS)))
    # l0 by the very product the integrator uses, so that a straight fish at z = 0 feels
    # exactly no force (not a round-off's worth)
    one: ComplexArray = np.ones((batch, model.length.size), dtype=complex)
    l0 = np.abs(_kinematics(per_fish, ET, EDT_real, one, one * 0)[0])
    l0.setflags(write=False)
    on_s = np.concatenate((on_p, on_p), 1)
    inv = 1.0 / (p["sigma"] * l0) if p["sigma"] > 0 else np.zeros_like(l0)
    return Fish(
        k=np.concatenate((k3, k3), 1),
        b=np.concatenate((b3, b3), 1),
        u=u,
        v=v,
        ends=np.concatenate((np.stack((fr, bk), -1),) * 2, axis=1),
        on=on_s,
        l0=l0,
        per_fish=bool(per_fish),
        ET=ET,
        EcS=EcS,
        ET_real=ET_real,
        EDT_real=EDT_real,
        GEN_real=GEN_real,
        inv_sigma_l0=np.where(on_s, inv, 0.0),
    )


def _spring_matrix(model: Model, front: IntArray, back: IntArray, u: FloatArray, v: FloatArray) -> ComplexArray:
    """E (B, 2n, 6) complex with Δ_j = Σ_k E_jk e_k, springs [left pairs, right pairs]:

    Δ = −((L_a − s_a) + iβ_a) e_a − Σ_{a<k<c} L_k e_k − (s_c − iβ_c) e_c, pair (a, c),
    s = u L from each body's front, β = ½ w v the left spring's lateral offset (m).
    """
    L, s, beta = _end_geometry(model, np.stack((front, back), axis=-1), u, v)  # (B, n, 2) each
    k = np.arange(N)
    between = (k > front[..., None]) & (k < back[..., None])  # (B, n, 6)
    mid = np.where(between, -model.length, 0.0)
    at_front, at_back = k == front[..., None], k == back[..., None]
    sides = []
    for sign in (1.0, -1.0):  # left, right
        cf = -((L[..., 0] - s[..., 0]) + 1j * sign * beta[..., 0])
        cb = -(s[..., 1] - 1j * sign * beta[..., 1])
        sides.append(np.where(at_front, cf[..., None], np.where(at_back, cb[..., None], mid)))
    out: ComplexArray = np.concatenate(sides, axis=1)
    return out


def _end_geometry(model: Model, bodies: IntArray, u: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Attachment points at (u, v) on `bodies`: each body's length L, the point's distance
    from its body's front s = u L, and the left spring's lateral offset β = ½ w v, w the
    body's width there (m; arrays of the shape of `bodies`)."""
    L = model.length[bodies]
    w = model.tab[bodies, 3] + (model.tab[bodies, 4] - model.tab[bodies, 3]) * u
    return L, u * L, 0.5 * w * v


def spring_kinematics(fish: Fish, e: ComplexArray, w: ComplexArray) -> tuple[ComplexArray, ComplexArray, ComplexArray | None]:
    """Spring vectors d, their rates dv (B, S) and, with shared attachments, the body
    velocities relative to Ẋ, pv (B, 6), from e = exp(iθ) and w = iθ̇e — in one product.

    (The 2-D product is computed for 2B rows at once, as a real one (pysim.engine.cproduct):
    a real 2-D BLAS product gives every row the same bits for any even number of rows.)
    """
    return _kinematics(fish.per_fish, fish.ET, fish.EDT_real, e, w)


def spring_vectors(fish: Fish, e: ComplexArray) -> ComplexArray:
    """Spring vectors Δ (B, S) for headings e = exp(iθ) (B, 6)."""
    if fish.ET_real is None:  # per-fish attachments: a product per fish
        out: ComplexArray = (e[:, None, :] @ fish.ET)[:, 0]
        return out
    return cmatmul(e, fish.ET_real)


def _kinematics(
    per_fish: bool,
    ET: ComplexArray,
    EDT_real: FloatArray | None,
    e: ComplexArray,
    w: ComplexArray,
) -> tuple[ComplexArray, ComplexArray, ComplexArray | None]:
    B = e.shape[0]
    if per_fish:
        dd = np.stack((e, w), axis=1) @ ET  # (B, 2, S), a product per fish
        return dd[:, 0], dd[:, 1], None
    assert EDT_real is not None  # make_fish builds it for shared attachments
    dd = cmatmul(np.concatenate((e, w)), EDT_real)  # (2B, 12)
    return dd[:B, :6], dd[B:, :6], dd[B:, 6:]


def attachment_offsets(model: Model, fish: Fish) -> ComplexArray:
    """Local offsets of the attachment points from their body's centre of mass.

    Returns complex (B, S springs, 2 ends) α + iβ in the body frame (α ahead of the
    centre of mass, β to the left), for drawing the springs.
    """
    bodies = fish.ends[:, : fish.n_pairs]  # (B, n, 2) the left springs' (the right ones mirror them)
    _, s, beta = _end_geometry(model, bodies, fish.u, fish.v)
    alpha = model.com[bodies] - s
    left = alpha + 1j * beta
    right = alpha - 1j * beta
    out: ComplexArray = np.concatenate((left, right), axis=1)
    return out
