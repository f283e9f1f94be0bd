"""Shared pieces of the ask/tell optimisers: the search space and plain-data state.

Every optimiser keeps its state as numpy arrays plus a numpy.random.Generator and
can turn it into JSON-able plain data (state_dict) and back (from_state), RNG
included, so a resumed run draws exactly the numbers an uninterrupted one would.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar, overload

import numpy as np

from ...arrays import ArrayLike, BoolArray, FloatArray, Json
from ...engine.genome import Layout
from ...errors import FieldError
from ...spec import spec, specs

_T = TypeVar("_T")
_O = TypeVar("_O", bound="Optimiser")


@dataclass(frozen=True)
class Space:
    """Box search space.

    lo, hi:             bounds (positions are clipped to them).
    start_lo, start_hi: range of the random initial population.
    mutate_lo/hi:       range GA mutation draws from (SPEC §8: start range for network
                        genes, bounds for spring and attachment genes).
    blocks:             (start, stop) index ranges kept whole by block crossover.
    block_mask:         True where a gene uses block (uniform) crossover, else BLX-α.
    """

    lo: FloatArray
    hi: FloatArray
    start_lo: FloatArray
    start_hi: FloatArray
    mutate_lo: FloatArray
    mutate_hi: FloatArray
    blocks: tuple[tuple[int, int], ...]
    block_mask: BoolArray

    @property
    def n(self) -> int:
        return int(np.size(self.lo))

    @classmethod
    def box(
        cls,
        n: int,
        lo: float,
        hi: float,
        start_lo: float | None = None,
        start_hi: float | None = None,
        blocks: Iterable[tuple[int, int]] | None = None,
        block_mask: ArrayLike | None = None,
    ) -> Space:
        """Same range for every gene; default: one gene per block, all BLX-α."""

        def f(x: float | None, d: float) -> FloatArray:
            return np.full(n, float(d if x is None else x))

        lo_, hi_ = f(lo, 0), f(hi, 0)
        s_lo, s_hi = f(start_lo, lo), f(start_hi, hi)
        blocks = tuple((i, i + 1) for i in range(n)) if blocks is None else tuple(blocks)
        mask = np.zeros(n, bool) if block_mask is None else np.asarray(block_mask, bool)
        return cls(lo_, hi_, s_lo, s_hi, s_lo.copy(), s_hi.copy(), blocks, mask)


def as_space(space: Space | Layout) -> Space:
    """Accept a Space or a genome Layout (pysim.engine.genome.Layout: its bounds, start
    and mutation ranges and neuron blocks; the engine does not know the optimisers)."""
    if isinstance(space, Space):
        return space
    return Space(
        lo=space.lo,
        hi=space.hi,
        start_lo=space.start_lo,
        start_hi=space.start_hi,
        mutate_lo=space.mutate_lo,
        mutate_hi=space.mutate_hi,
        blocks=space.blocks,
        block_mask=space.network_mask,
    )


# numpy's PCG64 state holds 128-bit integers; JavaScript numbers would round them, so
# integers beyond 2**53 are stored as decimal strings tagged with a leading "int:".
def _to_plain(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _to_plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_to_plain(v) for v in x]
    if isinstance(x, (int, np.integer)) and not isinstance(x, bool) and abs(int(x)) > 2**53:
        return "int:" + str(int(x))
    if isinstance(x, np.integer):
        return int(x)
    return x


def _from_plain(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _from_plain(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_from_plain(v) for v in x]
    if isinstance(x, str) and x.startswith("int:"):
        return int(x[4:])
    return x


def rng_state(rng: np.random.Generator) -> Json:
    out: Json = _to_plain(rng.bit_generator.state)
    return out


def rng_from_state(state: Json) -> np.random.Generator:
    state = _from_plain(state)
    bg = getattr(np.random, state["bit_generator"])()
    bg.state = state
    return np.random.Generator(bg)


def arr(x: ArrayLike | None) -> list[Any] | float | None:
    """Array -> nested lists of Python floats (exact round trip through JSON);
    non-finite entries (-inf = 'no fitness yet') become None, which strict JSON allows."""
    if x is None:
        return None
    a = np.asarray(x, dtype=float)
    if np.all(np.isfinite(a)):
        out: list[Any] | float = a.tolist()
        return out
    # numpy's stubs do not allow None in where (the result is an object array)
    return np.where(np.isfinite(a), a, None).tolist() if a.ndim else None  # type: ignore[call-overload]


@overload
def unarr(x: Sequence[Any], fill: float = ...) -> FloatArray: ...
@overload
def unarr(x: None, fill: float = ...) -> None: ...
def unarr(x: Sequence[Any] | None, fill: float = -np.inf) -> FloatArray | None:
    """Inverse of arr: None entries become `fill` (1-D or 2-D lists)."""
    if x is None:
        return None

    def sub(row: Iterable[float | None]) -> list[float]:
        return [fill if v is None else v for v in row]

    if len(x) and isinstance(x[0], list):
        return np.array([sub(row) for row in x], dtype=float)
    return np.array(sub(x), dtype=float)


def fnum(x: float | None) -> float | None:
    """Float -> JSON-able (None when not finite)."""
    return float(x) if x is not None and np.isfinite(x) else None


def unfnum(x: float | None, fill: float = -np.inf) -> float:
    return fill if x is None else float(x)


def plain_state(opt: Optimiser, include_rng: bool, **fields: Any) -> Json:
    """An optimiser's state_dict: its name, params and iteration, then `fields`, then its
    RNG's state (left out for an optimiser nested in another, which owns the RNG)."""
    d = dict(name=opt.name, params=params_dict(opt.params), iteration=opt.iteration, **fields)
    if include_rng:
        d["rng"] = rng_state(opt.rng)
    return d


def param(default: _T, lo: float, hi: float, source: str, doc: str, integer: bool = False) -> _T:
    """A params dataclass field with its spec (pysim.spec): range, where its number comes
    from (SPEC §8: "paper", Table 2, or "choice", ours) and what it means."""
    out: _T = spec(default, lo, hi, source=source, doc=doc, integer=integer)
    return out


def sources(cls: type) -> dict[str, str]:
    """{field: "paper" | "choice"} of a params dataclass (fields made with `param`)."""
    return {name: s.source for name, s in specs(cls).items()}


# The run's population is RunConfig's (pysim.evolution.run). Files and links made before
# it lived there alone carry one among the optimiser's parameters (also nested, the
# hybrid's "pso" and "ga"): it is dropped here, the one place that knows of it.
LEGACY = ("population",)


def without_legacy(d: Any) -> Any:
    """`d` (a params dict) without the legacy names, at its top and one level down."""
    if not isinstance(d, dict):
        return d
    return {k: without_legacy(v) if isinstance(v, dict) else v for k, v in d.items() if k not in LEGACY}


def params_dict(params: Any) -> Json:
    return dataclasses.asdict(params)


def check_names(cls: type, d: object) -> None:
    """Refuse names in `d` that are not fields of the params dataclass `cls`."""
    if not isinstance(d, dict):
        raise FieldError(cls.__name__, "an object", d)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(d) - names)
    if unknown:
        raise FieldError(
            str(unknown[0]),
            f"a {cls.__name__} field: {sorted(names)}",
            d[unknown[0]],
            message=f"unknown {cls.__name__} field(s) {unknown}; allowed: {sorted(names)}",
        )


def params_from(cls: type[_T], d: object) -> _T:
    """Build a params dataclass from a dict, refusing unknown names."""
    if d is None:
        return cls()
    if isinstance(d, cls):
        return d
    d = without_legacy(d)
    check_names(cls, d)
    assert isinstance(d, dict)  # check_names refused anything else
    return cls(**d)


def population_size(population: int | None) -> int:
    """The number of genomes an optimiser starts with: the run's population (RunConfig
    checks its range), given by the caller when no initial population is."""
    if population is None:
        raise TypeError("an optimiser without `init` needs `population` (RunConfig's)")
    return int(population)


def clean_fitness(fitness: ArrayLike) -> FloatArray:
    """Fitness as a flat float array in which NaN and ±inf are -inf: a fish whose score
    is not a number never wins, never counts as an improvement."""
    f = np.asarray(fitness, dtype=float).reshape(-1)
    out: FloatArray = np.where(np.isfinite(f), f, -np.inf)
    return out


class Optimiser:
    """The spine every ask/tell optimiser shares.

        x = opt.ask()          (population, n) genomes to evaluate
        opt.tell(fitness)      their fitness, higher is better
        opt.best()             (genome, fitness): the best genome asked so far
        opt.phase              "PSO" or "GA": the algorithm that made the population asked
        opt.state_dict()       JSON-able; cls.from_state(space, state) continues identically

    `tell` cleans the fitness once (clean_fitness), keeps the best so far, then hands the
    clean fitness to the subclass's `_tell`. A subclass sets `name`, `params_class` and
    `phase`, and implements `asked()` (the population last asked), `_tell`, `_fields()`
    (its state beyond name, params, iteration and RNG) and `_load(state)`.
    """

    name: str = ""
    phase: str = ""
    params_class: type = object

    space: Space
    params: Any
    rng: np.random.Generator
    iteration: int
    best_x: FloatArray
    best_f: float

    def _start(self, space: Space | Layout, params: object, rng: np.random.Generator | None) -> None:
        self.space = as_space(space)
        self.params = self._params(params)
        self.rng = np.random.default_rng(0) if rng is None else rng
        self.iteration = 0
        self.best_f = -np.inf

    def _first_genomes(self, init: ArrayLike | None, population: int | None) -> FloatArray:
        """The first population, clipped to the space: `init` when given, else `population`
        genomes drawn uniformly in the space's start range (one draw of the RNG)."""
        sp = self.space
        if init is None:
            x = self.rng.uniform(sp.start_lo, sp.start_hi, size=(population_size(population), sp.n))
        else:
            x = np.array(init, dtype=float)
        out: FloatArray = np.clip(x, sp.lo, sp.hi)
        return out

    @classmethod
    def _params(cls, d: object) -> Any:
        return params_from(cls.params_class, d)

    def asked(self) -> FloatArray:
        raise NotImplementedError

    def ask(self) -> FloatArray:
        return self.asked().copy()

    def tell(self, fitness: ArrayLike) -> None:
        f = clean_fitness(fitness)
        self._track_best(self.asked(), f)
        self._tell(f)
        self.iteration += 1

    def _track_best(self, x: FloatArray, f: FloatArray) -> None:
        i = int(np.argmax(f))
        if f[i] > self.best_f:
            self.best_f, self.best_x = float(f[i]), x[i].copy()

    def _tell(self, f: FloatArray) -> None:
        raise NotImplementedError

    def best(self) -> tuple[FloatArray, float]:
        return self.best_x.copy(), float(self.best_f)

    # -- plain-data state -------------------------------------------------------------
    def _fields(self) -> Json:
        raise NotImplementedError

    def _load(self, state: Json) -> None:
        raise NotImplementedError

    def state_dict(self, include_rng: bool = True) -> Json:
        return plain_state(self, include_rng, **self._fields())

    @classmethod
    def from_state(cls: type[_O], space: Space | Layout, state: Json, rng: np.random.Generator | None = None) -> _O:
        self = cls.__new__(cls)
        self.space = as_space(space)
        self.params = cls._params(state["params"])
        self.rng = rng_from_state(state["rng"]) if rng is None else rng
        self.iteration = int(state["iteration"])
        self._load(state)
        return self
