"""Evaluation metrics: the paper's ARI over concepts, and owner accuracy."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from sklearn.metrics import adjusted_rand_score


def ownership_ari(
    truth: Mapping[str, str], object_ids: Sequence[str], concepts: Sequence[int] | np.ndarray
) -> float:
    """ARI of predicted concepts against the true owners (each owner one label, shared one).

    Only objects with a ground truth count.

    Parameters
    ----------
    truth : mapping of object id -> owner or ``shared``
    object_ids : sequence of str, length N
    concepts : array of shape (N,)
        Predicted cluster label of every object (e.g. the MAP particle's C_n).
    """
    pairs = [(truth[o], int(c)) for o, c in zip(object_ids, concepts, strict=True) if o in truth]
    if not pairs:
        return float("nan")
    true, pred = zip(*pairs, strict=True)
    return float(adjusted_rand_score(list(true), list(pred)))


def owner_accuracy(truth: Mapping[str, str], predicted: Mapping[str, str]) -> float:
    """Fraction of objects with a ground truth whose predicted owner equals it."""
    keys = [o for o in truth if o in predicted]
    if not keys:
        return float("nan")
    return float(np.mean([predicted[o] == truth[o] for o in keys]))
