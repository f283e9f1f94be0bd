"""The fastest prescribed travelling wave at each spring stiffness (docs/results-why.md).

    python scripts/wave_scan.py [--k 5000,10000,15000,20000] [--b 0.1] [--param NAME=VALUE ...]

For each (k, b) it swims one batch of fish, one per (frequency, phase lag) of a grid
(amplitude 1; 1-8 Hz by 0.5 Hz; phase lag 0.25-2.5 rad by 0.25), each with the wave
z_j = sin(2 pi f t - j phi) of pysim.engine.drives.Wave, and prints the best mean forward speed
over the 5 s trial with its frequency and phase lag, and how many of the grid's fish the
guard flagged (diverged: NaN or a body faster than max_speed). `--param` sets any other
model parameter, e.g. the paper-like solver: --param substeps=1 --param integrator=1.
`--k 1000-20000:1000` is a range with its step.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from pysim.engine.drives import Table
from pysim.engine.fish import make_fish
from pysim.engine.model import build_model
from pysim.engine.rollout import simulate

FREQS = np.arange(1.0, 8.01, 0.5)
LAGS = np.arange(0.25, 2.51, 0.25)


def scan(k: float, b: float | None = None, params: dict | None = None) -> tuple[float, float, float, int]:
    """(best mean speed m/s, its frequency Hz, its phase lag rad, fish flagged by the
    guard out of the grid) at stiffness k N/m and viscosity b N s/m (None: the default)."""
    m = build_model({**(params or {}), "k": k, **({} if b is None else {"b": b})})
    f, lag = (a.ravel() for a in np.meshgrid(FREQS, LAGS, indexing="ij"))
    steps = int(m.params["steps"])
    t = np.arange(steps)[:, None, None] * m.dt
    z = np.sin(2 * np.pi * f[None, :, None] * t - lag[None, :, None] * np.arange(3))  # (steps, B, 3)
    r = simulate(m, make_fish(m, f.size), Table(z), 0, record=True)
    X = r.record["X"]
    v = np.where(r.bad, -np.inf, (X[:, -1] - X[:, 0]).real / (steps * m.dt))
    i = int(np.argmax(v))
    return float(v[i]), float(f[i]), float(lag[i]), int(np.count_nonzero(r.bad))


def values(text: str) -> list[float]:
    """ "5000,10000" or "1000-20000:1000" (a range including both ends)."""
    if ":" in text:
        span, step = text.split(":")
        lo, hi = (float(x) for x in span.split("-"))
        return list(np.arange(lo, hi + 0.5 * float(step), float(step)))
    return [float(x) for x in text.split(",")]


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--k", default="5000,10000,15000,20000", help="comma list or LO-HI:STEP, N/m")
    p.add_argument("--b", default=None, help="comma list or LO-HI:STEP, N s/m (default: the model's)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE", help="model parameter")
    a = p.parse_args()
    params = dict(item.split("=", 1) for item in a.param)
    bs = [None] if a.b is None else values(a.b)
    n = FREQS.size * LAGS.size
    print(f"k (N/m)   b (N s/m)   best mean speed (m/s)   frequency (Hz)   phase lag (rad)   flagged (of {n})")
    for b in bs:
        for k in values(a.k):
            v, f, lag, bad = scan(k, b, params)
            bt = "default" if b is None else f"{b:g}"
            print(f"{k:7.0f}   {bt:>9}   {v:21.2f}   {f:14.1f}   {lag:15.2f}   {bad:16d}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
