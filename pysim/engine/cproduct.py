"""Complex matrix products computed as real ones, so a fish's bits never depend on its batch.

OpenBLAS's complex product (zgemm) picks its kernel by the number of rows on some
processors: on an AMD EPYC (Zen) a row of (B, 6) @ (6, 7) came out different for B = 4
and B = 6, so a fish would not give the same bits alone as in a batch, and an evolution
would depend on how many workers computed it. The real product (dgemm) gives each row
the same bits for any even number of rows (``rollout.simulate`` pads a batch of one),
so every complex product of the hot path is written as a real one: the complex rows'
interleaved (re, im) parts, (B, 2K), times the matrix's real form, (2K, 2N), whose
columns come back as interleaved (re, im) parts of the (B, N) complex result.
"""

from __future__ import annotations

import numpy as np

from ..arrays import ComplexArray, FloatArray


def real_form(m: ComplexArray | FloatArray) -> FloatArray:
    """(K, N) complex or real -> (2K, 2N) real R with a.view(float64) @ R == (a @ m).view(float64).

    Row pair (2k, 2k+1) takes a_k's real and imaginary part; column pair (2n, 2n+1) gives
    the result's real and imaginary part: (x + iy)(p + iq) = (xp − yq) + i(xq + yp).
    """
    K, N = m.shape
    r = np.empty((2 * K, 2 * N))
    r[0::2, 0::2] = m.real
    r[1::2, 0::2] = -m.imag
    r[0::2, 1::2] = m.imag
    r[1::2, 1::2] = m.real
    return r


def cmatmul(a: ComplexArray, r: FloatArray) -> ComplexArray:
    """a (B, K) complex128, C-contiguous, times the matrix whose real form is r: (B, N) complex."""
    out: ComplexArray = (a.view(np.float64) @ r).view(np.complex128)
    return out
