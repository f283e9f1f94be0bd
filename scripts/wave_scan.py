"""The fastest prescribed travelling wave at each spring stiffness (docs/results-why.md).

    python scripts/wave_scan.py [--k 5000,10000,15000,20000]

For each k it swims one batch of fish, one per (frequency, phase lag) of a grid
(amplitude 1; 1-8 Hz by 0.5 Hz; phase lag 0.25-2.5 rad by 0.25), each with the wave
z_j = sin(2 pi f t - j phi) of pysim.drives.Wave, and prints the best mean forward speed
over the 5 s trial with its frequency and phase lag.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from pysim.drives import Table
from pysim.fish import make_fish
from pysim.model import build_model
from pysim.rollout import simulate

FREQS = np.arange(1.0, 8.01, 0.5)
LAGS = np.arange(0.25, 2.51, 0.25)


def scan(k: float) -> tuple[float, float, float]:
    """(best mean speed m/s, its frequency Hz, its phase lag rad) at stiffness k."""
    m = build_model(dict(k=k))
    f, lag = (a.ravel() for a in np.meshgrid(FREQS, LAGS, indexing="ij"))
    steps = int(m.params["steps"])
    t = np.arange(steps)[:, None, None] * m.dt
    z = np.sin(2 * np.pi * f[None, :, None] * t - lag[None, :, None] * np.arange(3))   # (steps, B, 3)
    r = simulate(m, make_fish(m, f.size), Table(z), 0, record=True)
    X = r.record["X"]
    v = np.where(r.bad, -np.inf, (X[:, -1] - X[:, 0]).real / (steps * m.dt))
    i = int(np.argmax(v))
    return float(v[i]), float(f[i]), float(lag[i])


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--k", default="5000,10000,15000,20000", help="comma list of N/m")
    a = p.parse_args()
    print("k (N/m)   best mean speed (m/s)   frequency (Hz)   phase lag (rad)")
    for k in (float(x) for x in a.k.split(",")):
        v, f, lag = scan(k)
        print(f"{k:7.0f}   {v:21.2f}   {f:14.1f}   {lag:15.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
