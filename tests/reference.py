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


def log_joint(
    C,
    I,
    x,
    o,
    w,
    *,
    L,
    K,
    W,
    h,
    m0,
    v0,
    fixed=None,
    w_position=1.0,
    w_attribute=1.0,
    w_answer=1.0,
    w_phi=1.0,
    block_of_dim=None,
    block_weights=None,
):
    """log p(C, i, x, o, w) of the collapsed model, tempered by the modality weights.

    o is a list of multi-hot vectors; w a list of word indices or -1. The weights are
    exponents on each modality's likelihood (METHOD.md): the joint is
    p(C) p(i | C)^ω_φ p(x | i)^ω_p p(o | C)^ω_o p(w | C)^ω_w, each factor computed in closed
    form from the raw assignments (all weights 1: the paper's untempered joint). With
    ``block_of_dim`` and ``block_weights`` the attributes are one Dirichlet-multinomial per
    block (one value per block at most), p(o | C) = Π_b p(o_b | C)^ω_b, and ω_o is unused.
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
        total += w_phi * log_polya_sequence(n_lk, h.lam / K)
        # attributes: multinomial coefficient per object times a Polya over tokens
        members = [n for n in range(N) if C[n] == l]
        tok = np.zeros(len(o[0]))
        attr = 0.0
        for n in members:
            tok += o[n]
            attr += math.lgamma(o[n].sum() + 1) - sum(math.lgamma(v + 1) for v in o[n])
        if block_weights is None:
            total += w_attribute * (attr + log_polya_sequence(tok, h.alpha))
        else:
            for b, wb in enumerate(block_weights):
                dims = [d for d in range(len(tok)) if block_of_dim[d] == b]
                total += wb * log_polya_sequence(tok[dims], h.alpha)
        ans = np.zeros(W)
        for n in members:
            if w[n] >= 0:
                ans[w[n]] += 1
        total += w_answer * log_polya_sequence(ans, h.beta)
    for k in range(K):
        pts = np.array([x[n] for n in range(N) if I[n] == k]).reshape(-1, 2)
        total += w_position * log_niw_marginal(pts, m0, h.kappa0, v0, h.nu0)
    return total


def enumerate_posterior(x, o, w, *, L, K, W, h, m0, v0, fixed=None, **weights):
    """Every assignment (C, i) with its normalised posterior probability.

    ``weights`` (w_position, w_attribute, w_answer, w_phi) temper the joint as in
    :func:`log_joint`.
    """
    N = len(x)
    i_choices = [
        [fixed[n]] if fixed is not None and fixed[n] >= 0 else list(range(K)) for n in range(N)
    ]
    rows = []
    for C in itertools.product(range(L), repeat=N):
        for I in itertools.product(*i_choices):
            lj = log_joint(C, I, x, o, w, L=L, K=K, W=W, h=h, m0=m0, v0=v0, **weights)
            rows.append((C, I, lj))
    lp = np.array([r[2] for r in rows])
    p = np.exp(lp - logsumexp(lp))
    return [(r[0], r[1], pi) for r, pi in zip(rows, p)]


def exact_marginals(rows, w, W, beta):
    """Co-clustering P(C_a = C_b) and owner marginals from enumerated posterior rows.

    The owner of object n in an assignment is read from the answers in its concept
    (its own included): p(u | C) = (n_{C_n, u} + β) / (n_{C_n} + Wβ), untempered.
    """
    N = len(w)
    co = np.zeros((N, N))
    own = np.zeros((N, W))
    for C, _I, p in rows:
        for a in range(N):
            for b in range(N):
                co[a, b] += p * (C[a] == C[b])
            counts = np.zeros(W)
            for m in range(N):
                if C[m] == C[a] and w[m] >= 0:
                    counts[w[m]] += 1
            own[a] += p * (counts + beta) / (counts.sum() + W * beta)
    return co, own
