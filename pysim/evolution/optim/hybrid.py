"""PSO/GA hybrid of SPEC §8.

Start with PSO.  Stall = neither the population's best nor its mean fitness has
improved on the best values seen in the current phase for `patience` iterations.
On a PSO stall the GA takes over with the particles' personal bests as its population
(their fitness is known, so the GA breeds its first generation at once).  On a GA stall
PSO takes over with a swarm of individuals drawn at random (with replacement) from the
GA's elites, each its own personal best.  Repeat until the run's last iteration.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .base import Optimiser, arr, check_names, check_range, fnum, param, params_from, unarr, unfnum
from ...errors import FieldError
from .ga import GA, GAParams
from .pso import PSO, PSOParams


@dataclass(frozen=True)
class HybridParams:
    population: int = param(50, "paper", "population size (Table 2; overrides pso/ga population)")
    patience: int = param(10, "choice", "stall length in iterations")
    min_improvement: float = param(0.0, "choice", "an improvement must exceed this (0: any)")
    pso: PSOParams = field(default_factory=PSOParams)
    ga: GAParams = field(default_factory=GAParams)

    def __post_init__(self):
        check_range(self, "population", 2, 100000, integer=True)
        check_range(self, "patience", 1, 100000, integer=True)
        check_range(self, "min_improvement", 0.0, float("inf"))
        # frozen: set the nested populations to ours
        pso = self.pso if isinstance(self.pso, PSOParams) else PSOParams(**self.pso)
        ga = self.ga if isinstance(self.ga, GAParams) else GAParams(**self.ga)
        object.__setattr__(self, "pso", _with(pso, population=self.population))
        object.__setattr__(self, "ga", _with(ga, population=self.population))


def _with(p, **kw):
    return dataclasses.replace(p, **kw)


def hybrid_params(d) -> HybridParams:
    """HybridParams from a dict whose "pso" and "ga" entries may be dicts themselves
    (a population given there is ignored: the hybrid's own population rules)."""
    if d is None or isinstance(d, HybridParams):
        return params_from(HybridParams, d)
    d = dict(d)
    check_names(HybridParams, d)
    for key, cls in (("pso", PSOParams), ("ga", GAParams)):
        if key not in d or isinstance(d[key], cls):
            continue
        if not isinstance(d[key], dict):
            raise FieldError(key, f"an object of {cls.__name__} fields", d[key])
        try:
            d[key] = params_from(cls, {k: v for k, v in d[key].items() if k != "population"})
        except FieldError as e:  # name the nested field: "pso.w"
            raise FieldError(f"{key}.{e.field}", e.allowed, e.got) from None
    return HybridParams(**d)


class Hybrid(Optimiser):
    name = "hybrid"

    def __init__(self, space, params=None, rng=None):
        self._start(space, params, rng)
        self.inner = PSO(self.space, self.params.pso, self.rng)
        self.stall = 0
        self.ref_best = self.ref_mean = -np.inf
        self.best_x = self.inner.x[0].copy()
        self.switches = []  # [iteration after which we switched, from phase, to phase]

    @classmethod
    def _params(cls, d):
        return hybrid_params(d)

    @property
    def phase(self) -> str:  # type: ignore[override]
        return self.inner.phase

    def asked(self) -> np.ndarray:
        return self.inner.asked()

    def _tell(self, f) -> None:
        fin = f[np.isfinite(f)]
        best = float(fin.max()) if fin.size else -np.inf
        mean = float(fin.mean()) if fin.size else -np.inf
        self.inner.tell(f)
        tol = self.params.min_improvement
        improved = best > self.ref_best + tol or mean > self.ref_mean + tol
        self.ref_best, self.ref_mean = max(self.ref_best, best), max(self.ref_mean, mean)
        self.stall = 0 if improved else self.stall + 1

    def tell(self, fitness) -> None:
        super().tell(fitness)
        if self.stall >= self.params.patience:
            self.switch()

    def switch(self) -> None:
        """Hand over to the other optimiser, building its population as SPEC §8 says."""
        old = self.inner
        if isinstance(old, PSO):
            self.inner = GA(self.space, self.params.ga, self.rng, init=old.pbest_x, init_fitness=old.pbest_f)
        else:
            idx = self.rng.integers(len(old.elite_x), size=self.params.population)
            self.inner = PSO(self.space, self.params.pso, self.rng, init=old.elite_x[idx], init_fitness=old.elite_f[idx])
        self.switches.append([self.iteration, old.phase, self.inner.phase])
        self.stall = 0
        self.ref_best = self.ref_mean = -np.inf

    # -- plain-data state -------------------------------------------------------------
    def _fields(self) -> dict:
        return dict(
            stall=self.stall,
            ref_best=fnum(self.ref_best),
            ref_mean=fnum(self.ref_mean),
            best_x=arr(self.best_x),
            best_f=fnum(self.best_f),
            switches=[list(s) for s in self.switches],
            inner=self.inner.state_dict(include_rng=False),
        )

    def _load(self, state) -> None:
        self.stall = int(state["stall"])
        self.ref_best, self.ref_mean = unfnum(state["ref_best"]), unfnum(state["ref_mean"])
        self.best_x, self.best_f = unarr(state["best_x"]), unfnum(state["best_f"])
        self.switches = [list(s) for s in state["switches"]]
        inner_cls = {"pso": PSO, "ga": GA}[state["inner"]["name"]]
        self.inner = inner_cls.from_state(self.space, state["inner"], rng=self.rng)
