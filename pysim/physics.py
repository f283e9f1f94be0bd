"""One control step of the fish: springs, drag, joint limits, heave (SPEC §2–5).

`step(model, fish, state, z)` advances every fish of the batch by one control step
(model.dt = 1/60 s) in `substeps` sub-steps of semi-implicit Euler. The joint-limit
spring is integrated linearly implicitly (its stiffness and damping folded into the
mass matrix), which keeps it stable at few sub-steps (ENGINE-NOTES lesson 4).

The hot path has no per-fish Python loop; its numpy calls are counted by
`pysim.bench` (see pysim/counting.py). Equations: see pysim/model.py.
"""

from __future__ import annotations

import numpy as np

from .fish import SPAN_INDEX, Fish
from .model import Model
from .state import State


def natural_lengths(model: Model, fish: Fish, z: np.ndarray) -> np.ndarray:
    """l1 = l0(1 + σz), l2 = l0(1 − σz) (eqs. 2, 3) for [left, right] springs, (B, 6) m."""
    return fish.l0 * (1.0 + model.params["sigma"] * np.concatenate((z, -z), axis=1))


def spring_state(fish: Fish, e: np.ndarray, w: np.ndarray):
    """Spring vectors and their rates from e = exp(iθ) and w = iθ̇ e, each (B, 6) complex."""
    ew = np.stack((e, w), axis=1)[:, :, SPAN_INDEX]          # (B, 2, 6 springs, 4 bodies)
    dd = (ew * fish.C[:, None]).sum(axis=3)                  # (B, 2, 6)
    return dd[:, 0], dd[:, 1]


def accelerations(model: Model, fish: Fish, th, thd, Xd, lnat, hv, c1, look, base=None):
    """θ̈ (B, 6) and the total force on the fish (B,) complex at (th, thd, Xd).

    hv, c1, look and `base` = (th0, thd0), the state the integrator steps from (default:
    th, thd), describe the update for the implicit joint limits (see there).
    """
    e = np.exp(1j * th)
    ec = e.conj()
    w = (1j * thd) * e
    # springs (eq. 1): tension T > 0 pulls the two attachment points together
    d, dv = spring_state(fish, e, w)
    il = 1.0 / np.abs(d)
    tension = fish.k * (np.abs(d) - lnat) + fish.b * ((d.conj() * dv).real * il)
    tn = (tension * il) * d                                   # force on the front end
    spring_g = ((tn[:, :, None] * fish.Cc).reshape(-1, 24)) @ _SCATTER
    # drag (eq. 5), split axial / lateral in each body's frame; lateral over strips
    u = (w @ model.D.T + Xd[:, None]) * ec                   # body-frame velocity of each centre
    vl = u.imag[:, :, None] + model.strip_alpha * thd[:, :, None]
    fl = vl * np.abs(vl) * (-model.k_lat)
    ua = u.real
    fw = (ua * np.abs(ua) * (-model.k_ax) + 1j * fl.sum(axis=2)) * e
    tau = (fl * model.strip_alpha).sum(axis=2)
    # generalised forces; the Coriolis term enters as Im(ec * (e θ̇²) G)
    g = fw @ model.D + (e * (thd * thd)) @ model.G - spring_g
    Q = (ec * g).imag + tau
    H = (model.G * (e[:, :, None] * ec[:, None, :])).real + np.diag(model.inertia)
    # joint limits: a one-sided stiff spring-damper, switched on when the joint would pass
    # its limit by the end of the sub-step (predictive, so it catches fast joints), and
    # integrated linearly implicitly. The integrator promises θ̇_new = θ̇ + hv θ̈ and
    # φ_new = φ + (look − c1) φ̇ + c1 φ̇_new; the limit torque at φ_new is linear in θ̈, so
    # its stiffness and damping fold into the mass matrix.
    th0, thd0 = (th, thd) if base is None else base
    phid = thd0 @ model.J.T
    pred = th0 @ model.J.T + look * phid
    p = model.params
    soft = model.joint_limit - np.deg2rad(p["limit_zone_deg"])
    stop_s = np.clip(pred, -soft, soft)
    if (pred != stop_s).any():
        stop = np.clip(pred, -model.joint_limit, model.joint_limit)
        on = pred != stop_s
        onl = pred != stop
        kz, kl, dl = p["limit_zone_stiffness"], p["limit_stiffness"], p["limit_damping"]
        Q = Q + (-kz * (pred - stop_s) - kl * (pred - stop) - on * dl * phid) @ model.J
        H = H + (hv * model.J.T) @ (((kz * on + kl * onl) * c1 + dl * on)[:, :, None] * model.J)
        acc = np.linalg.solve(H, Q[:, :, None])[:, :, 0]
        global LAST_ON
        LAST_ON = on.any(axis=1)
        return acc, fw.sum(axis=1)
    LAST_ON = None
    acc = np.linalg.solve(H, Q[:, :, None])[:, :, 0]
    return acc, fw.sum(axis=1)
LAST_ON = None


_SCATTER = np.zeros((24, 6))
for _j in range(6):
    for _m in range(4):
        _SCATTER[_j * 4 + _m, SPAN_INDEX[_j, _m]] = 1.0
_SCATTER.setflags(write=False)


def step(model: Model, fish: Fish, state: State, z: np.ndarray) -> State:
    """Advance one control step with controller values z (B, 3) in (−1, 1)."""
    p = model.params
    n = int(p["substeps"])
    h = model.dt / n
    lnat = natural_lengths(model, fish, z)
    th, thd, Xd, acc, Xdd = state.th, state.thd, state.Xd, state.acc, state.Xdd
    hm = h / model.total_mass
    Xsum = 0.0
    leap = p["integrator"] == 3
    with np.errstate(all="ignore"):
        for _ in range(n):
            if p["integrator"] == 2:      # midpoint: a semi-implicit half step, then the full step
                acc, F = accelerations(model, fish, th, thd, Xd, lnat, 0.5 * h, 0.5 * h, 0.5 * h)
                thd_m = thd + (0.5 * h) * acc
                acc, F = accelerations(model, fish, th + (0.5 * h) * thd_m, thd_m, Xd + (0.5 * hm) * F, lnat,
                                       h, 0.5 * h, h, base=(th, thd))
                thd_n = thd + h * acc
                th = th + (0.5 * h) * (thd + thd_n)
                thd = thd_n
                Xd_n = Xd + hm * F
                Xsum = Xsum + 0.5 * (Xd + Xd_n)
                Xd = Xd_n
                continue
            if leap:   # velocities live at half steps; forces see them extrapolated to the whole step
                acc, F = accelerations(model, fish, th, thd + (0.5 * h) * acc, Xd + (0.5 * h) * Xdd, lnat,
                                       h, h, h, base=(th, thd))
                Xdd = F * (1.0 / model.total_mass)
                if LAST_ON is not None and p["leapfix"]:
                    acc_x = np.where(LAST_ON[:, None], 0.0, acc)
                    thd = thd + h * acc
                    th = th + h * thd
                    Xd = Xd + hm * F
                    Xsum = Xsum + Xd
                    acc = acc_x
                    continue
            else:      # semi-implicit Euler
                acc, F = accelerations(model, fish, th, thd, Xd, lnat, h, h, h)
            thd = thd + h * acc
            th = th + h * thd
            Xd = Xd + hm * F
            Xsum = Xsum + Xd
        X = state.X + h * Xsum
        depth, depth_d = _heave(model, state.depth, state.depth_d)
    new = State(X=X, Xd=Xd, th=th, thd=thd, depth=depth, depth_d=depth_d, bad=state.bad, acc=acc, Xdd=Xdd)
    return guard(model, new)


def _heave(model: Model, depth, depth_d):
    """Depth (down positive): gravity − buoyancy (eq. 4) and quadratic drag, once per step.

    The drag is taken implicitly in |v| so that a light, draggy fish stays stable.
    """
    p = model.params
    weight = (model.total_mass - p["rho"] * model.total_volume) * p["g"]  # N, down positive
    dt, m = model.dt, model.total_mass
    depth_d = (depth_d + dt * weight / m) / (1.0 + dt * model.k_heave * np.abs(depth_d) / m)
    return depth + dt * depth_d, depth_d


def guard(model: Model, s: State) -> State:
    """Flag fish that went numerically wrong and freeze them at rest (SPEC guard).

    The check is a few whole-batch calls; only a batch that has a bad fish pays for
    resetting it, so healthy batch-mates are never touched.
    """
    limit = model.params["max_speed"]
    speed = np.abs(s.Xd[:, None] + (1j * s.thd * np.exp(1j * s.th)) @ model.D.T).max(axis=1)
    fast = ~(speed <= limit)  # NaN compares False
    if not (fast.any() or s.bad.any()):
        return s
    bad = s.bad | fast | ~np.isfinite(s.th).all(axis=1)
    keep = ~bad

    def fix(a, rest):
        m = keep.reshape((-1,) + (1,) * (a.ndim - 1))
        return np.where(m, a, rest)

    return State(X=fix(s.X, 0.0), Xd=fix(s.Xd, 0.0), th=fix(s.th, 0.0), thd=fix(s.thd, 0.0),
                 depth=fix(s.depth, 0.0), depth_d=fix(s.depth_d, 0.0), bad=bad,
                 acc=fix(s.acc, 0.0), Xdd=fix(s.Xdd, 0.0))
