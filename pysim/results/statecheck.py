"""The optimiser state of a run file ("optimizer_state"), checked field by field before
pysim.evolution.optim rebuilds the optimiser from it (docs/run-file-schema.md).

The state is what `state_dict()` of pysim.evolution.optim.PSO, GA or Hybrid wrote: its name,
params and iteration, the population arrays, the best so far and (at the top level)
numpy's PCG64 state. Every array has the run's population and genome length, every
position lies inside the gene bounds, every velocity inside the clamp, every fitness is
a finite number or null, every integer is bounded, and the state agrees with the run's
configuration (same optimiser, same parameters, same iteration). A file that passes
resumes without an exception.
"""

from __future__ import annotations

from . import filecheck as fc
from ..errors import short_repr
from .filecheck import FileFormatError
from ..evolution.optim import make_params
from ..evolution.optim.base import params_dict

PHASE_OF = {"pso": "PSO", "ga": "GA"}
U128 = 2**128 - 1
RNG_FIELDS = ("bit_generator", "state", "has_uint32", "uinteger")
COMMON = ("name", "params", "iteration")
FIELDS = {
    "pso": COMMON + ("x", "v", "pbest_x", "pbest_f", "gbest_x", "gbest_f"),
    "ga": COMMON + ("x", "elite_x", "elite_f", "best_x", "best_f"),
    "hybrid": COMMON + ("stall", "ref_best", "ref_mean", "best_x", "best_f", "switches", "inner"),
}


def rng(v, where) -> None:
    """numpy's PCG64 state (pysim.evolution.optim.base.rng_state): 128-bit state and odd increment."""
    fc.fields(v, RNG_FIELDS, where)
    fc.string(v["bit_generator"], f"{where}bit_generator", ("PCG64",))
    s = fc.fields(v["state"], ("state", "inc"), f"{where}state.")
    fc.big_integer(s["state"], f"{where}state.state", 0, U128)
    inc = fc.big_integer(s["inc"], f"{where}state.inc", 0, U128)
    if inc % 2 == 0:
        raise FileFormatError(f"{where}state.inc", "an odd integer (PCG64's increment)", inc)
    fc.integer(v["has_uint32"], f"{where}has_uint32", 0, 1)
    fc.integer(v["uinteger"], f"{where}uinteger", 0, 2**32 - 1)


def optimizer_state(st, cfg, iteration: int, where: str = "optimizer_state.") -> None:
    """Check a run file's optimizer_state against its RunConfig `cfg` and iteration."""
    _state(st, cfg.optimizer, cfg.opt_params(), cfg.layout, cfg.population, iteration, where, top=True)


def _state(st, name, params, lay, P, it, where, top):
    if not isinstance(st, dict):
        raise FileFormatError(fc.root(where), f"the state of optimiser {name!r}", st)
    source = "config.optimizer" if top else "the last of optimizer_state.switches"
    if st.get("name") != name:
        raise FileFormatError(
            f"{where}name",
            f"{name!r} ({source})",
            st.get("name"),
            message=f"{where}name = {short_repr(st.get('name'))}; expected {name!r} ({source})",
        )
    fc.fields(st, FIELDS[name] + (("rng",) if top else ()), where)
    given = fc.wrapped(
        f"{where}params.",
        f"{where}params",
        f"the parameters of {name!r}",
        make_params,
        name,
        fc.plain_numbers(st["params"], f"{where}params."),
    )
    if given != params:
        raise FileFormatError(
            f"{where}params", f"the parameters in config.optimizer_params ({params_dict(params)})", st["params"]
        )
    if top:
        fc.integer(st["iteration"], f"{where}iteration", it, it)
        rng(st["rng"], f"{where}rng.")
    else:
        fc.integer(st["iteration"], f"{where}iteration", 0, it)
    if name == "pso":
        vmax = params.v_clamp * (lay.start_hi - lay.start_lo)
        for key in ("x", "pbest_x"):
            fc.matrix(st[key], f"{where}{key}", P, lay.lo, lay.hi)
        fc.matrix(st["v"], f"{where}v", P, -vmax, vmax)
        fc.numbers(st["pbest_f"], f"{where}pbest_f", P, null=True)
        _genome(st["gbest_x"], f"{where}gbest_x", lay)
        fc.number_or_null(st["gbest_f"], f"{where}gbest_f")
    elif name == "ga":
        fc.matrix(st["x"], f"{where}x", P, lay.lo, lay.hi)
        # a GA of its own has no elites before its first generation; one inside the
        # hybrid is born bred (SPEC §8: the swarm's personal bests are its parents)
        ne = 0 if top and st["iteration"] == 0 else params.n_elite(P)
        fc.matrix(st["elite_x"], f"{where}elite_x", ne, lay.lo, lay.hi)
        fc.numbers(st["elite_f"], f"{where}elite_f", ne, null=True)
        _genome(st["best_x"], f"{where}best_x", lay)
        fc.number_or_null(st["best_f"], f"{where}best_f")
    else:
        fc.integer(st["stall"], f"{where}stall", 0, params.patience - 1)
        for key in ("ref_best", "ref_mean", "best_f"):
            fc.number_or_null(st[key], f"{where}{key}")
        _genome(st["best_x"], f"{where}best_x", lay)
        inner = _switches(st["switches"], f"{where}switches", it)
        _state(st["inner"], inner, getattr(params, inner), lay, P, it, f"{where}inner.", top=False)


def _genome(v, field, lay) -> None:
    fc.genes(v, field, lay.lo, lay.hi)


def _switches(v, field, it) -> str:
    """The hybrid's phase changes [[iteration, from, to], ...]; returns the optimiser now
    running ("pso" first, then alternating)."""
    fc.listed(v, field, None, "[iteration, from phase, to phase] entries")
    if len(v) > it:
        raise FileFormatError(field, f"at most {it} switches (one per iteration done)", f"a list of {len(v)}")
    now, last = "pso", 0
    for i, s in enumerate(v):
        fc.listed(s, f"{field}[{i}]", 3, "entries: iteration, from phase, to phase")
        last = fc.integer(s[0], f"{field}[{i}][0]", last + 1, it)  # at most one per iteration
        after = "ga" if now == "pso" else "pso"
        fc.string(s[1], f"{field}[{i}][1]", (PHASE_OF[now],))
        fc.string(s[2], f"{field}[{i}][2]", (PHASE_OF[after],))
        now = after
    return now
