"""Ask/tell optimisers over plain, JSON-serialisable state (evosax style).

    opt = REGISTRY[name](space_or_layout, params, rng)
    x = opt.ask()            # (population, n) genomes to evaluate
    opt.tell(fitness)        # (population,) fitness, higher is better
    opt.best()               # (genome, fitness) best seen so far
    state = opt.state_dict() # JSON-able, RNG included
    opt = REGISTRY[name].from_state(space_or_layout, state)

PARAMS[name] is the params dataclass of each optimiser (every number of Table 2 and
every SPEC §8 choice, with its default).
"""

import dataclasses

from ...errors import FieldError
from .base import Space, as_space, params_from, rng_from_state, rng_state, sources
from .ga import GA, GAParams
from .hybrid import Hybrid, HybridParams, hybrid_params
from .pso import PSO, PSOParams

REGISTRY = {"hybrid": Hybrid, "pso": PSO, "ga": GA}
PARAMS = {"hybrid": HybridParams, "pso": PSOParams, "ga": GAParams}
# Where each number comes from (SPEC §8), read from the params dataclasses' field metadata.
SOURCES = {k: v for cls in PARAMS.values() for k, v in sources(cls).items()}


def params_json() -> dict:
    """Defaults of every optimiser's parameters and their source ("paper" | "choice", from
    each dataclass field's metadata), for the web page."""
    return {"defaults": {name: dataclasses.asdict(cls()) for name, cls in PARAMS.items()}, "sources": SOURCES}


def make_params(name, d=None):
    """Params dataclass of optimiser `name` from a dict (unknown fields refused)."""
    if name not in REGISTRY:
        raise FieldError("optimizer", f"one of {sorted(REGISTRY)}", name)
    if name == "hybrid":
        return hybrid_params(d)
    return params_from(PARAMS[name], d)


def from_state(space, state):
    """Rebuild any optimiser from its state_dict."""
    name = state.get("name")
    if name not in REGISTRY:
        raise FieldError("name", f"one of {sorted(REGISTRY)}", name)
    return REGISTRY[name].from_state(space, state)


__all__ = [
    "REGISTRY",
    "PARAMS",
    "Space",
    "PSO",
    "GA",
    "Hybrid",
    "PSOParams",
    "GAParams",
    "HybridParams",
    "make_params",
    "params_json",
    "SOURCES",
    "from_state",
    "as_space",
    "rng_state",
    "rng_from_state",
]
