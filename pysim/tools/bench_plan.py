"""`python -m pysim bench --bodyplan`: what an evolved body plan costs (issue 26).

Experiment 4's fish (6 pair slots, any two bodies, a 16-8-6 network) against experiment
3's (the paper's 3 pairs, evolved attachments: the same per-fish spring path), each a batch
of network-driven fish from random genomes of its layout, in one run: numpy calls per
control step (counted, pysim.tools.counting) and fish-steps per second (the median of
`repeat` timings, the two experiments interleaved so that a change in the machine's load
hits both), in CPU time of this process (time.process_time: other programs on a busy
machine do not enter it) and in wall-clock time. The goal: experiment 4 at most 1.3 times
experiment 3's cost at batch 200 (the CPU-time ratio).
"""

from __future__ import annotations

import time

import numpy as np

from ..arrays import Json
from ..engine import genome
from ..engine.drives import Network
from ..engine.fish import Fish
from ..engine.model import Model
from ..engine.rollout import controller_from_decoded, fish_from_decoded, simulate
from ..engine.state import State
from .counting import Counted, counted

EXPERIMENTS = (3, 4)
GOAL = 1.3  # experiment 4's cost per fish-step at most this times experiment 3's


def _batch(model: Model, experiment: int, batch: int, seed: int) -> tuple[Fish, Network, float]:
    """Fish and controllers of `batch` random genomes, and the mean number of pairs that exist."""
    lay = genome.layout(genome.EXPERIMENTS[experiment])
    values = genome.random_genomes(lay, batch, np.random.default_rng(seed))
    decoded = genome.decode(lay, values, genome.defaults_from_params(model.params))
    fish = fish_from_decoded(model, decoded)
    return fish, controller_from_decoded(decoded), float(fish.on.sum(axis=1).mean() / 2)


def calls_per_step(model: Model, fish: Fish, ctrl: Network, state: State, steps: int = 10) -> float:
    """Numpy calls per control step of the whole loop (by difference of two lengths)."""
    cm, cf, cs, cn = counted(model), counted(fish), counted(state), Network(counted(ctrl.net))

    def loop(n: int) -> int:
        Counted.calls = 0
        simulate(cm, cf, cn, 0, steps=n, state=cs)
        return Counted.calls

    return (loop(2 * steps) - loop(steps)) / steps


def measure(model: Model, batch: int = 200, steps: int = 60, repeat: int = 5, seed: int = 0) -> Json:
    """Both experiments' calls per step and fish-steps/s at `batch`, and their ratios."""
    runs = {e: _batch(model, e, batch, seed) for e in EXPERIMENTS}
    out: dict[int, Json] = {}
    cpu: dict[int, list[float]] = {e: [] for e in EXPERIMENTS}
    wall: dict[int, list[float]] = {e: [] for e in EXPERIMENTS}
    for e, (fish, ctrl, pairs) in runs.items():
        warm = simulate(model, fish, ctrl, 0, steps=30).final  # mid-swim: joint limits active
        out[e] = dict(calls_per_step=calls_per_step(model, fish, ctrl, warm), mean_pairs=round(pairs, 2))
    for _ in range(repeat):
        for e, (fish, ctrl, _) in runs.items():
            c0, t0 = time.process_time(), time.perf_counter()
            simulate(model, fish, ctrl, 0, steps=steps)
            cpu[e].append(time.process_time() - c0)
            wall[e].append(time.perf_counter() - t0)
    for e in EXPERIMENTS:
        out[e]["fish_steps_per_cpu_s"] = round(batch * steps / float(np.median(cpu[e])))
        out[e]["fish_steps_per_s"] = round(batch * steps / float(np.median(wall[e])))
    a, b = out[3], out[4]
    return dict(
        batch=batch,
        steps=steps,
        repeat=repeat,
        experiments={str(e): v for e, v in out.items()},
        cost_ratio=round(a["fish_steps_per_cpu_s"] / b["fish_steps_per_cpu_s"], 3),
        wall_ratio=round(a["fish_steps_per_s"] / b["fish_steps_per_s"], 3),
        calls_ratio=round(b["calls_per_step"] / a["calls_per_step"], 3),
        goal=GOAL,
    )


def format_report(r: Json) -> str:
    e3, e4 = r["experiments"]["3"], r["experiments"]["4"]
    verdict = "within" if r["cost_ratio"] <= r["goal"] else "OVER"
    return "\n".join(
        [
            f"body plan (experiment 4) against experiment 3, batch {r['batch']}, "
            f"median of {r['repeat']} x {r['steps']} steps, interleaved",
            "experiment   pairs   numpy calls/step   fish-steps per CPU s   fish-steps per wall s",
            *(
                f"{e}            {x['mean_pairs']:>5}   {x['calls_per_step']:>16.0f}   {x['fish_steps_per_cpu_s']:>20,}"
                f"   {x['fish_steps_per_s']:>21,}"
                for e, x in (("3", e3), ("4", e4))
            ),
            f"cost per fish-step, experiment 4 / 3: x{r['cost_ratio']:.3f} in CPU time ({verdict} the goal "
            f"x{r['goal']}), x{r['wall_ratio']:.3f} in wall time; numpy calls x{r['calls_ratio']:.3f}",
        ]
    )
