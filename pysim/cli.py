"""`python -m pysim ...`: the engine from the command line.

    python -m pysim model                       the model table and every parameter
    python -m pysim simulate --wave 1,4,1       a trajectory as JSON (docs/trajectory-schema.md)
    python -m pysim bench                       fish-steps per second and numpy calls per step
    python -m pysim bench --floor               what bounds that speed (pysim/floor.py)
    python -m pysim evolve / replay             see pysim/cli_evolve.py
    python -m pysim figures                     see pysim/cli_figures.py (needs matplotlib)

Each subcommand sets `func(args) -> exit status`. Wrong arguments or files print one
line naming the field and its allowed range and exit with status 2, no traceback.
"""
from __future__ import annotations

import argparse
import importlib
import json
import math
import sys

import numpy as np

from . import __version__
from .allocator import keep_freed_memory

EXIT_USAGE = 2


class UsageError(ValueError):
    """A wrong argument or input file; the message names the field and allowed range."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse's own errors: one line, status 2
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m pysim", description=__doc__.split("\n\n")[0])
    parser.add_argument("--version", action="version", version=f"pysim {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("model", help="the model table (masses, inertias, areas, l0) and the parameters")
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    _add_env(p)
    p.set_defaults(func=cmd_model)

    p = sub.add_parser("simulate", help="simulate one fish into a trajectory JSON")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--genome", metavar="FILE", help="a genome file or a run file (its best genome)")
    src.add_argument("--z", metavar="C", help="constant z for every pair: C or C0,C1,C2 in [-1, 1]")
    src.add_argument("--wave", metavar="AMP,FREQ,PHASE_LAG",
                     help="travelling wave z_j = AMP sin(2π FREQ t − j PHASE_LAG); default 1,4,1")
    src.add_argument("--z-table", metavar="FILE", help="JSON list of [z0, z1, z2] rows, one per step")
    p.add_argument("--goal", type=int, default=0, help="goal 0 ahead, 1 left, 2 behind, 3 right (default 0)")
    p.add_argument("--out", default="-", help="output file (default: standard output)")
    _add_env(p)
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("bench", help="fish-steps per second and numpy calls per control step")
    p.add_argument("--batches", default="1,50,200,1000", help="batch sizes (default 1,50,200,1000)")
    p.add_argument("--timing-steps", type=int, default=60, help="control steps per timing (default 60)")
    p.add_argument("--repeat", type=int, default=5, help="timings per batch; the median is shown (default 5)")
    p.add_argument("--no-iteration", action="store_true",
                   help="skip timing a paper-scale evolution iteration against its batch alone")
    p.add_argument("--floor", action="store_true",
                   help="instead: time the unavoidable pieces of a sub-step against a throughput target")
    p.add_argument("--target", type=float, default=300000.0,
                   help="with --floor: fish-steps/s at batch 200 (default 300000)")
    p.add_argument("--json", action="store_true")
    _add_env(p)
    p.set_defaults(func=cmd_bench)

    for name in ("cli_evolve", "cli_figures"):   # subcommands that live in their own modules
        try:
            mod = importlib.import_module(f"{__package__}.{name}")
        except ModuleNotFoundError as e:
            if e.name != f"{__package__}.{name}":
                raise
            continue
        mod.add_commands(sub)
    return parser


def _add_env(p):
    g = p.add_argument_group("environment (see `python -m pysim model` for every parameter)")
    g.add_argument("--no-water", action="store_true", help="drag off")
    g.add_argument("--density", type=float, help="fish density, kg/m^3 (water: 1000)")
    g.add_argument("--k", type=float, help="spring stiffness, N/m")
    g.add_argument("--b", type=float, help="spring viscosity, N s/m")
    g.add_argument("--substeps", type=float, help="integrator sub-steps per control step")
    g.add_argument("--steps", dest="trial_steps", type=float, help="control steps per trial (60 per s)")
    g.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="any model parameter, repeatable")


def env_params(a) -> dict:
    """Model parameter overrides from the environment flags (checked by build_model)."""
    out = {}
    for item in a.param:
        name, eq, value = item.partition("=")
        if not eq:
            raise UsageError(f"--param: expected NAME=VALUE, got {item!r}")
        out[name.strip()] = value.strip()
    for flag, name in (("density", "fish_density"), ("k", "k"), ("b", "b"),
                       ("substeps", "substeps"), ("trial_steps", "steps")):
        v = getattr(a, flag, None)
        if v is not None:
            out[name] = v
    if getattr(a, "no_water", False):
        out["water"] = 0
    return out


def _model(a):
    from .model import build_model
    from .params import ParamError
    try:
        return build_model(env_params(a))
    except ParamError as e:
        raise UsageError(str(e)) from None


# ---------------------------------------------------------------- model

def cmd_model(a) -> int:
    from .fish import make_fish
    from .model import describe_model
    from .params import PARAMS
    m = _model(a)
    desc = describe_model(m)
    fish = make_fish(m, 1)
    desc["spring_rest_length_l0"] = fish.l0[0, :3].tolist()
    desc["params"] = [dict(name=p.name, value=m.params[p.name], unit=p.unit, range=[p.lo, p.hi],
                           source=p.source, doc=p.doc) for p in PARAMS.values()]
    if a.json:
        print(json.dumps(desc, indent=1))
        return 0
    print("Bodies (SPEC §2, Table 1; rectangular linear taper; density "
          f"{m.params['fish_density']:g} kg/m^3)")
    print(f"{'body':8} {'L m':>5} {'mass kg':>8} {'I kg m2':>8} {'c.o.m. m':>8} {'axial m2':>8} "
          f"{'side m2':>8} {'top m2':>7}")
    for b in desc["bodies"]:
        print(f"{b['name']:8} {b['length']:5.2f} {b['mass']:8.2f} {b['inertia']:8.3f} "
              f"{b['com_from_front']:8.3f} {b['axial_area']:8.3f} {b['side_area']:8.3f} {b['top_area']:7.3f}")
    print(f"total mass {desc['total_mass']:.1f} kg, length {desc['total_length']:.2f} m, frontal area "
          f"{desc['frontal_area']:.2f} m^2, head tip {desc['head_tip_ahead_of_com']:.3f} m ahead of the "
          "centre of mass")
    print("Springs (pair j joins body j+1 to body j+4; left and right mirror each other): rest length l0 "
          + ", ".join(f"pair {j}: {l:.3f} m" for j, l in enumerate(desc["spring_rest_length_l0"])))
    print("\nParameters (paper: a number of the paper; choice: ours, SPEC.md says why)")
    print(f"{'name':22} {'value':>10} {'unit':10} {'range':>20}  source  meaning")
    for p in desc["params"]:
        rng = f"[{p['range'][0]:g}, {p['range'][1]:g}]"
        print(f"{p['name']:22} {p['value']:>10.6g} {p['unit']:10} {rng:>20}  {p['source']:6}  {p['doc']}")
    return 0


# ---------------------------------------------------------------- simulate

def _numbers(text, flag, n_allowed, lo, hi, names):
    try:
        vals = [float(x) for x in text.split(",")]
    except ValueError:
        raise UsageError(f"{flag}: expected {' or '.join(map(str, n_allowed))} comma-separated numbers, "
                         f"got {text!r}") from None
    if len(vals) not in n_allowed:
        raise UsageError(f"{flag}: expected {' or '.join(map(str, n_allowed))} numbers, got {len(vals)}")
    for v, name, (a, b) in zip(vals, names, zip(lo, hi)):
        if not (math.isfinite(v) and a <= v <= b):
            raise UsageError(f"{flag}: {name} = {v:g} is out of range; allowed [{a:g}, {b:g}]")
    return vals


def drive_from_args(a):
    """The controller a simulate command asks for (a drive or a genome's network)."""
    from .drives import Constant, Table, Wave
    if a.z is not None:
        v = _numbers(a.z, "--z", (1, 3), [-1] * 3, [1] * 3, ["z0", "z1", "z2"])
        return Constant(np.array(v * 3 if len(v) == 1 else v)[:3]), "constant"
    if a.z_table is not None:
        return Table(load_z_table(a.z_table)), "table"
    text = a.wave or "1,4,1"
    amp, freq, lag = _numbers(text, "--wave", (3,), [0, 0, -2 * math.pi], [1, 30, 2 * math.pi],
                              ["AMP", "FREQ (Hz)", "PHASE_LAG (rad)"])
    return Wave(amp, freq, lag), "wave"


def load_z_table(path) -> np.ndarray:
    try:
        with open(path) as fh:
            rows = json.load(fh)
    except OSError as e:
        raise UsageError(f"--z-table: cannot read {path}: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise UsageError(f"--z-table: {path} is not JSON ({e.msg} at line {e.lineno})") from None
    try:
        z = np.asarray(rows, dtype=float)
    except (TypeError, ValueError):
        raise UsageError(f"--z-table: {path}: expected a list of [z0, z1, z2] rows of numbers") from None
    if z.ndim != 2 or z.shape[1] != 3 or len(z) == 0:
        raise UsageError(f"--z-table: {path}: expected a list of [z0, z1, z2] rows, got shape {z.shape}")
    bad = ~(np.isfinite(z) & (np.abs(z) <= 1))
    if bad.any():
        r, c = map(int, np.argwhere(bad)[0])
        raise UsageError(f"--z-table: {path}: row {r} z{c} = {float(z[r, c])!r} is out of range; allowed [-1, 1]")
    return z


def cmd_simulate(a) -> int:
    from . import trajectory
    from .fish import make_fish
    from .rollout import controller_from_decoded, fish_from_decoded, simulate
    if a.goal not in range(4):
        raise UsageError(f"--goal: {a.goal} is out of range; allowed 0, 1, 2, 3")
    if a.genome is not None:
        from . import genome
        from .files import FileFormatError, load_genome
        from .model import build_model
        try:
            g = load_genome(a.genome)
        except FileFormatError as e:
            raise UsageError(f"--genome: {e}") from None
        try:
            model = build_model({**g["model_params"], **env_params(a)})
        except ValueError as e:
            raise UsageError(str(e)) from None
        decoded = genome.decode(genome.layout(g["groups"]), g["values"][None],
                                genome.defaults_from_params(model.params))
        fish, ctrl = fish_from_decoded(model, decoded), controller_from_decoded(decoded)
        meta = dict(source="genome", file=a.genome, groups=list(g["groups"]))
    else:
        model = _model(a)
        fish = make_fish(model, 1)
        ctrl, kind = drive_from_args(a)
        meta = dict(source="drive", drive=kind, **{k: getattr(ctrl, k) for k in ("amplitude", "frequency", "phase_lag")
                                                  if hasattr(ctrl, k)})
    r = simulate(model, fish, ctrl, a.goal, record=True)
    meta.update(goal=a.goal, params=model.params)
    text = json.dumps(trajectory.to_json(model, fish, r, 0, meta), allow_nan=False)
    if a.out == "-":
        sys.stdout.write(text + "\n")
    else:
        with open(a.out, "w") as fh:
            fh.write(text)
        print(f"simulate: fitness {r.fitness[0]:.6g}, diverged {bool(r.bad[0])}; wrote {a.out}", file=sys.stderr)
    return 0


# ---------------------------------------------------------------- bench

def cmd_bench(a) -> int:
    from .bench import format_report, run_bench
    batches = _numbers(a.batches, "--batches", range(1, 20), [1] * 20, [100000] * 20, ["batch"] * 20)
    if not 1 <= a.timing_steps <= 100000:
        raise UsageError(f"--timing-steps: {a.timing_steps} is out of range; allowed [1, 100000]")
    if not 1 <= a.repeat <= 1000:
        raise UsageError(f"--repeat: {a.repeat} is out of range; allowed [1, 1000]")
    if a.floor:
        from . import floor
        if not 1000.0 <= a.target <= 1.0e8:
            raise UsageError(f"--target: {a.target:g} is out of range; allowed [1000, 1e+08]")
        f = floor.measure(_model(a), target=a.target)
        print(json.dumps(f, indent=1) if a.json else floor.format_report(f))
        return 0
    report = run_bench(_model(a), [int(b) for b in batches], a.timing_steps, a.repeat, not a.no_iteration)
    print(json.dumps(report, indent=1) if a.json else format_report(report))
    return 0


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    keep_freed_memory()
    try:
        return int(args.func(args) or 0)
    except UsageError as e:
        print(f"pysim {args.command}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
