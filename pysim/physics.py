"""One control step of the fish: springs, drag, joint limits, heave (SPEC §2–5).

`step(model, fish, state, z)` advances every fish of the batch by one control step
(model.dt = 1/60 s) in `substeps` sub-steps. Equations: see pysim/model.py.

Integrator (Choice, parameter `integrator`):
  2 (default) leapfrog: velocities live at half sub-steps; the velocity-dependent forces
    (drag, spring damping, Coriolis) see them extrapolated half a sub-step with the last
    acceleration, which makes the scheme second order between joint-limit contacts;
    in a sub-step that touches a joint limit the extrapolation is skipped (the contact
    impulse must not be counted twice).
  1 semi-implicit Euler (first order; kept for comparison).
Joint limits: a one-sided stiff spring-damper that switches on when a joint would pass
its limit by the end of the sub-step, integrated linearly implicitly (its stiffness and
damping folded into the mass matrix), so it is stable at a few sub-steps.

The hot path has no per-fish Python loop and few numpy calls (counted by
`python -m pysim bench`, see pysim/counting.py): every call costs about 1 µs in CPython
and 3 µs in Pyodide, whatever the batch size.
"""

from __future__ import annotations

import numpy as np

from .fish import Fish, spring_kinematics
from .model import Model
from .state import State


def natural_lengths(model: Model, fish: Fish, z: np.ndarray) -> np.ndarray:
    """l1 = l0(1 + σz), l2 = l0(1 − σz) (eqs. 2, 3) for [left, right] springs, (B, 6) m."""
    return fish.l0 * (1.0 + model.params["sigma"] * np.concatenate((z, -z), axis=1))


def unit(th: np.ndarray) -> np.ndarray:
    """exp(iθ) as cos θ + i sin θ written into one complex array (faster than complex exp)."""
    out = np.empty_like(th, dtype=complex)
    v = out.view(np.float64)
    np.cos(th, out=v[..., 0::2])
    np.sin(th, out=v[..., 1::2])
    return out


def accelerations(model: Model, fish: Fish, th, thd, Xd, lnat, h, look, base):
    """θ̈ (B, 6), total external force on the fish (B,) complex, joint-limit contact (B,)|None.

    Forces are evaluated at (th, thd, Xd). The implicit joint limit assumes the integrator
    steps from `base` = (th0, thd0) as θ̇_new = θ̇0 + h θ̈, φ_new = φ0 + look φ̇0 + h φ̇_new − h φ̇0
    (look = h for both integrators here).
    """
    e = np.exp(1j * th)
    ec = e.conj()
    w = (1j * thd) * e                                   # d/dt e
    # one product gives spring vectors d, their rates dv and body velocities pv (minus Ẋ)
    d, dv, pv = spring_kinematics(fish.per_fish, fish.ET, fish.EDT, e, w)
    if pv is None:
        pv = w @ model.DTc
    # springs (eq. 1): tension T = k(l − l_nat) + b l̇ pulls the attachment points together;
    # T/l = k (1 − l_nat / l) + b Re(ḋ/d), and the force on the front end is (T/l) d.
    tn = (fish.k * (1.0 - lnat / np.abs(d)) + fish.b * (dv / d).real) * d
    # drag (eq. 5) in each body's frame: axial on the exposed frontal area, lateral on
    # strips; the strip velocity is the body's plus α θ̇ sideways. Real/imaginary parts of
    # the complex strip velocities are the axial/lateral components (a free view).
    U = ((pv + Xd[:, None]) * ec)[:, :, None] + model.strip_ialpha * thd[:, :, None]
    Uv = U.view(np.float64)
    f = (Uv * np.abs(Uv) * model.drag_coef).view(np.complex128)   # (B, 6, strips) body frame
    tau = (f * model.strip_alpha).sum(axis=2)            # imaginary part: yaw torque
    fw = f.sum(axis=2) * e                               # world-frame force on each body
    # generalised forces Q = Im(ē ∘ g) + τ with g = fw D − Σ conj(E) T n + (e θ̇²) G
    if fish.per_fish:
        g = np.concatenate((fw, w * thd), axis=1) @ model.GEN - (tn[:, None, :] @ fish.EcS)[:, 0]
    else:
        g = np.concatenate((fw, w * thd, tn), axis=1) @ fish.GEN
    Q = (ec * g + tau).imag
    H = mass_matrix(model, e, ec)
    # joint limits
    th0, thd0 = base
    pred = (th0 + look * thd0) @ model.JT
    over = pred - np.clip(pred, -model.joint_limit, model.joint_limit)
    contact = None
    if over.any():
        on = over != 0
        p = model.params
        kl, dl = p["limit_stiffness"], p["limit_damping"]
        Q = Q + (over * -kl - (on * dl) * (thd0 @ model.JT)) @ model.J
        H = H + ((on * (h * (kl * h + dl))) @ model.JJ).reshape(H.shape)   # Jᵀ diag(c) J
        contact = on.any(axis=1)
    try:
        acc = np.linalg.solve(H, Q[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:  # only a diverged fish can make H singular: isolate it
        acc = _solve_isolating(H, Q)
    return acc, fw.sum(axis=1), contact


def mass_matrix(model: Model, e, ec=None):
    """H = G ∘ cos(θ_k − θ_l) + diag(I), (B, 6, 6) kg m^2, from e = exp(iθ) (and ē)."""
    ec = e.conj() if ec is None else ec
    return (e[:, :, None] * ec[:, None, :]).real * model.G + model.Idiag


def _solve_isolating(H, Q):
    """Solve fish by fish where the batched solve failed; a singular fish gets NaN (the
    guard then flags it) and its batch-mates their exact solution."""
    out = np.full(Q.shape, np.nan)
    for i in range(Q.shape[0]):  # rare path: only after some fish has already diverged
        try:
            out[i] = np.linalg.solve(H[i], Q[i])
        except np.linalg.LinAlgError:
            pass
    return out


def step(model: Model, fish: Fish, state: State, z: np.ndarray) -> State:
    """Advance one control step with controller values z (B, 3) in [−1, 1]."""
    p = model.params
    n = int(p["substeps"])
    h = model.dt / n
    hm = h / model.total_mass
    lnat = natural_lengths(model, fish, z)
    th, thd, Xd, acc = state.th, state.thd, state.Xd, state.acc
    leap = p["integrator"] == 2
    Xsum = 0.0
    with np.errstate(all="ignore"):
        for _ in range(n):
            thd_f = thd + (0.5 * h) * acc if leap else thd
            acc, F, contact = accelerations(model, fish, th, thd_f, Xd, lnat, h, h, (th, thd))
            thd = thd + h * acc
            th = th + h * thd
            Xd = Xd + hm * F
            Xsum = Xsum + Xd
            if contact is not None and leap:
                acc = np.where(contact[:, None], 0.0, acc)
        X = state.X + h * Xsum
    return State(X=X, Xd=Xd, th=th, thd=thd, bad=state.bad, acc=acc)


def heave(model: Model, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Depth (down positive) and its rate after each of `steps` control steps, (steps,) m, m/s.

    Gravity minus buoyancy (eq. 4) with quadratic drag on the top area; it does not
    depend on anything else, so it is the same for every fish of a model and computed
    once per trial. The drag is implicit in |v| so a light, draggy fish stays stable.
    """
    p = model.params
    weight = (p["fish_density"] - p["rho"]) * model.total_volume * p["g"]  # N, down positive
    dt, m = model.dt, model.total_mass
    depth, v = np.zeros(steps), np.zeros(steps)
    x = u = 0.0
    for t in range(steps):
        u = (u + dt * weight / m) / (1.0 + dt * model.k_heave * abs(u) / m)
        x += dt * u
        depth[t], v[t] = x, u
    return depth, v


def body_speeds(model: Model, s: State) -> np.ndarray:
    """Speed of each body's centre of mass, (B, 6) m/s."""
    return np.abs(s.Xd[:, None] + (1j * s.thd * np.exp(1j * s.th)) @ model.D.T)


def guard(model: Model, s: State) -> State:
    """Flag fish that went numerically wrong (NaN, inf, a body faster than max_speed) and
    freeze them at rest. Batch-mates are untouched: every operation of the step is per
    fish, and only a batch that has a bad fish pays for resetting it."""
    fast = ~(body_speeds(model, s).max(axis=1) <= model.params["max_speed"])  # NaN: True
    if not fast.any():
        return s
    bad = s.bad | fast
    keep = ~bad

    def fix(a):
        return np.where(keep.reshape((-1,) + (1,) * (a.ndim - 1)), a, 0.0)

    return State(X=fix(s.X), Xd=fix(s.Xd), th=fix(s.th), thd=fix(s.thd), bad=bad, acc=fix(s.acc))
