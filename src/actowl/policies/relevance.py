"""Feature relevance learned from the answers (``weights="auto"``).

The paper sets modality weights by hand per experiment (attribute 0.1 in its Experiment 3).
Here the attributes are split into blocks — class, colour, size, shape — each its own
Dirichlet-multinomial with its own weight, and position has a weight too; the weights are
chosen to maximise the leave-one-out predictive probability of the owners already given:

    score(w) = Σ_{a answered} log Σ_r ω_r Σ_l p_w(C_a = l | Z^r without a, x_a, o_a) p(w_a | l, r)

where p_w(C_a = l | ...) ∝ p(C_a = l) · exp(w_pos · T_pos + Σ_b w_b · T_b [+ w_e · T_e]) and
p(w_a | l, r) leaves a's own answer out; T_e, the embeddings' term, is there when the scene's
objects carry embeddings. The maximisation is coordinate ascent over a small grid; a change
must gain at least ½·log(A) nats (the BIC price of one parameter with A answers), so weights
move away from the paper's 1 only when the answers support it.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from actowl.core.filter import NO_ANSWER, ModelSpec, Observations, ParticleState, logsumexp
from actowl.core.predictive import (
    answer_log_likelihood,
    block_attribute_terms,
    embedding_term,
    leave_one_out,
    onehot_concepts,
    position_term,
    state_tables,
)
from actowl.core.reduce import max_last, sum_last

GRID = (0.0, 0.1, 0.3, 1.0, 3.0)


def loo_score_terms(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The pieces of the score for answered objects ``idx``.

    Returns
    -------
    base : (R, A, L)      log p(C_a = l | C_-a)
    t_pos : (R, A, L)     the position term at weight 1 (φ, and x for a latent area)
    t_blocks : (R, A, L, B [+ 1])  per-block attribute terms at weight 1, then the
        embeddings' term at weight 1 when the model has embeddings
    log_answer : (R, A, L)   log p(w_a | l) without a's own answer
    """
    tables = state_tables(spec, state)
    c_a, base = leave_one_out(spec, state, idx, tables)
    if spec.use_position:
        unit = replace(spec, w_phi=1.0, w_position=1.0)
        t_pos = position_term(unit, state, obs, idx, c_a, tables)
    else:
        t_pos = np.zeros_like(base)
    t_blocks = block_attribute_terms(spec, state, obs, idx, c_a, tables)
    if state.n_le is not None:
        t_embed = embedding_term(spec, state, obs, idx, c_a)
        t_blocks = np.concatenate([t_blocks, t_embed[..., None]], axis=-1)
    log_answer = answer_log_likelihood(spec, state, obs, idx, onehot_concepts(spec, c_a))
    return base, t_pos, t_blocks, log_answer


def _features(
    terms: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:
    """The terms each weight multiplies, [T_pos, T_1..T_B], shape (1 + B, R, A, L), and the
    answers' likelihoods p(w_a | l) without their own count, shape (R, A, L)."""
    _, t_pos, t_blocks, log_answer = terms
    return np.concatenate([t_pos[None], np.moveaxis(t_blocks, -1, 0)]), np.exp(log_answer)


def _scores_along(
    weights: np.ndarray,
    j: int,
    values: np.ndarray,
    terms: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    features: tuple[np.ndarray, np.ndarray],
    particle_weights: np.ndarray,
) -> np.ndarray:
    """The score of ``weights`` with coordinate j set to each of ``values``, shape (V,).

    With the logits λ_l = log p(C_a = l) + Σ_i w_i T_i[l], each answered object's term is
    log Σ_r ω_r Σ_l e^λ_l p(w_a | l) / Σ_l e^λ_l: the logits other than coordinate j's are
    summed once, and every value costs one exponential per (particle, object, concept).
    """
    base = terms[0]
    terms_of, likelihood = features
    rest = base.copy()
    for i, w in enumerate(weights):
        if i != j and w != 0.0:
            rest += w * terms_of[i]
    logits = rest + np.asarray(values, dtype=float)[:, None, None, None] * terms_of[j]
    top = max_last(logits, keepdims=True)
    logits -= np.where(np.isfinite(top), top, 0.0)  # a row of −∞ only stays −∞, never NaN
    np.exp(logits, out=logits)
    total = sum_last(logits)  # (V, R, A)
    logits *= likelihood
    with np.errstate(divide="ignore"):
        per_particle = np.log(sum_last(logits) / total)
    log_pw = np.log(np.maximum(particle_weights, 1e-300))[:, None]
    return logsumexp(per_particle + log_pw, axis=1).sum(axis=1)


def score(
    weights: np.ndarray,
    terms: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    particle_weights: np.ndarray,
) -> float:
    """The leave-one-out log predictive of the answers for weights [w_pos, w_1..w_B (, w_e)]."""
    weights = np.asarray(weights, dtype=float)
    features = _features(terms)
    return float(_scores_along(weights, 0, weights[:1], terms, features, particle_weights)[0])


def weight_vector(spec: ModelSpec, state: ParticleState) -> np.ndarray:
    """The weights :func:`learn_weights` moves, [w_pos, w_1..w_B (, w_e)], of a blockwise spec
    (w_e when ``state`` holds embeddings)."""
    assert spec.block_weights is not None
    tail = [spec.w_embedding] if state.n_le is not None else []
    return np.concatenate([[spec.w_position], spec.block_weights, tail])


def with_weights(spec: ModelSpec, weights: np.ndarray) -> ModelSpec:
    """``spec`` with the weights of a :func:`weight_vector` (its length says whether w_e is in
    it); the position weight scales φ too."""
    assert spec.block_weights is not None
    B = spec.block_weights.size
    out = replace(
        spec,
        w_position=float(weights[0]),
        w_phi=float(weights[0]),
        block_weights=np.asarray(weights[1 : 1 + B], dtype=float),
    )
    if weights.size > 1 + B:
        out = replace(out, w_embedding=float(weights[1 + B]))
    return out


def learn_weights(
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    answered: np.ndarray,
    *,
    start: np.ndarray | None = None,
    grid: tuple[float, ...] = GRID,
    sweeps: int = 3,
) -> tuple[np.ndarray, float]:
    """Coordinate ascent on :func:`score`.

    The moves of one coordinate are scored together (:func:`_scores_along`) and then taken in
    grid order, each accepted when it gains the price over the best so far.

    Parameters
    ----------
    answered : array of shape (A,) of int
        Objects with a real answer.
    start : array of shape (1 + B [+ 1],), optional
        [w_pos, w_1..w_B (, w_e)] to start from (default: all 1, the paper's).

    Returns
    -------
    weights : array of shape (1 + B [+ 1],)
        [w_pos, w_class, w_color, w_size, w_shape] (the blocks the scene has), then
        w_embedding when the model has embeddings.
    score : float
    """
    answered = np.asarray(answered, dtype=int)
    answered = answered[obs.answers[answered] != NO_ANSWER]
    assert spec.block_weights is not None
    current = (
        np.ones(1 + spec.block_weights.size + (state.n_le is not None))
        if start is None
        else np.asarray(start, dtype=float).copy()
    )
    if answered.size < 2:
        return current, float("nan")
    terms = loo_score_terms(spec, state, obs, answered)
    features = _features(terms)
    pw = state.weights()
    best = float(_scores_along(current, 0, current[:1], terms, features, pw)[0])
    price = 0.5 * np.log(answered.size)
    for _ in range(sweeps):
        moved = False
        for j in range(current.size):
            if j == 0 and not spec.use_position:
                continue
            # a move back to where the coordinate started cannot gain: the best only grows
            moves = [v for v in grid if v != current[j]]
            found = _scores_along(current, j, np.array(moves), terms, features, pw)
            for value, s in zip(moves, found, strict=True):
                if s > best + price:
                    current = current.copy()
                    current[j] = value
                    best, moved = float(s), True
        if not moved:
            break
    return current, best


#: The prior of the learned profile weight: this many answers' worth at the settings' value,
#: on top of a flat prior (Beta(1 + s·start, 1 + s·(1 − start)): the score stays concave).
PROFILE_PRIOR_STRENGTH = 2.0
#: Bisection steps of :func:`learn_profile_weight` (2^-60: exact to the float).
PROFILE_STEPS = 60


def learn_profile_weight(
    rows: np.ndarray, answers: np.ndarray, owner_words: list[int], start: float
) -> float:
    """How much of an answer the profile prior is worth, from the answers so far.

    The answers about objects that have a profile prior are read as draws from a mixture:
    with probability f the owner follows the prior, P(u) = rows[a, u] / Σ_owners rows[a],
    else any owner equally (1/U). f is the posterior mode under the Beta prior
    Beta(1 + s·start, 1 + s·(1 − start)), s = :data:`PROFILE_PRIOR_STRENGTH` answers: the
    log posterior is concave in f, so its mode is where the derivative changes sign
    (bisection), or an end of [0, 1]. A prior that predicts the answers better than chance
    keeps or gains its say, one that predicts them worse loses it (f → 0). No answers:
    ``start``.

    Parameters
    ----------
    rows : (A, W)       the prior's evidence rows of the answered objects
    answers : (A,)      the owner word each was answered with
    owner_words : the word indices of the owners
    start : float in [0, 1]
    """
    if answers.size == 0:
        return float(start)
    owners = np.asarray(owner_words, dtype=int)
    p = rows[np.arange(answers.size), answers] / rows[:, owners].sum(axis=1)
    u = 1.0 / owners.size
    a1 = PROFILE_PRIOR_STRENGTH * start  # a - 1 and b - 1 of the Beta prior
    b1 = PROFILE_PRIOR_STRENGTH * (1.0 - start)

    def slope(f: float) -> float:
        up = (a1 / f if f > 0.0 else math.inf) if a1 else 0.0
        down = (b1 / (1.0 - f) if f < 1.0 else math.inf) if b1 else 0.0
        prior = up - down
        return float(np.sum((p - u) / (f * p + (1.0 - f) * u))) + prior

    if slope(0.0) <= 0.0:
        return 0.0
    if slope(1.0) >= 0.0:
        return 1.0
    lo, hi = 0.0, 1.0
    for _ in range(PROFILE_STEPS):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if slope(mid) > 0.0 else (lo, mid)
    return 0.5 * (lo + hi)
