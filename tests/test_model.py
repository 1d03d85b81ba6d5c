"""The conjugate algebra, each function against an independent computation."""

import numpy as np
import pytest
from scipy import stats
from scipy.special import gammaln

from actowl.core.model import (
    categorical_log_predictive,
    dirmult_log_predictive,
    multihot_log_predictive,
    niw_log_predictive,
    niw_posterior,
    student_t_logpdf,
)
from reference import log_niw_marginal, log_polya_sequence


def test_student_t_matches_scipy():
    rng = np.random.default_rng(0)
    for _ in range(20):
        a = rng.normal(size=(2, 2))
        scale = a @ a.T + 0.1 * np.eye(2)
        loc = rng.normal(size=2)
        dof = rng.uniform(1.5, 12)
        x = rng.normal(size=2) * 3
        ref = stats.multivariate_t(loc=loc, shape=scale, df=dof).logpdf(x)
        assert student_t_logpdf(x, loc, scale, dof) == pytest.approx(ref, rel=1e-10, abs=1e-10)


def test_student_t_general_dimension_matches_scipy():
    rng = np.random.default_rng(1)
    a = rng.normal(size=(3, 3))
    scale = a @ a.T + np.eye(3)
    x, loc = rng.normal(size=3), rng.normal(size=3)
    ref = stats.multivariate_t(loc=loc, shape=scale, df=4.5).logpdf(x)
    assert student_t_logpdf(x, loc, scale, np.float64(4.5)) == pytest.approx(ref, rel=1e-10)


@pytest.mark.parametrize("d", [1, 3, 4, 8])
def test_student_t_batched_over_matrices_matches_scipy_per_matrix(d):
    """The batched Cholesky of d > 2 against scipy one matrix at a time, ``x`` broadcast."""
    rng = np.random.default_rng(10 + d)
    a = rng.normal(size=(3, 4, d, d))
    scale = a @ np.swapaxes(a, -1, -2) + 0.2 * np.eye(d)
    loc = rng.normal(size=(3, 4, d))
    dof = rng.uniform(1.5, 12, size=(3, 4))
    x = rng.normal(size=(4, d)) * 2
    got = student_t_logpdf(x, loc, scale, dof)
    assert got.shape == (3, 4)
    for i, j in np.ndindex(3, 4):
        ref = stats.multivariate_t(loc=loc[i, j], shape=scale[i, j], df=dof[i, j]).logpdf(x[j])
        assert got[i, j] == pytest.approx(ref, rel=1e-10, abs=1e-10)


def test_niw_update_matches_direct_recomputation():
    rng = np.random.default_rng(2)
    xs = rng.normal(size=(7, 2)) + [3.0, -1.0]
    m0, kappa0, v0, nu0 = np.array([0.5, 0.2]), 1.0, 0.1 * np.eye(2), 5.0
    m_n, k_n, v_n, nu_n = niw_posterior(np.float64(7), xs.sum(0), xs.T @ xs, m0, kappa0, v0, nu0)
    xbar = xs.mean(0)
    s = (xs - xbar).T @ (xs - xbar)
    assert k_n == 8.0 and nu_n == 12.0
    np.testing.assert_allclose(m_n, (kappa0 * m0 + 7 * xbar) / 8)
    np.testing.assert_allclose(
        v_n, v0 + s + (kappa0 * 7 / 8) * np.outer(xbar - m0, xbar - m0), atol=1e-12
    )


def test_niw_predictive_is_ratio_of_marginals():
    rng = np.random.default_rng(3)
    xs = rng.normal(size=(5, 2))
    x_new = rng.normal(size=2)
    m0, kappa0, v0, nu0 = np.zeros(2), 1.0, 0.1 * np.eye(2), 5.0
    lp = niw_log_predictive(x_new, np.float64(5), xs.sum(0), xs.T @ xs, m0, kappa0, v0, nu0)
    ref = log_niw_marginal(np.vstack([xs, x_new]), m0, kappa0, v0, nu0) - log_niw_marginal(
        xs, m0, kappa0, v0, nu0
    )
    assert lp == pytest.approx(ref, rel=1e-9)
    # empty component: the prior predictive
    lp0 = niw_log_predictive(
        x_new, np.float64(0), np.zeros(2), np.zeros((2, 2)), m0, kappa0, v0, nu0
    )
    assert lp0 == pytest.approx(log_niw_marginal(x_new[None], m0, kappa0, v0, nu0), rel=1e-9)


def _polya_count_vector(counts, alpha):
    """log p(count vector) = multinomial coefficient × Pólya of the token sequence."""
    coef = gammaln(counts.sum() + 1) - gammaln(counts + 1).sum()
    return coef + log_polya_sequence(counts, alpha)


def test_dirmult_predictive_is_ratio_of_polya_marginals():
    rng = np.random.default_rng(4)
    for _ in range(10):
        D = 9
        seen = [(rng.random(D) < 0.3).astype(float) for _ in range(4)]
        o = (rng.random(D) < 0.4).astype(float)
        counts = np.sum(seen, axis=0)

        # joint of all vectors = Π coef × Pólya(total tokens); the predictive is the ratio
        def joint(vectors):
            tok = np.sum(vectors, axis=0)
            return sum(
                gammaln(v.sum() + 1) - gammaln(v + 1).sum() for v in vectors
            ) + log_polya_sequence(tok, 1.0)

        ref = joint([*seen, o]) - joint(seen)
        assert dirmult_log_predictive(o, counts, 1.0) == pytest.approx(ref, rel=1e-10, abs=1e-10)


def test_multihot_shortcut_equals_full_formula():
    rng = np.random.default_rng(5)
    D, alpha = 21, 1.0
    counts = rng.integers(0, 4, size=D).astype(float)
    o = np.zeros(D)
    active = np.array([2, 9, 15, 18])
    o[active] = 1
    full = dirmult_log_predictive(o, counts, alpha)
    short = multihot_log_predictive(counts[active], counts.sum(), 4, D, alpha)
    assert short == pytest.approx(full, rel=1e-12)


def test_categorical_predictive():
    counts = np.array([3.0, 0.0, 1.0, 0.0])
    lp = categorical_log_predictive(counts, 0.01)
    np.testing.assert_allclose(np.exp(lp), (counts + 0.01) / (4 + 0.04))
    assert np.exp(lp).sum() == pytest.approx(1.0)


@pytest.mark.parametrize("m", [0, 1, 2, 3, 4, 8, 9, 15])
def test_log_rising_is_a_ratio_of_gamma_functions(m):
    from actowl.core.model import log_rising

    x = np.array([0.3, 1.0, 7.5, 123.0, 4.0e4])
    np.testing.assert_allclose(log_rising(x, m), gammaln(x + m) - gammaln(x), rtol=1e-9, atol=1e-9)
    # an increment per entry
    for ms in (np.array([0, 1, 3, 9, 2]), np.array([2, 3, 5, 2, 4])):  # some terms every entry has
        np.testing.assert_allclose(
            log_rising(x, ms), gammaln(x + ms) - gammaln(x), rtol=1e-9, atol=1e-9
        )


def test_log_factorial_and_refusals():
    from actowl.core.model import log_factorial, log_rising

    for k in range(12):
        assert float(log_factorial(k)) == pytest.approx(gammaln(k + 1.0), abs=1e-12)
    np.testing.assert_allclose(log_factorial(np.array([0.0, 3.0, 5.0])), gammaln([1.0, 4.0, 6.0]))
    with pytest.raises(ValueError, match="whole"):
        log_rising(2.0, 1.5)
    with pytest.raises(ValueError, match="whole"):
        log_factorial(-1)
