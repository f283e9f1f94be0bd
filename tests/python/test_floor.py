"""`python -m pysim bench --floor` (pysim/floor.py): its solver and its arithmetic.
Its timings are printed by the command, never asserted."""

import numpy as np
import pytest

from pysim.tools import floor
from pysim.engine.model import build_model


def test_the_vectorised_elimination_solves_like_lapack():
    r = np.random.default_rng(4)
    M = r.normal(size=(50, 6, 6))
    H = M @ M.transpose(0, 2, 1) + 6.0 * np.eye(6)
    q = r.normal(size=(50, 6))
    A = np.ascontiguousarray(np.concatenate((H, q[:, :, None]), axis=2).transpose(1, 2, 0))
    x = floor.eliminate(A)
    assert np.abs(x.T - np.linalg.solve(H, q[:, :, None])[:, :, 0]).max() < 1e-12


def test_the_budget_is_the_target_spread_over_the_batch_and_its_substeps():
    f = floor.measure(build_model(dict(substeps=3)), batch=20, target=300000.0, repeat=1)
    assert f["substeps"] == 3
    assert f["budget_us_per_substep"] == pytest.approx(1e6 * 20 / 300000 / 3, abs=0.05)  # 22.2 µs
    solve = min(f["solve_lapack_us"], f["solve_elimination_us"])
    # the report adds up (to its own rounding, 0.1 µs)
    assert f["fixed_us"] == pytest.approx(solve + f["sincos_us"] + floor.CALLS_PER_SUBSTEP * f["call_us"], abs=0.06)
    assert f["left_us"] == pytest.approx(f["budget_us_per_substep"] - f["fixed_us"], abs=0.06)
    assert "leaving" in floor.format_report(f)
