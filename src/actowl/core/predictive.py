"""Leave-one-out predictive distributions, vectorised over particles and objects.

For particle r and object a, the exact conditional of a's concept given everything else in
the particle is

    p(C_a = l | Z^r without a, x_a, o_a[, w_a])
        ∝ p(C_a = l | C_-a) · Σ_k p(i_a = k | l) p(x_a | k)^ω_p · p(o_a | l)^ω_o [· p(w_a | l)^ω_w]

and the predictive of an answer about a is p_r(w) = Σ_l p(C_a = l | ...) p(w | l). These feed
question selection (the paper's IG, with the answer unknown) and the ownership read-out (with
the answer, when there is one). Shapes: R particles, A objects, L concepts, K components,
W answer words.
"""

from __future__ import annotations

import numpy as np
from scipy.special import gammaln

from actowl.core.filter import (
    NO_ANSWER,
    ModelSpec,
    Observations,
    ParticleState,
    block_totals,
    logsumexp,
)
from actowl.core.model import (
    log_component_given_concept,
    log_concept_prior,
    niw_log_predictive,
    sighting_log_predictive,
)

_CHUNK_ELEMENTS = 4_000_000


def _chunks(idx: np.ndarray, per_object: int) -> list[np.ndarray]:
    size = max(1, _CHUNK_ELEMENTS // max(1, per_object))
    return [idx[i : i + size] for i in range(0, idx.size, size)] or [idx]


def concept_logits(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray, *, with_answer: bool
) -> np.ndarray:
    """Unnormalised log p(C_a = l | Z^r without a, x_a, o_a[, w_a]).

    Parameters
    ----------
    idx : array of shape (A,) of int
        Objects; every one must have been processed by the filter.
    with_answer : bool
        Include a's own answer term (for the read-out); the IG leaves it out.

    Returns
    -------
    array of shape (R, A, L)
    """
    idx = np.asarray(idx, dtype=int)
    R, L, K = state.n_particles, spec.n_concepts, spec.n_components
    out = np.empty((R, idx.size, L))
    per_object = R * L * max(K, obs.active.shape[1], 1)
    start = 0
    for part in _chunks(idx, per_object):
        out[:, start : start + part.size] = _concept_logits_chunk(
            spec, state, obs, part, with_answer
        )
        start += part.size
    return out


def leave_one_out(
    spec: ModelSpec, s: ParticleState, idx: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Each object's concept and the counts of every concept without it.

    Returns
    -------
    c_a : (R, A) int       C_a in every particle
    one_l : (R, A, L)      onehot(C_a)
    n_l : (R, A, L)        objects per concept without a
    prior : (R, A, L)      log p(C_a = l | C_-a) (:func:`actowl.core.model.log_concept_prior`)
    """
    c_a = s.C[:, idx]  # (R, A)
    if np.any(c_a < 0):
        raise ValueError("concept_logits needs objects the filter has processed")
    one_l = (c_a[:, :, None] == np.arange(spec.n_concepts)).astype(float)  # (R, A, L)
    n_l = s.n_l[:, None, :] - one_l
    return c_a, one_l, n_l, log_concept_prior(n_l, s.n_assigned - 1.0, spec.hyper.gamma)


def _concept_logits_chunk(
    spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray, with_answer: bool
) -> np.ndarray:
    c_a, one_l, n_l, logits = leave_one_out(spec, s, idx)

    if spec.use_position:
        logits = logits + position_term(spec, s, obs, idx, one_l, n_l)

    if spec.block_weights is not None:
        logits = logits + np.einsum(
            "ralb,b->ral", block_attribute_terms(spec, s, obs, idx, one_l), spec.block_weights
        )
    elif spec.n_dims and spec.w_attribute != 0.0:
        logits = logits + spec.w_attribute * _attribute_term(spec, s, obs, idx, c_a, one_l)

    if obs.sightings is not None and spec.w_use != 0.0:
        logits = logits + spec.w_use * _sighting_term(s, obs, idx, one_l)

    if with_answer:
        answered = np.flatnonzero(obs.answers[idx] != NO_ANSWER)
        if answered.size:
            sub = idx[answered]
            weight = obs.answer_weight[sub]
            log_pw = answer_log_likelihood(spec, s, obs, sub, one_l[:, answered])
            logits[:, answered] = logits[:, answered] + weight[None, :, None] * log_pw
    return logits


def block_attribute_terms(
    spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray, one_l: np.ndarray
) -> np.ndarray:
    """log p(o_ab | concept l without a) per block, unweighted, shape (R, A, L, B).

    One Dirichlet-multinomial per block (one active dimension at most per block); a block
    the object has no value in contributes 0.
    """
    assert spec.block_of_dim is not None and spec.block_weights is not None
    h = spec.hyper
    B = spec.block_weights.size
    D = spec.n_dims
    active = obs.active[idx]  # (A, M)
    valid = active < D
    safe = np.where(valid, active, 0)
    blocks = spec.block_of_dim[safe]  # (A, M)
    sizes = np.bincount(spec.block_of_dim, minlength=B).astype(float)
    counts = np.moveaxis(s.n_ld[:, :, safe], 1, 2) - one_l[..., None] * valid[None, :, None, :]
    tot = (
        np.moveaxis(block_totals(spec, s.n_ld)[:, :, blocks], 1, 2)
        - one_l[..., None] * valid[None, :, None, :]
    )
    terms = (
        np.log(h.alpha + counts) - np.log(tot + h.alpha * sizes[blocks][None, :, None, :])
    ) * valid[None, :, None, :]
    out = np.zeros(terms.shape[:3] + (B,))
    onehot = (blocks[..., None] == np.arange(B)) & valid[..., None]  # (A, M, B)
    return out + np.einsum("ralm,amb->ralb", terms, onehot.astype(float))


def _sighting_term(
    s: ParticleState, obs: Observations, idx: np.ndarray, one_l: np.ndarray
) -> np.ndarray:
    """log p(sightings of a | concept l without a), shape (R, A, L).

    :func:`actowl.core.model.sighting_log_predictive` against each concept's sightings with
    a's own taken out of C_a.
    """
    assert obs.sightings is not None
    c = obs.sightings[idx][None, :, None, :]  # (1, A, 1, U)
    counts = s.n_lu[:, None] - one_l[..., None] * c  # (R, A, L, U)
    return sighting_log_predictive(c, counts)


def answer_log_likelihood(
    spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray, one_l: np.ndarray
) -> np.ndarray:
    """log Σ_z p(z | l, counts without a) L_a(z) for answered objects, shape (R, A, L).

    With one trusted answer (L_a = onehot) this is log p(w_a | l) without a's own count.
    """
    h = spec.hyper
    W = spec.n_words
    if obs.evidence is None:
        w_a = obs.answers[idx]
        own = one_l * obs.counts(idx)[None, :, None]
        n_w = np.moveaxis(s.n_lw[:, :, w_a], 1, 2) - own  # (R, A, L)
        tot = s.n_lw.sum(axis=2)[:, None, :] - own
        return np.log(n_w + h.beta) - np.log(tot + W * h.beta)
    counts = _own_answer_counts(spec, s, obs, idx)  # (R, A, L, W)
    p_z = (counts + h.beta) / (counts.sum(axis=3, keepdims=True) + W * h.beta)
    with np.errstate(divide="ignore"):
        return np.log(np.einsum("ralw,aw->ral", p_z, obs.likelihood(idx, W)))


def _attribute_term(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    c_a: np.ndarray,
    one_l: np.ndarray,
) -> np.ndarray:
    """log p(o_a | concept l without a), shape (R, A, L) (:func:`multihot_log_predictive`).

    Computed for every concept from the full counts, then corrected at l = C_a, the one
    concept whose counts contain a itself: the big (R, A, L, M) gather needs no logs.
    """
    h = spec.hyper
    D = spec.n_dims
    active = obs.active[idx]  # (A, M)
    n_tok = obs.n_tokens[idx].astype(float)  # (A,)
    valid = (active < D).astype(float)
    log_c = np.log(h.alpha + s.n_ld)  # (R, L, D + 1); the padding column gives log 1 = 0
    # objects often share an attribute vector: gather once per distinct vector
    uniq, inv = np.unique(active, axis=0, return_inverse=True)
    act_sum = np.moveaxis(log_c[:, :, uniq].sum(axis=3)[:, :, inv.reshape(-1)], 1, 2)  # (R, A, L)
    big_a = s.tok_l + h.alpha * D  # (R, L)
    # Γ(A + m) − Γ(A) for the few distinct token counts m
    m_values, m_inv = np.unique(n_tok, return_inverse=True)
    gam = np.stack([gammaln(big_a + m) - gammaln(big_a) for m in m_values], axis=1)  # (R, V, L)
    out = gammaln(n_tok + 1.0)[None, :, None] + act_sum - gam[:, m_inv.reshape(-1), :]
    # correction at the object's own concept
    rows = np.arange(s.n_particles)[:, None]
    own_counts = (
        s.n_ld[rows[:, :, None], c_a[:, :, None], active[None, :, :]] - valid[None]
    )  # (R, A, M)
    own_a = big_a[rows, c_a] - n_tok[None, :]  # (R, A)
    own = (
        gammaln(n_tok + 1.0)[None, :]
        + np.log(h.alpha + own_counts).sum(axis=2)
        - (gammaln(own_a + n_tok[None, :]) - gammaln(own_a))
    )
    out = out * (1.0 - one_l) + own[:, :, None] * one_l
    return np.where(n_tok[None, :, None] > 0, out, 0.0)


def position_term(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    one_l: np.ndarray,
    n_l: np.ndarray,
) -> np.ndarray:
    """log Σ_k p(i_a = k | l) p(x_a | k)^ω_p without a, shape (R, A, L).

    With a fixed i_a the position likelihood is the same for every concept and drops out of
    the conditional; only φ (which areas a concept uses) remains.
    """
    h = spec.hyper
    K = spec.n_components
    R, A, L = one_l.shape
    out = np.empty((R, A, L))
    fixed = obs.fixed_area[idx]
    f = np.flatnonzero(fixed >= 0)
    if f.size:
        k0 = fixed[f]
        n_lk = np.moveaxis(s.n_lk[:, :, k0], 1, 2) - one_l[:, f]  # i_a = k0 in every particle
        out[:, f] = (
            spec.w_phi * log_component_given_concept(n_lk[..., None], n_l[:, f], h.lam, K)[..., 0]
        )
    z = np.flatnonzero(fixed < 0)
    if z.size:
        sub = idx[z]
        i_a = s.I[:, sub]
        one_k = (i_a[:, :, None] == np.arange(K)).astype(float)  # (R, Z, K)
        n_lk = s.n_lk[:, None] - one_l[:, z, :, None] * one_k[:, :, None, :]  # (R, Z, L, K)
        log_phi = spec.w_phi * log_component_given_concept(n_lk, n_l[:, z], h.lam)
        x = obs.positions[sub]  # (Z, 2)
        n_k = s.n_k[:, None] - one_k
        sx = s.sx[:, None] - one_k[..., None] * x[None, :, None, :]
        sxx = (
            s.sxx[:, None] - one_k[..., None, None] * (x[:, :, None] * x[:, None, :])[None, :, None]
        )
        log_px = niw_log_predictive(
            x[None, :, None, :], n_k, sx, sxx, spec.m0, h.kappa0, spec.v0, h.nu0
        )
        out[:, z] = logsumexp(log_phi + spec.w_position * log_px[:, :, None, :], axis=3)
    return out


def concept_posterior(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray, *, with_answer: bool
) -> np.ndarray:
    """Normalised p(C_a = l | ...) per particle, shape (R, A, L)."""
    logits = concept_logits(spec, state, obs, idx, with_answer=with_answer)
    return np.exp(logits - logsumexp(logits, axis=2, keepdims=True))


def word_probabilities(spec: ModelSpec, counts: np.ndarray) -> np.ndarray:
    """p(w | l) = (n_lw + β_lw) / (n_l + Σ_w β_lw) from answer counts of shape (..., L, W).

    Without elimination β_lw = β. With elimination strength s > 0 the concept → owner map is
    treated as a matching: a word that another concept already claims (its most frequent
    answer) gets β_lw = β·e^(−s), so a concept with no answer of its own leans towards the
    words nobody has claimed yet. A soft prior, not a rule: with evidence the counts win, and
    an owner who owns nothing only costs a little mass.
    """
    beta = spec.hyper.beta
    if spec.elimination <= 0.0:
        return (counts + beta) / (counts.sum(axis=-1, keepdims=True) + counts.shape[-1] * beta)
    top = np.argmax(counts, axis=-1)  # (..., L)
    has = counts.max(axis=-1) > 0
    claim = (top[..., None] == np.arange(counts.shape[-1])) & has[..., None]  # (..., L, W)
    others = claim.sum(axis=-2, keepdims=True) - claim
    b = beta * np.exp(-spec.elimination * (others > 0))
    return (counts + b) / (counts.sum(axis=-1, keepdims=True) + b.sum(axis=-1, keepdims=True))


def word_given_concept(spec: ModelSpec, state: ParticleState) -> np.ndarray:
    """p(w | l) in every particle from its answer counts, shape (R, L, W)."""
    return word_probabilities(spec, state.n_lw)


def _own_answer_counts(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray
) -> np.ndarray:
    """Answer counts without object a's own answer, shape (R, A, L, W), for answered a."""
    one_l = (state.C[:, idx][:, :, None] == np.arange(spec.n_concepts)).astype(float)
    own = obs.count_vectors(idx, spec.n_words)  # (A, W)
    return state.n_lw[:, None] - one_l[..., None] * own[None, :, None, :]


def answer_predictive(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray
) -> np.ndarray:
    """p_r(w_a = w): what a person would answer about each object a, shape (R, A, W).

    For an object without an answer this is the paper's predictive. For an object that
    carries a (pseudo-)answer — a soft pre-classification — the answer is part of what is
    known: the conditional includes it, and p(w | l) is computed without its own count.
    Uses the untempered p(w | l): the modality weight shapes the posterior over concepts,
    but the predictive of a single answer is a distribution over words.
    """
    idx = np.asarray(idx, dtype=int)
    has = obs.answers[idx] != NO_ANSWER
    out = np.empty((state.n_particles, idx.size, spec.n_words))
    plain = np.flatnonzero(~has)
    if plain.size:
        q = concept_posterior(spec, state, obs, idx[plain], with_answer=False)
        out[:, plain] = np.einsum("ral,rlw->raw", q, word_given_concept(spec, state))
    hinted = np.flatnonzero(has)
    if hinted.size:
        sub = idx[hinted]
        q = concept_posterior(spec, state, obs, sub, with_answer=True)
        pw = word_probabilities(spec, _own_answer_counts(spec, state, obs, sub))
        out[:, hinted] = np.einsum("ral,ralw->raw", q, pw)
    return out


def loo_answer_predictive(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray
) -> np.ndarray:
    """P(owner_a = z | everything but a's own answers), per particle, shape (R, A, W).

    What the rest of the evidence says about each object: used to check answers against
    it (reliability learning, contradictions).
    """
    idx = np.asarray(idx, dtype=int)
    q = concept_posterior(spec, state, obs, idx, with_answer=False)
    has = obs.answers[idx] != NO_ANSWER
    out = np.einsum("ral,rlw->raw", q, word_given_concept(spec, state))
    if np.any(has):
        sub = np.flatnonzero(has)
        pw = word_probabilities(spec, _own_answer_counts(spec, state, obs, idx[sub]))
        out[:, sub] = np.einsum("ral,ralw->raw", q[:, sub], pw)
    return out


def owner_marginals(spec: ModelSpec, state: ParticleState, obs: Observations) -> np.ndarray:
    """P(owner_n = w) = Σ_r ω_r Σ_l p(C_n = l | r) p(w | l, r) for every object, shape (N, W).

    For an answered object, p(w | l) counts its own answer at l whichever l it takes.
    """
    N = obs.positions.shape[0]
    idx = np.arange(N)
    weights = state.weights()
    q = concept_posterior(spec, state, obs, idx, with_answer=True)  # (R, N, L)
    pw = word_given_concept(spec, state)  # (R, L, W)
    out = np.einsum("r,ral,rlw->aw", weights, q, pw)
    answered = np.flatnonzero(obs.answers != NO_ANSWER)
    if answered.size:
        counts = _own_answer_counts(spec, state, obs, answered)
        own = obs.count_vectors(answered, spec.n_words)
        pw_a = word_probabilities(spec, counts + own[None, :, None, :])
        out[answered] = np.einsum("r,ral,ralw->aw", weights, q[:, answered], pw_a)
    return out / out.sum(axis=1, keepdims=True)
