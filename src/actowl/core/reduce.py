"""Sums and maxima over a short last axis, one whole slice at a time.

numpy reduces the last axis of an (..., n) array row by row; with n a handful of concepts,
words or attribute tokens and thousands of rows (particles × concepts, particles ×
objects × concepts), that costs far more than the arithmetic. Here the n slices
``a[..., j]`` are combined as whole arrays instead, with the same additions in the same
order as numpy's own reduction of a contiguous axis (sequential below eight terms, eight
running sums combined in pairs from eight to fifteen), so the
results are the same numbers; maxima are exact in any order. Arrays outside the sizes where
this pays are reduced by numpy itself.
"""

from __future__ import annotations

import numpy as np

#: Slices are combined whole when there are at least this many rows per term of the axis.
_ROWS_PER_TERM = 8
#: numpy adds fewer than this many terms one after another (more: in pairs of partial sums).
_SEQUENTIAL = 8
#: From eight terms numpy keeps eight running sums; below this many terms one pass of them
#: and a few terms left over (the slices of a longer axis, far apart in memory, are slower
#: than numpy's own reduction).
_PAIRWISE_MAX = 16
#: Maxima over at most this many terms are taken slice by slice.
_MAX_TERMS = 32


def _rows(a: np.ndarray) -> int:
    return a.size // a.shape[-1] if a.shape[-1] else 0


def sum_last(a: np.ndarray) -> np.ndarray:
    """``a.sum(axis=-1)`` — the same numbers, faster for many rows of a few terms."""
    n = a.shape[-1]
    if (
        not 1 < n < _PAIRWISE_MAX
        or _rows(a) < _ROWS_PER_TERM * n
        or a.strides[-1] != a.itemsize
        or a.dtype.kind != "f"
    ):
        return np.add.reduce(a, axis=-1)
    if n < _SEQUENTIAL:
        out = a[..., 0] + 0.0  # numpy's sum starts from +0.0 (a sum of -0.0 is 0.0)
        for j in range(1, n):
            out += a[..., j]
        return out
    # numpy's pairwise sum of 8 to 15 terms: the first eight combined as
    # ((a0 + a1) + (a2 + a3)) + ((a4 + a5) + (a6 + a7)), then the rest one after another
    out, pair = (a[..., j] + a[..., j + 1] for j in (0, 2))
    out += pair
    half, pair = (a[..., j] + a[..., j + 1] for j in (4, 6))
    half += pair
    out += half
    for j in range(_SEQUENTIAL, n):
        out += a[..., j]
    out += 0.0  # numpy's sum starts from +0.0 (a sum of -0.0 is 0.0)
    return out


def max_last(a: np.ndarray, keepdims: bool = False) -> np.ndarray:
    """``a.max(axis=-1)`` — the same numbers, faster for many rows of a few terms."""
    n = a.shape[-1]
    if not 1 < n <= _MAX_TERMS or _rows(a) < _ROWS_PER_TERM * n:
        out = np.maximum.reduce(a, axis=-1)
        return out[..., None] if keepdims else out
    out = np.maximum(a[..., 0], a[..., 1])
    for j in range(2, n):
        np.maximum(out, a[..., j], out=out)
    return out[..., None] if keepdims else out
