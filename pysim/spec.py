"""One spec per range-checked value, and the one check every range goes through.

A Spec says what a number may be: its range [lo, hi], whether it is an integer, its unit,
where it comes from ("paper": the paper fixes it; "choice": ours where the paper is
silent, SPEC.md) and what it means. Engine parameters (pysim.engine.params.PARAMS) are
Specs with a name; dataclasses attach theirs to their fields' metadata with `spec(...)`
(drives, optimiser parameters, RunConfig's population, iterations and seed), and
`check_fields` checks every such field of an instance. describe() exports them all, so the
page reads each range from here (web/src/fields/check.ts checks the page's side).
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass
from typing import Any

from .arrays import Json
from .errors import FieldError

SOURCES = ("paper", "choice")
_BIG = 2**1000  # float() of a longer int overflows; no range needs one


@dataclass(frozen=True)
class Spec:
    """What a number may be. `unit` "1" (or "") is dimensionless; `hi_text` writes hi
    when its digits say less than a formula ("2^53 − 1")."""

    lo: float
    hi: float
    integer: bool = False
    unit: str = "1"
    source: str = "choice"
    doc: str = ""
    hi_text: str = ""

    @property
    def allowed(self) -> str:
        """The allowed values in words: "a number in [lo, hi] unit", "an integer in [lo, hi]"."""
        kind = "an integer" if self.integer else "a number"
        hi = self.hi_text or _bound(self.hi, self.integer)
        unit = f" {self.unit}" if self.unit not in ("", "1") else ""
        return f"{kind} in [{_bound(self.lo, self.integer)}, {hi}]{unit}"

    def check(self, value: object, field: str, *, text: bool = False, error: type[FieldError] = FieldError) -> float | int:
        """`value` as a float (an int when `integer`) if it is a finite number in [lo, hi];
        else `error` (a FieldError) naming `field`. Booleans are refused; strings too,
        unless `text` (a CLI flag's value is text)."""
        v = value
        if text and isinstance(v, str):
            try:
                v = float(v)
            except ValueError:
                raise error(field, self.allowed, value) from None
        ok = isinstance(v, numbers.Real) and not isinstance(v, bool)
        if ok and isinstance(v, numbers.Integral):
            ok = abs(int(v)) < _BIG
        if ok:
            f = float(v)  # type: ignore[arg-type]
            ok = math.isfinite(f) and self.lo <= f <= self.hi and (not self.integer or f.is_integer())
        if not ok:
            raise error(field, self.allowed, value)
        return int(v) if self.integer else float(v)  # type: ignore[call-overload, arg-type]


def _bound(v: float, integer: bool) -> str:
    return str(int(v)) if integer and math.isfinite(v) else f"{v:g}"


def spec(
    default: Any, lo: float, hi: float, *, source: str, doc: str, integer: bool = False, unit: str = "1", hi_text: str = ""
) -> Any:
    """A dataclass field whose value has this spec (read back by `specs`)."""
    assert source in SOURCES, source
    s = Spec(lo, hi, integer=integer, unit=unit, source=source, doc=doc, hi_text=hi_text)
    return dataclasses.field(default=default, metadata={"spec": s})


def spec_field(p: Any) -> Any:
    """A dataclass field for a named spec that has a default (a pysim.engine.params.Param)."""
    return dataclasses.field(default=p.default, metadata={"spec": p})


def specs(cls: Any) -> dict[str, Spec]:
    """{field name: Spec} of a dataclass (class or instance), for the fields made by `spec`."""
    return {f.name: f.metadata["spec"] for f in dataclasses.fields(cls) if "spec" in f.metadata}


def check_fields(obj: Any, error: type[FieldError] = FieldError) -> None:
    """Check every spec'd field of a (frozen) dataclass instance and store the checked value
    (an int for integers, else a float); `error` (a FieldError) names the field."""
    for name, s in specs(obj).items():
        object.__setattr__(obj, name, s.check(getattr(obj, name), name, error=error))


def spec_json(name: str, default: Any, s: Spec, group: str) -> Json:
    """A spec in the protocol's ParamSpec shape (web/src/protocol.ts), for describe."""
    return dict(
        name=name,
        default=float(default),
        unit=s.unit,
        lo=float(s.lo),
        hi=float(s.hi),
        source=s.source,
        doc=s.doc,
        integer=bool(s.integer),
        group=group,
    )
