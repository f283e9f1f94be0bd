"""Array types for annotations (numpy.typing), one name for each dtype the engine uses.

Shapes are not part of the type; docstrings give them (batch first, SI units).
"""

from __future__ import annotations

from typing import Any, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["AnyArray", "ArrayLike", "BoolArray", "ComplexArray", "FloatArray", "IntArray", "Json", "JsonValue"]

FloatArray: TypeAlias = NDArray[np.float64]  # real quantities (m, rad, s, kg, N)
ComplexArray: TypeAlias = NDArray[np.complex128]  # planar vectors x + iy (m, m/s)
BoolArray: TypeAlias = NDArray[np.bool_]  # masks (bad fish, joints at their limit)
IntArray: TypeAlias = NDArray[np.int64]  # indices and counts
AnyArray: TypeAlias = NDArray[Any]  # an array whose dtype the caller chooses (files, exports)
Json: TypeAlias = dict[str, Any]  # a JSON object (a request, a result, a file's content)
JsonValue: TypeAlias = Any  # a value parsed from JSON (or sent by the page), not yet checked
