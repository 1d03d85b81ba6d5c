"""Conformal owner sets: a set of labels per object that holds the true owner at a chosen level.

Split conformal prediction (Vovk et al. 2005; Angelopoulos & Bates 2021, §1) on the answers
so far. Before each first answer about an object the learner records the probability p̂ its
read-out gave the answer it then got (:attr:`actowl.engine.state.Record.predictions`); the
nonconformity score of that answer is s = 1 − p̂. With n scores and a level 1 − α, the
threshold is the ⌈(n + 1)(1 − α)⌉-th smallest score q̂, and an object's conformal set is

    Γ(x) = {w : 1 − p(w | x) ≤ q̂}  =  {w : p(w | x) ≥ 1 − q̂}

(the "least ambiguous set" score, which gives the smallest sets on average; Sadinle et al.
2019). A set is never empty: the most probable label is always in it (a superset keeps the
guarantee).

Guarantee: if the n scored objects and a new object are exchangeable, the new object's true
owner is in its set with probability ≥ 1 − α (marginally over the objects). When
⌈(n + 1)(1 − α)⌉ > n the threshold is +∞ and every set holds every label — the guarantee
cannot be given yet from n answers (n ≥ ⌈1/α⌉ − 1 are needed). The answers are chosen by the
selector, not at random, so exchangeability is an assumption; the benchmark measures the
coverage on the objects not yet answered (``benchmarks/owner_set_coverage.py``).
"""

from __future__ import annotations

import math

import numpy as np

#: The default level 1 − α of the conformal owner sets.
LEVEL = 0.9


def check_level(level: float) -> float:
    """``level`` as a float in (0, 1), or ValueError naming it."""
    level = float(level)
    if not (math.isfinite(level) and 0.0 < level < 1.0):
        raise ValueError(f"conformal level must be in (0, 1), got {level!r}")
    return level


def threshold(scores: np.ndarray, level: float) -> float:
    """The split-conformal threshold q̂ of the nonconformity scores at ``level`` = 1 − α.

    Parameters
    ----------
    scores : array of shape (n,)
        Nonconformity scores 1 − p̂ of the answers so far.
    level : float in (0, 1)

    Returns
    -------
    float
        The ⌈(n + 1) level⌉-th smallest score; +inf when that rank exceeds n.
    """
    level = check_level(level)
    s = np.sort(np.asarray(scores, dtype=float).ravel())
    rank = math.ceil((s.size + 1) * level - 1e-12)
    if rank > s.size:
        return math.inf
    return float(s[rank - 1])


def sets(probs: np.ndarray, q_hat: float) -> np.ndarray:
    """Membership of every label in every object's conformal set, shape (N, W) of bool.

    ``probs`` (N, W): the read-out the scores were taken from. Label w is in object n's set
    when 1 − p(w) ≤ q̂; the most probable label always is.
    """
    probs = np.asarray(probs, dtype=float)
    member = (1.0 - probs) <= q_hat + 1e-12
    top = np.argmax(probs, axis=1)
    member[np.arange(probs.shape[0]), top] = True
    return member


def all_singletons(probs: np.ndarray, q_hat: float) -> bool:
    """True when every row's conformal set is one label (no rows: True)."""
    if probs.shape[0] == 0:
        return True
    return bool((sets(probs, q_hat).sum(axis=1) == 1).all())
