"""The ownership read-out and the answer predictive against plain loops over the particles."""

import numpy as np
from scipy.special import logsumexp

from actowl.core import filter as pf
from actowl.core.predictive import answer_predictive, owner_marginals
from test_filter import H, loop_table, tiny_problem


def _concept_conditional(spec, state, obs, n, r, table):
    """p(C_n = l | everything else in particle r), from the plain-loop joint table."""
    t = logsumexp(table[r], axis=1)
    return np.exp(t - logsumexp(t))


def _word_counts(spec, state, obs, n, r, l, *, own):
    """Answer counts of the objects in concept l of particle r (n's own at l when ``own``)."""
    counts = np.zeros(spec.n_words)
    for m in range(obs.positions.shape[0]):
        if obs.answers[m] < 0:
            continue
        if (m == n and own) or (m != n and state.C[r, m] == l):
            counts[obs.answers[m]] += obs.counts(np.array([m]))[0]
    return counts


def loop_read_out(spec, state, obs):
    """P(owner_n = u) = Σ_r ω_r Σ_l p(C_n = l | r) (n_lu + β)/(n_l + Wβ), n's own answer counted."""
    N, W = obs.positions.shape[0], spec.n_words
    weights = state.weights()
    out = np.zeros((N, W))
    for n in range(N):
        table = loop_table(spec, state, obs, n)
        for r in range(state.n_particles):
            q = _concept_conditional(spec, state, obs, n, r, table)
            for l in range(spec.n_concepts):
                counts = _word_counts(spec, state, obs, n, r, l, own=True)
                out[n] += weights[r] * q[l] * (counts + H.beta) / (counts.sum() + W * H.beta)
    return out


def loop_answer_predictive(spec, state, obs, n):
    """p_r(w_n = u): the conditional (with n's own answer, if any), p(u | l) without it."""
    W = spec.n_words
    table = loop_table(spec, state, obs, n)
    out = np.zeros((state.n_particles, W))
    for r in range(state.n_particles):
        q = _concept_conditional(spec, state, obs, n, r, table)
        for l in range(spec.n_concepts):
            counts = _word_counts(spec, state, obs, n, r, l, own=False)
            out[r] += q[l] * (counts + H.beta) / (counts.sum() + W * H.beta)
    return out


def _problem():
    """Real answers (weight 5), a soft pseudo-answer (weight 2, count 0.4), unanswered objects."""
    spec, obs, *_ = tiny_problem(
        seed=15, N=6, L=3, K=2, W=3, D=5, answers=[0, 1, -1, 2, 2, -1], fixed=[-1, 0, -1, 1, -1, -1]
    )
    weight = np.array([5.0, 5.0, 0.0, 5.0, 2.0, 0.0])
    count = np.array([1.0, 1.0, 1.0, 1.0, 0.4, 1.0])
    obs = obs.with_answers(obs.answers, weight, count)
    state, _ = pf.run(np.random.default_rng(2), spec, obs, range(6), 25)
    # unequal weights, so that the particle weighting is exercised
    state = pf.ParticleState(
        **{**state.__dict__, "log_w": np.random.default_rng(3).normal(size=25)}
    )
    return spec, obs, state


def test_owner_marginals_equal_a_plain_loop():
    spec, obs, state = _problem()
    np.testing.assert_allclose(
        owner_marginals(spec, state, obs), loop_read_out(spec, state, obs), rtol=1e-9
    )


def test_answer_predictive_equals_a_plain_loop_with_and_without_a_hint():
    spec, obs, state = _problem()
    idx = np.arange(6)  # objects 0, 1, 3, 4 carry an answer, 4 a soft one
    pred = answer_predictive(spec, state, obs, idx)
    for n in idx:
        np.testing.assert_allclose(
            pred[:, n], loop_answer_predictive(spec, state, obs, n), rtol=1e-9, atol=1e-12
        )
