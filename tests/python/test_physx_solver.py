"""The PhysX-like solver preset (issue 16, docs/results-why.md) against its own
definition: one semi-implicit Euler step per 1/60 s control step, and energy growth
above its stability bound (none with the default solver)."""

import numpy as np
import pytest

from pysim.engine.fish import make_fish, spring_kinematics
from pysim.engine.model import build_model
from pysim.engine.params import PARAMS, SOLVERS, ParamError, solver_params
from pysim.engine.physics import mass_matrix, step, unit
from pysim.engine.state import initial_state

PHYSX = solver_params("physx-like")
BENT_DEG = np.array([20.0, 20.0, 20.0, 20.0, 20.0])  # joint angles, well inside the ±60° limits


def bent_state(m, phi_deg=BENT_DEG):
    """At rest, joints bent by phi_deg (θ_j − θ_{j+1} = φ_j), centre of mass at 0."""
    th = np.concatenate(([0.0], -np.cumsum(np.deg2rad(phi_deg))))[None]
    return initial_state(m, 1).replace(th=th)


def spring_energy(m, f, th):
    """Σ ½ k (l − l0)² of the six springs at z = 0, J (B,)."""
    e = unit(th)
    d = spring_kinematics(f, e, e * 0)[0]
    return 0.5 * (f.k * (np.abs(d) - f.l0) ** 2).sum(1)


def energy(m, f, s):
    """Kinetic (translation + the headings' ½ θ̇ᵀ H θ̇) plus spring energy, J (B,)."""
    H = mass_matrix(m, unit(s.th))
    kin = 0.5 * np.einsum("bi,bij,bj->b", s.thd, H, s.thd) + 0.5 * m.total_mass * np.abs(s.Xd) ** 2
    return kin + spring_energy(m, f, s.th)


def test_the_presets_are_the_parameters_they_name():
    assert PHYSX == {"substeps": 1, "integrator": 1}
    assert SOLVERS["physx-like"].source == "choice"
    assert {k: PARAMS[k].default for k in SOLVERS["default"].params} == SOLVERS["default"].params
    with pytest.raises(ParamError) as e:
        solver_params("bullet")
    assert e.value.field == "solver" and "physx-like" in e.value.allowed


def test_one_control_step_is_one_hand_written_semi_implicit_euler_step():
    # vacuum, no spring damping, z = 0: θ̈ = H(θ)⁻¹ (−∂V/∂θ − (G ∘ sin(θ_k − θ_l)) θ̇²),
    # with V the springs' energy differentiated numerically; then θ̇ += h θ̈, θ += h θ̇
    m = build_model(dict(k=8000, b=0, water=0, **PHYSX))
    f = make_fish(m, 1)
    s = bent_state(m)
    h = 1.0 / 60.0
    th, thd = s.th[0].copy(), s.thd[0].copy()
    for _ in range(3):  # from rest, then with θ̇ ≠ 0 (Coriolis)
        eps = 1e-6
        Q = np.array(
            [
                -(
                    spring_energy(m, f, (th + eps * np.eye(6)[i])[None])[0]
                    - spring_energy(m, f, (th - eps * np.eye(6)[i])[None])[0]
                )
                / (2 * eps)
                for i in range(6)
            ]
        )
        H = m.G * np.cos(th[:, None] - th[None, :]) + np.diag(m.inertia)
        C = (m.G * np.sin(th[:, None] - th[None, :])) @ thd**2
        acc = np.linalg.solve(H, Q - C)
        thd = thd + h * acc
        th = th + h * thd
        s = step(m, f, s, np.zeros((1, 3)))
        np.testing.assert_allclose(s.thd[0], thd, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(s.th[0], th, rtol=0, atol=1e-9)
        assert abs(s.Xd[0]) < 1e-12 and abs(s.X[0]) < 1e-12  # no external force in vacuum
    assert np.abs(thd).max() > 1.0  # it did move (rad/s)


def released(k, solver, seconds=10.0):
    """Largest energy over `seconds` of an undriven, undamped fish in vacuum released
    from the bent pose, over its start energy (inf once it is NaN/inf)."""
    m = build_model(dict(k=k, b=0, water=0, **solver_params(solver)))
    f = make_fish(m, 1)
    s = bent_state(m)
    e0 = top = energy(m, f, s)[0]
    with np.errstate(all="ignore"):
        for _ in range(round(seconds / m.dt)):
            s = step(m, f, s, np.zeros((1, 3)))
            e = energy(m, f, s)[0]
            if not np.isfinite(e):
                return np.inf
            top = max(top, e)
    return top / e0


def test_physx_like_gains_energy_above_its_bound_and_not_below():
    # measured (docs/results-why.md): at k = 2 000 the energy only oscillates (+11 %, the
    # scheme's shadow energy); at 10 000 it grows without bound and the fish blows up
    # within 10 s; the default solver keeps it within 5 % at 10 000 and 20 000
    assert released(2000, "physx-like") < 1.2
    assert released(10000, "physx-like") == np.inf
    assert released(10000, "default") < 1.05
    assert released(20000, "default") < 1.1
