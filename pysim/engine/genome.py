"""Gene layout of SPEC §7, defined once for any mix of gene groups.

A genome is one flat float array.  The network part is laid out neuron by neuron
(SPEC §7 'Choice: layout'): for each of the 8 hidden neurons [10 input weights, θ, a],
then for each of the 3 output neurons [8 input weights, θ, a] = 126 genes.  Spring
genes (k_j, b_j per pair) and attachment genes (u, v per pair end) are appended when
their group is switched on.  Everything a GA, a file loader or the web page needs to
know about a gene (name, bounds, start range, unit, group, neuron block) is here.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from functools import cached_property
from typing import Any

import numpy as np

from ..errors import FieldError, short_repr
from .model import N_PAIRS
from .network import N_HIDDEN, N_IN, N_OUT
from .params import PARAMS

ENDS = ("f", "b")  # attachment ends: front body, back body

GROUPS = ("network", "springs", "attachments")
EXPERIMENTS = {1: ("network",), 2: ("network", "springs"), 3: ("network", "springs", "attachments")}

# The bounds of the spring and attachment genes are their model parameters' ranges.
_bounds = lambda name: (float(PARAMS[name].lo), float(PARAMS[name].hi))

# Per kind of gene: (bounds lo, hi), (start range lo, hi), unit, paper|choice, doc.
# SPEC §7 'Choice: ranges' and the experiment-2/3 gene ranges.
KINDS: dict[str, dict[str, Any]] = {
    "w": dict(bounds=(-10.0, 10.0), start=(-1.0, 1.0), unit="1", group="network", doc="input weight of a neuron"),
    "theta": dict(bounds=(-10.0, 10.0), start=(-1.0, 1.0), unit="1", group="network", doc="threshold θ of a neuron"),
    "gain": dict(bounds=(0.05, 20.0), start=(0.5, 5.0), unit="1", group="network", doc="sigmoid gain a of a neuron"),
    "k": dict(bounds=_bounds("k"), start=(4000.0, 6000.0), unit="N/m", group="springs", doc="stiffness of spring pair j"),
    "b": dict(bounds=_bounds("b"), start=(0.0, 1.0), unit="N s/m", group="springs", doc="viscosity of spring pair j"),
    "u": dict(
        bounds=_bounds("attach_u"),
        start=(0.4, 0.6),
        unit="1",
        group="attachments",
        doc="attachment position along the body (0 front, 1 back)",
    ),
    "v": dict(
        bounds=_bounds("attach_v"),
        start=(0.8, 1.0),
        unit="1",
        group="attachments",
        doc="lateral attachment position, fraction of the half-width (left +v)",
    ),
}

# Values of genes that are not evolved: the model's parameters (SPEC §3 experiment 1,
# default attachment), named here by gene kind.
PARAM_OF_KIND = {"k": "k", "b": "b", "u": "attach_u", "v": "attach_v"}
DEFAULTS = {kind: PARAMS[name].default for kind, name in PARAM_OF_KIND.items()}


def defaults_from_params(params: dict) -> dict:
    """Not-evolved gene values from a model parameter dict (pysim.engine.params.make_params)."""
    return {kind: float(params[name]) for kind, name in PARAM_OF_KIND.items()}


# SPEC §8 'Choices': network genes mutate within their start range, the others
# within their bounds (else mutation would pull k back to 5 000).
MUTATE_FROM = {"network": "start", "springs": "bounds", "attachments": "bounds"}


@dataclass(frozen=True)
class Gene:
    name: str
    kind: str
    group: str
    lo: float
    hi: float
    start_lo: float
    start_hi: float
    unit: str


def _network_genes():
    """Neuron blocks of the network, in genome order: list of (block name, genes)."""
    blocks = []
    for layer, n_neurons, n_inputs in (("h", N_HIDDEN, N_IN), ("o", N_OUT, N_HIDDEN)):
        for j in range(n_neurons):
            genes = [(f"{layer}{j}.w{i}", "w") for i in range(n_inputs)]
            genes += [(f"{layer}{j}.theta", "theta"), (f"{layer}{j}.gain", "gain")]
            blocks.append((f"{layer}{j}", genes))
    return blocks


def _gene(name, kind):
    k = KINDS[kind]
    return Gene(name, kind, k["group"], *k["bounds"], *k["start"], k["unit"])


@dataclass(frozen=True)
class Layout:
    """Gene layout for a choice of gene groups (always includes 'network').

    genes:  every gene in genome order.
    blocks: (start, stop) index ranges a GA must keep whole: one per neuron for the
            network, one per gene for springs and attachments.
    """

    groups: tuple
    genes: tuple
    blocks: tuple

    @property
    def n(self) -> int:
        return len(self.genes)

    @cached_property
    def names(self) -> tuple:
        return tuple(g.name for g in self.genes)

    @cached_property
    def index(self) -> dict:
        return {g.name: i for i, g in enumerate(self.genes)}

    def _arr(self, attr):
        a = np.array([getattr(g, attr) for g in self.genes], dtype=float)
        a.flags.writeable = False
        return a

    @cached_property
    def lo(self):
        return self._arr("lo")

    @cached_property
    def hi(self):
        return self._arr("hi")

    @cached_property
    def start_lo(self):
        return self._arr("start_lo")

    @cached_property
    def start_hi(self):
        return self._arr("start_hi")

    @cached_property
    def network_mask(self):
        """True for network genes (neuron-block crossover), False for BLX-α genes."""
        m = np.array([g.group == "network" for g in self.genes])
        m.flags.writeable = False
        return m

    @cached_property
    def mutate_lo(self):
        return np.where([MUTATE_FROM[g.group] == "start" for g in self.genes], self.start_lo, self.lo)

    @cached_property
    def mutate_hi(self):
        return np.where([MUTATE_FROM[g.group] == "start" for g in self.genes], self.start_hi, self.hi)


def normalise_groups(groups, field: str = "groups") -> tuple:
    """Validated groups in canonical order; 'network' is always included.

    `groups`: a list, tuple or set of names, or one comma-separated string. Anything else,
    or a name that is not a gene group, raises FieldError naming `field` (or `field[i]`);
    its message leaves the field out, because callers put their own name for it in front
    ("--evolve: ", "config.groups: ").
    """
    if isinstance(groups, str):
        groups = [g.strip() for g in groups.split(",") if g.strip()]
    if not isinstance(groups, (list, tuple, set, frozenset)):
        raise FieldError(
            field,
            f"a list of gene groups from {list(GROUPS)}",
            groups,
            message=f"expected a list of gene groups from {list(GROUPS)}, got {short_repr(groups)}",
        )
    bad = [(i, g) for i, g in enumerate(groups) if not isinstance(g, str) or g not in GROUPS]
    if bad:
        at = field if isinstance(groups, (set, frozenset)) else f"{field}[{bad[0][0]}]"
        raise FieldError(
            at,
            f"{list(GROUPS)}",
            bad[0][1],
            message=f"unknown gene group(s) {short_repr([g for _, g in bad])}; allowed: {list(GROUPS)}",
        )
    present = set(groups) | {"network"}
    return tuple(g for g in GROUPS if g in present)


_CACHE: dict = {}


def layout(groups=("network",)) -> Layout:
    """The layout for these gene groups (cached; Layout is immutable)."""
    groups = normalise_groups(groups)
    if groups in _CACHE:
        return _CACHE[groups]
    genes: list[Gene] = []
    blocks: list[tuple[int, int]] = []
    for _, block in _network_genes():
        start = len(genes)
        genes += [_gene(name, kind) for name, kind in block]
        blocks.append((start, len(genes)))
    if "springs" in groups:
        for j in range(N_PAIRS):
            for kind in ("k", "b"):
                blocks.append((len(genes), len(genes) + 1))
                genes.append(_gene(f"{kind}{j}", kind))
    if "attachments" in groups:
        for j in range(N_PAIRS):
            for end in ENDS:
                for kind in ("u", "v"):
                    blocks.append((len(genes), len(genes) + 1))
                    genes.append(_gene(f"{kind}{j}{end}", kind))
    lay = Layout(groups=groups, genes=tuple(genes), blocks=tuple(blocks))
    _CACHE[groups] = lay
    return lay


def layout_json(groups=("network",)) -> dict:
    """Plain-data description of a layout, for the web page and files."""
    lay = layout(groups)
    return {
        "groups": list(lay.groups),
        "n": lay.n,
        "genes": [
            dict(name=g.name, kind=g.kind, group=g.group, lo=g.lo, hi=g.hi, start_lo=g.start_lo, start_hi=g.start_hi, unit=g.unit)
            for g in lay.genes
        ],
        "blocks": [list(b) for b in lay.blocks],
        "kinds": {k: dict(v, bounds=list(v["bounds"]), start=list(v["start"])) for k, v in KINDS.items()},
        "defaults": dict(DEFAULTS),
        "mutate_from": dict(MUTATE_FROM),
        "experiments": {str(k): list(v) for k, v in EXPERIMENTS.items()},
        "all_groups": list(GROUPS),
    }


def _network_index():
    """Index arrays mapping the network genes onto W1, th1, a1, W2, th2, a2."""
    w1 = np.zeros((N_IN, N_HIDDEN), int)
    w2 = np.zeros((N_HIDDEN, N_OUT), int)
    th1, a1 = np.zeros(N_HIDDEN, int), np.zeros(N_HIDDEN, int)
    th2, a2 = np.zeros(N_OUT, int), np.zeros(N_OUT, int)
    block = N_IN + 2
    for h in range(N_HIDDEN):
        w1[:, h] = h * block + np.arange(N_IN)
        th1[h], a1[h] = h * block + N_IN, h * block + N_IN + 1
    base = N_HIDDEN * block
    block = N_HIDDEN + 2
    for o in range(N_OUT):
        w2[:, o] = base + o * block + np.arange(N_HIDDEN)
        th2[o], a2[o] = base + o * block + N_HIDDEN, base + o * block + N_HIDDEN + 1
    return dict(W1=w1, th1=th1, a1=a1, W2=w2, th2=th2, a2=a2)


_NET_INDEX = _network_index()
N_NETWORK = N_HIDDEN * (N_IN + 2) + N_OUT * (N_HIDDEN + 2)  # 126 (paper)


@dataclass(frozen=True, eq=False)
class Decoded:
    """P decoded genomes: what rollout builds fish and networks from (batch first)."""

    W1: np.ndarray  # (P, 10, 8) hidden layer: input weights [input, neuron]
    th1: np.ndarray  # (P, 8) thresholds θ
    a1: np.ndarray  # (P, 8) sigmoid gains a
    W2: np.ndarray  # (P, 8, 3) output layer
    th2: np.ndarray  # (P, 3)
    a2: np.ndarray  # (P, 3)
    k: np.ndarray  # (P, 3) N/m per spring pair (the model's k when not evolved)
    b: np.ndarray  # (P, 3) N s/m
    u: np.ndarray  # (P, 3, 2) per pair, [front end, back end]: along the body, 0 front .. 1 back
    v: np.ndarray  # (P, 3, 2) lateral fraction of the half-width, left spring +v
    per_fish: bool  # attachments evolve: the engine's per-fish spring path

    @property
    def population(self) -> int:
        return int(self.k.shape[0])

    def take(self, start: int, stop: int) -> "Decoded":
        """Genomes start..stop-1."""
        return replace(self, **{f.name: getattr(self, f.name)[start:stop] for f in fields(self) if f.name != "per_fish"})


def decode(lay: Layout, genomes, defaults=None) -> Decoded:
    """Genomes (P, n) -> Decoded.

    Genes not evolved take `defaults` (DEFAULTS: k=5000 N/m, b=0.1 N s/m, u=0.5, v=1.0).
    """
    g = np.asarray(genomes, dtype=float)
    if g.ndim == 1:
        g = g[None, :]
    if g.ndim != 2 or g.shape[1] != lay.n:
        raise FieldError(
            "genomes",
            f"an array of shape (P, {lay.n}) for groups {list(lay.groups)}",
            np.shape(genomes),
            message=f"genomes must have shape (P, {lay.n}) for groups {list(lay.groups)}, got {np.shape(genomes)}",
        )
    d = dict(DEFAULTS, **(defaults or {}))
    P = g.shape[0]
    out = {key: g[:, idx] for key, idx in _NET_INDEX.items()}
    ix = lay.index
    if "springs" in lay.groups:
        out["k"] = g[:, [ix[f"k{j}"] for j in range(N_PAIRS)]]
        out["b"] = g[:, [ix[f"b{j}"] for j in range(N_PAIRS)]]
    else:
        out["k"] = np.full((P, N_PAIRS), float(d["k"]))
        out["b"] = np.full((P, N_PAIRS), float(d["b"]))
    if "attachments" in lay.groups:
        for kind in ("u", "v"):
            idx = [[ix[f"{kind}{j}{e}"] for e in ENDS] for j in range(N_PAIRS)]
            out[kind] = g[:, np.array(idx)]
    else:
        out["u"] = np.full((P, N_PAIRS, 2), float(d["u"]))
        out["v"] = np.full((P, N_PAIRS, 2), float(d["v"]))
    # evolved attachments take the engine's per-fish path, for one genome as for fifty, so
    # a replay gives the bits the evolution scored (the path is chosen by the layout, not
    # by whether this batch's attachments happen to differ)
    return Decoded(**out, per_fish="attachments" in lay.groups)


def encode(lay: Layout, decoded: Decoded) -> np.ndarray:
    """Inverse of decode for the genes in `lay` (used by tests and tools)."""
    P = decoded.population
    g = np.zeros((P, lay.n))
    for key, idx in _NET_INDEX.items():
        g[:, idx] = getattr(decoded, key)
    ix = lay.index
    if "springs" in lay.groups:
        for j in range(N_PAIRS):
            g[:, ix[f"k{j}"]] = decoded.k[:, j]
            g[:, ix[f"b{j}"]] = decoded.b[:, j]
    if "attachments" in lay.groups:
        for kind in ("u", "v"):
            for j in range(N_PAIRS):
                for e, end in enumerate(ENDS):
                    g[:, ix[f"{kind}{j}{end}"]] = getattr(decoded, kind)[:, j, e]
    return g


def random_genomes(lay: Layout, P: int, rng: np.random.Generator) -> np.ndarray:
    """P genomes uniform in the start ranges."""
    return rng.uniform(lay.start_lo, lay.start_hi, size=(P, lay.n))
