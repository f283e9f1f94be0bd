"""docs/results.md from the analysed runs of scripts/reproduce.py: tables and claims.

`render(rows, args, ...)` takes one row per run (pysim.analysis.analyse output plus
experiment, seed, path, bytes, evolve_seconds, iterations) and returns the Markdown.
Each claim of SPEC §10 is checked by a function returning (verdict, evidence); the
thresholds that turn a qualitative claim into a test are the constants below.
"""
from __future__ import annotations

import os
import statistics

K_START = 5000.0          # N/m, experiment 1's k (paper)
K_NEAR = (0.8, 1.2)       # "near twice": median evolved k within ±20 % of 2 × K_START
B_SPREAD_REL = 0.5        # "b differs": range of the runs' mean b ≥ half their median ...
B_SPREAD_ABS = 1.0        # ... and ≥ 1 N s/m (the width of b's start range)
PAPER = {"population": 50, "iterations": 500, "seeds": 5, "steps": 300}

DESCRIPTION = {
    1: "Experiment 1: only the network evolved; k = 5000 N/m, b = 0.1 N s/m, springs at the "
       "side centres (SPEC §10).",
    2: "Experiment 2: network and spring constants k, b evolved (SPEC §10).",
    3: "Experiment 3: network, spring constants and attachment points evolved (SPEC §10).",
}


def _f(x, fmt=".4g", none="n/a"):
    return none if x is None else format(x, fmt)


def _med(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def _by(rows, e):
    return sorted((r for r in rows if r["experiment"] == e), key=lambda r: r["seed"])


def _reach(r):
    return r["reach_time"][0]


# -- claims -------------------------------------------------------------------------------

def _beats(rows, hi, lo):
    a, b = {r["seed"]: r for r in _by(rows, hi)}, {r["seed"]: r for r in _by(rows, lo)}
    seeds = sorted(set(a) & set(b))
    if not seeds:
        return None, f"not checked: needs experiments {lo} and {hi} with a common seed"
    wins = [a[s]["stored_fitness"] > b[s]["stored_fitness"] for s in seeds]
    ev = "; ".join(f"seed {s}: {a[s]['stored_fitness']:.4g} vs {b[s]['stored_fitness']:.4g}"
                   f" (×{a[s]['stored_fitness'] / b[s]['stored_fitness']:.3g})"
                   if b[s]["stored_fitness"] else f"seed {s}: {a[s]['stored_fitness']:.4g} vs 0"
                   for s in seeds)
    return all(wins), f"experiment {hi} higher on {sum(wins)} of {len(seeds)} seeds: {ev}"


def claim_2_beats_1(rows):
    return _beats(rows, 2, 1)


def claim_3_beats_2(rows):
    v, ev = _beats(rows, 3, 2)
    v1, ev1 = _beats(rows, 3, 1)
    if v is None:
        return v, ev
    return v, ev + (f". Against experiment 1: {ev1}" if v1 is not None else "")


def claim_k_twice(rows):
    runs = _by(rows, 2)
    if not runs:
        return None, "not checked: needs experiment 2"
    ks = [k for r in runs for k in r["k"]]
    med = statistics.median(ks)
    lo, hi = (2 * K_START * f for f in K_NEAR)
    per = "; ".join(f"seed {r['seed']}: " + ", ".join(f"{k:.0f}" for k in r["k"]) for r in runs)
    extra = ""
    k3 = [k for r in _by(rows, 3) for k in (r["k"] or ())]
    if k3:
        extra = f". Experiment 3: median k {statistics.median(k3):.0f} N/m"
    return lo <= med <= hi, (f"experiment 2: median k over {len(runs)} run(s) × 3 pairs = "
                             f"{med:.0f} N/m = {med / K_START:.2f} × 5000 (test: within "
                             f"[{lo:.0f}, {hi:.0f}]); per run (pairs 0, 1, 2): {per}{extra}")


def claim_b_differs(rows):
    runs = _by(rows, 2)
    if len(runs) < 2:
        return None, "not checked: needs at least 2 runs of experiment 2"
    means = [sum(r["b"]) / 3 for r in runs]
    spread, med = max(means) - min(means), statistics.median(means)
    need = max(B_SPREAD_ABS, B_SPREAD_REL * abs(med))
    per = "; ".join(f"seed {r['seed']}: " + ", ".join(f"{b:.3g}" for b in r["b"]) for r in runs)
    return spread >= need, (f"experiment 2: the runs' mean b ranges {min(means):.3g} to "
                            f"{max(means):.3g} N s/m (spread {spread:.3g}; test: ≥ "
                            f"{need:.3g} = max({B_SPREAD_ABS:g}, {B_SPREAD_REL:g} × median "
                            f"{med:.3g})); per run (pairs 0, 1, 2): {per}")


def claim_wave(rows):
    parts, ok, any_ = [], True, False
    for e in (1, 2, 3):
        runs = _by(rows, e)
        if not runs:
            continue
        lags = [r["phase_lag"] for r in runs]
        ratios = [r["amplitude_ratio"] for r in runs]
        if _med(lags) is None or _med(ratios) is None:
            parts.append(f"experiment {e}: not measurable (trial shorter than the 2-5 s window)")
            ok = False
            continue
        any_ = True
        fwd = sum(x is not None and x > 0 for x in lags)
        grow = sum(x is not None and x > 1 for x in ratios)
        ok &= _med(lags) > 0 and _med(ratios) > 1
        parts.append(f"experiment {e}: median phase lag joint 1→5 {_med(lags):.2f} rad "
                     f"({_med(lags) / 6.283185307179586:.2f} cycles), head to tail in {fwd} of "
                     f"{len(runs)} runs; median amplitude ratio 5/1 {_med(ratios):.2f}, > 1 in "
                     f"{grow} of {len(runs)}")
    if not parts:
        return None, "not checked: no runs"
    return (ok if any_ else None), ("test: median lag > 0 and median ratio > 1 in every "
                                    "experiment. " + "; ".join(parts))


def claim_reach(rows):
    parts, ok, n = [], True, 0
    for e in (2, 3):
        runs = _by(rows, e)
        if not runs:
            continue
        n += 1
        got = [r for r in runs if _reach(r) is not None]
        ok &= len(got) == len(runs)
        times = ", ".join(f"seed {r['seed']}: " + _f(_reach(r), ".2f", "not reached") +
                          ("" if _reach(r) is None else " s") for r in runs)
        parts.append(f"experiment {e}: reached in {len(got)} of {len(runs)} runs ({times})")
    if not n:
        return None, "not checked: needs experiment 2 or 3"
    trial = rows[0]["trial"]
    note = "" if abs(trial - 5.0) < 1e-9 else f" (trial is {trial:.2f} s here, not 5 s)"
    return ok, "; ".join(parts) + note


def claim_head(rows):
    med = {e: _med([r["head_amplitude"] for r in _by(rows, e)]) for e in (1, 2, 3)}
    if not _by(rows, 3) or not (_by(rows, 2) or _by(rows, 1)):
        return None, "not checked: needs experiment 3 and experiment 1 or 2"
    if med[3] is None:
        return None, "not measurable (trial too short for the 1 s start-up)"
    others = {e: m for e, m in med.items() if e != 3 and m is not None}
    ok = all(med[3] < m for m in others.values())
    tails = {e: _med([r["tail_amplitude"] for r in _by(rows, e)]) for e in (1, 2, 3)}
    ev = "; ".join(f"experiment {e}: head {_f(med[e], '.3f')} m, tail {_f(tails[e], '.3f')} m"
                   for e in (1, 2, 3) if _by(rows, e))
    return ok, f"median peak-to-peak lateral amplitude towards goal 0 — {ev}"


def claim_period(rows):
    p1, p2 = _med([r["period"] for r in _by(rows, 1)]), _med([r["period"] for r in _by(rows, 2)])
    if not _by(rows, 1) or not _by(rows, 2):
        return None, "not checked: needs experiments 1 and 2"
    if p1 is None or p2 is None:
        return None, "not measurable (trial shorter than the 2-5 s window)"
    return p2 < p1, f"median swimming period: experiment 1 {p1:.3f} s, experiment 2 {p2:.3f} s"


CLAIMS = [
    ("Experiment 2 beats experiment 1 on every seed", claim_2_beats_1),
    ("Experiment 3 beats experiment 2 on every seed", claim_3_beats_2),
    ("k converges near twice 5 000 N/m (≈ 10 000) in experiment 2", claim_k_twice),
    ("b converges to different values in different runs (experiment 2)", claim_b_differs),
    ("The joint wave runs from head to tail with amplitude growing towards the tail",
     claim_wave),
    ("Goal 0 is reached within the 5 s trial in experiments 2 and 3", claim_reach),
    ("The head swings less in experiment 3", claim_head),
    ("Experiment 2 swims with a slightly shorter period than experiment 1", claim_period),
]


# -- tables -------------------------------------------------------------------------------

def _triple(xs, fmt):
    return "n/a" if xs is None else ", ".join(format(x, fmt) for x in xs)


def _summary(rows, exps):
    cols = [_by(rows, e) for e in exps]
    line = lambda name, f: f"| {name} | " + " | ".join(f(rs) for rs in cols) + " |"
    med_list = lambda key, i: (lambda rs: _f(_med([r[key][i] if r[key] else None for r in rs])))
    out = ["| measure | " + " | ".join(f"experiment {e}" for e in exps) + " |",
           "|---|" + "---|" * len(exps),
           line("runs (seeds)", lambda rs: f"{len(rs)} ({', '.join(str(r['seed']) for r in rs)})"),
           line("best fitness (seed)", lambda rs: (lambda b: f"{b['stored_fitness']:.4g} "
                                                          f"({b['seed']})")(
               max(rs, key=lambda r: r["stored_fitness"]))),
           line("median fitness", lambda rs: _f(_med([r["stored_fitness"] for r in rs])))]
    for i, name in enumerate(("ahead", "left", "behind", "right")):
        out.append(line(f"median fitness, goal {i} ({name})", med_list("per_goal", i)))
    for key, unit in (("k", "N/m"), ("b", "N s/m")):
        out.append(line(f"median {key} per pair 0, 1, 2 ({unit})", lambda rs, key=key: (
            "not evolved" if rs[0][key] is None or rs[0]["groups"] == ["network"] else
            ", ".join(_f(_med([r[key][j] for r in rs]), ".4g") for j in range(3)))))
    out += [
        line("goal 0 reached (runs; median time)", lambda rs: (
            f"{sum(_reach(r) is not None for r in rs)} of {len(rs)}; "
            + _f(_med([_reach(r) for r in rs]), ".2f", "—") + " s")),
        line("median head amplitude (m)", lambda rs: _f(_med([r["head_amplitude"] for r in rs]), ".3f")),
        line("median tail amplitude (m)", lambda rs: _f(_med([r["tail_amplitude"] for r in rs]), ".3f")),
        line("median phase lag joint 1→5 (rad)", lambda rs: _f(_med([r["phase_lag"] for r in rs]), ".2f")),
        line("median amplitude ratio joint 5 / 1", lambda rs: _f(_med([r["amplitude_ratio"] for r in rs]), ".2f")),
        line("median swimming period (s)", lambda rs: _f(_med([r["period"] for r in rs]), ".3f")),
    ]
    return out


def _per_run(rows, e):
    head = ("| seed | fitness | per goal 0, 1, 2, 3 | k (N/m) | b (N s/m) | goal 0 at (s) | "
            "head / tail amp. (m) | lag 1→5 (rad) | ratio 5/1 | period (s) | evolve time | file |")
    out = [head, "|---" * 12 + "|"]
    for r in _by(rows, e):
        out.append(
            f"| {r['seed']} | {r['stored_fitness']:.4g} | {_triple(r['per_goal'], '.4g')} | "
            f"{_triple(r['k'], '.0f') if r['k'] and e > 1 else '—'} | "
            f"{_triple(r['b'], '.3g') if r['b'] and e > 1 else '—'} | "
            f"{_f(_reach(r), '.2f', 'not reached')} | {_f(r['head_amplitude'], '.3f')} / "
            f"{_f(r['tail_amplitude'], '.3f')} | {_f(r['phase_lag'], '.2f')} | "
            f"{_f(r['amplitude_ratio'], '.2f')} | {_f(r['period'], '.3f')} | "
            f"{r['evolve_seconds'] / 60:.1f} min | {os.path.basename(r['path'])} "
            f"({r['bytes'] / 1e3:.0f} kB) |")
    return out


def render(rows, a, figures="made", large=(), total_seconds=None, genome_paths=()) -> str:
    exps = sorted({r["experiment"] for r in rows})
    seeds = sorted({r["seed"] for r in rows})
    paper = (a.population == PAPER["population"] and a.iterations == PAPER["iterations"]
             and len(seeds) >= PAPER["seeds"] and not a.overrides)
    worst = max(abs(r["fitness"] - r["stored_fitness"]) / max(abs(r["stored_fitness"]), 1e-300)
                for r in rows)
    cmd = "python scripts/reproduce.py" + ("" if paper else
                                           f" --only {','.join(map(str, exps))} --seeds "
                                           f"{','.join(map(str, seeds))} --population "
                                           f"{a.population} --iterations {a.iterations}"
                                           + "".join(f" --param {k}={v}"
                                                     for k, v in a.overrides.items()))
    L = ["# Results: reproducing Fukumoto et al. 2010 (SPEC §10)", "",
         f"Generated by `{cmd}` (`npm run reproduce` at the paper's scale); do not edit by "
         "hand: the command rewrites this file.", ""]
    if not paper:
        L += [f"> **Not the paper's scale**: population {a.population}, {a.iterations} "
              f"iterations, {len(seeds)} seed(s)"
              + (f", model overrides {a.overrides}" if a.overrides else "")
              + ". The numbers below only show that the tooling works.", ""]
    L += [f"Settings: hybrid optimiser, population {a.population}, {a.iterations} iterations, "
          f"seeds {', '.join(map(str, seeds))}, trial {rows[0]['trial']:.2f} s. Each run's best "
          f"genome was re-simulated (pysim.analysis.replay); largest relative difference from "
          f"its stored fitness: {worst:.1e}."
          + (f" Total time of the command: {total_seconds / 60:.1f} min." if total_seconds else ""),
          "", "## Summary (median over the seeds)", "", *_summary(rows, exps), "",
          "## The paper's claims", ""]
    for i, (name, check) in enumerate(CLAIMS, 1):
        verdict, ev = check(rows)
        mark = {True: "**holds**", False: "**does not hold**", None: "not checked"}[verdict]
        L += [f"{i}. {name}: {mark}. {ev}.", ""]
    for e in exps:
        L += [f"## Experiment {e}", "", DESCRIPTION[e], "", *_per_run(rows, e), ""]
    L += ["## Definitions", "",
          "Measured on each run's best genome, re-simulated towards goal 0 (pysim/analysis.py "
          "has the exact definitions):",
          "- fitness: the product of the four goals' fitness (SPEC §9), as stored in the run file.",
          "- goal 0 at: the first step the head tip is within the goal radius, × 1/60 s.",
          "- head / tail amplitude: peak-to-peak of the tip's distance from the mean swimming "
          "line (least-squares line through the centre-of-mass path), from 1 s until goal 0 is "
          "reached or the trial ends.",
          "- lag 1→5: phase of joint 1 minus phase of joint 5 at the dominant frequency of the "
          "joint angles over 2-5 s, summed joint by joint (positive: head to tail); ratio 5/1: "
          "their Fourier amplitudes there; period: 1 / dominant frequency.",
          f"- thresholds: k near twice 5 000 = median within ±{(K_NEAR[1] - 1) * 100:.0f} % of "
          f"10 000 N/m; b differs = the runs' mean b spread ≥ max({B_SPREAD_ABS:g} N s/m, "
          f"{B_SPREAD_REL:g} × median).", "",
          "## Files", "",
          "- run files: docs/runs/expE-seedS.json (pysim-run, docs/run-file-schema.md)"
          + (f"; over 1 MB and kept out of git: {', '.join(large)}" if large else
             "; all under 1 MB, kept in git"),
          "- best genome of each experiment: " + ", ".join(genome_paths)
          + " (with public/genomes/index.json), for the notebook's gallery",
          "- figures (docs/): " + ("expE-path.png (Figs. 4, 6, 8), expE-joints.png (Fig. 5), "
                                   "expE-springs.png (Fig. 7), compare-head.png (Fig. 8)"
                                   if figures == "made" else figures), ""]
    return "\n".join(L)
