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
from .base import Space, as_space, rng_from_state, rng_state
from .ga import GA, GAParams
from .hybrid import Hybrid, HybridParams, hybrid_params
from .pso import PSO, PSOParams

REGISTRY = {"hybrid": Hybrid, "pso": PSO, "ga": GA}
PARAMS = {"hybrid": HybridParams, "pso": PSOParams, "ga": GAParams}


# Where each number comes from (SPEC §8): "paper" (Table 2) or "choice" (ours).
SOURCES = {
    "population": "paper", "w": "paper", "c1": "paper", "c2": "paper",
    "v_clamp": "choice", "v_init": "choice",
    "elite_frac": "paper", "crossover_prob": "paper", "mutation_prob": "paper",
    "blx_alpha": "choice", "patience": "choice", "min_improvement": "choice",
}


def params_json() -> dict:
    """Defaults of every optimiser's parameters and their source, for the web page."""
    import dataclasses
    return {"defaults": {name: dataclasses.asdict(cls()) for name, cls in PARAMS.items()},
            "sources": dict(SOURCES)}


def make_params(name, d=None):
    """Params dataclass of optimiser `name` from a dict (unknown fields refused)."""
    if name not in REGISTRY:
        raise ValueError(f"unknown optimizer {name!r}; allowed: {sorted(REGISTRY)}")
    if name == "hybrid":
        return hybrid_params(d)
    from .base import params_from
    return params_from(PARAMS[name], d)


def from_state(space, state):
    """Rebuild any optimiser from its state_dict."""
    name = state.get("name")
    if name not in REGISTRY:
        raise ValueError(f"unknown optimizer {name!r}; allowed: {sorted(REGISTRY)}")
    return REGISTRY[name].from_state(space, state)


__all__ = ["REGISTRY", "PARAMS", "Space", "PSO", "GA", "Hybrid", "PSOParams", "GAParams",
           "HybridParams", "make_params", "params_json", "SOURCES", "from_state", "as_space", "rng_state",
           "rng_from_state"]
