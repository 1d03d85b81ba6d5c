"""The ARI of experiments/metrics.py against scikit-learn's, the reference implementation."""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.metrics import adjusted_rand_score

from actowl.experiments.metrics import adjusted_rand_index, ownership_ari


@pytest.mark.parametrize("seed", range(40))
def test_random_labelings_match_sklearn_exactly(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 60))
    a = rng.integers(0, int(rng.integers(1, 8)), size=n).tolist()
    b = rng.integers(0, int(rng.integers(1, 8)), size=n).tolist()
    assert adjusted_rand_index(a, b) == adjusted_rand_score(a, b)


@pytest.mark.parametrize(
    ("a", "b"),
    [
        ([], []),
        ([0], [5]),
        ([0, 0, 0, 0], [1, 1, 1, 1]),  # one cluster each
        ([0, 1, 2, 3], [3, 2, 1, 0]),  # every object alone, relabelled
        ([0, 0, 0, 0], [0, 1, 2, 3]),  # all together vs all apart: 0
        ([0, 0, 1, 1], [0, 1, 0, 1]),  # worse than chance: -0.5
        ([0, 0, 1, 2], [0, 0, 1, 1]),
        (["taro", "taro", "shared", "jiro"], [2, 2, 0, 0]),  # mixed label types
    ],
)
def test_edge_cases_match_sklearn(a, b):
    assert adjusted_rand_index(a, b) == adjusted_rand_score(a, b)


def test_known_values():
    assert adjusted_rand_index([0, 0, 1, 1], [1, 1, 0, 0]) == 1.0
    assert adjusted_rand_index([0, 0, 1, 1], [0, 1, 0, 1]) == -0.5
    assert adjusted_rand_index([0, 0, 0, 0], [0, 1, 2, 3]) == 0.0


def test_large_counts_do_not_overflow():
    rng = np.random.default_rng(0)
    a = rng.integers(0, 3, size=200_000).tolist()
    b = [x if rng.random() < 0.9 else (x + 1) % 3 for x in a]
    assert adjusted_rand_index(a, b) == adjusted_rand_score(a, b)


def test_lengths_must_agree():
    with pytest.raises(ValueError, match="same length"):
        adjusted_rand_index([0, 1], [0])


def test_ownership_ari_counts_only_objects_with_a_truth():
    truth = {"a": "taro", "b": "taro", "c": "jiro"}
    ids = ["a", "b", "c", "d"]
    assert ownership_ari(truth, ids, [1, 1, 0, 1]) == 1.0
    assert np.isnan(ownership_ari({}, ids, [0, 0, 0, 0]))
