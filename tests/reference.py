"""Slow, obviously-right reference implementations used only by the tests.

Everything here recomputes statistics from raw assignments with plain Python loops, so it
shares no vectorised code with the library.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy.special import gammaln, logsumexp


def log_polya_sequence(counts: np.ndarray, conc: float) -> float:
    """log p of a sequence of categorical draws with counts n under a symmetric Dirichlet(conc)."""
    n = counts.sum()
    k = counts.size
    return float(
        gammaln(k * conc) - gammaln(n + k * conc) + np.sum(gammaln(counts + conc) - gammaln(conc))
    )


def log_niw_marginal(
    xs: np.ndarray, m0: np.ndarray, kappa0: float, v0: np.ndarray, nu0: float
) -> float:
    """log p(x_1..x_n) of points under a NIW prior (closed form, directly from the points)."""
    n, d = xs.shape if xs.size else (0, m0.size)
    if n == 0:
        return 0.0
    xbar = xs.mean(axis=0)
    s = sum(np.outer(x - xbar, x - xbar) for x in xs)
    kn = kappa0 + n
    nun = nu0 + n
    vn = v0 + s + (kappa0 * n / kn) * np.outer(xbar - m0, xbar - m0)

    def lmvgamma(a: float) -> float:
        return d * (d - 1) / 4 * math.log(math.pi) + sum(
            math.lgamma(a + (1 - j) / 2) for j in range(1, d + 1)
        )

    return (
        -n * d / 2 * math.log(math.pi)
        + lmvgamma(nun / 2)
        - lmvgamma(nu0 / 2)
        + nu0 / 2 * np.linalg.slogdet(v0)[1]
        - nun / 2 * np.linalg.slogdet(vn)[1]
        + d / 2 * math.log(kappa0 / kn)
    )


def log_joint(C, I, x, o, w, *, L, K, W, h, m0, v0, fixed=None):
    """log p(C, i, x, o, w) of the collapsed model with all modality weights 1.

    o is a list of multi-hot vectors; w a list of word indices or -1.
    """
    N = len(C)
    n_l = np.array([sum(1 for c in C if c == l) for l in range(L)], dtype=float)
    total = float(
        gammaln(h.gamma)
        - gammaln(N + h.gamma)
        + np.sum(gammaln(n_l + h.gamma / L) - gammaln(h.gamma / L))
    )
    for l in range(L):
        n_lk = np.array(
            [sum(1 for c, i in zip(C, I) if c == l and i == k) for k in range(K)], dtype=float
        )
        total += log_polya_sequence(n_lk, h.lam / K)
        # attributes: multinomial coefficient per object times a Polya over tokens
        members = [n for n in range(N) if C[n] == l]
        tok = np.zeros(len(o[0]))
        for n in members:
            tok += o[n]
            total += math.lgamma(o[n].sum() + 1) - sum(math.lgamma(v + 1) for v in o[n])
        total += log_polya_sequence(tok, h.alpha)
        ans = np.zeros(W)
        for n in members:
            if w[n] >= 0:
                ans[w[n]] += 1
        total += log_polya_sequence(ans, h.beta)
    for k in range(K):
        pts = np.array([x[n] for n in range(N) if I[n] == k]).reshape(-1, 2)
        total += log_niw_marginal(pts, m0, h.kappa0, v0, h.nu0)
    return total


def enumerate_posterior(x, o, w, *, L, K, W, h, m0, v0, fixed=None):
    """Every assignment (C, i) with its normalised posterior probability."""
    N = len(x)
    i_choices = [
        [fixed[n]] if fixed is not None and fixed[n] >= 0 else list(range(K)) for n in range(N)
    ]
    rows = []
    for C in itertools.product(range(L), repeat=N):
        for I in itertools.product(*i_choices):
            rows.append((C, I, log_joint(C, I, x, o, w, L=L, K=K, W=W, h=h, m0=m0, v0=v0)))
    lp = np.array([r[2] for r in rows])
    p = np.exp(lp - logsumexp(lp))
    return [(r[0], r[1], pi) for r, pi in zip(rows, p)]
