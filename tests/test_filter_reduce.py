"""Short-axis sums and maxima (core/reduce.py) and the filter's logsumexp built on them."""

import math

import numpy as np
import pytest
from scipy.special import logsumexp as scipy_logsumexp

from actowl.core import filter as pf
from actowl.core.reduce import max_last, sum_last

pytestmark = pytest.mark.filterwarnings("ignore:invalid value encountered")

SHAPES = [
    (100, 2), (100, 3), (100, 8, 4), (800, 7), (100, 8, 8), (40, 12, 9), (3, 4), (5, 1),
    (300, 16), (200, 5, 17), (100, 51), (60, 128), (30, 40, 129), (2000, 8), (100, 23), (3, 8),
]  # fmt: skip


def awkward(shape, seed=0):
    """Values of very different sizes and signs, some ±0, ±∞ and NaN."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=shape) * np.exp(rng.normal(size=shape) * 4)
    flat = a.reshape(-1)
    picks = rng.choice(flat.size, size=min(flat.size, 12), replace=False)
    for p, v in zip(picks, [0.0, -0.0, -0.0, np.inf, -np.inf, np.nan] * 2, strict=False):
        flat[p] = v
    return a


@pytest.mark.parametrize("shape", SHAPES)
def test_sum_last_is_numpys_sum_bit_for_bit(shape):
    for seed in range(3):
        a = awkward(shape, seed)
        np.testing.assert_array_equal(sum_last(a), a.sum(axis=-1))
        # all −0: numpy's sum is +0
        z = np.full(shape, -0.0)
        np.testing.assert_array_equal(np.signbit(sum_last(z)), np.signbit(z.sum(axis=-1)))


@pytest.mark.parametrize("shape", SHAPES)
def test_sum_last_adds_like_a_plain_loop(shape):
    a = np.random.default_rng(1).random(shape)
    rows = a.reshape(-1, shape[-1])
    expected = [math.fsum(row) for row in rows]
    np.testing.assert_allclose(sum_last(a).reshape(-1), expected, rtol=1e-14)


def test_sum_last_of_a_strided_axis_is_numpys():
    a = np.random.default_rng(2).random((6, 200)).T  # last axis not contiguous
    np.testing.assert_array_equal(sum_last(a), a.sum(axis=-1))


@pytest.mark.parametrize("shape", SHAPES)
def test_max_last_is_the_maximum(shape):
    a = awkward(shape, 3)
    np.testing.assert_array_equal(max_last(a), a.max(axis=-1))
    np.testing.assert_array_equal(max_last(a, keepdims=True), a.max(axis=-1, keepdims=True))
    for row, m in zip(a.reshape(-1, shape[-1]), max_last(a).reshape(-1), strict=True):
        if np.isnan(row).any():
            assert np.isnan(m)
        else:
            assert m == max(row.tolist())


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("keepdims", [False, True])
def test_logsumexp_over_the_last_axis(shape, keepdims):
    rng = np.random.default_rng(4)
    a = rng.normal(size=shape) * 30
    a.reshape(-1)[::7] = -np.inf
    a[0] = -np.inf  # a slice of −∞ only: −∞, not NaN
    b = rng.random(shape)
    for weights in (None, b):
        got = pf.logsumexp(a, axis=-1, b=weights, keepdims=keepdims)
        with np.errstate(divide="ignore"):
            want = scipy_logsumexp(a, axis=-1, b=weights, keepdims=keepdims)
        np.testing.assert_allclose(got, want, rtol=1e-12)
        assert np.all(got[0] == -np.inf)
        # the same numbers as the general path (over an axis given as its index)
        other = pf.logsumexp(
            a[..., None],
            axis=a.ndim - 1,
            b=None if weights is None else weights[..., None],
            keepdims=keepdims,
        )
        np.testing.assert_array_equal(np.squeeze(other, -1), got)
