"""Body plans of evolved fish (experiment 4, beyond the paper): which spring pairs exist,
the bodies each joins and the joints it spans, as numbers and as text, and how alike the
plans of several runs are.

Bodies are numbered 0 (head) to 5 (tail), as the engine numbers them; a pair joining body
a to body c spans c - a joints (the paper's joints a + 1 .. c, numbered 1..5 from the
head). A pair is a left and a right spring on the same bodies (mirror images), so a plan
lists pairs, not springs. A pair exists when the fish builds it (Fish.on): its "on" gene
is at least 0.5 and it is not shorter than MIN_SPRING_LENGTH in the straight pose.

Text forms (docs/sweeps.md, docs/csv.md): plan "0:0-3,1:1-4,2:2-5" (slot:front-back per
existing pair, slot order; the paper's plan), spans "3,3,3" (joints per existing pair,
same order); an empty text is a plan without a pair.

Similarity of two plans (`similarity`): the multiset Jaccard index of their (front, back)
body pairs, slots ignored (slots are interchangeable: the same pair in slot 0 or slot 4 is
the same fish): shared pairs / pairs in either, counting a body pair that occurs twice
twice; 1 = the same pairs, 0 = none shared. Runs converge to similar plans when their
mean pairwise similarity is well above CHANCE_SIMILARITY, that of two plans drawn as the
evolution draws its first population.
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Iterable, Sequence
from functools import cache
from typing import TypeAlias

import numpy as np

from ..arrays import FloatArray, Json
from ..engine import genome as gen
from ..engine.fish import Fish
from ..engine.model import MAX_PAIRS, N
from .claims import CLAIMS

Pair: TypeAlias = tuple[int, int, int]  # (slot, front body, back body)

SEVERAL = 2  # joints: a pair spans "several" joints when it spans at least this many
CHANCE_DRAWS = 20000  # random plan pairs behind CHANCE_SIMILARITY (fixed seed: the same number each time)


def pairs_of(fish: Fish, index: int = 0) -> list[Pair]:
    """(slot, front body, back body) of every spring pair fish `index` has, in slot order."""
    return [(j, int(fish.ends[index, j, 0]), int(fish.ends[index, j, 1])) for j in range(fish.n_pairs) if fish.on[index, j]]


def as_json(pairs: Iterable[Pair]) -> list[Json]:
    """[{slot, front, back, joints}] (bodies 0 head .. 5 tail; joints = back - front)."""
    return [{"slot": j, "front": a, "back": c, "joints": c - a} for j, a, c in pairs]


def from_json(pairs: Iterable[Json]) -> list[Pair]:
    return [(int(p["slot"]), int(p["front"]), int(p["back"])) for p in pairs]


def plan_text(pairs: Iterable[Pair]) -> str:
    """'0:0-3,1:1-4,2:2-5': slot:front-back of each existing pair."""
    return ",".join(f"{j}:{a}-{c}" for j, a, c in pairs)


def spans_text(pairs: Iterable[Pair]) -> str:
    """'3,3,3': the joints each existing pair spans, in plan_text's order."""
    return ",".join(str(c - a) for _, a, c in pairs)


def bodies_text(pairs: Iterable[Pair]) -> str:
    """'0-3, 1-4, 2-5': the body pairs, slots left out (for prose and tables)."""
    return ", ".join(f"{a}-{c}" for _, a, c in pairs) or "none"


def similarity(a: Iterable[Pair], b: Iterable[Pair]) -> float:
    """Multiset Jaccard index of two plans' (front, back) body pairs: 1 same, 0 disjoint
    (two plans without a pair: 1)."""
    ca, cb = Counter((f, c) for _, f, c in a), Counter((f, c) for _, f, c in b)
    union = sum((ca | cb).values())
    return 1.0 if union == 0 else sum((ca & cb).values()) / union


def mean_similarity(plans: Sequence[Sequence[Pair]]) -> float | None:
    """Mean similarity over every two of the plans; None with fewer than 2."""
    sims = [similarity(a, b) for a, b in itertools.combinations(plans, 2)]
    return float(np.mean(sims)) if sims else None


def _random_counts(rng: np.random.Generator, draws: int) -> FloatArray:
    """Body-pair counts (draws, N, N) of random plans drawn like a first population: per
    slot on, front, span uniform in their start ranges ([0, 1), [0, 5), [1, 6)), decoded as
    pysim.engine.genome.bodyplan does (too-short pairs, which depend on the attachments, kept)."""
    on = rng.random((draws, MAX_PAIRS)) >= 0.5
    front = np.floor(rng.random((draws, MAX_PAIRS)) * (N - 1)).astype(int)
    span = 1 + np.floor(rng.random((draws, MAX_PAIRS)) * (N - 1)).astype(int)
    back = np.minimum(front + span, N - 1)
    counts = np.zeros((draws, N, N))
    rows = np.repeat(np.arange(draws), MAX_PAIRS)
    np.add.at(counts, (rows, front.ravel(), back.ravel()), on.ravel())
    return counts


@cache
def chance_similarity() -> float:
    """Expected similarity of two random plans (first-population draws; CHANCE_DRAWS pairs
    of plans, seed 0; two empty plans count 1, as in `similarity`)."""
    rng = np.random.default_rng(0)
    a, b = _random_counts(rng, CHANCE_DRAWS), _random_counts(rng, CHANCE_DRAWS)
    shared, either = np.minimum(a, b).sum(axis=(1, 2)), np.maximum(a, b).sum(axis=(1, 2))
    return float(np.mean(np.where(either > 0, shared / np.maximum(either, 1), 1.0)))


def chance_spans() -> dict[int, float]:
    """{joints: probability} of one random pair's span (front uniform 0..4, span 1..5,
    cut at the tail), exactly: 1 joint 0.36, 2 0.28, 3 0.20, 4 0.12, 5 0.04 (mean 2.2)."""
    got: Counter[int] = Counter(min(s, N - 1 - f) for f in range(N - 1) for s in range(1, N))
    total = sum(got.values())
    return {j: got[j] / total for j in range(1, N)}


CHANCE_MEAN_SPAN = sum(j * p for j, p in chance_spans().items())  # 2.2 joints
CHANCE_SEVERAL = sum(p for j, p in chance_spans().items() if j >= SEVERAL)  # 0.64


def common_pairs(plans: Sequence[Sequence[Pair]]) -> list[tuple[tuple[int, int], int]]:
    """[((front, back), runs having it)], most runs first (then head first)."""
    got: Counter[tuple[int, int]] = Counter()
    for plan in plans:
        got.update({(a, c) for _, a, c in plan})
    return sorted(got.items(), key=lambda kv: (-kv[1], kv[0]))


def springs_json(fish: Fish, index: int = 0) -> list[Json]:
    """Every spring of fish `index` in the trajectory's order (left pairs, then right):
    {name "L0".., pair slot, side, exists, front, back, joints} (bodies 0..5; None for
    a spring the fish does not have), for a trajectory JSON's "springs" field."""
    n = fish.n_pairs
    out: list[Json] = []
    for s in range(2 * n):
        j, side, on = s % n, ("left", "right")[s // n], bool(fish.on[index, s])
        a, c = (int(fish.ends[index, s, 0]), int(fish.ends[index, s, 1])) if on else (None, None)
        joints = c - a if a is not None and c is not None else None
        out.append({"name": f"{'LR'[s // n]}{j}", "pair": j, "side": side, "exists": on, "front": a, "back": c, "joints": joints})
    return out


# -- over the runs of scripts/reproduce.py (docs/results.md, experiment 4) ----------------


def _by(rows: Iterable[Json], e: int) -> list[Json]:
    return sorted((r for r in rows if r["experiment"] == e), key=lambda r: r["seed"])


def at_bounds(g: Json, pairs: Iterable[Pair]) -> int:
    """How many of the pairs have their front or span gene exactly at a bound of its range
    in genome g (files.load_genome's dict): where the optimiser's clip left it (front 5.0
    is body 4, span 6.0 reaches the tail), so such a pair was pushed there, not placed."""
    lay = gen.layout(g["groups"])
    values = g["values"]

    def pinned(name: str) -> bool:
        i = lay.index[name]
        return bool(values[i] in (lay.lo[i], lay.hi[i]))

    return sum(pinned(f"front{j}") or pinned(f"span{j}") for j, _, _ in pairs)


def travelling_wave(m: Json) -> bool | None:
    """The joint-wave claim's test (pysim.results.claims, "joint-wave") on one genome's
    measures m (analysis.analyse): a wave from head to tail, growing towards the tail."""
    judge = next(c for c in CLAIMS if c.key == "joint-wave").judge
    assert judge is not None
    return judge(m)[0]


def over_runs(rows: Sequence[Json], experiment: int = 4, against: int = 3) -> Json | None:
    """The body plans of the runs of `experiment` (rows: analysis.analyse output plus
    experiment, seed), measured for docs/results.md; None without such runs.

    Keys: runs (per run: seed, fitness, against (the same seed's fitness in experiment
    `against`, or None), pairs (Pair list), spans, mean_span, wave (the joint-wave claim's
    verdict, pysim.results.claims), phase_lag, amplitude_ratio, at_bounds (its pairs with
    a plan gene at a bound; None without the row's "genome")); beats (seeds where it is
    higher, seeds compared); pair_counts; at_bounds (summed; None if unknown); span_counts {joints: pairs, pooled over the
    runs}; mean_span, several (share of the pairs spanning >= SEVERAL joints, pooled) and
    their chance values (CHANCE_MEAN_SPAN, CHANCE_SEVERAL); similarity (mean_similarity)
    and chance_similarity; common (common_pairs); verdicts several_joints (more than half
    the runs have more than half their pairs spanning >= SEVERAL joints; per run: several)
    and wave (the joint-wave test holds in more than half the runs), each (verdict, runs
    where it holds); wave_by_span {several, short: (runs with a wave, runs)}, the runs
    whose pairs mostly span several joints and the others."""
    runs = _by(rows, experiment)
    if not runs:
        return None
    base = {r["seed"]: r["stored_fitness"] for r in _by(rows, against)}
    per: list[Json] = []
    for r in runs:
        pairs = from_json(r["pairs"])
        spans = [c - a for _, a, c in pairs]
        per.append(
            {
                "seed": r["seed"],
                "fitness": r["stored_fitness"],
                "against": base.get(r["seed"]),
                "pairs": pairs,
                "spans": spans,
                "mean_span": float(np.mean(spans)) if spans else None,
                "wave": travelling_wave(r),
                "at_bounds": at_bounds(r["genome"], pairs) if "genome" in r else None,
                "phase_lag": r["phase_lag"],
                "amplitude_ratio": r["amplitude_ratio"],
            }
        )
    compared = [p for p in per if p["against"] is not None]
    pooled = [s for p in per for s in p["spans"]]
    for p in per:  # most of its pairs span several joints
        p["several"] = sum(s >= SEVERAL for s in p["spans"]) > len(p["spans"]) / 2
    several_runs = sum(p["several"] for p in per)
    wave_runs = sum(p["wave"] is True for p in per)
    return {
        "experiment": experiment,
        "against_experiment": against,
        "runs": per,
        "beats": (sum(p["fitness"] > p["against"] for p in compared), len(compared)),
        "pair_counts": [len(p["pairs"]) for p in per],
        "at_bounds": None if any(p["at_bounds"] is None for p in per) else sum(p["at_bounds"] for p in per),
        "span_counts": {j: pooled.count(j) for j in range(1, N)},
        "mean_span": float(np.mean(pooled)) if pooled else None,
        "several": sum(s >= SEVERAL for s in pooled) / len(pooled) if pooled else None,
        "chance_mean_span": CHANCE_MEAN_SPAN,
        "chance_several": CHANCE_SEVERAL,
        "similarity": mean_similarity([p["pairs"] for p in per]),
        "chance_similarity": chance_similarity(),
        "common": common_pairs([p["pairs"] for p in per]),
        "several_joints": (several_runs > len(per) / 2, several_runs),
        "wave": (wave_runs > len(per) / 2 if any(p["wave"] is not None for p in per) else None, wave_runs),
        # the conclusion's link: a wave in the runs whose springs span several joints, and in the others
        "wave_by_span": {
            key: (sum(p["wave"] is True for p in per if p["several"] is want), sum(p["several"] is want for p in per))
            for key, want in (("several", True), ("short", False))
        },
    }
