"""Masses, inertias and areas of Table 1's bodies against the SPEC's formulas (§2, §4)."""

import numpy as np
import pytest

from pysim.engine import geometry as geo
from pysim.engine.model import build_model


def test_volumes_match_the_closed_form_and_the_spec_masses():
    t = geo.table_m()
    L, h0, h1, w0, w1 = t.T
    closed = L * ((h0 * w0 + h1 * w1) / 3 + (h0 * w1 + h1 * w0) / 6)
    assert np.allclose(geo.volumes(t), closed, rtol=1e-13)
    m = build_model().mass
    assert m == pytest.approx([48.0, 285.0, 158.333333, 42.0, 8.833333, 10.0], rel=1e-6)
    assert m.sum() == pytest.approx(552.1667, rel=1e-5)


def test_inertia_matches_a_fine_riemann_sum():
    t = geo.table_m()
    I = geo.yaw_inertias(t, 1000.0)
    for i, (L, h0, h1, w0, w1) in enumerate(t):
        s = (np.arange(200000) + 0.5) * L / 200000
        h = h0 + (h1 - h0) * s / L
        w = w0 + (w1 - w0) * s / L
        dm = 1000.0 * h * w * (L / 200000)
        sc = (s * dm).sum() / dm.sum()
        assert I[i] == pytest.approx((dm * ((s - sc) ** 2 + w**2 / 12)).sum(), rel=1e-8)
    assert I == pytest.approx([0.864, 21.9085, 4.9086, 0.48986, 0.040712, 0.15219], rel=1e-4)


def test_exposed_frontal_area_is_the_fish_frontal_area():
    t = geo.table_m()
    assert geo.exposed_frontal_areas(t) == pytest.approx([0.24, 0.16, 0, 0, 0, 0])
    assert geo.exposed_frontal_areas(t).sum() == pytest.approx(0.40)
    assert geo.max_cross_sections(t).sum() == pytest.approx(1.37)  # SPEC: full sections, 3.4x
    assert geo.side_areas(t) == pytest.approx([0.24, 0.81, 0.45, 0.18, 0.07, 0.225])


def test_chain_geometry_head_tip_and_centre_of_mass():
    m = build_model()
    assert m.mass @ m.D == pytest.approx(np.zeros(6), abs=1e-12)  # X is the centre of mass
    assert m.head_tip.sum() == pytest.approx(1.3444, abs=1e-4)  # ENGINE-NOTES: 1.34 m
    assert m.head_tip.sum() - m.tail_tip.sum() == pytest.approx(3.0)
