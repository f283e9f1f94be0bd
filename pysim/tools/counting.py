"""Count numpy calls, not estimate them (for `python -m pysim bench`).

`Counted` is an ndarray subclass whose every ufunc (arithmetic, comparisons, reductions,
matmul), array function (concatenate, stack, where, linalg.solve, ...), indexing and
.real/.imag/.T access adds one to `Counted.calls`. Running a step on counted arrays
therefore counts the numpy calls the hot path makes (each costs ~1 µs in CPython and
~3 µs in Pyodide whatever the batch size, so this count is what speed depends on).
"""

from __future__ import annotations

import dataclasses

import numpy as np


class Counted(np.ndarray):
    calls = 0

    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):
        Counted.calls += 1
        args = [i.view(np.ndarray) if isinstance(i, Counted) else i for i in inputs]
        if "out" in kwargs:
            kwargs["out"] = tuple(o.view(np.ndarray) if isinstance(o, Counted) else o for o in kwargs["out"])
        out = getattr(ufunc, method)(*args, **kwargs)
        return _wrap(out)

    def __array_function__(self, func, types, args, kwargs):
        Counted.calls += 1
        out = func(*_unwrap(args), **_unwrap(kwargs))
        return _wrap(out)

    def __getitem__(self, key):
        Counted.calls += 1
        return _wrap(np.asarray(self)[key])

    @property  # type: ignore[misc]
    def real(self):
        Counted.calls += 1
        return _wrap(np.asarray(self).real)

    @property  # type: ignore[misc]
    def imag(self):
        Counted.calls += 1
        return _wrap(np.asarray(self).imag)

    @property
    def T(self):
        Counted.calls += 1
        return _wrap(np.asarray(self).T)

    def view(self, *a, **kw):
        if a and isinstance(a[0], type) and issubclass(a[0], np.ndarray):
            return np.ndarray.view(self, *a, **kw)
        Counted.calls += 1
        return _wrap(np.asarray(self).view(*a, **kw))

    def conj(self):
        Counted.calls += 1
        return _wrap(np.asarray(self).conj())

    conjugate = conj

    def reshape(self, *a, **kw):
        Counted.calls += 1
        return _wrap(np.asarray(self).reshape(*a, **kw))


def _unwrap(x):
    if isinstance(x, Counted):
        return x.view(np.ndarray)
    if isinstance(x, (list, tuple)):
        return type(x)(_unwrap(i) for i in x)
    if isinstance(x, dict):
        return {k: _unwrap(v) for k, v in x.items()}
    return x


def _wrap(x):
    if isinstance(x, np.ndarray) and not isinstance(x, Counted):
        return x.view(Counted)
    if isinstance(x, tuple):
        return tuple(_wrap(i) for i in x)
    return x


def counted(obj):
    """A copy of a frozen dataclass (model, fish, state, net) with its arrays counted."""
    changes = {}
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, np.ndarray):
            changes[f.name] = v.view(Counted)
    return dataclasses.replace(obj, **changes)
