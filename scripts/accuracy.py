"""How accurate the default integrator is: travelling waves against a fine-step reference.

    python scripts/accuracy.py [--substeps 3,4,6] [--reference 48]

For 16 travelling waves (amplitude 0.5 and 1, 3-6 Hz, phase lags 0.5-1.5 rad, at k =
10 000 and 20 000 N/m) it prints the mean forward speed over the 5 s trial with
`--reference` sub-steps and the relative error of each `--substeps` count, then how
many are within 3 % and the worst. docs/choices.md quotes its output.
"""

from __future__ import annotations

import argparse
import sys

from pysim.engine.drives import Wave
from pysim.engine.fish import make_fish
from pysim.engine.model import build_model
from pysim.engine.rollout import simulate

WAVES = [
    (1.0, 3.0, 1.0),
    (1.0, 4.0, 1.0),
    (1.0, 5.0, 1.0),
    (1.0, 6.0, 1.0),
    (0.5, 4.0, 1.0),
    (0.5, 6.0, 1.0),
    (1.0, 4.0, 0.5),
    (1.0, 5.0, 1.5),
]


def speed(k: float, substeps: int, wave) -> float:
    """Mean forward speed (m/s) of one fish over the trial."""
    m = build_model(dict(k=k, substeps=substeps))
    r = simulate(m, make_fish(m, 1), Wave(*wave), 0, record=True)
    X = r.record["X"][0]
    return float((X[-1] - X[0]).real / ((len(X) - 1) * m.dt))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--substeps", default="4", help="comma list, default 4")
    p.add_argument("--reference", type=int, default=48, help="sub-steps of the reference (48)")
    a = p.parse_args()
    ns = [int(x) for x in a.substeps.split(",")]
    print(f"{'k N/m':>7} {'wave (A, Hz, rad)':>18} {'ref m/s':>8} " + " ".join(f"{n:>3} sub" for n in ns))
    errs = {n: [] for n in ns}
    for k in (10000.0, 20000.0):
        for wave in WAVES:
            ref = speed(k, a.reference, wave)
            row = []
            for n in ns:
                e = 100.0 * (speed(k, n, wave) / ref - 1.0)
                errs[n].append((abs(e), e, k, wave))
                row.append(f"{e:+6.2f}%")
            print(f"{k:7.0f} {str(wave):>18} {ref:8.3f} " + " ".join(row))
    for n in ns:
        worst = max(errs[n])
        print(
            f"{n} sub-steps: {sum(e < 3.0 for e, *_ in errs[n])} of {len(errs[n])} within 3 %; "
            f"worst {worst[1]:+.2f}% (k {worst[2]:.0f}, wave {worst[3]})"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
