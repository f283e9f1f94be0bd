"""Particle swarm optimisation, SPEC §8 eqs. 8-9 (maximisation).

    v <- φw v + φ1 R1 (x_best_i - x) + φ2 R2 (x_global - x);  x <- x + v

R1, R2 diagonal with uniform [0, 1) entries, drawn afresh per particle and gene.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...arrays import ArrayLike, FloatArray, Json
from ...engine.genome import Layout
from ...spec import check_fields
from .base import Optimiser, Space, arr, clean_fitness, fnum, param, unarr, unfnum


@dataclass(frozen=True)
class PSOParams:
    """PSO's parameters (the swarm's size is the run's population: RunConfig)."""

    w: float = param(0.9, 0.0, 10.0, "paper", "φw, inertia (Table 2)")
    c1: float = param(2.0, 0.0, 10.0, "paper", "φ1, pull to the particle's own best (Table 2)")
    c2: float = param(2.0, 0.0, 10.0, "paper", "φ2, pull to the swarm's best (Table 2)")
    v_clamp: float = param(0.5, 0.0, 100.0, "choice", "|v| <= v_clamp x the gene's start range width")
    v_init: float = param(0.0, 0.0, 1.0, "choice", "initial |v| uniform up to v_init x the clamp; 0 = at rest")

    def __post_init__(self) -> None:
        check_fields(self)


class PSO(Optimiser):
    """Ask/tell PSO of `population` particles.  `init` (P, n) seeds the swarm instead;
    with `init_fitness` those positions are taken as already evaluated (personal bests),
    and the swarm moves at once."""

    name = "pso"
    phase = "PSO"
    params_class = PSOParams
    params: PSOParams

    def __init__(
        self,
        space: Space | Layout,
        params: object = None,
        rng: np.random.Generator | None = None,
        init: ArrayLike | None = None,
        init_fitness: ArrayLike | None = None,
        *,
        population: int | None = None,
    ) -> None:
        self._start(space, params, rng)
        sp = self.space
        self.vmax = self.params.v_clamp * (sp.start_hi - sp.start_lo)
        self.x = self._first_genomes(init, population)
        P = len(self.x)
        self.v = self.rng.uniform(-1, 1, size=self.x.shape) * self.params.v_init * self.vmax
        self.pbest_x = self.x.copy()
        self.pbest_f = np.full(P, -np.inf)
        self.gbest_x = self.x[0].copy()
        self.gbest_f = -np.inf
        self.best_x = self.gbest_x
        if init_fitness is not None:
            f = clean_fitness(init_fitness)
            self._track_best(self.x, f)
            self._record(f)
            self._move()

    def asked(self) -> FloatArray:
        return self.x

    def _tell(self, f: FloatArray) -> None:
        self._record(f)
        self._move()

    def _record(self, f: FloatArray) -> None:
        better = f > self.pbest_f
        self.pbest_x[better] = self.x[better]
        self.pbest_f[better] = f[better]
        g = int(np.argmax(self.pbest_f))
        if self.pbest_f[g] > self.gbest_f:
            self.gbest_f = float(self.pbest_f[g])
            self.gbest_x = self.pbest_x[g].copy()

    def _move(self) -> None:
        p, sp = self.params, self.space
        r1 = self.rng.random(self.x.shape)
        r2 = self.rng.random(self.x.shape)
        v = p.w * self.v + p.c1 * r1 * (self.pbest_x - self.x) + p.c2 * r2 * (self.gbest_x - self.x)
        self.v = np.clip(v, -self.vmax, self.vmax)
        self.x = np.clip(self.x + self.v, sp.lo, sp.hi)

    # -- plain-data state: the swarm's best is the best so far ------------------------
    def _fields(self) -> Json:
        return dict(
            x=arr(self.x),
            v=arr(self.v),
            pbest_x=arr(self.pbest_x),
            pbest_f=arr(self.pbest_f),
            gbest_x=arr(self.gbest_x),
            gbest_f=fnum(self.gbest_f),
        )

    def _load(self, state: Json) -> None:
        self.vmax = self.params.v_clamp * (self.space.start_hi - self.space.start_lo)
        self.x, self.v = unarr(state["x"]), unarr(state["v"])
        self.pbest_x, self.pbest_f = unarr(state["pbest_x"]), unarr(state["pbest_f"])
        self.gbest_x, self.gbest_f = unarr(state["gbest_x"]), unfnum(state["gbest_f"])
        self.best_x, self.best_f = self.gbest_x.copy(), self.gbest_f
