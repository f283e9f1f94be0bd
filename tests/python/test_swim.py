"""A travelling wave swims (SPEC §3–5), and the default integrator is accurate for it."""

import pytest
from helpers import mean_speed, swim

from pysim.engine.drives import Wave


@pytest.mark.parametrize("wave", [(1.0, 4.0, 1.0), (1.0, 5.0, 1.0), (0.5, 4.0, 1.0)])
def test_a_travelling_wave_swims_forward_within_3_percent_of_a_fine_step_reference(wave):
    _, r = swim(dict(k=10000), drive=Wave(*wave))
    _, ref = swim(dict(k=10000, substeps=48), drive=Wave(*wave))
    v, v_ref = mean_speed(r), mean_speed(ref)
    assert v > 1.0
    assert abs(v / v_ref - 1) < 0.03
    assert not r.bad.any()


def test_the_best_wave_reaches_the_goal_ahead_within_5_s_at_k_10000():
    """The speed is pinned against a reference run of the same wave at 48 sub-steps
    (measured: 2.059 m/s at the default 4, 2.080 m/s at 48; the ENGINE-NOTES prototype
    swam 2.2 m/s)."""
    _, r = swim(dict(k=10000), drive=Wave(1.0, 4.0, 1.0))
    _, ref = swim(dict(k=10000, substeps=48), drive=Wave(1.0, 4.0, 1.0))
    assert mean_speed(r) == pytest.approx(mean_speed(ref), rel=0.02)
    assert 1.9 < mean_speed(ref) < 2.3  # about 2 m/s, as the prototype
    assert 0 < r.reached_step[0] <= 300
    _, slow = swim(dict(k=5000), drive=Wave(1.0, 3.0, 1.0))
    assert 1.0 < mean_speed(slow) < mean_speed(r)  # softer springs swim slower
