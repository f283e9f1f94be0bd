"""The worker requests' argument checks: each returns the checked value or raises
pysim.errors.FieldError naming the field by its protocol path ("config.population",
"source.genome[12]"), what is allowed and what came.
"""

from __future__ import annotations

from collections.abc import Collection

import numpy as np

from ..arrays import FloatArray, IntArray, Json, JsonValue
from ..engine import genome
from ..engine.model import Model, build_model
from ..errors import FieldError
from ..spec import Spec


def obj(x: JsonValue, field: str) -> Json:
    """A request object; None (a field left out) is {}."""
    if x is None:
        return {}
    if not isinstance(x, dict):
        raise FieldError(field, "an object", x)
    return x


def renamed(e: FieldError, field: str) -> FieldError:
    """The same error under another field name (the protocol's name of an engine field)."""
    return FieldError(field, e.allowed, e.got) if e.has_got else FieldError(field, e.allowed)


def known_fields(d: Json, field: str, known: Collection[str]) -> Json:
    """Refuse fields of `d` not in `known` (a typo must not pass silently)."""
    unknown = sorted(str(k) for k in set(d) - set(known))
    if unknown:
        raise FieldError(f"{field}.{unknown[0]}", f"a field of {field}: {', '.join(known)}", d[unknown[0]])
    return d


def number(d: Json, key: str, default: float, lo: float, hi: float, where: str, unit: str = "") -> float:
    return float(Spec(lo, hi, unit=unit).check(d.get(key, default), f"{where}.{key}"))


def integer(d: Json, key: str, default: int, lo: int, hi: int, where: str) -> int:
    return int(Spec(lo, hi, integer=True).check(d.get(key, default), f"{where}.{key}"))


def spec_value(d: Json, key: str, default: float, spec: Spec, where: str) -> float | int:
    """d[key] (or `default`) checked against a field's spec, named "where.key"."""
    return spec.check(d.get(key, default), f"{where}.{key}")


def string(d: Json, key: str, default: str | None, allowed: Collection[str], where: str) -> str:
    """One of `allowed` (strings)."""
    v = d.get(key, default)
    if not isinstance(v, str) or v not in allowed:
        raise FieldError(f"{where}.{key}", "one of " + ", ".join(repr(a) for a in allowed), v)
    return v


def groups(value: JsonValue, field: str) -> tuple[str, ...]:
    """Gene groups: a list of names from pysim.engine.genome.GROUPS ('network' is always on).
    A string is refused: the page sends lists, and "network" must not be read as letters."""
    allowed = f"a list of gene groups from {list(genome.GROUPS)}"
    if not isinstance(value, (list, tuple)) or not all(isinstance(g, str) for g in value) or not set(value) <= set(genome.GROUPS):
        raise FieldError(field, allowed, value)
    return genome.normalise_groups(value)


def checked_genome(d: Json, where: str = "") -> tuple[genome.Layout, FloatArray]:
    """(layout, genome (n,)) from a request's `groups` and `genome`, or FieldError naming
    the field: unknown groups, a wrong length, a gene outside its bounds, or a body plan
    without any spring pair (genome.check_plan)."""
    lay = genome.layout(groups(d.get("groups", ["network"]), f"{where}groups"))
    raw = d.get("genome", [])
    allowed = f"a list of {lay.n} numbers (groups {', '.join(lay.groups)})"
    if (
        not isinstance(raw, (list, tuple))
        or len(raw) != lay.n
        or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw)
    ):
        raise FieldError(f"{where}genome", allowed, raw)
    g = np.asarray(raw, dtype=float)
    bad = ~((g >= lay.lo) & (g <= lay.hi))
    if bad.any():
        i = int(np.argmax(bad))
        gene = lay.genes[i]
        raise FieldError(f"{where}genome[{i}]", f"{gene.name}: a number in [{gene.lo:g}, {gene.hi:g}] {gene.unit}", float(g[i]))
    try:
        genome.check_plan(lay, g, f"{where}genome")
    except FieldError as e:  # the standard message: it names the field and the allowed values
        raise FieldError(e.field, e.allowed, e.got) from None
    return lay, g


def goals(value: JsonValue, field: str, n_goals: int) -> IntArray:
    """A non-empty list of goal indices in [0, n_goals)."""
    if (
        not isinstance(value, (list, tuple))
        or not value
        or not all(isinstance(v, int) and not isinstance(v, bool) and 0 <= v < n_goals for v in value)
    ):
        raise FieldError(field, f"a non-empty list of goal indices in [0, {n_goals - 1}]", value)
    return np.asarray(value, dtype=int)


_MODELS: dict[tuple[tuple[str, str], ...], Model] = {}


def model(params: JsonValue) -> Model:
    """The model for these parameter overrides (checked by pysim.engine.params; a ParamError is a
    FieldError naming the parameter). Models are immutable: the last few are cached."""
    params = obj(params, "params")
    key = tuple(sorted((str(k), repr(v)) for k, v in params.items()))
    if key not in _MODELS:
        if len(_MODELS) > 8:
            _MODELS.clear()
        _MODELS[key] = build_model(params)
    return _MODELS[key]


def plain(x: JsonValue) -> JsonValue:
    """numpy scalars and arrays inside a result -> plain Python (for JSON)."""
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    return x
