"""Count numpy calls, not estimate them (for `python -m pysim bench`).

`Counted` is an ndarray subclass whose every ufunc (arithmetic, comparisons, reductions,
matmul), array function (concatenate, stack, where, linalg.solve, ...), indexing and
.real/.imag/.T access adds one to `Counted.calls`. Running a step on counted arrays
therefore counts the numpy calls the hot path makes (each costs ~1 µs in CPython and
~3 µs in Pyodide whatever the batch size, so this count is what speed depends on).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

_D = TypeVar("_D", bound="DataclassInstance")


class Counted(np.ndarray[Any, np.dtype[Any]]):
    calls = 0

    def __array_ufunc__(self, ufunc: np.ufunc, method: str, *inputs: Any, **kwargs: Any) -> Any:
        Counted.calls += 1
        args = [i.view(np.ndarray) if isinstance(i, Counted) else i for i in inputs]
        if "out" in kwargs:
            kwargs["out"] = tuple(o.view(np.ndarray) if isinstance(o, Counted) else o for o in kwargs["out"])
        out = getattr(ufunc, method)(*args, **kwargs)
        return _wrap(out)

    def __array_function__(
        self, func: Callable[..., Any], types: Iterable[Any], args: Iterable[Any], kwargs: Mapping[str, Any]
    ) -> Any:
        Counted.calls += 1
        out = func(*_unwrap(args), **_unwrap(kwargs))
        return _wrap(out)

    def __getitem__(self, key: Any) -> Any:
        Counted.calls += 1
        return _wrap(np.asarray(self)[key])

    # ndarray's real and imag are settable properties; these read-only ones count a read
    @property  # type: ignore[misc]
    def real(self) -> Any:
        Counted.calls += 1
        return _wrap(np.asarray(self).real)

    @property  # type: ignore[misc]
    def imag(self) -> Any:
        Counted.calls += 1
        return _wrap(np.asarray(self).imag)

    @property
    def T(self) -> Any:
        Counted.calls += 1
        return _wrap(np.asarray(self).T)

    def view(self, *a: Any, **kw: Any) -> Any:
        if a and isinstance(a[0], type) and issubclass(a[0], np.ndarray):
            return np.ndarray.view(self, *a, **kw)
        Counted.calls += 1
        return _wrap(np.asarray(self).view(*a, **kw))

    def conj(self) -> Any:
        Counted.calls += 1
        return _wrap(np.asarray(self).conj())

    conjugate = conj

    def reshape(self, *a: Any, **kw: Any) -> Any:
        Counted.calls += 1
        return _wrap(np.asarray(self).reshape(*a, **kw))


def _unwrap(x: Any) -> Any:
    if isinstance(x, Counted):
        return x.view(np.ndarray)
    if isinstance(x, (list, tuple)):
        return type(x)(_unwrap(i) for i in x)
    if isinstance(x, dict):
        return {k: _unwrap(v) for k, v in x.items()}
    return x


def _wrap(x: Any) -> Any:
    if isinstance(x, np.ndarray) and not isinstance(x, Counted):
        return x.view(Counted)
    if isinstance(x, tuple):
        return tuple(_wrap(i) for i in x)
    return x


def counted(obj: _D) -> _D:
    """A copy of a frozen dataclass (model, fish, state, net) with its arrays counted."""
    changes: dict[str, Counted] = {}
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, np.ndarray):
            changes[f.name] = v.view(Counted)
    return dataclasses.replace(obj, **changes)
