"""Choosing the next question: the paper's IG, exact IG, IG-min and random.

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

from dataclasses import dataclass

import numpy as np

SELECTORS = ("paper-ig", "exact-ig", "ig-min", "random", "lookahead")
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
    utilities: np.ndarray | None = None,
) -> Selection:
    """Apply a selector to the answer predictives of the candidates.

    Parameters
    ----------
    rng : numpy.random.Generator
    selector : {"paper-ig", "exact-ig", "ig-min", "random", "lookahead"}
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
    if selector == "lookahead":
        if utilities is None:
            raise ValueError("the lookahead selector needs its utilities (see lookahead_gain)")
    elif selector == "paper-ig":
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


def _entropy(p: np.ndarray, axis: int = -1) -> np.ndarray:
    return -np.sum(p * np.log(np.maximum(p, _TINY)), axis=axis)


def lookahead_gain(
    weights: np.ndarray,
    pred: np.ndarray,
    q_all: np.ndarray,
    pw: np.ndarray,
    counts: np.ndarray,
    c_cand: np.ndarray,
    cand_index: np.ndarray,
    beta: float,
    *,
    chunk: int = 64,
) -> np.ndarray:
    """Expected reduction of the entropy of every object's owner marginal after each answer.

    For candidate a and each possible answer w, the particles are reweighted by p_r(w) and
    the answer counts of the concept a sits in (in each particle) gain w — so an answer also
    moves a's cluster-mates. The new marginal of object m is

        P'_m(u | a, w) = Σ_r ω'_r [Σ_l q_m[r, l] p(u | l) + q_m[r, C_a] (p'(u | C_a) − p(u | C_a))],

    with ω'_r ∝ ω_r p_r(w), and a itself becomes certain. The gain is
    Σ_m H(P_m) − Σ_w p̄(w) Σ_m H(P'_m(· | a, w)), in nats.

    Parameters
    ----------
    weights : (R,)
    pred : (R, A, W)
        p_r(w_a = w) for the candidates.
    q_all : (R, N, L)
        p(C_m = l | ...) for every object (the read-out's conditional).
    pw : (R, L, W)
        p(u | l) in every particle (with the read-out's prior; the change an answer makes is
        computed from the plain Dirichlet estimate).
    counts : (R, L, W)
        Answer counts per concept in every particle.
    c_cand : (R, A) of int
        The concept of each candidate in each particle.
    cand_index : (A,) of int
        The candidates' object indices (0..N-1).
    beta : float

    Returns
    -------
    (A,)
    """
    R, A, W = pred.shape
    base = np.einsum("rml,rlu->rmu", q_all, pw)  # (R, N, W)
    now = np.einsum("r,rmu->mu", weights, base)
    h_now = _entropy(now).sum()
    out = np.empty(A)
    rows = np.arange(R)[:, None]
    total = counts.sum(axis=2)  # (R, L)
    for start in range(0, A, chunk):
        sl = slice(start, min(A, start + chunk))
        c = c_cand[:, sl]  # (R, a)
        mix = np.einsum("r,raw->aw", weights, pred[:, sl])  # (a, W)
        w_new = weights[:, None, None] * pred[:, sl] / np.maximum(mix, _TINY)[None]  # (R, a, W)
        n_c = counts[rows, c]  # (R, a, W)
        t_c = total[rows, c][..., None]  # (R, a, 1)
        p_old = (n_c + beta) / (t_c + W * beta)  # (R, a, U), the plain estimate
        eye = np.eye(W)
        # p'(u | C_a) after answer w: (R, a, W_answer, U)
        p_new = (n_c[:, :, None, :] + eye[None, None] + beta) / (t_c[..., None] + 1.0 + W * beta)
        delta = p_new - p_old[:, :, None, :]
        g = q_all[
            rows[:, :, None], np.arange(q_all.shape[1])[None, None, :], c[:, :, None]
        ]  # (R, a, N)
        term1 = np.einsum("raw,rmu->awmu", w_new, base)
        term2 = np.einsum("raw,ram,rawu->awmu", w_new, g, delta, optimize=True)
        h_after = _entropy(term1 + term2)  # (a, W, N)
        own = cand_index[sl]
        h_after[np.arange(own.size), :, own] = 0.0
        out[sl] = h_now - np.einsum("aw,aw->a", mix, h_after.sum(axis=2))
    return out
