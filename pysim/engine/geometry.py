"""The fish's six bodies (SPEC §2, Table 1): shape, volume, mass, inertia and areas.

Each body is a box tapering linearly from its front to its back end (Choice:
rectangular cross-section h(s) x w(s), both linear in s). s is measured from the
body's front end towards the tail, in metres. Integrals use 5-point Gauss-Legendre,
which is exact for these polynomials (degree <= 4).
"""

from __future__ import annotations

import numpy as np

# Table 1 (mm): length, height front/back, width front/back. Paper.
TABLE1_MM = np.array(
    [
        # L,    h0,   h1,   w0,  w1
        [600.0, 0.0, 800.0, 0.0, 300.0],  # 1 head
        [900.0, 800.0, 1000.0, 300.0, 400.0],
        [500.0, 1000.0, 800.0, 400.0, 300.0],
        [300.0, 800.0, 400.0, 300.0, 150.0],
        [200.0, 400.0, 300.0, 150.0, 100.0],
        [500.0, 300.0, 600.0, 100.0, 0.0],  # 6 tail
    ]
)
N_BODIES = 6

_GL_X, _GL_W = np.polynomial.legendre.leggauss(5)


def table_m() -> np.ndarray:
    """Table 1 in metres, shape (6, 5): L, h0, h1, w0, w1."""
    return TABLE1_MM / 1000.0


def height(tab: np.ndarray, s):
    """h(s) of each body (m); `s` broadcasts against the body axis (6,) or (6, n)."""
    L, h0, h1 = (tab[:, i, None] for i in range(3))
    return h0 + (h1 - h0) * (s / L)


def width(tab: np.ndarray, s):
    """w(s) of each body (m)."""
    L, w0, w1 = tab[:, 0, None], tab[:, 3, None], tab[:, 4, None]
    return w0 + (w1 - w0) * (s / L)


def _quad(tab: np.ndarray, f) -> np.ndarray:
    """∫_0^L f(s) ds for each body, f taking s of shape (6, 5)."""
    L = tab[:, 0, None]
    s = 0.5 * L * (_GL_X[None, :] + 1.0)
    return (f(s) * _GL_W).sum(axis=1) * 0.5 * L[:, 0]


def volumes(tab: np.ndarray) -> np.ndarray:
    """V = ∫ h w ds (m^3)."""
    return _quad(tab, lambda s: height(tab, s) * width(tab, s))


def com_offsets(tab: np.ndarray) -> np.ndarray:
    """Distance of each body's centre of mass from its front end, s_c (m)."""
    return _quad(tab, lambda s: s * height(tab, s) * width(tab, s)) / volumes(tab)


def yaw_inertias(tab: np.ndarray, density: float) -> np.ndarray:
    """I = ∫ ρ h w [(s − s_c)² + w²/12] ds about each body's centre of mass (kg m^2)."""
    sc = com_offsets(tab)[:, None]
    return density * _quad(tab, lambda s: height(tab, s) * width(tab, s) * ((s - sc) ** 2 + width(tab, s) ** 2 / 12.0))


def side_areas(tab: np.ndarray) -> np.ndarray:
    """Side (lateral) area ∫ h ds of each body (m^2)."""
    return _quad(tab, lambda s: height(tab, s))


def top_areas(tab: np.ndarray) -> np.ndarray:
    """Top area ∫ w ds of each body (m^2), for the heave drag."""
    return _quad(tab, lambda s: width(tab, s))


def max_cross_sections(tab: np.ndarray) -> np.ndarray:
    """Largest cross-section max_s h(s) w(s) of each body (m^2).

    h w is quadratic in s; its maximum is at an end or at the vertex of a concave parabola.
    """
    L, h0, h1, w0, w1 = tab.T
    dh, dw = h1 - h0, w1 - w0
    ends = np.maximum(h0 * w0, h1 * w1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dh * dw < 0, -(h0 * dw + w0 * dh) / (2 * dh * dw), -1.0)
    inside = (t > 0) & (t < 1)
    tv = np.clip(t, 0, 1)
    vertex = (h0 + dh * tv) * (w0 + dw * tv)
    return np.where(inside, np.maximum(ends, vertex), ends)


def exposed_frontal_areas(tab: np.ndarray) -> np.ndarray:
    """Axial drag area of each body: the part of its largest cross-section not covered by
    the body in front, max(0, A_i − A_{i−1}); the head's is its whole A_1 (SPEC §4 Choice)."""
    a = max_cross_sections(tab)
    return np.maximum(0.0, a - np.concatenate(([0.0], a[:-1])))


def strip_geometry(tab: np.ndarray, n: int):
    """Split each body into `n` equal strips along its length.

    Returns (s_mid (6, n) strip mid-points from the body front, side (6, n) strip side
    areas ∫ h ds over the strip). Strips are what make a rotating body feel drag that
    varies along its length (and so a yaw-damping torque).
    """
    L = tab[:, 0, None]
    edges = L * np.linspace(0.0, 1.0, n + 1)[None, :]
    s_mid = 0.5 * (edges[:, 1:] + edges[:, :-1])
    h_mid = height(tab, s_mid)
    return s_mid, h_mid * (L / n)  # h is linear, so the midpoint rule is exact
