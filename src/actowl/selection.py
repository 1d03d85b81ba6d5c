"""Choosing the next question: the paper's IG, exact IG, IG-min and random.

A selector maps the particles' answer predictives to one utility per candidate and picks
one; ties are broken with the seeded generator, never by position (METHOD.md).

Information gain is a mutual information between the particle identity Z and the answer W_a,
in nats:

    exact:  IG_a = Σ_r ω_r Σ_w p_r(w) log [p_r(w) / p̄(w)],   p̄ = Σ_r ω_r p_r
    paper:  IG_a = Σ_r ω_r (1/J) Σ_j log [p_r(W^{rj}) / p̄(W^{rj})],   W^{rj} ~ p_r

The paper's equation sums over j without 1/J; dividing by J makes the estimate a mutual
information that does not grow with J and converges to the exact value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SELECTORS = ("paper-ig", "exact-ig", "ig-min", "random")
TIE_TOLERANCE = 1e-9
_TINY = 1e-300


@dataclass(frozen=True)
class Selection:
    """The outcome of a selector.

    Attributes
    ----------
    index : int
        Position of the chosen candidate in the candidate array.
    utilities : array of shape (A,)
        Every candidate's utility (IG in nats for the IG selectors; the selection probability
        for random).
    tied : int
        How many candidates shared the best utility (1 = no tie).
    """

    index: int
    utilities: np.ndarray
    tied: int


def exact_ig(pred: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Exact IG by enumerating the answer words.

    Parameters
    ----------
    pred : array of shape (R, A, W)
        p_r(w_a = w).
    weights : array of shape (R,)
        Normalised particle weights.

    Returns
    -------
    array of shape (A,)
    """
    mix = np.einsum("r,raw->aw", weights, pred)
    ratio = np.log(np.maximum(pred, _TINY)) - np.log(np.maximum(mix, _TINY))[None]
    ig = np.einsum("r,raw->a", weights, pred * ratio)
    return np.maximum(ig, 0.0)


def paper_ig(
    rng: np.random.Generator, pred: np.ndarray, weights: np.ndarray, n_samples: int
) -> np.ndarray:
    """The paper's IG estimator with J pseudo-answers per particle and candidate, divided by J.

    Parameters
    ----------
    rng : numpy.random.Generator
    pred : array of shape (R, A, W)
    weights : array of shape (R,)
    n_samples : int
        J (the paper: 10).

    Returns
    -------
    array of shape (A,)
    """
    if n_samples < 1:
        raise ValueError("the number of pseudo-answers J must be at least 1")
    R, A, W = pred.shape
    mix = np.einsum("r,raw->aw", weights, pred)
    cdf = np.cumsum(pred, axis=2)
    u = rng.random((R, A, n_samples)) * cdf[:, :, -1:]
    draws = np.minimum((cdf[:, :, None, :] < u[..., None]).sum(axis=3), W - 1)  # (R, A, J)
    p_r = np.take_along_axis(pred, draws, axis=2)
    p_bar = np.take_along_axis(np.broadcast_to(mix, (R, A, W)), draws, axis=2)
    terms = np.log(np.maximum(p_r, _TINY)) - np.log(np.maximum(p_bar, _TINY))
    return np.einsum("r,ra->a", weights, terms.mean(axis=2))


def rand_argmax(
    rng: np.random.Generator, values: np.ndarray, tol: float = TIE_TOLERANCE
) -> tuple[int, int]:
    """Index of a maximum of ``values``, ties (within ``tol``) broken uniformly at random.

    Returns
    -------
    (index, number of tied maxima)
    """
    if values.size == 0:
        raise ValueError("no candidates to choose from")
    best = np.flatnonzero(values >= values.max() - tol)
    return int(best[rng.integers(best.size)]) if best.size > 1 else int(best[0]), int(best.size)


def select(
    rng: np.random.Generator,
    selector: str,
    pred: np.ndarray,
    weights: np.ndarray,
    *,
    n_samples: int = 10,
) -> Selection:
    """Apply a selector to the answer predictives of the candidates.

    Parameters
    ----------
    rng : numpy.random.Generator
    selector : {"paper-ig", "exact-ig", "ig-min", "random"}
    pred : array of shape (R, A, W)
    weights : array of shape (R,)
    n_samples : int
        J for ``paper-ig``.
    """
    A = pred.shape[1]
    if A == 0:
        raise ValueError("no candidates to choose from")
    if selector == "random":
        utilities = np.full(A, 1.0 / A)
        return Selection(int(rng.integers(A)), utilities, A)
    if selector == "paper-ig":
        utilities = paper_ig(rng, pred, weights, n_samples)
    elif selector in ("exact-ig", "ig-min"):
        utilities = exact_ig(pred, weights)
    else:
        raise ValueError(f"unknown selector {selector!r} (expected one of {', '.join(SELECTORS)})")
    if selector == "ig-min":
        index, tied = rand_argmax(rng, -utilities)
    else:
        index, tied = rand_argmax(rng, utilities)
    return Selection(index, utilities, tied)
