"""docs/results.md from the analysed runs of scripts/reproduce.py: tables and claims.

`render(rows, args, ...)` takes one row per run (pysim.results.analysis.analyse output plus
experiment, seed, path, bytes, evolve_seconds, iterations) and returns the Markdown.
The claims of SPEC §10 (their measures, thresholds and the reasons for them) are
pysim.results.claims', the same the notebook's results cell shows; this module only lays them out.
"""

from __future__ import annotations

import os
import statistics
from dataclasses import asdict

from pysim.results import claims, plans, realfish, waters
from pysim.results.intervals import format_interval, median_interval

PAPER = {"population": 50, "iterations": 500, "seeds": 5, "steps": 300}

DESCRIPTION = {
    1: "Experiment 1: only the network evolved; k = 5000 N/m, b = 0.1 N s/m, springs at the side centres (SPEC §10).",
    2: "Experiment 2: network and spring constants k, b evolved (SPEC §10).",
    3: "Experiment 3: network, spring constants and attachment points evolved (SPEC §10).",
    4: "Experiment 4 (beyond the paper, its future work): the body plan evolved too: up to 6 "
    "spring pairs, each with genes for whether it exists, its front body and the joints it "
    "spans, besides its k, b and attachment points; a 16-8-6 network (docs/choices.md, "
    '"The body plan").',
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


def _bodyplan(rs):
    return "bodyplan" in rs[0]["groups"]


def _existing(r, key):
    """r[key] (k, b per pair slot) of the pairs the fish has."""
    return [r[key][p["slot"]] for p in r["pairs"]]


def _pooled(rs, key):
    """The median over every pair that exists in the runs (slots differ from run to run)."""
    return f"{_f(_med([x for r in rs for x in _existing(r, key)]), '.4g')} (all pairs)"


# -- tables -------------------------------------------------------------------------------


def _ci(xs, fmt, unit=""):
    """The median with its bootstrap 95 % interval (pysim.results.intervals)."""
    return format_interval(median_interval(xs), fmt, unit)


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
        line("median fitness (95 % CI)", lambda rs: _ci([r["stored_fitness"] for r in rs], ".4g")),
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
                    else _pooled(rs, key)
                    if _bodyplan(rs)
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
        line("median speed (m/s; 95 % CI)", lambda rs: _ci([r["speed"] for r in rs], ".3g")),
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


def _range(r):
    """A published range as text: lo-hi, or one side where the source gives one bound."""
    unit = "" if r["unit"] == "1" else f" {r['unit']}"
    if r["lo"] is not None and r["hi"] is not None:
        return f"{r['lo']:g}–{r['hi']:g}{unit}"
    return f"≤ {r['hi']:g}{unit}" if r["hi"] is not None else f"≥ {r['lo']:g}{unit}"


WHERE = {"inside": "inside", "below": "below", "above": "above", None: "n/a"}


def _fishlike(rows, exps):
    """Does it swim like a fish? Each experiment's median real-fish measure beside the
    published range (pysim.results.realfish), with how many runs lie inside it."""
    per = {e: {m["key"]: m for m in realfish.over_runs(rows, e)} for e in exps}
    out = [
        "| measure | real fish (source) | " + " | ".join(f"experiment {e}" for e in exps) + " |",
        "|---|---|" + "---|" * len(exps),
    ]
    for r in realfish.RANGES:
        cells = []
        for e in exps:
            m = per[e][r.key]
            cells.append(
                f"{format_interval(m['interval'], '.3g')} ({WHERE[m['verdict']]}; {m['inside']} of {m['runs']} runs inside)"
            )
        out.append(f"| {r.name} | {_range(per[exps[0]][r.key])} ({r.source}) | " + " | ".join(cells) + " |")
    return out


def _per_run_fish(rows, e):
    """Each run's real-fish measures (the same window as the amplitudes)."""
    out = [
        "| seed | tail beat (Hz) | St = f·A/U | A/L | stride (L per beat) | head / tail amplitude |",
        "|---" * 6 + "|",
    ]
    for r in _by(rows, e):
        out.append(
            f"| {r['seed']} | {_f(r['tail_frequency'], '.3g')} | {_f(r['strouhal'], '.3g')} | "
            f"{_f(r['amplitude_per_length'], '.3f')} | {_f(r['stride_length'], '.3f')} | {_f(r['head_tail_ratio'], '.2f')} |"
        )
    return out


def _plan_runs(rows, e):
    """Experiment e's runs with their body plans (docs/results.md, experiment 4)."""
    m = plans.over_runs(rows, e)
    against = m["against_experiment"]
    out = [
        f"| seed | fitness | experiment {against}, same seed | pairs | bodies joined (front-back) | joints spanned "
        "| k (N/m) | lag 1→5 (rad) | ratio 5/1 | travelling wave | goal 0 at (s) | evolve time | file |",
        "|---" * 13 + "|",
    ]
    for p, r in zip(m["runs"], _by(rows, e)):
        vs = "—" if p["against"] is None else f"{p['against']:.4g} (×{p['fitness'] / p['against']:.3g})"
        wave = {True: "yes", False: "no", None: "n/a"}[p["wave"]]
        out.append(
            f"| {r['seed']} | {r['stored_fitness']:.4g} | {vs} | {len(p['pairs'])} | "
            f"{plans.bodies_text(p['pairs'])} | {', '.join(map(str, p['spans'])) or '—'} | "
            f"{', '.join(format(x, '.0f') for x in _existing(r, 'k')) or '—'} | "
            f"{_f(r['phase_lag'], '.2f')} | {_f(r['amplitude_ratio'], '.2f')} | {wave} | "
            f"{_f(_reach(r), '.2f', 'not reached')} | {r['evolve_seconds'] / 60:.1f} min | "
            f"{os.path.basename(r['path'])} ({r['bytes'] / 1e3:.0f} kB) |"
        )
    return out


def _plan_answers(rows, e):
    """The issue's questions about the evolved body plans, answered from the runs."""
    m = plans.over_runs(rows, e)
    runs, n = m["runs"], len(m["runs"])
    against = m["against_experiment"]
    wins, compared = m["beats"]
    vs = "; ".join(
        f"seed {p['seed']}: {p['fitness']:.4g} vs {p['against']:.4g} (×{p['fitness'] / p['against']:.3g})"
        for p in runs
        if p["against"] is not None
    )
    counts = m["pair_counts"]
    pooled = sum(m["span_counts"].values())
    spans = ", ".join(f"{j} joint{'s' if j > 1 else ''}: {c}" for j, c in m["span_counts"].items())
    common = ", ".join(f"{a}-{c} in {k} of {n}" for (a, c), k in m["common"][:5]) or "none"
    several, several_runs = m["several_joints"]
    wave, wave_runs = m["wave"]
    (ws, ks), (wo, ko) = m["wave_by_span"]["several"], m["wave_by_span"]["short"]
    base = _by(rows, against)
    base_wave = sum(plans.travelling_wave(r) is True for r in base)
    mark = {True: "**yes**", False: "**no**", None: "not measurable"}
    return [
        f"1. Fitness against experiment {against}, seed by seed: "
        + (f"higher on {wins} of {compared} seeds: {vs}." if compared else f"no common seed with experiment {against}."),
        f"2. How many pairs survive (of {plans.MAX_PAIRS} slots; the paper has 3): "
        f"{', '.join(map(str, counts))} (seeds {', '.join(str(p['seed']) for p in runs)}); median "
        f"{_f(_med(counts), '.3g')}.",
        f"3. How many joints each spans (pooled over the {pooled} pairs of the {n} runs): {spans}; mean "
        f"{_f(m['mean_span'], '.2f')} joints, {_f(m['several'], '.0%')} span {plans.SEVERAL} or more "
        f"(a random first population: mean {m['chance_mean_span']:.2f}, {m['chance_several']:.0%}; the paper's "
        "pairs span 3 each)"
        + (
            f"; {m['at_bounds']} of the {pooled} pairs have a front or span gene at a bound of its range, where "
            "the optimiser's clip leaves a gene pushed past it (front 5.0 is body 4, span 6.0 reaches the tail)."
            if m["at_bounds"] is not None
            else "."
        ),
        f"4. Do the runs converge to similar plans? Mean similarity of every two runs' plans "
        f"{_f(m['similarity'], '.2f')} (two random plans: {m['chance_similarity']:.2f}; 1 = the same body pairs). "
        f"Body pairs found most often: {common}.",
        f"5. The paper's conclusion tested: do the evolved springs span several joints? {mark[several]}: in "
        f"{several_runs} of {n} runs most pairs span {plans.SEVERAL} joints or more. Does a travelling wave "
        f"still appear? {mark[wave]}: the joint-wave test (phase lag joint 1→5 ≥ π/4 rad and amplitude ratio "
        f"5/1 > 1) holds in {wave_runs} of {n} runs"
        + (f" (experiment {against}: {base_wave} of {len(base)})" if base else "")
        + f". A wave appears in {ws} of the {ks} runs whose pairs mostly span several joints and in {wo} of "
        f"the {ko} others.",
    ]


def _reactive(rows, exps):
    """The paper's water against the reactive water (pysim.results.waters), seed for seed."""
    got = [c for c in (waters.compare(rows, e) for e in exps) if c is not None]
    if not got:
        return []
    out = [
        "| measure | " + " | ".join(f"experiment {c['experiment']}, paper's water | reactive water" for c in got) + " |",
        "|---|" + "---|---|" * len(got),
    ]
    ranges = {r.key: r for r in realfish.RANGES}
    for i, m in enumerate(got[0]["measures"]):
        cells = []
        for c in got:
            x = c["measures"][i]
            for w in waters.WATERS:
                text = format_interval(x[w], x["fmt"], x["unit"])
                if "inside" in x:
                    text += f" ({x['inside'][w]} of {c['runs']} inside)"
                cells.append(text)
        name = m["name"] + (f" (real fish {_range(asdict(ranges[m['key']]))})" if m["key"] in ranges else "")
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    reached = lambda c, w: sum(
        r["reach_time"][0] is not None
        for r in rows
        if r["experiment"] == c["experiment"] and r["water"] == w and r["seed"] in c["seeds"]
    )
    out.append(
        "| goal 0 reached (runs) | " + " | ".join(f"{reached(c, w)} of {c['runs']}" for c in got for w in waters.WATERS) + " |"
    )
    out += ["", *_reactive_answers(got)]
    return out


def _reactive_answers(got):
    """The issue's three questions, answered per experiment from the medians."""
    questions = (
        ("strouhal", "Does the Strouhal number move towards 0.2–0.4?", ".3g", ""),
        ("stride", "Does the stride lengthen?", ".3g", " body lengths per beat"),
        ("head", "Is the head steadier (less head amplitude per metre swum each second)?", ".3f", " s"),
    )
    out = []
    for i, (key, q, fmt, unit) in enumerate(questions, 1):
        parts = []
        for c in got:
            a = c["answers"][key]
            mark = "**about the same**" if a["same"] else {True: "**yes**", False: "**no**", None: "not measurable"}[a["better"]]
            apart = {True: "the 95 % intervals do not overlap", False: "the 95 % intervals overlap", None: ""}[a["apart"]]
            parts.append(
                f"experiment {c['experiment']}: {mark}, {format_interval(a['paper'], fmt, unit)} in the paper's water, "
                f"{format_interval(a['reactive'], fmt, unit)} in the reactive water" + (f" ({apart})" if apart else "")
            )
        out.append(f"{i}. {q} " + "; ".join(parts) + ".")
    return out


def _per_run_reactive(rows, e):
    """Each reactive-water run beside the paper's water's run of the same seed."""
    paper = {r["seed"]: r for r in _by(rows, e) if r["water"] == "paper"}
    out = [
        "| seed | fitness, reactive (paper's water) | goal 0 at (s) | speed (m/s) | tail beat (Hz) | St | stride | "
        "head / tail amplitude | evolve time | file |",
        "|---" * 10 + "|",
    ]
    for r in (x for x in _by(rows, e) if x["water"] == "reactive"):
        p = paper.get(r["seed"])
        out.append(
            f"| {r['seed']} | {r['stored_fitness']:.4g} ({'—' if p is None else format(p['stored_fitness'], '.4g')}) | "
            f"{_f(_reach(r), '.2f', 'not reached')} | {_f(r['speed'], '.3g')} | {_f(r['tail_frequency'], '.3g')} | "
            f"{_f(r['strouhal'], '.3g')} | {_f(r['stride_length'], '.3f')} | {_f(r['head_tail_ratio'], '.2f')} | "
            f"{r['evolve_seconds'] / 60:.1f} min | runs-reactive/{os.path.basename(r['path'])} ({r['bytes'] / 1e3:.0f} kB) |"
        )
    return out


def _seeds_text(rows, exps):
    """experiments 1, 2, 3 seeds 0-9; experiment 4 seeds 0-4"""
    groups = {}
    for e in exps:
        groups.setdefault(tuple(r["seed"] for r in _by(rows, e)), []).append(e)
    return "; ".join(
        f"experiment{'s' if len(es) > 1 else ''} {', '.join(map(str, es))} seeds {seed_span(ss)}" for ss, es in groups.items()
    )


def seed_span(seeds):
    """0-9 for a run of consecutive seeds, else 0, 3, 7."""
    seeds = list(seeds)
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))


def _command(a, exps, paper):
    """The command that regenerates this file."""
    flags = []
    if exps != sorted(DESCRIPTION):
        flags.append(f"--only {','.join(map(str, exps))}")
    if a.seeds is not None:
        flags.append(f"--seeds {a.seeds}")
    if a.reactive_seeds != (a.seeds or str(waters.REACTIVE_SEEDS)):
        flags.append(f"--reactive-seeds {a.reactive_seeds}")
    if not paper:
        flags.append(f"--population {a.population} --iterations {a.iterations}")
        flags += [f"--param {k}={v}" for k, v in a.overrides.items()]
    return " ".join(["python scripts/reproduce.py", *flags])


def render(rows, a, figures="made", large=(), total_seconds=None, genome_paths=()) -> str:
    every = rows
    rows = [r for r in every if r.get("water", "paper") == "paper"]  # the paper's water: everything but the comparison
    exps = sorted({r["experiment"] for r in rows})
    paper = (
        a.population == PAPER["population"]
        and a.iterations == PAPER["iterations"]
        and min(len(_by(rows, e)) for e in exps) >= PAPER["seeds"]
        and not a.overrides
    )
    worst = max(abs(r["fitness"] - r["stored_fitness"]) / max(abs(r["stored_fitness"]), 1e-300) for r in every)
    cmd = _command(a, exps, paper)
    L = [
        "# Results: reproducing Fukumoto et al. 2010 (SPEC §10)",
        "",
        f"Generated by `{cmd}` (`npm run reproduce` at the paper's scale); do not edit by hand: the command rewrites this file.",
        "",
    ]
    if not paper:
        L += [
            f"> **Not the paper's scale**: population {a.population}, {a.iterations} "
            f"iterations, {min(len(_by(rows, e)) for e in exps)} seed(s)"
            + (f", model overrides {a.overrides}" if a.overrides else "")
            + ". The numbers below only show that the tooling works.",
            "",
        ]
    L += [
        f"Settings: hybrid optimiser, population {a.population}, {a.iterations} iterations, "
        f"{_seeds_text(rows, exps)}, trial {rows[0]['trial']:.2f} s. Each run's best "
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
        "other experiments' counts are indicative. A median over runs is quoted with its "
        "bootstrap 95 % interval (pysim/results/intervals.py: 10 000 resamples of the runs, "
        "fixed seed); where two experiments' intervals overlap, the runs do not settle which "
        "is larger, whatever the medians say. Measures, thresholds and their reasons: "
        "see Definitions.",
        "",
    ]
    judged = claims.over_runs(rows)
    for i, c in enumerate(judged, 1):
        mark = {True: "**holds**", False: "**does not hold**", None: "not checked"}[c["verdict"]]
        L += [f"{i}. Experiment {c['experiment']}: {c['paper'].rstrip('.')}: {mark}. Test: {c['test']}. {c['evidence']}.", ""]
    L += [
        "## Does it swim like a fish?",
        "",
        "Each experiment's median (over its runs) of the real-fish measures, beside the range "
        "published for real fish and its source (pysim/results/realfish.py, the same table the "
        'notebook\'s results cell shows; docs/choices.md, "Real-fish ranges", says how each range '
        "was read from its source). Measured like the amplitudes: towards goal 0, from 1 s until it is "
        f"reached or the trial ends; L = {rows[0]['body_length']:g} m, the fish's length.",
        "",
        *_fishlike(rows, exps),
        "",
        *[f"- {r.name} ({r.source}): {r.note}." for r in realfish.RANGES],
        "",
    ]
    reactive = [r for r in every if r.get("water") == "reactive"]
    if reactive:
        rexps = sorted({r["experiment"] for r in reactive})
        L += [
            "## The reactive water (beyond the paper)",
            "",
            "The paper's water gives each body buoyancy and quadratic drag only, so thrust can only come "
            "from dragging bodies sideways. The reactive water (`--water reactive`, docs/reactive-water.md) "
            "adds the forces of the water each body accelerates (added mass) and the momentum shed at the "
            f"tail (Lighthill 1971). {_seeds_text(reactive, rexps).capitalize()} were evolved again in it "
            "and are compared here with the paper's water's runs of the same seeds (docs/results-why.md "
            "says what changed and why). Medians over the seeds with their "
            "bootstrap 95 % intervals; the real-fish ranges as in Does it swim like a fish?.",
            "",
            *_reactive(every, rexps),
            "",
        ]
        for e in rexps:
            L += [f"Experiment {e} in the reactive water, run by run:", "", *_per_run_reactive(every, e), ""]
    for e in exps:
        plan = _bodyplan(_by(rows, e))
        L += [
            f"## Experiment {e}" + (": the body plan (beyond the paper)" if plan else ""),
            "",
            DESCRIPTION[e],
            "",
            *(_plan_runs(rows, e) if plan else _per_run(rows, e)),
            "",
        ]
        if plan:
            L += [
                "Bodies are numbered 0 (head) to 5 (tail); a pair joining bodies a-c spans c − a joints "
                "(the paper's joints a + 1 to c). k is listed for the pairs that exist, in slot order.",
                "",
                *_plan_answers(rows, e),
                "",
            ]
        L += [
            "The claims' measures:",
            "",
            *_per_run_claims(rows, e),
            "",
            "The real-fish measures (see Does it swim like a fish?):",
            "",
            *_per_run_fish(rows, e),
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
        "- real-fish measures: Strouhal number St = f·A/U (f the tail's beat frequency from the spectrum of its "
        "lateral motion, A the tail amplitude, U the speed); A/L the tail amplitude per body length; stride "
        "U/(f·L), body lengths swum per tail beat; head / tail amplitude, the ratio of the two amplitudes.",
        *(
            [
                "- body plan (experiment 4, pysim/results/plans.py): the spring pairs the fish builds (its on-gene ≥ 0.5 "
                "and at least 1 cm long in the straight pose), each joining a front and a back body (0 head .. 5 "
                "tail) and spanning back − front joints; a random first population gives a pair's span as 1-5 "
                "joints with probabilities 0.36, 0.28, 0.20, 0.12, 0.04 (front body and span drawn uniformly, "
                "cut at the tail).",
                "- similarity of two plans: shared body pairs / body pairs in either (the multiset Jaccard index; "
                "slots ignored, as they are interchangeable); the runs' value is the mean over every two runs, "
                f"against that of two random first-population plans ({plans.chance_similarity():.2f}, "
                f"{plans.CHANCE_DRAWS} draws).",
                f"- several joints: a run's springs span several joints when more than half its pairs span "
                f"{plans.SEVERAL} or more; the conclusion holds when that is so in more than half the runs. "
                "Travelling wave: the joint-wave test of claim 3, in more than half the runs.",
            ]
            if any(_bodyplan(_by(rows, e)) for e in exps)
            else []
        ),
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
        "- run files: docs/runs/expE-seedS.json (pysim-run, docs/run-file-schema.md; version 2 with the body plan)"
        + ("; the reactive water's in docs/runs-reactive/expE-seedS.json" if reactive else "")
        + (f"; over 1 MB and kept out of git: {', '.join(large)}" if large else "; all under 1 MB, kept in git"),
        "- best genome of each experiment (of seeds 0-4, so the gallery's fish stay the same; docs/choices.md): "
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
