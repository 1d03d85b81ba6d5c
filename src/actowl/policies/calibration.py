"""Calibration of the read-out: how often an object departs from what the model expects.

The generative model says an object's owner follows its concept. In a real room some objects
do not (a cup left on another person's desk, a colour nobody else uses): the model is then
sure and wrong. ``calibration="deviation"`` adds that possibility to the read-out. An object
nobody has answered about deviates with probability ε, and then its owner is anyone but the
one the model expects — any word u with probability (1 − P(u | n)) / (W − 1):

    P_cal(u | n) = (1 − ε) P(u | n) + ε (1 − P(u | n)) / (W − 1)

ε is learned from the session's own record. Before each first answer about an object the
learner writes down its most probable owner for that object and that owner's probability p_k
(a prediction made before the answer was known, so the record is out of sample). Whether the
guess turned out right is a Bernoulli draw with probability (1 − ε) p_k + ε d_k, d_k =
(1 − p_k) / (W − 1), the calibrated probability of that guess; so

    ε̂ = argmax_ε  Σ_k log Bernoulli(right_k; (1 − ε) p_k + ε d_k)
                  + log Beta(ε; m·s + 1, (1 − m)·s + 1),

computed by EM over "deviated or not" — the prior is s answers' worth of deviations at rate m.
A sure guess that turned out wrong is strong evidence for a larger ε, a sure one that was right
is evidence against, an unsure one says little either way, so the prior speaks until the
answers do. The record is of the guess, not of the probability of the answer: with many owners
an unsure prediction gives the true owner more than 1/W almost always, and counting that as
evidence against deviations would make a learner that asks its unsure objects first believe
the sure ones too much (measured in docs/improvements.md).

The mixture never changes the order of an object's owners (for ε < (W − 1)/W), only how sure
the learner says it is — which is what the confidence stop and the calibration error read.
"""

from __future__ import annotations

import numpy as np

# the names and the prior are defined without numpy (the settings and --help read them)
from actowl.policies.spec import CALIBRATIONS as CALIBRATIONS
from actowl.policies.spec import DEVIATION_PRIOR as DEVIATION_PRIOR
from actowl.policies.spec import check_prior as check_prior

_TINY = 1e-300


def deviation_rate(
    p_top: np.ndarray,
    right: np.ndarray,
    n_words: int,
    prior: tuple[float, float] = DEVIATION_PRIOR,
    *,
    iterations: int = 500,
    tol: float = 1e-10,
) -> float:
    """The MAP deviation rate ε from out-of-sample guesses and whether they were right.

    Parameters
    ----------
    p_top : array of shape (K,)
        The probability of the most probable owner, before the answer was known.
    right : bool array of shape (K,)
        Whether the answer was that owner.
    n_words : int
        W, the number of answer words (owners, groups and ``shared``); at least 2.
    prior : (mean, strength)
        ``strength`` answers' worth of deviations at rate ``mean`` (with no answers ε̂ is
        ``mean``).

    Returns
    -------
    float in (0, 1)
    """
    check_prior(prior)
    mean, strength = prior
    if n_words < 2:
        raise ValueError("the deviation rate needs at least two answer words")
    p = np.clip(np.asarray(p_top, dtype=float), 0.0, 1.0)
    ok = np.asarray(right, dtype=bool)
    if p.shape != ok.shape:
        raise ValueError("p_top and right must have the same shape")
    d = (1.0 - p) / (n_words - 1)
    keep = np.where(ok, p, 1.0 - p)  # likelihood of the outcome if the object follows the model
    dev = np.where(ok, d, 1.0 - d)  # ... and if it deviates
    eps = mean
    for _ in range(iterations):
        r = eps * dev / np.maximum((1.0 - eps) * keep + eps * dev, _TINY)
        new = float((r.sum() + mean * strength) / (p.size + strength))
        if abs(new - eps) < tol:
            return new
        eps = new
    return eps


def calibrate(probs: np.ndarray, eps: float, unanswered: np.ndarray) -> np.ndarray:
    """P_cal = (1 − ε) P + ε (1 − P) / (W − 1) on the unanswered rows; answered rows are kept.

    Parameters
    ----------
    probs : array of shape (N, W)
    eps : float
    unanswered : bool array of shape (N,)

    Returns
    -------
    array of shape (N, W), rows summing to 1
    """
    out = probs.copy()
    W = probs.shape[1]
    p = probs[unanswered]
    out[unanswered] = (1.0 - eps) * p + eps * (1.0 - p) / (W - 1)
    return out
