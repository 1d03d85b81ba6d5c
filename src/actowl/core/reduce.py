"""Sums and maxima over a short last axis, one whole slice at a time.

numpy reduces the last axis of an (..., n) array row by row; with n a handful of concepts,
words or attribute tokens and thousands of rows (particles × concepts, particles ×
objects × concepts), that costs far more than the arithmetic. Here the n slices
``a[..., j]`` are combined as whole arrays instead, with the same additions in the same
order as numpy's own reduction of a contiguous axis (sequential below eight terms), so the
results are the same numbers; maxima are exact in any order. Arrays outside the sizes where
this pays are reduced by numpy itself.
"""

from __future__ import annotations

import numpy as np

#: Slices are combined whole when there are at least this many rows per term of the axis.
_ROWS_PER_TERM = 8
#: numpy adds fewer than this many terms one after another (more: in pairs of partial sums).
_SEQUENTIAL = 8
#: Maxima over at most this many terms are taken slice by slice.
_MAX_TERMS = 32


def _rows(a: np.ndarray) -> int:
    return a.size // a.shape[-1] if a.shape[-1] else 0


def sum_last(a: np.ndarray) -> np.ndarray:
    """``a.sum(axis=-1)`` — the same numbers, faster for many rows of a few terms."""
    n = a.shape[-1]
    if not 1 < n < _SEQUENTIAL or _rows(a) < _ROWS_PER_TERM * n or a.strides[-1] != a.itemsize:
        return np.add.reduce(a, axis=-1)
    out = a[..., 0] + 0.0  # numpy's sum starts from +0.0 (a sum of -0.0 is 0.0)
    for j in range(1, n):
        out += a[..., j]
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
