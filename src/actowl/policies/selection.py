"""Choosing the next question: the paper's IG, exact IG, IG-min, random, look-ahead, hybrid.

A selector maps the particles' answer predictives to one utility per candidate and picks
one; ties are broken with the seeded generator, never by position (docs/method.md).

Information gain is a mutual information between the particle identity Z and the answer W_a,
in nats:

    exact:  IG_a = Σ_r ω_r Σ_w p_r(w) log [p_r(w) / p̄(w)],   p̄ = Σ_r ω_r p_r
    paper:  IG_a = Σ_r ω_r (1/J) Σ_j log [p_r(W^{rj}) / p̄(W^{rj})],   W^{rj} ~ p_r

The paper's equation sums over j without 1/J; dividing by J makes the estimate a mutual
information that does not grow with J and converges to the exact value.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

SELECTORS = (
    "paper-ig",
    "exact-ig",
    "ig-min",
    "random",
    "lookahead",
    "expected-accuracy",
    "hybrid",
)
#: The look-ahead selectors and the criterion of :func:`lookahead_gain` each uses.
LOOKAHEADS = {"lookahead": "entropy", "expected-accuracy": "accuracy"}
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


def hybrid_utility(pred: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Exact IG plus the probability that the current guess about the object is wrong.

    IG_a is what the answer teaches about the particles — which clustering, which weights —
    and is ≈ 0 for an object whose concept has no answer yet, since every particle predicts
    it equally uniformly. 1 − max_w p̄(w_a = w) is the expected number of owners the answer
    corrects on the object itself, largest exactly there. One nat counts as one object (the
    saving is flat between weights 0.5 and 2: docs/improvements.md).

    Parameters
    ----------
    pred : array of shape (R, A, W)
    weights : array of shape (R,)

    Returns
    -------
    array of shape (A,)
    """
    mix = np.einsum("r,raw->aw", weights, pred)
    return exact_ig(pred, weights) + (1.0 - mix.max(axis=1))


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
    utilities: np.ndarray | None = None,
) -> Selection:
    """Apply a selector to the answer predictives of the candidates.

    Parameters
    ----------
    rng : numpy.random.Generator
    selector : one of SELECTORS
    pred : array of shape (R, A, W)
    weights : array of shape (R,)
    n_samples : int
        J for ``paper-ig``.
    utilities : array of shape (A,), optional
        Precomputed utilities (``lookahead`` needs the whole model: see
        :func:`lookahead_gain`); the best is chosen with the seeded tie-break.
    """
    A = pred.shape[1]
    if A == 0:
        raise ValueError("no candidates to choose from")
    if selector == "random":
        utilities = np.full(A, 1.0 / A)
        return Selection(int(rng.integers(A)), utilities, A)
    if selector in LOOKAHEADS:
        if utilities is None:
            raise ValueError(f"the {selector} selector needs its utilities (see lookahead_gain)")
    elif selector == "paper-ig":
        utilities = paper_ig(rng, pred, weights, n_samples)
    elif selector in ("exact-ig", "ig-min"):
        utilities = exact_ig(pred, weights)
    elif selector == "hybrid":
        utilities = hybrid_utility(pred, weights)
    else:
        raise ValueError(f"unknown selector {selector!r} (expected one of {', '.join(SELECTORS)})")
    if selector == "ig-min":
        index, tied = rand_argmax(rng, -utilities)
    else:
        index, tied = rand_argmax(rng, utilities)
    return Selection(index, utilities, tied)


def _entropy(p: np.ndarray, axis: int = -1) -> np.ndarray:
    return -np.sum(p * np.log(np.maximum(p, _TINY)), axis=axis)


def lookahead_gain(
    weights: np.ndarray,
    pred: np.ndarray,
    q_all: np.ndarray,
    counts: np.ndarray,
    c_cand: np.ndarray,
    cand_index: np.ndarray,
    word_probs: Callable[[np.ndarray], np.ndarray],
    *,
    criterion: str = "entropy",
    local: bool = False,
    chunk: int | None = None,
) -> np.ndarray:
    """Expected improvement of every object's owner marginal after each candidate's answer.

    For candidate a and each possible answer w, the particles are reweighted by p_r(w) and
    the answer counts of the concept a sits in (in each particle) gain w; the table p(u | l)
    is recomputed from the new counts with ``word_probs`` — so an answer moves a's
    cluster-mates and, with the elimination prior, also tells the concepts without an
    answer that w is taken. The new marginal of object m is

        P'_m(u | a, w) = Σ_r ω'_r Σ_l q_m[r, l] p'_{r,a,w}(u | l),   ω'_r ∝ ω_r p_r(w),

    and a itself becomes certain. With ``criterion="entropy"`` the gain is
    Σ_m H(P_m) − Σ_w p̄(w) Σ_m H(P'_m(· | a, w)) in nats; with ``"accuracy"`` it is the
    expected increase of Σ_m max_u P_m(u), the expected number of objects whose most probable
    owner is right.

    Parameters
    ----------
    weights : (R,)
    pred : (R, A, W)
        p_r(w_a = w) for the candidates.
    q_all : (R, N, L)
        p(C_m = l | ...) for every object (the read-out's conditional).
    counts : (R, L, W)
        Answer counts per concept in every particle.
    c_cand : (R, A) of int
        The concept of each candidate in each particle.
    cand_index : (A,) of int
        The candidates' object indices (0..N-1).
    word_probs : callable
        counts of shape (..., L, W) → p(u | l) of the same shape (the read-out's table,
        :func:`actowl.core.predictive.word_probabilities`).
    criterion : {"entropy", "accuracy"}
    local : bool
        True when ``word_probs`` computes each concept's row from that row's counts alone
        (no elimination prior): only the row of a's concept changes, which is much cheaper.
    chunk : int, optional
        Candidates per vectorised block (default: as many as fit in about 16 M numbers).

    Returns
    -------
    (A,)
    """
    if criterion not in ("entropy", "accuracy"):
        raise ValueError(
            f"unknown look-ahead criterion {criterion!r} (expected entropy or accuracy)"
        )
    R, A, W = pred.shape
    N, L = q_all.shape[1], q_all.shape[2]
    if chunk is None:
        chunk = max(1, int(16_000_000 // max(1, R * W * max(N * W, L * W * 2))))

    def score(P: np.ndarray) -> np.ndarray:
        if criterion == "entropy":
            return -_entropy(P).sum(axis=-1)
        return P.max(axis=-1).sum(axis=-1)

    pw = word_probs(counts)  # (R, L, W)
    base = np.einsum("rml,rlu->rmu", q_all, pw)  # (R, N, W)
    now = score(np.einsum("r,rmu->mu", weights, base))
    out = np.empty(A)
    rows = np.arange(R)[:, None]
    eye = np.eye(W)
    for start in range(0, A, chunk):
        sl = slice(start, min(A, start + chunk))
        c = c_cand[:, sl]  # (R, a)
        a_n = c.shape[1]
        mix = np.einsum("r,raw->aw", weights, pred[:, sl])  # (a, W)
        w_new = weights[:, None, None] * pred[:, sl] / np.maximum(mix, _TINY)[None]  # (R, a, W)
        # Σ_r ω'_r base_r as one matrix product (BLAS): (aW, NU)
        after = (w_new.reshape(R, a_n * W).T @ base.reshape(R, N * W)).reshape(a_n, W, N, W)
        if local:
            # only the row of a's concept changes: (R, a, W, U)
            row = counts[rows, c][:, :, None, None, :]  # (R, a, 1, 1, U)
            delta = (word_probs(row + eye[:, None, :]) - word_probs(row))[:, :, :, 0, :]
            g = q_all[rows[:, :, None], np.arange(N)[None, None, :], c[:, :, None]]  # (R, a, N)
            wd = (w_new[..., None] * delta).transpose(1, 0, 2, 3).reshape(a_n, R, W * W)
            after += (g.transpose(1, 2, 0) @ wd).reshape(a_n, N, W, W).transpose(0, 2, 1, 3)
        else:
            # every row may change (a claimed word, with elimination): (R, a, W, L, U)
            new = np.broadcast_to(counts[:, None, None], (R, a_n, W, L, W)).copy()
            new[rows, np.arange(a_n)[None, :], :, c, :] += eye
            delta = word_probs(new) - pw[:, None, None]
            wd = (w_new[..., None, None] * delta).transpose(0, 3, 1, 2, 4)  # (R, L, a, W, U)
            term2 = q_all.transpose(1, 0, 2).reshape(N, R * L) @ wd.reshape(R * L, -1)
            after += term2.reshape(N, a_n, W, W).transpose(1, 2, 0, 3)
        own = cand_index[sl]
        after[np.arange(a_n), :, own] = eye[0]  # the asked object becomes certain
        out[sl] = np.einsum("aw,aw->a", mix, score(after)) - now
    return out
