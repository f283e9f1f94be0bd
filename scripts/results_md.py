"""docs/results.md from the analysed runs of scripts/reproduce.py: tables and claims.

`render(rows, args, ...)` takes one row per run (pysim.results.analysis.analyse output plus
experiment, seed, path, bytes, evolve_seconds, iterations) and returns the Markdown.
The claims of SPEC §10 (their measures, thresholds and the reasons for them) are
pysim.results.claims', the same the notebook's results cell shows; this module only lays them out.
"""

from __future__ import annotations

import os
import statistics

from pysim.results import claims

PAPER = {"population": 50, "iterations": 500, "seeds": 5, "steps": 300}

DESCRIPTION = {
    1: "Experiment 1: only the network evolved; k = 5000 N/m, b = 0.1 N s/m, springs at the side centres (SPEC §10).",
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


# -- tables -------------------------------------------------------------------------------


def _triple(xs, fmt):
    return "n/a" if xs is None else ", ".join(format(x, fmt) for x in xs)


def _summary(rows, exps):
    cols = [_by(rows, e) for e in exps]
    line = lambda name, f: f"| {name} | " + " | ".join(f(rs) for rs in cols) + " |"
    med_list = lambda key, i: lambda rs: _f(_med([r[key][i] if r[key] else None for r in rs]))
    out = [
        "| measure | " + " | ".join(f"experiment {e}" for e in exps) + " |",
        "|---|" + "---|" * len(exps),
        line("runs (seeds)", lambda rs: f"{len(rs)} ({', '.join(str(r['seed']) for r in rs)})"),
        line(
            "best fitness (seed)",
            lambda rs: (lambda b: f"{b['stored_fitness']:.4g} ({b['seed']})")(max(rs, key=lambda r: r["stored_fitness"])),
        ),
        line("median fitness", lambda rs: _f(_med([r["stored_fitness"] for r in rs]))),
    ]
    for i, name in enumerate(("ahead", "left", "behind", "right")):
        out.append(line(f"median fitness, goal {i} ({name})", med_list("per_goal", i)))
    for key, unit in (("k", "N/m"), ("b", "N s/m")):
        out.append(
            line(
                f"median {key} per pair 0, 1, 2 ({unit})",
                lambda rs, key=key: (
                    "not evolved"
                    if rs[0][key] is None or rs[0]["groups"] == ["network"]
                    else ", ".join(_f(_med([r[key][j] for r in rs]), ".4g") for j in range(3))
                ),
            )
        )
    out += [
        line(
            "goal 0 reached (runs; median time)",
            lambda rs: (
                f"{sum(_reach(r) is not None for r in rs)} of {len(rs)}; " + _f(_med([_reach(r) for r in rs]), ".2f", "—") + " s"
            ),
        ),
        line("median head amplitude (m)", lambda rs: _f(_med([r["head_amplitude"] for r in rs]), ".3f")),
        line("median tail amplitude (m)", lambda rs: _f(_med([r["tail_amplitude"] for r in rs]), ".3f")),
        line("median phase lag joint 1→5 (rad)", lambda rs: _f(_med([r["phase_lag"] for r in rs]), ".2f")),
        line("median amplitude ratio joint 5 / 1", lambda rs: _f(_med([r["amplitude_ratio"] for r in rs]), ".2f")),
        line("median swimming period (s)", lambda rs: _f(_med([r["period"] for r in rs]), ".3f")),
        line("median straightness to goal 0", lambda rs: _f(_med([r["straightness"] for r in rs]), ".3f")),
        line(
            "median spectral concentration head / tail",
            lambda rs: (
                f"{_f(_med([r['head_concentration'] for r in rs]), '.2f')} / "
                f"{_f(_med([r['tail_concentration'] for r in rs]), '.2f')}"
            ),
        ),
        line("median speed (m/s)", lambda rs: _f(_med([r["speed"] for r in rs]), ".3g")),
        line("median head amplitude / speed (s)", lambda rs: _f(_med([r["head_amplitude_per_speed"] for r in rs]), ".3f")),
        line(
            "faces goal 2 (runs; median time)",
            lambda rs: (
                f"{sum(r['turn_time'][2] is not None for r in rs)} of {len(rs)}; "
                + _f(_med([r["turn_time"][2] for r in rs]), ".2f", "—")
                + " s"
            ),
        ),
    ]
    return out


def _per_run_claims(rows, e):
    out = [
        "| seed | straightness to goal 0 | spectral concentration head / tail (at Hz) | "
        "speed (m/s) | head amp. / speed (s) | faces goal 2 at (s) |",
        "|---" * 6 + "|",
    ]
    for r in _by(rows, e):
        out.append(
            f"| {r['seed']} | {_f(r['straightness'], '.3f')} | "
            f"{_f(r['head_concentration'], '.2f')} ({_f(r['head_frequency'], '.3g')}) / "
            f"{_f(r['tail_concentration'], '.2f')} ({_f(r['tail_frequency'], '.3g')}) | "
            f"{_f(r['speed'], '.3g')} | {_f(r['head_amplitude_per_speed'], '.3f')} | "
            f"{_f(r['turn_time'][2], '.2f', 'never')} |"
        )
    return out


def _per_run(rows, e):
    head = (
        "| seed | fitness | per goal 0, 1, 2, 3 | k (N/m) | b (N s/m) | goal 0 at (s) | "
        "head / tail amp. (m) | lag 1→5 (rad) | ratio 5/1 | period (s) | evolve time | file |"
    )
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
            f"({r['bytes'] / 1e3:.0f} kB) |"
        )
    return out


def render(rows, a, figures="made", large=(), total_seconds=None, genome_paths=()) -> str:
    exps = sorted({r["experiment"] for r in rows})
    seeds = sorted({r["seed"] for r in rows})
    paper = (
        a.population == PAPER["population"]
        and a.iterations == PAPER["iterations"]
        and len(seeds) >= PAPER["seeds"]
        and not a.overrides
    )
    worst = max(abs(r["fitness"] - r["stored_fitness"]) / max(abs(r["stored_fitness"]), 1e-300) for r in rows)
    cmd = "python scripts/reproduce.py" + (
        ""
        if paper
        else f" --only {','.join(map(str, exps))} --seeds "
        f"{','.join(map(str, seeds))} --population "
        f"{a.population} --iterations {a.iterations}" + "".join(f" --param {k}={v}" for k, v in a.overrides.items())
    )
    L = [
        "# Results: reproducing Fukumoto et al. 2010 (SPEC §10)",
        "",
        f"Generated by `{cmd}` (`npm run reproduce` at the paper's scale); do not edit by hand: the command rewrites this file.",
        "",
    ]
    if not paper:
        L += [
            f"> **Not the paper's scale**: population {a.population}, {a.iterations} "
            f"iterations, {len(seeds)} seed(s)"
            + (f", model overrides {a.overrides}" if a.overrides else "")
            + ". The numbers below only show that the tooling works.",
            "",
        ]
    L += [
        f"Settings: hybrid optimiser, population {a.population}, {a.iterations} iterations, "
        f"seeds {', '.join(map(str, seeds))}, trial {rows[0]['trial']:.2f} s. Each run's best "
        f"genome was re-simulated (pysim.results.analysis.replay); largest relative difference from "
        f"its stored fitness: {worst:.1e}."
        + (f" Total time of the command: {total_seconds / 60:.1f} min" if total_seconds else "")
        + (
            f"{'; the' if total_seconds else ' The'} evolutions' own time, summed over the runs "
            f"(run files' history): {sum(r['evolve_seconds'] for r in rows) / 60:.1f} min."
        ),
        "",
        "## Summary (median over the seeds)",
        "",
        *_summary(rows, exps),
        "",
        "## The paper's claims",
        "",
    ]
    L += [
        "Each claim is judged for the experiment the paper makes it for (pysim/results/claims.py, "
        "the same definitions the notebook's results cell shows): a claim about one fish "
        "holds when its test holds in most runs (more than half) of that experiment; the "
        "other experiments' counts are indicative. Measures, thresholds and their reasons: "
        "see Definitions.",
        "",
    ]
    judged = claims.over_runs(rows)
    for i, c in enumerate(judged, 1):
        mark = {True: "**holds**", False: "**does not hold**", None: "not checked"}[c["verdict"]]
        L += [f"{i}. Experiment {c['experiment']}: {c['paper'].rstrip('.')}: {mark}. Test: {c['test']}. {c['evidence']}.", ""]
    for e in exps:
        L += [
            f"## Experiment {e}",
            "",
            DESCRIPTION[e],
            "",
            *_per_run(rows, e),
            "",
            "The claims' measures:",
            "",
            *_per_run_claims(rows, e),
            "",
        ]
    L += [
        "## Definitions",
        "",
        "Measured on each run's best genome, re-simulated towards goal 0 (pysim/results/analysis.py has the exact definitions):",
        "- fitness: the product of the four goals' fitness (SPEC §9), as stored in the run file.",
        "- goal 0 at: the first step the head tip is within the goal radius, × 1/60 s.",
        "- head / tail amplitude: peak-to-peak of the tip's distance from the mean swimming "
        "line (least-squares line through the centre-of-mass path), from 1 s until goal 0 is "
        "reached or the trial ends.",
        "- lag 1→5: phase of joint 1 minus phase of joint 5 at the dominant frequency of the "
        "joint angles over 2-5 s, summed joint by joint (positive: head to tail); ratio 5/1: "
        "their Fourier amplitudes there; period: 1 / dominant frequency.",
        "- straightness to goal 0: straight distance / path length of the centre-of-mass "
        "path, averaged over one tail stroke (1 / the tail's frequency), from the start until "
        "goal 0 is reached or the trial ends.",
        "- spectral concentration: the share of a tip's lateral-motion power (window as for "
        "the amplitudes; mean and trend removed, Hann window) within ±2/T of its dominant "
        "frequency (at least 2 cycles per window) and the first 2 harmonics; 1 = a clean wave.",
        "- speed: centre-of-mass path length / time over the amplitudes' window; head amp. / "
        "speed: the head's amplitude per metre swum each second.",
        "- faces goal 2 at: the first time the body axis (tail tip → head tip) points within 45° of goal 2 (behind).",
        "",
        "Each claim's measure, test and the reason for its threshold (pysim/results/claims.py):",
        "",
        *[
            f"{i}. {c['paper']} Measure: {c['measure']}. Test: {c['test']}"
            + (
                f" (on one genome, in the notebook: {c['genome_test']})"
                if c["genome_test"] and c["genome_test"] != c["test"]
                else ""
            )
            + f". Why: {c['reason']}."
            for i, c in enumerate(judged, 1)
        ],
        "",
        "## Files",
        "",
        "- run files: docs/runs/expE-seedS.json (pysim-run, docs/run-file-schema.md)"
        + (f"; over 1 MB and kept out of git: {', '.join(large)}" if large else "; all under 1 MB, kept in git"),
        "- best genome of each experiment: "
        + ", ".join(genome_paths)
        + " (with public/genomes/index.json), for the notebook's gallery",
        "- figures (docs/): "
        + (
            "expE-path.png (Figs. 4, 6, 8), expE-joints.png (Fig. 5), expE-springs.png (Fig. 7), compare-head.png (Fig. 8)"
            if figures == "made"
            else figures
        ),
        "",
    ]
    return "\n".join(L)
