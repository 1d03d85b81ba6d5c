"""Evaluation metrics: the paper's ARI over concepts, owner accuracy, and for groups of
owners the exact set accuracy and the mean Jaccard index of owner sets (docs/groups.md)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Hashable, Mapping, Sequence

import numpy as np

from actowl.scenes.scene import SHARED, Scene


def adjusted_rand_index(labels_true: Sequence[Hashable], labels_pred: Sequence[Hashable]) -> float:
    """The adjusted Rand index of two labelings (Hubert & Arabie 1985), in exact integers.

    From the pair counts of the contingency table n_ij (objects with true label i and
    predicted label j), a_i = Σ_j n_ij, b_j = Σ_i n_ij and N objects:

        tp = Σ n_ij² − N,  fp = Σ_j b_j² − Σ n_ij²,  fn = Σ_i a_i² − Σ n_ij²,
        tn = N² − tp − fp − fn − N,
        ARI = 2 (tp·tn − fn·fp) / ((tp + fn)(fn + tn) + (tp + fp)(fp + tn)),

    (ordered pairs, so every count is twice the number of unordered pairs) and 1 when no pair
    is split differently (fp = fn = 0: identical partitions, one object, or none). The
    integers are Python's, so nothing overflows and the one division is the only rounding.
    """
    if len(labels_true) != len(labels_pred):
        raise ValueError("the two labelings must have the same length")
    n = len(labels_true)
    cells = Counter(zip(labels_true, labels_pred, strict=True))
    rows = Counter(labels_true)
    cols = Counter(labels_pred)
    squares = sum(c * c for c in cells.values())
    tp = squares - n
    fp = sum(c * c for c in cols.values()) - squares
    fn = sum(c * c for c in rows.values()) - squares
    tn = n * n - fp - fn - squares
    if fn == 0 and fp == 0:
        return 1.0
    return 2.0 * (tp * tn - fn * fp) / ((tp + fn) * (fn + tn) + (tp + fp) * (fp + tn))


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
    return adjusted_rand_index(true, pred)


def owner_accuracy(truth: Mapping[str, str], predicted: Mapping[str, str]) -> float:
    """Fraction of objects with a ground truth whose predicted owner equals it."""
    keys = [o for o in truth if o in predicted]
    if not keys:
        return float("nan")
    return float(np.mean([predicted[o] == truth[o] for o in keys]))


def member_set(word: str, scene: Scene) -> frozenset[str] | None:
    """The owners an answer word stands for: one owner → {owner}, a group → its members.

    ``shared`` is its own set (returned as None: equal only to itself); ``unknown`` or any
    word outside the scene's vocabulary is the empty set.
    """
    if word == SHARED:
        return None
    if word in scene.owners or word in scene.group_labels:
        return frozenset(scene.members(word))
    return frozenset()


def _keys(truth: Mapping[str, str], predicted: Mapping[str, str]) -> list[str]:
    return [o for o in truth if o in predicted]


def set_accuracy(truth: Mapping[str, str], predicted: Mapping[str, str], scene: Scene) -> float:
    """Fraction of objects whose predicted owner set equals the true one exactly.

    A group counts as the set of its members, an owner as a singleton, ``shared`` as its own
    set (:func:`member_set`). Only objects with a ground truth and a prediction count; NaN
    when there are none.
    """
    keys = _keys(truth, predicted)
    if not keys:
        return float("nan")
    hits = [member_set(predicted[o], scene) == member_set(truth[o], scene) for o in keys]
    return float(np.mean(hits))


def jaccard(a: frozenset[str] | None, b: frozenset[str] | None) -> float:
    """|a ∩ b| / |a ∪ b| of two member sets; ``shared`` (None) vs ``shared`` is 1, vs any set 0."""
    if a is None or b is None:
        return 1.0 if a is None and b is None else 0.0
    union = a | b
    return len(a & b) / len(union) if union else 0.0


def mean_jaccard(truth: Mapping[str, str], predicted: Mapping[str, str], scene: Scene) -> float:
    """Mean Jaccard index of the predicted and true member sets over the objects.

    Partial credit for a group: predicting ``taro`` for ``taro+hanako`` scores 1/2. NaN when
    no object has both a ground truth and a prediction.
    """
    keys = _keys(truth, predicted)
    if not keys:
        return float("nan")
    values = [jaccard(member_set(predicted[o], scene), member_set(truth[o], scene)) for o in keys]
    return float(np.mean(values))
