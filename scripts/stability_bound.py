"""How stiff the spring-tail is against the explicit step: ω h per k (docs/results-why.md).

    python scripts/stability_bound.py [--k 1000,5000,10000,20000] [--poses 300]

Linearises the undriven, undamped fish in vacuum (z = 0, b = 0, water off) about a pose:
the springs' stiffness K = −∂θ̈/∂θ (central differences of pysim.engine.physics.accelerations,
which solves H(θ) θ̈ = Q) gives the oscillation frequencies ω = sqrt(eig K), rad/s, the
tail bodies' small yaw inertia against the springs' lever arms. Semi-implicit Euler with
one step h = 1/60 s per control step is stable for ω h < 2 (x'' = −ω² x). Printed: the
largest ω h at the straight pose and the largest over `--poses` random bent poses (joints
within ±55°, natural lengths z in [−1, 1]), and the k at which each reaches 2 (ω ∝ √k).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from pysim.engine.fish import make_fish
from pysim.engine.model import build_model
from pysim.engine.physics import accelerations, natural_lengths


def omega_max(m, f, th, z) -> float:
    """Largest ω (rad/s) of the linearisation about pose th (1, 6) with drive z (1, 3)."""
    thd, Xd = np.zeros((1, 6)), np.zeros((1, 1), complex)
    ln = natural_lengths(m, f, z)

    def acc(t):  # h → 0: the implicit joint-limit and drag terms vanish
        return accelerations(m, f, t, thd, Xd, ln, 1e-12, (t, thd))[0][0]

    eps = 1e-6
    K = -np.array([(acc(th + eps * e) - acc(th - eps * e)) / (2 * eps) for e in np.eye(6)]).T
    return float(np.sqrt(np.abs(np.linalg.eigvals(K))).max())


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--k", default="1000,5000,10000,20000", help="comma list of N/m")
    p.add_argument("--poses", type=int, default=300, help="random bent poses per k")
    a = p.parse_args()
    rng = np.random.default_rng(0)
    phis = rng.uniform(-1, 1, (a.poses, 5)) * np.deg2rad(55.0)
    zs = rng.uniform(-1, 1, (a.poses, 1, 3))
    print("k (N/m)   omega h straight   k at omega h = 2   omega h worst bent pose   k at omega h = 2")
    for k in (float(x) for x in a.k.split(",")):
        m = build_model(dict(k=k, b=0, water=0, substeps=1, integrator=1))
        f = make_fish(m, 1)
        h = m.dt
        w0 = omega_max(m, f, np.zeros((1, 6)), np.zeros((1, 3)))
        worst = max(omega_max(m, f, np.concatenate(([0.0], -np.cumsum(phi)))[None], z) for phi, z in zip(phis, zs))
        print(
            f"{k:7.0f}   {w0 * h:16.3f}   {k * (2 / (w0 * h)) ** 2:16.0f}   {worst * h:23.3f}   "
            f"{k * (2 / (worst * h)) ** 2:16.0f}",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
