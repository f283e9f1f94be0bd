"""Gene layout of SPEC §7, defined once for any mix of gene groups.

A genome is one flat float array.  The network part is laid out neuron by neuron
(SPEC §7 'Choice: layout'): for each of the 8 hidden neurons [10 input weights, θ, a],
then for each of the 3 output neurons [8 input weights, θ, a] = 126 genes.  Spring
genes (k_j, b_j per pair) and attachment genes (u, v per pair end) are appended when
their group is switched on.  The body plan (experiment 4, beyond the paper) gives every
one of MAX_PAIRS pair slots three genes (whether it exists, its front body, the joints it
spans) and the network one output per slot and two spring inputs per slot (16-8-6); its
continuous genes map to discrete choices as `bodyplan` says (docs/choices.md, "The body
plan").  Everything a GA, a file loader or the web page needs to know about a gene (name,
bounds, start range, unit, group, neuron block) is here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from functools import cached_property
from typing import Any

import numpy as np

from ..arrays import AnyArray, ArrayLike, BoolArray, FloatArray, IntArray, Json
from ..errors import FieldError, short_repr
from .model import BACK_BODY, FRONT_BODY, MAX_PAIRS, N_PAIRS, N
from .network import N_HIDDEN, N_IN, N_OUT, network_shape
from .params import PARAMS

ENDS = ("f", "b")  # attachment ends: front body, back body

GROUPS = ("network", "springs", "attachments", "bodyplan")
EXPERIMENTS = {
    1: ("network",),
    2: ("network", "springs"),
    3: ("network", "springs", "attachments"),
    4: ("network", "springs", "attachments", "bodyplan"),  # beyond the paper: its future work
}
ON_AT = 0.5  # a pair slot's spring pair exists when its "on" gene is at least this


# The bounds of the spring and attachment genes are their model parameters' ranges.
def _bounds(name: str) -> tuple[float, float]:
    return (float(PARAMS[name].lo), float(PARAMS[name].hi))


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
    # the body plan (decode): on >= ON_AT: the pair exists; front: its front body is
    # floor(front) (0 head .. 4); span: it spans floor(span) joints (1..5), cut at the tail
    "on": dict(bounds=(0.0, 1.0), start=(0.0, 1.0), unit="1", group="bodyplan", doc="spring pair j exists when ≥ 0.5"),
    "front": dict(
        bounds=(0.0, float(N - 1)),
        start=(0.0, float(N - 1)),
        unit="body",
        doc="front body of pair j: floor of the gene, 0 (head) to 4",
        group="bodyplan",
    ),
    "span": dict(
        bounds=(1.0, float(N)),
        start=(1.0, float(N)),
        unit="joints",
        doc="joints pair j spans: floor of the gene, 1 to 5, cut at the tail",
        group="bodyplan",
    ),
}

# Values of genes that are not evolved: the model's parameters (SPEC §3 experiment 1,
# default attachment), named here by gene kind.
PARAM_OF_KIND = {"k": "k", "b": "b", "u": "attach_u", "v": "attach_v"}
DEFAULTS = {kind: PARAMS[name].default for kind, name in PARAM_OF_KIND.items()}


def defaults_from_params(params: Mapping[str, float]) -> dict[str, float]:
    """Not-evolved gene values from a model parameter dict (pysim.engine.params.make_model_params)."""
    return {kind: float(params[name]) for kind, name in PARAM_OF_KIND.items()}


# SPEC §8 'Choices': network genes mutate within their start range, the others
# within their bounds (else mutation would pull k back to 5 000).
MUTATE_FROM = {"network": "start", "springs": "bounds", "attachments": "bounds", "bodyplan": "bounds"}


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


def _network_genes(n_in: int = N_IN, n_out: int = N_OUT) -> list[tuple[str, list[tuple[str, str]]]]:
    """Neuron blocks of the network, in genome order: list of (block name, genes)."""
    blocks = []
    for layer, n_neurons, n_inputs in (("h", N_HIDDEN, n_in), ("o", n_out, N_HIDDEN)):
        for j in range(n_neurons):
            genes = [(f"{layer}{j}.w{i}", "w") for i in range(n_inputs)]
            genes += [(f"{layer}{j}.theta", "theta"), (f"{layer}{j}.gain", "gain")]
            blocks.append((f"{layer}{j}", genes))
    return blocks


def _gene(name: str, kind: str) -> Gene:
    k = KINDS[kind]
    (lo, hi), (start_lo, start_hi) = k["bounds"], k["start"]
    return Gene(name, kind, k["group"], lo, hi, start_lo, start_hi, k["unit"])


@dataclass(frozen=True)
class Layout:
    """Gene layout for a choice of gene groups (always includes 'network').

    genes:  every gene in genome order.
    blocks: (start, stop) index ranges a GA must keep whole: one per neuron for the
            network, one per gene for springs and attachments.
    """

    groups: tuple[str, ...]
    genes: tuple[Gene, ...]
    blocks: tuple[tuple[int, int], ...]

    @property
    def n(self) -> int:
        return len(self.genes)

    @property
    def n_pairs(self) -> int:
        """Spring pair slots: the paper's 3, or MAX_PAIRS when the body plan evolves."""
        return MAX_PAIRS if "bodyplan" in self.groups else N_PAIRS

    @cached_property
    def names(self) -> tuple[str, ...]:
        return tuple(g.name for g in self.genes)

    @cached_property
    def index(self) -> dict[str, int]:
        return {g.name: i for i, g in enumerate(self.genes)}

    def _arr(self, attr: str) -> FloatArray:
        a: FloatArray = np.array([getattr(g, attr) for g in self.genes], dtype=float)
        a.flags.writeable = False
        return a

    @cached_property
    def lo(self) -> FloatArray:
        return self._arr("lo")

    @cached_property
    def hi(self) -> FloatArray:
        return self._arr("hi")

    @cached_property
    def start_lo(self) -> FloatArray:
        return self._arr("start_lo")

    @cached_property
    def start_hi(self) -> FloatArray:
        return self._arr("start_hi")

    @cached_property
    def network_mask(self) -> BoolArray:
        """True for network genes (neuron-block crossover), False for BLX-α genes."""
        m: BoolArray = np.array([g.group == "network" for g in self.genes])
        m.flags.writeable = False
        return m

    @cached_property
    def mutate_lo(self) -> FloatArray:
        return np.where([MUTATE_FROM[g.group] == "start" for g in self.genes], self.start_lo, self.lo)

    @cached_property
    def mutate_hi(self) -> FloatArray:
        return np.where([MUTATE_FROM[g.group] == "start" for g in self.genes], self.start_hi, self.hi)


def normalise_groups(groups: object, field: str = "groups") -> tuple[str, ...]:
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


_CACHE: dict[tuple[str, ...], Layout] = {}


def layout(groups: object = ("network",)) -> Layout:
    """The layout for these gene groups (cached; Layout is immutable)."""
    groups = normalise_groups(groups)
    if groups in _CACHE:
        return _CACHE[groups]
    genes: list[Gene] = []
    blocks: list[tuple[int, int]] = []
    n_pairs = MAX_PAIRS if "bodyplan" in groups else N_PAIRS
    for _, block in _network_genes(*network_shape(n_pairs)):
        start = len(genes)
        genes += [_gene(name, kind) for name, kind in block]
        blocks.append((start, len(genes)))
    if "springs" in groups:
        for j in range(n_pairs):
            for kind in ("k", "b"):
                blocks.append((len(genes), len(genes) + 1))
                genes.append(_gene(f"{kind}{j}", kind))
    if "attachments" in groups:
        for j in range(n_pairs):
            for end in ENDS:
                for kind in ("u", "v"):
                    blocks.append((len(genes), len(genes) + 1))
                    genes.append(_gene(f"{kind}{j}{end}", kind))
    if "bodyplan" in groups:
        for j in range(n_pairs):
            for kind in BODYPLAN_KINDS:
                blocks.append((len(genes), len(genes) + 1))
                genes.append(_gene(f"{kind}{j}", kind))
    lay = Layout(groups=groups, genes=tuple(genes), blocks=tuple(blocks))
    _CACHE[groups] = lay
    return lay


def layout_json(groups: object = ("network",)) -> Json:
    """Plain-data description of a layout, for the web page and files."""
    lay = layout(groups)
    return {
        "groups": list(lay.groups),
        "n": lay.n,
        "n_pairs": lay.n_pairs,
        "network": dict(zip(("inputs", "hidden", "outputs"), (network_shape(lay.n_pairs)[0], N_HIDDEN, lay.n_pairs))),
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


def _network_index(n_in: int = N_IN, n_out: int = N_OUT) -> dict[str, IntArray]:
    """Index arrays mapping the network genes onto W1, th1, a1, W2, th2, a2."""
    w1 = np.zeros((n_in, N_HIDDEN), int)
    w2 = np.zeros((N_HIDDEN, n_out), int)
    th1, a1 = np.zeros(N_HIDDEN, int), np.zeros(N_HIDDEN, int)
    th2, a2 = np.zeros(n_out, int), np.zeros(n_out, int)
    block = n_in + 2
    for h in range(N_HIDDEN):
        w1[:, h] = h * block + np.arange(n_in)
        th1[h], a1[h] = h * block + n_in, h * block + n_in + 1
    base = N_HIDDEN * block
    block = N_HIDDEN + 2
    for o in range(n_out):
        w2[:, o] = base + o * block + np.arange(N_HIDDEN)
        th2[o], a2[o] = base + o * block + N_HIDDEN, base + o * block + N_HIDDEN + 1
    return dict(W1=w1, th1=th1, a1=a1, W2=w2, th2=th2, a2=a2)


_NET_INDEX = {n: _network_index(*network_shape(n)) for n in (N_PAIRS, MAX_PAIRS)}  # by pair slots
N_NETWORK = N_HIDDEN * (N_IN + 2) + N_OUT * (N_HIDDEN + 2)  # 126 (paper)
BODYPLAN_KINDS = ("on", "front", "span")


@dataclass(frozen=True, eq=False)
class Decoded:
    """P decoded genomes: what rollout builds fish and networks from (batch first)."""

    W1: FloatArray  # (P, 10, 8) hidden layer: input weights [input, neuron] (16 inputs: body plan)
    th1: FloatArray  # (P, 8) thresholds θ
    a1: FloatArray  # (P, 8) sigmoid gains a
    W2: FloatArray  # (P, 8, n) output layer, n = 3 pair slots (6: body plan)
    th2: FloatArray  # (P, n)
    a2: FloatArray  # (P, n)
    k: FloatArray  # (P, n) N/m per spring pair (the model's k when not evolved)
    b: FloatArray  # (P, n) N s/m
    u: FloatArray  # (P, n, 2) per pair, [front end, back end]: along the body, 0 front .. 1 back
    v: FloatArray  # (P, n, 2) lateral fraction of the half-width, left spring +v
    front: IntArray  # (P, n) front body of each pair (the paper's: 0, 1, 2)
    back: IntArray  # (P, n) back body (the paper's: 3, 4, 5)
    on: BoolArray  # (P, n) the pair exists (the paper's: all)
    per_fish: bool  # attachments or the body plan evolve: the engine's per-fish spring path

    @property
    def population(self) -> int:
        return int(self.k.shape[0])

    def take(self, start: int, stop: int) -> Decoded:
        """Genomes start..stop-1."""
        return replace(self, **{f.name: getattr(self, f.name)[start:stop] for f in fields(self) if f.name != "per_fish"})


def decode(lay: Layout, genomes: ArrayLike, defaults: Mapping[str, float] | None = None) -> Decoded:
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
    P, n = g.shape[0], lay.n_pairs
    out: dict[str, Any] = {key: g[:, idx] for key, idx in _NET_INDEX[n].items()}
    ix = lay.index
    if "springs" in lay.groups:
        out["k"] = g[:, [ix[f"k{j}"] for j in range(n)]]
        out["b"] = g[:, [ix[f"b{j}"] for j in range(n)]]
    else:
        out["k"] = np.full((P, n), float(d["k"]))
        out["b"] = np.full((P, n), float(d["b"]))
    if "attachments" in lay.groups:
        for kind in ("u", "v"):
            idx = [[ix[f"{kind}{j}{e}"] for e in ENDS] for j in range(n)]
            out[kind] = g[:, np.array(idx)]
    else:
        out["u"] = np.full((P, n, 2), float(d["u"]))
        out["v"] = np.full((P, n, 2), float(d["v"]))
    out.update(bodyplan(lay, g))
    # evolved attachments or body plans take the engine's per-fish path, for one genome as
    # for fifty, so a replay gives the bits the evolution scored (the path is chosen by the
    # layout, not by whether this batch's attachments happen to differ)
    return Decoded(**out, per_fish="attachments" in lay.groups or "bodyplan" in lay.groups)


def bodyplan(lay: Layout, genomes: FloatArray) -> dict[str, AnyArray]:
    """front, back (P, n) int and on (P, n) bool of genomes (P, lay.n).

    Without the body plan: the paper's pairs (body j to body j + 3, all present). With it
    (docs/choices.md, "The body plan"): pair j exists when on_j >= ON_AT; its front body is
    floor(front_j) clipped to 0..4; it spans floor(span_j) joints clipped to 1..5, and a
    span past the tail ends at the tail (body 5).
    """
    P, n = genomes.shape[0], lay.n_pairs
    if "bodyplan" not in lay.groups:
        return dict(
            front=np.broadcast_to(FRONT_BODY, (P, n)).copy(),
            back=np.broadcast_to(BACK_BODY, (P, n)).copy(),
            on=np.ones((P, n), dtype=bool),
        )
    ix = lay.index

    def col(kind: str) -> FloatArray:
        return genomes[:, [ix[f"{kind}{j}"] for j in range(n)]]

    front = np.clip(np.floor(col("front")), 0, N - 2).astype(int)
    span = np.clip(np.floor(col("span")), 1, N - 1).astype(int)
    return dict(front=front, back=np.minimum(front + span, N - 1), on=col("on") >= ON_AT)


def check_plan(lay: Layout, values: ArrayLike, field: str = "values") -> None:
    """Refuse a body-plan genome (n,) without any spring pair: FieldError naming the
    on-genes (a fish with no muscle cannot swim; an evolution may still score one)."""
    if "bodyplan" not in lay.groups:
        return
    ons = [lay.index[f"on{j}"] for j in range(lay.n_pairs)]
    got = np.asarray(values, dtype=float)[ons]
    if not (got >= ON_AT).any():
        names = f"on0..on{lay.n_pairs - 1}"
        raise FieldError(
            f"{field}[{ons[0]}]",
            f"at least one of {names} in [{ON_AT}, 1] (a spring pair that exists)",
            got.tolist(),
            message=f"the body plan has no spring pair: {names} are all below {ON_AT}; allowed: at least one in [{ON_AT}, 1]",
        )


def encode(lay: Layout, decoded: Decoded) -> FloatArray:
    """Inverse of decode for the genes in `lay` (used by tests and tools)."""
    P, n = decoded.population, lay.n_pairs
    g = np.zeros((P, lay.n))
    for key, idx in _NET_INDEX[n].items():
        g[:, idx] = getattr(decoded, key)
    ix = lay.index
    if "springs" in lay.groups:
        for j in range(n):
            g[:, ix[f"k{j}"]] = decoded.k[:, j]
            g[:, ix[f"b{j}"]] = decoded.b[:, j]
    if "attachments" in lay.groups:
        for kind in ("u", "v"):
            for j in range(n):
                for e, end in enumerate(ENDS):
                    g[:, ix[f"{kind}{j}{end}"]] = getattr(decoded, kind)[:, j, e]
    if "bodyplan" in lay.groups:  # the middle of each gene's interval
        for j in range(n):
            g[:, ix[f"on{j}"]] = np.where(decoded.on[:, j], 1.0, 0.0)
            g[:, ix[f"front{j}"]] = decoded.front[:, j] + 0.5
            g[:, ix[f"span{j}"]] = decoded.back[:, j] - decoded.front[:, j] + 0.5
    return g


def random_genomes(lay: Layout, P: int, rng: np.random.Generator) -> FloatArray:
    """P genomes uniform in the start ranges."""
    return rng.uniform(lay.start_lo, lay.start_hi, size=(P, lay.n))
