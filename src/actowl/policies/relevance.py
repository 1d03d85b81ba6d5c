"""Feature relevance learned from the answers (``weights="auto"``).

The paper sets modality weights by hand per experiment (attribute 0.1 in its Experiment 3).
Here the attributes are split into blocks — class, colour, size, shape — each its own
Dirichlet-multinomial with its own weight, and position has a weight too; the weights are
chosen to maximise the leave-one-out predictive probability of the owners already given:

    score(w) = Σ_{a answered} log Σ_r ω_r Σ_l p_w(C_a = l | Z^r without a, x_a, o_a) p(w_a | l, r)

where p_w(C_a = l | ...) ∝ p(C_a = l) · exp(w_pos · T_pos + Σ_b w_b · T_b) and p(w_a | l, r)
leaves a's own answer out. The maximisation is coordinate ascent over a small grid; a change
must gain at least ½·log(A) nats (the BIC price of one parameter with A answers), so weights
move away from the paper's 1 only when the answers support it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from actowl.core.filter import NO_ANSWER, ModelSpec, Observations, ParticleState, logsumexp
from actowl.core.predictive import (
    answer_log_likelihood,
    block_attribute_terms,
    leave_one_out,
    onehot_concepts,
    position_term,
    state_tables,
)

GRID = (0.0, 0.1, 0.3, 1.0, 3.0)


def loo_score_terms(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The pieces of the score for answered objects ``idx``.

    Returns
    -------
    base : (R, A, L)      log p(C_a = l | C_-a)
    t_pos : (R, A, L)     the position term at weight 1 (φ, and x for a latent area)
    t_blocks : (R, A, L, B)  per-block attribute terms at weight 1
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
    log_answer = answer_log_likelihood(spec, state, obs, idx, onehot_concepts(spec, c_a))
    return base, t_pos, t_blocks, log_answer


def score(
    weights: np.ndarray,
    terms: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    particle_weights: np.ndarray,
) -> float:
    """The leave-one-out log predictive of the answers for weights [w_pos, w_1..w_B]."""
    base, t_pos, t_blocks, log_answer = terms
    logits = base + weights[0] * t_pos + np.einsum("ralb,b->ral", t_blocks, weights[1:])
    logq = logits - logsumexp(logits, axis=2, keepdims=True)
    per_particle = logsumexp(logq + log_answer, axis=2)  # (R, A)
    per_object = logsumexp(
        per_particle + np.log(np.maximum(particle_weights, 1e-300))[:, None], axis=0
    )
    return float(per_object.sum())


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

    Parameters
    ----------
    answered : array of shape (A,) of int
        Objects with a real answer.
    start : array of shape (1 + B,), optional
        [w_pos, w_1..w_B] to start from (default: all 1, the paper's).

    Returns
    -------
    weights : array of shape (1 + B,)
        [w_pos, w_class, w_color, w_size, w_shape] (the blocks the scene has).
    score : float
    """
    answered = np.asarray(answered, dtype=int)
    answered = answered[obs.answers[answered] != NO_ANSWER]
    assert spec.block_weights is not None
    current = (
        np.ones(1 + spec.block_weights.size)
        if start is None
        else np.asarray(start, dtype=float).copy()
    )
    if answered.size < 2:
        return current, float("nan")
    terms = loo_score_terms(spec, state, obs, answered)
    pw = state.weights()
    best = score(current, terms, pw)
    price = 0.5 * np.log(answered.size)
    for _ in range(sweeps):
        moved = False
        for j in range(current.size):
            if j == 0 and not spec.use_position:
                continue
            for value in grid:
                if value == current[j]:
                    continue
                trial = current.copy()
                trial[j] = value
                s = score(trial, terms, pw)
                if s > best + price:
                    best, current, moved = s, trial, True
        if not moved:
            break
    return current, best
