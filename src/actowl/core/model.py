"""Collapsed predictive distributions of the ownership model (docs/method.md, "Generative model").

Every parameter of the paper's generative model (π, φ_l, μ_k, Σ_k, ϕ_l, η_l) is integrated
out, so each modality enters through a posterior predictive that depends only on sufficient
statistics. Each function here is pure, broadcasts over leading axes (particles, candidates,
concepts, components) and works in log space.
"""

from __future__ import annotations

import math

import numpy as np

from actowl.core.reduce import sum_last

# defined without numpy (the settings read it); the model's modules take it from here too
from actowl.core.spec import Hyperparameters as Hyperparameters

Array = np.ndarray


# -- Gamma-function ratios ------------------------------------------------------------------
def log_rising(x: Array | float, m: Array | float) -> Array:
    """log Γ(x + m) − log Γ(x) = Σ_{j<m} log(x + j), the log rising factorial, for integer m ≥ 0.

    Every Gamma ratio of the collapsed predictives (Pólya, Student-t in 2-D) is of this kind:
    a count added to a count. A sum of m logs (m is a token or sighting count, a few at most)
    instead of a log-Gamma, which keeps scipy off the path. Broadcasts.
    """
    x = np.asarray(x, dtype=float)
    if np.ndim(m) == 0:
        k = float(m)
        if k < 0 or k != math.floor(k):
            raise ValueError("log_rising needs whole, non-negative increments")
        if k <= _PRODUCT_TERMS:
            # one increment for every entry (the filter's hot path): the log of a short product
            if k == 0:
                return np.zeros(x.shape)
            acc = x
            for j in range(1, int(k)):
                acc = acc * (x + j)
            return np.log(acc)
    m = np.asarray(m, dtype=float)
    if np.any(m < 0) or np.any(m != np.floor(m)):
        raise ValueError("log_rising needs whole, non-negative increments")
    out = np.zeros(np.broadcast_shapes(x.shape, m.shape))
    every = int(m.min()) if m.size else 0  # terms every entry has
    for j in range(int(m.max(initial=0.0))):
        out = out + (np.log(x + j) if j < every else np.where(j < m, np.log(x + j), 0.0))
    return out


#: Up to this many factors, a rising factorial is one product and one log (no overflow: the
#: counts it multiplies are at most the number of objects).
_PRODUCT_TERMS = 8


def log_gamma_ratio(x: Array | float, m: Array | float) -> Array:
    """log Γ(x + m) − log Γ(x) for any m ≥ 0, elementwise (0 where m = 0). Broadcasts.

    :func:`log_rising` for the counts of a whole marginal likelihood, which reach the number
    of objects: one pair of log-Gammas per non-zero entry instead of m logs.
    """
    x, m = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(m, dtype=float))
    if np.any(m < 0):
        raise ValueError("log_gamma_ratio needs non-negative increments")
    out = np.zeros(x.shape)
    nz = m != 0
    lgamma = np.frompyfunc(math.lgamma, 1, 1)
    out[nz] = lgamma(x[nz] + m[nz]).astype(float) - lgamma(x[nz]).astype(float)
    return out


def log_factorial(m: Array | float) -> Array:
    """log m! = :func:`log_rising` (1, m) for whole m ≥ 0."""
    if np.ndim(m) == 0:
        k = float(m)
        if k < 0 or k != math.floor(k):
            raise ValueError("log_factorial needs a whole, non-negative number")
        return np.asarray(math.lgamma(k + 1.0))
    return log_rising(1.0, m)


# -- concept and component priors -------------------------------------------------------
def log_concept_prior(
    n_l: Array, n_total: Array | float, gamma: float, n_concepts: int | None = None
) -> Array:
    """log p(C_n = l | C_{-n}) = log (n_l + γ/L) / (N_{-n} + γ) — weak-limit Dirichlet.

    The paper's Eqs. (1) and (7), π ~ Dir(γ) and C_n ~ Cat(π), with π integrated out
    (METHOD.md, "Generative model"). The one place this prior is written: the filter's
    sequential table, the leave-one-out conditionals and the weight learning call it.

    Parameters
    ----------
    n_l : array of shape (..., L)
        Objects per concept, excluding n.
    n_total : array broadcastable to (...) or float
        N_{-n}, the number of other assigned objects.
    n_concepts : int, optional
        L, when ``n_l`` holds only some of the concepts (default: its last axis).
    """
    L = n_l.shape[-1] if n_concepts is None else n_concepts
    return np.log(n_l + gamma / L) - np.log(np.asarray(n_total, dtype=float) + gamma)[..., None]


def log_component_given_concept(
    n_lk: Array, n_l: Array, lam: float, n_components: int | None = None
) -> Array:
    """log p(i_n = k | C_n = l) = log (n_lk + λ/K) / (n_l + λ) — truncated DP (weak limit): φ.

    The paper's Eqs. (4) and (8), φ_l ~ DP(λ) and i_n ~ Cat(φ_{C_n}), with φ integrated out
    (METHOD.md, "Generative model"). The one place the φ term is written: the filter's table
    (latent or fixed i_n) and the leave-one-out conditionals call it.

    Parameters
    ----------
    n_lk : array of shape (..., L, K')
        Objects per concept and component, for every component (K' = K) or for a selection
        of them (K' = 1 for a fixed i_n).
    n_l : array of shape (..., L)
    n_components : int, optional
        K, when ``n_lk`` holds only some of the components (default: K' = K).
    """
    K = n_lk.shape[-1] if n_components is None else n_components
    return np.log(n_lk + lam / K) - np.log(n_l + lam)[..., None]


def log_component_marginal(n_lk: Array, n_l: Array, lam: float) -> Array:
    """log p(i_{1:N} | C_{1:N}) = Σ_l [Σ_k log Γ(n_lk + λ/K)/Γ(λ/K) − log Γ(n_l + λ)/Γ(λ)].

    The product of :func:`log_component_given_concept` over the objects, in any order: φ
    integrated out of the whole assignment, from the counts alone.

    Parameters
    ----------
    n_lk : array of shape (..., L, K)
    n_l : array of shape (..., L)

    Returns
    -------
    array of shape (...)
    """
    K = n_lk.shape[-1]
    return log_gamma_ratio(lam / K, n_lk).sum(axis=(-2, -1)) - log_gamma_ratio(lam, n_l).sum(
        axis=-1
    )


# -- positions: Normal-inverse-Wishart ----------------------------------------------------
def niw_posterior(
    n: Array, sx: Array, sxx: Array, m0: Array, kappa0: float, v0: Array, nu0: float
) -> tuple[Array, Array, Array, Array]:
    """NIW posterior parameters from sufficient statistics.

    Parameters
    ----------
    n : array of shape (...)
        Number of points.
    sx : array of shape (..., d)
        Σ x.
    sxx : array of shape (..., d, d)
        Σ x xᵀ.
    m0 : array of shape (d,)
    v0 : array of shape (d, d)

    Returns
    -------
    m_n, kappa_n, v_n, nu_n
        With shapes (..., d), (...), (..., d, d), (...):
        κ_N = κ0 + n, m_N = (κ0 m0 + Σx)/κ_N, ν_N = ν0 + n,
        V_N = V0 + Σxxᵀ + κ0 m0 m0ᵀ − κ_N m_N m_Nᵀ.
    """
    n = np.asarray(n, dtype=float)
    kappa_n = kappa0 + n
    m_n = (kappa0 * m0 + sx) / kappa_n[..., None]
    nu_n = nu0 + n
    v_n = (
        v0
        + sxx
        + kappa0 * np.outer(m0, m0)
        - kappa_n[..., None, None] * (m_n[..., :, None] * m_n[..., None, :])
    )
    return m_n, kappa_n, v_n, nu_n


def _cholesky_maha(scale: Array, diff: Array) -> tuple[Array, Array]:
    """(diffᵀ scale⁻¹ diff, log|scale|) for a batch of small positive-definite matrices.

    Cholesky scale = G Gᵀ entry by entry, each entry one array operation over the batch, then
    z = G⁻¹ diff by forward substitution: maha = |z|², log|scale| = 2 Σ log G_jj. For the
    few dimensions of the embeddings this is a few dozen array operations where LAPACK's
    batched solve and determinant pay a call per matrix. ``diff`` broadcasts against (..., d).
    """
    d = scale.shape[-1]
    a = np.moveaxis(scale, (-2, -1), (0, 1))  # a[i][j]: the batch of entries (i, j)
    x = np.moveaxis(diff, -1, 0)
    g: list[list[Array]] = [[] for _ in range(d)]  # g[i][k], k ≤ i: the factor's rows
    z: list[Array] = []
    logdet: Array = np.zeros(scale.shape[:-2])
    for j in range(d):
        pivot = a[j][j] - sum((g[j][k] ** 2 for k in range(j)), np.zeros(()))
        root = np.sqrt(pivot)
        logdet = logdet + 2.0 * np.log(root)
        for i in range(j + 1, d):
            g[i].append((a[i][j] - sum((g[i][k] * g[j][k] for k in range(j)), np.zeros(()))) / root)
        g[j].append(root)
        z.append((x[j] - sum((g[j][k] * z[k] for k in range(j)), np.zeros(()))) / root)
    return sum((zj * zj for zj in z), np.zeros(())), logdet


def student_t_logpdf(x: Array, loc: Array, scale: Array, dof: Array) -> Array:
    """Log density of a multivariate Student-t.

    Parameters
    ----------
    x : array of shape (..., d)
    loc : array of shape (..., d)
    scale : array of shape (..., d, d)
        The shape matrix Σ (not the covariance).
    dof : array of shape (...)
    """
    d = x.shape[-1]
    diff = x - loc
    if d == 2:
        a, b, c = scale[..., 0, 0], scale[..., 0, 1], scale[..., 1, 1]
        det = a * c - b * b
        maha = (
            c * diff[..., 0] ** 2 - 2 * b * diff[..., 0] * diff[..., 1] + a * diff[..., 1] ** 2
        ) / det
        logdet = np.log(det)
    else:
        maha, logdet = _cholesky_maha(scale, diff)
    dof = np.asarray(dof, dtype=float)
    if d % 2 == 0:
        log_gamma_ratio = log_rising(dof / 2.0, d // 2)  # Γ((ν + d)/2) / Γ(ν/2)
    else:
        lgamma = np.vectorize(math.lgamma, otypes=[float])
        log_gamma_ratio = lgamma((dof + d) / 2.0) - lgamma(dof / 2.0)
    return (
        log_gamma_ratio
        - 0.5 * d * np.log(dof * np.pi)
        - 0.5 * logdet
        - 0.5 * (dof + d) * np.log1p(maha / dof)
    )


def niw_log_predictive(
    x: Array, n: Array, sx: Array, sxx: Array, m0: Array, kappa0: float, v0: Array, nu0: float
) -> Array:
    """log p(x | points already in the component): the NIW Student-t posterior predictive.

    dof = ν_N − d + 1, scale = V_N (κ_N + 1) / (κ_N · dof) (docs/method.md). Shapes as in
    :func:`niw_posterior`; ``x`` broadcasts against (..., d).
    """
    d = sx.shape[-1]
    m_n, kappa_n, v_n, nu_n = niw_posterior(n, sx, sxx, m0, kappa0, v0, nu0)
    dof = nu_n - d + 1.0
    scale = v_n * ((kappa_n + 1.0) / (kappa_n * dof))[..., None, None]
    return student_t_logpdf(x, m_n, scale, dof)


def niw_log_marginal(
    n: Array, sx: Array, sxx: Array, m0: Array, kappa0: float, v0: Array, nu0: float
) -> Array:
    """log p(x_1, …, x_n) of the points in a component, the NIW parameters integrated out.

    −(n d/2) log π + log Γ_d(ν_N/2) − log Γ_d(ν0/2) + (ν0/2) log|V0| − (ν_N/2) log|V_N|
    + (d/2) log(κ0/κ_N): the product of :func:`niw_log_predictive` over the points, in any
    order. Shapes as in :func:`niw_posterior`; returns (...).
    """
    d = sx.shape[-1]
    n = np.asarray(n, dtype=float)
    _, kappa_n, v_n, nu_n = niw_posterior(n, sx, sxx, m0, kappa0, v0, nu0)
    # Γ_d(a) = π^{d(d−1)/4} Π_{j<d} Γ(a − j/2): the ratio of the two is one Γ ratio per j
    gammas = sum(log_gamma_ratio(nu0 / 2.0 - j / 2.0, n / 2.0) for j in range(d))
    return (
        -0.5 * n * d * np.log(np.pi)
        + gammas
        + 0.5 * nu0 * np.linalg.slogdet(v0)[1]
        - 0.5 * nu_n * np.linalg.slogdet(v_n)[1]
        + 0.5 * d * (np.log(kappa0) - np.log(kappa_n))
    )


def embedding_prior(d: int) -> tuple[Array, float, Array, float]:
    """The NIW prior (m0, κ0, V0, ν0) of a concept's projected embeddings in d dimensions.

    The projection is centred and whitened over the scene (:func:`actowl.core.features.
    project_embeddings`), so the prior is stated in units of the scene's own spread:
    m0 = 0, the scene's mean; κ0 = 1, one object's worth, as for positions; ν0 = d + 2, the
    fewest whole degrees of freedom for which the prior mean of the covariance exists; and
    V0 = (ν0 − d − 1) I, so that E[Σ] = V0 / (ν0 − d − 1) = I: before its objects say
    otherwise, a concept's embeddings are as spread as the whole scene's, and the modality
    tells the concepts apart only as far as their embeddings cluster.
    """
    nu0 = d + 2.0
    return np.zeros(d), 1.0, (nu0 - d - 1.0) * np.eye(d), nu0


# -- attributes: Dirichlet-multinomial ----------------------------------------------------
def dirmult_log_predictive(o: Array, counts: Array, alpha: float) -> Array:
    """Exact Pólya predictive log p(o | counts) of a count vector o (here multi-hot).

    p(o | n) = m!/Π o_d! · Γ(A)/Γ(A + m) · Π_d Γ(α + n_d + o_d)/Γ(α + n_d),
    with m = Σ o_d and A = Σ_d (α + n_d).

    Parameters
    ----------
    o : array of shape (..., D)
    counts : array of shape (..., D)
    """
    o = np.asarray(o, dtype=float)
    m = o.sum(axis=-1)
    big_a = counts.sum(axis=-1) + alpha * counts.shape[-1]
    return (
        log_factorial(m)
        - log_factorial(o).sum(axis=-1)
        - log_rising(big_a, m)
        + log_rising(alpha + counts, o).sum(axis=-1)
    )


def multihot_log_predictive(
    active_counts: Array, token_total: Array, n_tokens: Array, n_dims: int, alpha: float
) -> Array:
    """:func:`dirmult_log_predictive` for a 0/1 vector, from its active dimensions only.

    For o_d ∈ {0, 1} the Gamma ratios reduce to logs:
    log p = log m! + Σ_{d active} log(α + n_d) − Σ_{j<m} log(A + j).

    Parameters
    ----------
    active_counts : array of shape (..., M)
        n_d at the M active dimensions of o (padding entries must be masked by the caller
        via ``n_tokens``: pass count −α+1 there so that log(α + n) = 0).
    token_total : array of shape (...)
        Σ_d n_d.
    n_tokens : array of shape (...)
        m, the number of active dimensions.
    n_dims : int
        D.
    """
    big_a = token_total + alpha * n_dims
    m = np.asarray(n_tokens, dtype=float)
    return log_factorial(m) + sum_last(np.log(alpha + active_counts)) - log_rising(big_a, m)


def block_log_predictive(
    count: Array, block_total: Array, alpha: float, block_size: Array | float
) -> Array:
    """log p(o_b = d | counts) = log (α + n_d) / (T_b + α S_b) for one block of o_n.

    With per-block weights each attribute block b (class, colour, size, shape) is its own
    Dirichlet-multinomial over its S_b dimensions and an object has at most one active
    dimension d in it; n_d counts that dimension and T_b the whole block (docs/method.md,
    "Learned weights"). The one place it is written: the filter's table and the
    leave-one-out conditionals call it. Arrays broadcast.
    """
    return np.log(alpha + count) - np.log(block_total + alpha * np.asarray(block_size))


def polya_log_marginal(counts: Array, alpha: float) -> Array:
    """log p of a sequence of categorical draws with counts n under a symmetric Dirichlet(α):
    Σ_d log Γ(α + n_d)/Γ(α) − log Γ(Sα + Σ n)/Γ(Sα), S the last axis.

    The product of :func:`block_log_predictive` over the objects of a concept, one block at a
    time (each object one value of the block at most), in any order. Returns (...).
    """
    size = counts.shape[-1]
    return log_gamma_ratio(alpha, counts).sum(axis=-1) - log_gamma_ratio(
        alpha * size, counts.sum(axis=-1)
    )


# -- answers: Dirichlet-categorical -------------------------------------------------------
def categorical_log_predictive(counts: Array, beta: float, word: int | None = None) -> Array:
    """log p(w | counts) for every word: log (n_w + β) / (n + Wβ).

    Parameters
    ----------
    counts : array of shape (..., W)
    word : int, optional
        Only this word's entry (the same numbers as ``[..., word]`` of the full result).

    Returns
    -------
    array of shape (..., W), or (...) with ``word``
    """
    W = counts.shape[-1]
    if word is not None:
        return np.log(counts[..., word] + beta) - np.log(sum_last(counts) + W * beta)
    return np.log(counts + beta) - np.log(sum_last(counts)[..., None] + W * beta)


# -- observed use: Dirichlet-categorical sequence -----------------------------------------
#: Dirichlet parameter per user of the observed-use modality.
USE_CONCENTRATION = 1.0


def sighting_log_predictive(c: Array, n_lu: Array) -> Array:
    """log p(the sightings c of one object | sightings n_lu already in each concept).

    The Pólya probability of the sequence of sightings: a Dirichlet-categorical over the U
    users with parameter a = USE_CONCENTRATION, integrated out (docs/method.md, "Observed
    use"; not in the paper),

        log p(c | n) = Σ_u [log Γ(a + n_u + c_u) − log Γ(a + n_u)]
                       − log Γ(aU + Σ n + Σ c) + log Γ(aU + Σ n)

    (sightings are whole counts, so each ratio is a :func:`log_rising`).

    The one place it is written: the filter's table and the leave-one-out conditionals call it.

    Parameters
    ----------
    c : array of shape (..., U)
        The object's sightings per user (broadcasts against ``n_lu``).
    n_lu : array of shape (..., L, U)

    Returns
    -------
    array of shape (..., L)
    """
    a = USE_CONCENTRATION
    total = n_lu.sum(axis=-1)
    k = c.sum(axis=-1)
    return log_rising(a + n_lu, c).sum(axis=-1) - log_rising(a * n_lu.shape[-1] + total, k)
