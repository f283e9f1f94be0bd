"""The teacher's guide's answers, measured by pysim: web/src/features/teacher/measured.json
and the lessons of docs/teaching.md (between its `<!-- lessons:start -->` markers).

Every number a lesson's answers quote is measured here, never written by hand:

- lesson "waves" (cells 2 and 3): the head's distance in the 5 s trial for the springs
  cell's travelling wave at its defaults, at other frequencies and phase lags, and with
  the water off (the same requests the page sends: pysim.api.simulate);
- lesson "search" (cell 5): the optimiser shoot-out (PSO, GA, hybrid) at a small budget
  from one seed, and the gallery's genomes (public/genomes), the best of 50 × 500 runs;
- lesson "fitness" (cells 6 and 9): the gallery genomes' fitness per goal and reach
  times, their score under the Python cell's starter fitness (speed only), and what an
  evolution with that fitness reaches on the paper's fitness.

    python scripts/lesson_numbers.py            # rewrite the JSON and the doc's lessons
    python scripts/lesson_numbers.py --check    # exit 1 if either differs from a fresh run

The lesson texts are the catalogue's (web/locales/en.json, section "teacher"); the doc's
lessons are that text with the numbers filled in, as the page's "For teachers" guide shows
them (web/src/features/teacher/). tests/python/test_lesson_numbers.py runs --check.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path
from typing import Any
from urllib.parse import urlencode

import numpy as np

from pysim.api.simulate import simulate
from pysim.engine import genome
from pysim.evolution.run import Run, RunConfig
from pysim.results import analysis, files
from pysim.usercode.fitness import CustomFitness

ROOT = Path(__file__).resolve().parents[1]
GALLERY = ROOT / "public" / "genomes"
TEACHER = ROOT / "web" / "src" / "features" / "teacher"
JSON_PATH = TEACHER / "measured.json"
LESSONS_PATH = TEACHER / "lessons.json"
EN = ROOT / "web" / "locales" / "en.json"
DOC = ROOT / "docs" / "teaching.md"
START, END = "<!-- lessons:start (generated: python scripts/lesson_numbers.py) -->", "<!-- lessons:end -->"
STARTER = ROOT / "pysim" / "usercode" / "starters" / "fitness.py"

# the lessons' small evolutions: one budget, one seed (the evolution cell's defaults
# otherwise: experiment 1, the network only)
SHOOT_OUT = {"experiment": 1, "population": 10, "iterations": 20, "seed": 0}
OPTIMISERS = ("pso", "ga", "hybrid")
# the springs cell's wave variants a lesson asks about (frequency Hz, phase lag rad)
WAVES = {"slow": {"frequency": 1.5}, "fast": {"frequency": 6.0}, "inPhase": {"phaseLag": 0.0}, "backwards": {"phaseLag": -1.0}}


def r(x: float | None, digits: int = 2) -> float | None:
    """A measured value as shown (rounded once, here: the page and the doc show this)."""
    return None if x is None else round(float(x), digits)


def head_distance(t: dict[str, Any]) -> float:
    """How far the head moved along x in the trial (the springs and water cells' line)."""
    head = np.asarray(t["head"]).reshape(-1, 2)
    return float(head[-1, 0] - head[0, 0])


def wave(drive: dict[str, float] | None = None, params: dict[str, float] | None = None) -> float:
    t = simulate({"source": {"kind": "drive", "drive": {"kind": "wave", **(drive or {})}}, "params": params or {}})
    return head_distance(t)


def waves() -> dict[str, float | None]:
    out = {"waveDefault": r(wave()), "waveWaterOff": r(wave(params={"water": 0}))}
    for name, d in WAVES.items():
        out[f"wave{name[0].upper()}{name[1:]}"] = r(wave(d))
    return out


def evolve(optimizer: str, fitness_code: str | None = None) -> Run:
    s = SHOOT_OUT
    cfg = RunConfig(s["experiment"], None, optimizer, s["population"], s["iterations"], s["seed"], fitness_code=fitness_code)
    run = Run(cfg)
    for _ in run:
        pass
    return run


def paper_fitness(run: Run) -> float:
    """The paper's fitness (SPEC §9) of a run's best genome, re-simulated."""
    g = {"groups": list(run.layout.groups), "values": np.asarray(run.best_genome), "model_params": {}, "fitness": None}
    return float(analysis.analyse(g)["fitness"])


def search() -> dict[str, float | None]:
    out: dict[str, float | None] = {}
    for opt in OPTIMISERS:
        run = evolve(opt)
        out[f"shoot_{opt}"] = r(run.best_fitness / 1e9, 3)
        if opt == "hybrid":
            out["shoot_hybridGa"] = float(sum(p == "ga" for p in run.history["phase"]))
    speedy = evolve("hybrid", STARTER.read_text())
    out["speedOnlyPaper"] = r(paper_fitness(speedy) / 1e9, 3)
    return out


def gallery() -> dict[str, float | None]:
    out: dict[str, float | None] = {}
    starter = CustomFitness(STARTER.read_text())
    for e in (1, 2, 3):
        g = files.load_genome(GALLERY / f"exp{e}.json")
        rep = analysis.replay(g)
        m = analysis.analyse(g, rep)
        p = f"exp{e}_"
        out[p + "fitness"] = r(m["fitness"] / 1e9, 2)
        for i, f in enumerate(m["per_goal"]):
            out[f"{p}goal{i}"] = r(f, 0)
        for i, t in enumerate(m["reach_time"]):
            out[f"{p}reach{i}"] = r(t, 2)
        out[p + "reached"] = float(sum(t is not None for t in m["reach_time"]))
        out[p + "speed"] = r(m["speed"], 2)
        out[p + "frequency"] = r(m["frequency"], 1)
        out[p + "phaseLag"] = r(m["phase_lag"], 2)
        out[p + "ratio"] = r(m["amplitude_ratio"], 2)
        out[p + "genes"] = float(genome.layout(g["groups"]).n)
        if m["k"] is not None:
            out[p + "kMin"] = r(min(m["k"]), -2)
        speed = starter.score_rollout(rep.model, rep.fish, rep.rollout, np.asarray(rep.goals))
        out[p + "speedOnly"] = r(float(np.prod(speed)), 1)
    return out


def measure() -> dict[str, Any]:
    values = {**waves(), **search(), **gallery()}
    return {
        "generated": "python scripts/lesson_numbers.py (pysim on public/genomes; do not edit)",
        "shootOut": SHOOT_OUT,
        "values": values,
    }


# -- the doc -------------------------------------------------------------------------------


def shown(v: float | None) -> str:
    """A number as the page's English shows it (Intl en-US: thousands grouped, up to 3 decimals)."""
    if v is None:
        return "not reached"
    if float(v).is_integer():
        return f"{int(v):,}"
    return f"{v:,.3f}".rstrip("0").rstrip(".")


def fill(text: str, values: dict[str, float | None]) -> str:
    return re.sub(r"\{\{(\w+)\}\}", lambda m: shown(values[m.group(1)]), text)


def link(cfg: dict[str, Any], lang: str) -> str:
    """A lesson's query string, in the URL schema's order and format (web/src/url/state.ts formatState)."""
    q: list[tuple[str, str]] = []
    if cfg.get("hide"):
        q.append(("hide", ",".join(cfg["hide"])))
    for flag, default in (("prose", True), ("controls", True), ("large", False)):
        if flag in cfg and cfg[flag] != default:
            q.append((flag, "1" if cfg[flag] else "0"))
    q.append(("lang", lang))
    if cfg.get("lock"):
        q.append(("lock", ",".join(cfg["lock"])))
    return "?" + urlencode(q, safe=",")  # commas kept, as the page writes them (teacher/guide.ts)


def lessons_md(measured: dict[str, Any]) -> str:
    cat = json.loads(EN.read_text(encoding="utf-8"))["teacher"]
    lessons = json.loads(LESSONS_PATH.read_text(encoding="utf-8"))
    values = measured["values"]
    out = [
        f"*{fill(cat['intro'], values)}*",
        "",
        f"{cat['measuredNote']} `{JSON_PATH.relative_to(ROOT)}`.",
    ]
    for n, cfg in enumerate(lessons, 1):
        lesson = cat["lessons"][cfg["id"]]
        out += [
            "",
            f"### {cat['lessonHeading'].replace('{{n}}', str(n))}: {lesson['title']}",
            "",
            f"{lesson['goal']} ({cat['duration']})",
            "",
            f"**{cat['linkLabel']}**: [`{link(cfg, 'en')}`]({link(cfg, 'en')}) "
            f"({cat['linkJa']}: [`{link(cfg, 'ja')}`]({link(cfg, 'ja')}))",
            "",
            f"**{cat['stepsHeading']}**",
            "",
        ]
        out += [f"{i}. {fill(s, values)}" for i, s in enumerate(lesson["steps"].values(), 1)]
        out += ["", f"**{cat['questionsHeading']}**", ""]
        out += [f"{i}. {fill(s, values)}" for i, s in enumerate(lesson["questions"].values(), 1)]
        out += ["", f"**{cat['answersHeading']}**", ""]
        out += [f"{i}. {fill(s, values)}" for i, s in enumerate(lesson["answers"].values(), 1)]
    return "\n".join(out)


def with_lessons(doc: str, section: str) -> str:
    block = f"{START}\n{section}\n{END}"
    if START in doc:
        head, rest = doc.split(START, 1)
        return head + block + rest.split(END, 1)[1]
    return doc.rstrip("\n") + "\n\n" + block + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("--check", action="store_true", help="compare with the files; write nothing")
    a = ap.parse_args(argv)
    measured = measure()
    text = json.dumps(measured, indent=2, ensure_ascii=False) + "\n"
    doc = with_lessons(DOC.read_text(encoding="utf-8"), lessons_md(measured))
    if a.check:
        stale = [str(p.relative_to(ROOT)) for p, t in ((JSON_PATH, text), (DOC, doc)) if p.read_text(encoding="utf-8") != t]
        if stale:
            print(f"stale: {', '.join(stale)}; run python scripts/lesson_numbers.py", file=sys.stderr)
            return 1
        return 0
    JSON_PATH.write_text(text, encoding="utf-8")
    DOC.write_text(doc, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
