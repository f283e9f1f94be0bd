"""Genetic algorithm of SPEC §8 (Table 2), maximisation.

One generation: sort by fitness; keep the best elite_frac unchanged (elitist
selection); fill the rest with children, two per pair of parents drawn at random from
the elites (two distinct ones).  With crossover_prob per pair the children are crossed,
else they are copies: genes in whole blocks (the network's neurons: input weights, θ
and gain together) are swapped block by block with probability ½ (uniform crossover),
the other genes get BLX-α (each child gene uniform in [min − α d, max + α d], d = |p1 − p2|).
Then each child gene is, with mutation_prob, replaced by a uniform draw from the gene's
mutation range; children are clipped to the bounds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...arrays import ArrayLike, FloatArray, IntArray, Json
from ...engine.genome import Layout
from ...spec import check_fields
from .base import Optimiser, Space, arr, clean_fitness, fnum, param, unarr, unfnum


@dataclass(frozen=True)
class GAParams:
    """The GA's parameters (its population is the run's: RunConfig)."""

    elite_frac: float = param(0.2, 0.0, 1.0, "paper", "fraction kept unchanged (Table 2)")
    crossover_prob: float = param(
        0.6, 0.0, 1.0, "paper", "crossover rate per parent pair (the paper's rate; per pair is our reading)"
    )
    mutation_prob: float = param(0.05, 0.0, 1.0, "paper", "mutation rate per gene (Table 2)")
    blx_alpha: float = param(0.5, 0.0, 10.0, "choice", "BLX-α widening")

    def __post_init__(self) -> None:
        check_fields(self)

    def n_elite(self, P: int) -> int:
        return int(min(P, max(2, round(self.elite_frac * P))))


class GA(Optimiser):
    """Ask/tell GA of `population` genomes.  `init` (P, n) is the first population instead;
    with `init_fitness` it is taken as evaluated and the first generation is bred at once."""

    name = "ga"
    phase = "GA"
    params_class = GAParams
    params: GAParams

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
        self.x = self._first_genomes(init, population)
        self.elite_x = self.x[:0].copy()
        self.elite_f = np.zeros(0)
        self.best_x = self.x[0].copy()
        if init_fitness is not None:
            f = clean_fitness(init_fitness)
            self._track_best(self.x, f)
            self._breed(f)

    def asked(self) -> FloatArray:
        return self.x

    def _tell(self, f: FloatArray) -> None:
        self._breed(f)

    @property
    def _gene_block(self) -> IntArray:
        gb: IntArray = np.zeros(self.space.n, int)
        for i, (a, b) in enumerate(self.space.blocks):
            gb[a:b] = i
        return gb

    def _breed(self, fitness: FloatArray) -> None:
        """The next generation from the population's (clean) fitness."""
        p, sp, rng = self.params, self.space, self.rng
        f = fitness
        P = len(self.x)
        order = np.argsort(-f, kind="stable")
        ne = p.n_elite(P)
        self.elite_x, self.elite_f = self.x[order[:ne]].copy(), f[order[:ne]].copy()
        n_child = P - ne
        pairs = (n_child + 1) // 2
        # two distinct elites per pair
        a = rng.integers(ne, size=pairs)
        b = (a + 1 + rng.integers(ne - 1, size=pairs)) % ne
        p1, p2 = self.elite_x[a], self.elite_x[b]
        cross = rng.random(pairs) < p.crossover_prob
        # uniform crossover over whole blocks
        swap = (rng.random((pairs, len(sp.blocks))) < 0.5)[:, self._gene_block]
        swap &= sp.block_mask[None, :] & cross[:, None]
        c1 = np.where(swap, p2, p1)
        c2 = np.where(swap, p1, p2)
        # BLX-α for the other genes
        lo, hi = np.minimum(p1, p2), np.maximum(p1, p2)
        d = hi - lo
        u1 = rng.uniform(lo - p.blx_alpha * d, hi + p.blx_alpha * d)
        u2 = rng.uniform(lo - p.blx_alpha * d, hi + p.blx_alpha * d)
        blx = (~sp.block_mask)[None, :] & cross[:, None]
        c1 = np.where(blx, u1, c1)
        c2 = np.where(blx, u2, c2)
        children = np.stack([c1, c2], axis=1).reshape(2 * pairs, sp.n)[:n_child]
        # mutation: uniform replacement
        mut = rng.random(children.shape) < p.mutation_prob
        draw = rng.uniform(sp.mutate_lo, sp.mutate_hi, size=children.shape)
        children = np.clip(np.where(mut, draw, children), sp.lo, sp.hi)
        self.x = np.concatenate([self.elite_x, children])

    # -- plain-data state -------------------------------------------------------------
    def _fields(self) -> Json:
        return dict(
            x=arr(self.x), elite_x=arr(self.elite_x), elite_f=arr(self.elite_f), best_x=arr(self.best_x), best_f=fnum(self.best_f)
        )

    def _load(self, state: Json) -> None:
        self.x = unarr(state["x"])
        self.elite_x = unarr(state["elite_x"]).reshape(-1, self.space.n)
        self.elite_f = unarr(state["elite_f"])
        self.best_x, self.best_f = unarr(state["best_x"]), unfnum(state["best_f"])
