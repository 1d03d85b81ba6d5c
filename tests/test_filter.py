"""The particle filter against exact enumeration and against a plain per-particle loop."""

import numpy as np
import pytest
from scipy.special import logsumexp

from actowl.core import filter as pf
from actowl.core.model import (
    Hyperparameters,
    categorical_log_predictive,
    dirmult_log_predictive,
    niw_log_predictive,
)
from actowl.core.predictive import owner_marginals
from reference import enumerate_posterior, log_polya_sequence

H = Hyperparameters()


def tiny_problem(seed=0, N=4, L=3, K=2, W=3, D=5, fixed=None, answers=None):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(N, 2)) * 0.5 + rng.integers(0, 2, size=(N, 1)) * 1.0
    o = np.zeros((N, D))
    for n in range(N):
        o[n, rng.choice(D, size=2, replace=False)] = 1
    w = np.full(N, -1) if answers is None else np.asarray(answers)
    fixed = np.full(N, -1) if fixed is None else np.asarray(fixed)
    spec = pf.ModelSpec(
        n_concepts=L,
        n_components=K,
        n_words=W,
        n_dims=D,
        hyper=H,
        m0=x.mean(0),
        v0=0.1 * np.eye(2),
        w_position=1.0,
        w_attribute=1.0,
        w_answer=1.0,
    )
    active = np.full((N, 2), D)
    for n in range(N):
        nz = np.flatnonzero(o[n])
        active[n, : nz.size] = nz
    obs = pf.Observations(
        positions=x,
        active=active,
        n_tokens=o.sum(1).astype(int),
        fixed_area=fixed,
        answers=w,
        answer_weight=np.where(w >= 0, 1.0, 0.0),
    )
    return spec, obs, x, o, w, fixed


def filter_estimates(spec, obs, R, seeds):
    """Co-clustering P(C_a = C_b) and owner marginals from several independent filters."""
    N = obs.positions.shape[0]
    co, own = [], []
    for s in seeds:
        state, _ = pf.run(np.random.default_rng(s), spec, obs, range(N), R)
        wts = state.weights()
        same = (state.C[:, :, None] == state.C[:, None, :]).astype(float)
        co.append(np.einsum("r,rab->ab", wts, same))
        own.append(owner_marginals(spec, state, obs))
    return np.array(co), np.array(own)


def exact_estimates(spec, x, o, w, fixed):
    rows = enumerate_posterior(
        x,
        list(o),
        list(w),
        L=spec.n_concepts,
        K=spec.n_components,
        W=spec.n_words,
        h=H,
        m0=spec.m0,
        v0=spec.v0,
        fixed=fixed,
    )
    N = len(x)
    co = np.zeros((N, N))
    own = np.zeros((N, spec.n_words))
    for C, _I, p in rows:
        C = np.array(C)
        co += p * (C[:, None] == C[None, :])
        for n in range(N):
            counts = np.zeros(spec.n_words)
            for m in range(N):
                if C[m] == C[n] and w[m] >= 0:
                    counts[w[m]] += 1
            own[n] += p * (counts + H.beta) / (counts.sum() + spec.n_words * H.beta)
    return co, own


@pytest.mark.parametrize(
    "case",
    [
        dict(seed=0),
        dict(seed=1, answers=[0, -1, 1, -1]),
        dict(seed=2, answers=[2, -1, -1, 2], fixed=[0, 1, 0, -1]),
        dict(seed=3, N=5, L=2, K=2, W=2, answers=[0, 1, -1, -1, -1], fixed=[0, 0, 1, 1, 0]),
    ],
)
def test_filter_matches_exact_enumeration(case):
    spec, obs, x, o, w, fixed = tiny_problem(**case)
    co_exact, own_exact = exact_estimates(spec, x, o, w, fixed)
    seeds = range(8)
    co, own = filter_estimates(spec, obs, 3000, seeds)
    for est, exact in ((co, co_exact), (own, own_exact)):
        mean = est.mean(0)
        se = est.std(0, ddof=1) / np.sqrt(len(seeds))
        # 5 standard errors of the mean over independent filters, plus a floor for the
        # O(1/R) bias of a particle filter with resampling.
        assert np.all(np.abs(mean - exact) <= 5 * se + 0.01), np.max(np.abs(mean - exact))


def loop_table(spec, state, obs, n):
    """T[r, l, k] recomputed for each particle from its raw assignments, with plain loops."""
    R, L, K = state.n_particles, spec.n_concepts, spec.n_components
    N = obs.positions.shape[0]
    D = spec.n_dims
    out = np.full((R, L, K), -np.inf)
    for r in range(R):
        members = [m for m in range(N) if m != n and state.C[r, m] >= 0]
        n_tot = len(members)
        for l in range(L):
            in_l = [m for m in members if state.C[r, m] == l]
            for k in range(K):
                if obs.fixed_area[n] >= 0 and k != obs.fixed_area[n]:
                    continue
                val = np.log(len(in_l) + H.gamma / L) - np.log(n_tot + H.gamma)
                n_lk = sum(1 for m in in_l if state.I[r, m] == k)
                val += np.log(n_lk + H.lam / K) - np.log(len(in_l) + H.lam)
                pts = np.array([obs.positions[m] for m in members if state.I[r, m] == k]).reshape(
                    -1, 2
                )
                val += spec.w_position * niw_log_predictive(
                    obs.positions[n],
                    np.float64(len(pts)),
                    pts.sum(0),
                    pts.T @ pts,
                    spec.m0,
                    H.kappa0,
                    spec.v0,
                    H.nu0,
                )
                counts = np.zeros(D)
                for m in in_l:
                    counts[obs.active[m][obs.active[m] < D]] += 1
                o = np.zeros(D)
                o[obs.active[n][obs.active[n] < D]] = 1
                val += spec.w_attribute * dirmult_log_predictive(o, counts, H.alpha)
                if obs.answers[n] >= 0:
                    wc = np.zeros(spec.n_words)
                    for m in in_l:
                        if obs.answers[m] >= 0:
                            like = obs.likelihood(np.array([m]), spec.n_words)[0]
                            wc += obs.counts(np.array([m]))[0] * like / like.sum()
                    p_z = np.exp(categorical_log_predictive(wc, H.beta))
                    like_n = obs.likelihood(np.array([n]), spec.n_words)[0]
                    val += obs.answer_weight[n] * np.log(np.sum(p_z * like_n))
                if obs.sightings is not None and obs.sightings[n].any():
                    seen = np.zeros(obs.sightings.shape[1])
                    for m in in_l:
                        seen += obs.sightings[m]
                    val += spec.w_use * (
                        log_polya_sequence(seen + obs.sightings[n], 1.0)
                        - log_polya_sequence(seen, 1.0)
                    )
                out[r, l, k] = val
    return out


def test_vectorised_table_equals_plain_loop():
    spec, obs, *_ = tiny_problem(
        seed=5,
        N=7,
        L=3,
        K=3,
        W=3,
        D=5,
        answers=[0, 1, -1, 2, -1, 0, 1],
        fixed=[-1, 0, -1, 2, -1, -1, 1],
    )
    spec = pf.ModelSpec(**{**spec.__dict__, "w_position": 0.7, "w_attribute": 1.3})
    obs = obs.with_answers(obs.answers, np.where(obs.answers >= 0, 5.0, 0.0))
    rng = np.random.default_rng(0)
    state = pf.init_state(spec, 16, 7)
    for n in range(6):
        state, _ = pf.step(rng, spec, state, obs, n)
        table = pf.object_table(spec, state, obs, n + 1)
        np.testing.assert_allclose(
            table, loop_table(spec, state, obs, n + 1), rtol=1e-10, atol=1e-10
        )


def test_weight_update_is_joint_logsumexp():
    spec, obs, *_ = tiny_problem(seed=6, answers=[0, -1, 1, -1])
    rng = np.random.default_rng(1)
    state = pf.init_state(spec, 10, 4)
    state, _ = pf.step(rng, spec, state, obs, 0)
    table = pf.object_table(spec, state, obs, 1)
    before = state.log_w.copy()
    # without resampling, so that the weight increment is always checked
    new, info = pf._step_inplace(
        np.random.default_rng(2), spec, state.copy(), obs, 1, resample=False
    )
    assert not info.resampled
    np.testing.assert_allclose(new.log_w - before, logsumexp(table.reshape(10, -1), axis=1))
    stepped, _ = pf.step(np.random.default_rng(2), spec, state, obs, 1)
    assert np.all(stepped.C[:, 1] >= 0)
    assert np.all(state.C[:, 1] == -1), "step must not modify its input state"


@pytest.mark.parametrize(
    "fixed", [None, [0, 1, 1, 0, 1, 0], [0, 1, -1, 0, -1, 1], [-1, 0, 1, 1, 0, 0]]
)
def test_statistics_match_raw_assignments_after_run(fixed):
    answers = [0, 1, -1, 2, -1, 0]
    spec, obs, x, o, *_ = tiny_problem(seed=7, N=6, answers=answers, fixed=fixed)
    state, _ = pf.run(np.random.default_rng(3), spec, obs, range(6), 50)
    assert state.n_assigned == 6
    for r in range(50):
        if fixed is not None:
            placed = np.asarray(fixed) >= 0
            np.testing.assert_array_equal(state.I[r, placed], np.asarray(fixed)[placed])
        for l in range(spec.n_concepts):
            members = np.flatnonzero(state.C[r] == l)
            assert state.n_l[r, l] == members.size
            np.testing.assert_allclose(state.n_ld[r, l, :-1], o[members].sum(0))
            np.testing.assert_allclose(state.tok_l[r, l], o[members].sum())
            words = [answers[m] for m in members if answers[m] >= 0]
            np.testing.assert_allclose(state.n_lw[r, l], np.bincount(words, minlength=3))
            for k in range(spec.n_components):
                assert state.n_lk[r, l, k] == np.sum(state.I[r, members] == k)
        for k in range(spec.n_components):
            members = np.flatnonzero(state.I[r] == k)
            assert state.n_k[r, k] == members.size
            np.testing.assert_allclose(state.sx[r, k], x[members].sum(0), atol=1e-12)
            np.testing.assert_allclose(state.sxx[r, k], x[members].T @ x[members], atol=1e-12)


FIXED_AREAS = {
    "fixed then latent": [0, 1] * 5 + [-1, 0, -1, 1, -1, -1],
    "all fixed": [0, 1, 1, 0] * 4,
    "latent first": [-1] + [0, 1, 1] * 5,
    "all latent": None,
}


@pytest.mark.parametrize("weights", [{}, {"w_position": 0.4, "w_phi": 2.0}, {"w_position": 0.0}])
@pytest.mark.parametrize("case", list(FIXED_AREAS))
def test_run_is_the_step_by_step_filter_bit_for_bit(case, weights):
    """pf.run (the position terms of the fixed lead computed once, each step's weights
    normalised once) gives the same bytes as stepping object by object with pf.step."""
    from dataclasses import replace

    spec, obs, *_ = tiny_problem(
        seed=21,
        N=16,
        L=3,
        K=2,
        W=3,
        D=5,
        fixed=FIXED_AREAS[case],
        answers=[0, -1, 1, 2, -1, 0, -1, 1] * 2,
    )
    spec = replace(spec, **weights)
    R = 10  # few particles: some of these runs resample on the way
    state, infos = pf.run(np.random.default_rng(7), spec, obs, range(16), R)
    rng = np.random.default_rng(7)
    ref = pf.init_state(spec, R, 16)
    ref_infos = []
    for n in range(16):
        ref, info = pf.step(rng, spec, ref, obs, n)
        ref_infos.append(info)
    if not weights and case in ("fixed then latent", "all latent"):
        assert any(i.resampled for i in infos)  # the resampling path is compared too
    for name in ref.__dataclass_fields__:
        np.testing.assert_array_equal(getattr(state, name), getattr(ref, name), err_msg=name)
    assert [(i.ess, i.resampled, i.log_evidence) for i in infos] == [
        (i.ess, i.resampled, i.log_evidence) for i in ref_infos
    ]


def test_log_evidence_is_the_weighted_increment():
    spec, obs, *_ = tiny_problem(seed=6, answers=[0, -1, 1, -1])
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(2), 10)
    state = replace_log_w(state, np.linspace(-2.0, 0.0, 10))
    prior = pf.normalised_weights(state.log_w)
    table = pf.object_table(spec, state, obs, 2)
    new, info = pf._step_inplace(np.random.default_rng(1), spec, state.copy(), obs, 2, False)
    increment = logsumexp(table.reshape(10, -1), axis=1)
    np.testing.assert_allclose(new.log_w - state.log_w, increment)
    assert info.log_evidence == pytest.approx(float(logsumexp(increment, b=prior)), rel=1e-12)
    assert info.ess == pytest.approx(1.0 / np.sum(pf.normalised_weights(new.log_w) ** 2))


def replace_log_w(state, log_w):
    from dataclasses import replace

    return replace(state, log_w=np.asarray(log_w, dtype=float))


@pytest.mark.filterwarnings("ignore:invalid value encountered")
def test_sampled_cells_follow_the_table_like_a_plain_loop():
    """Each particle's cell is the first whose cumulative probability reaches u · total."""
    rng = np.random.default_rng(0)
    table = rng.normal(size=(40, 3, 4)) * 3
    table[5] = -np.inf  # a particle that gives the object zero probability
    table[6, :, 1:] = -np.inf
    l, k, lse = pf._sample_cells(np.random.default_rng(9), table)
    u = np.random.default_rng(9).random(40)
    for r in range(40):
        flat = table[r].reshape(-1)
        top = flat.max()
        if not np.isfinite(top):
            assert lse[r] == -np.inf
            continue
        assert lse[r] == pytest.approx(top + np.log(np.sum(np.exp(flat - top))), rel=1e-12)
        p = [float(np.exp(v - lse[r])) for v in flat]
        acc, cell = 0.0, 0
        cum = []
        for v in p:
            acc += v
            cum.append(acc)
        while cum[cell] < u[r] * cum[-1]:
            cell += 1
        assert (l[r], k[r]) == divmod(cell, 4)
    assert np.all(k[6] == 0)
    fixed_l, fixed_k, _ = pf._sample_cells(np.random.default_rng(9), table[:, :, :1], 2)
    assert fixed_k == 2 and fixed_l.shape == (40,)


def test_all_weights_vanishing_is_a_clear_error():
    with pytest.raises(pf.FilterError, match="vanished"):
        pf.normalised_weights(np.full(5, -np.inf))
    with pytest.raises(pf.FilterError):
        pf.normalised_weights(np.array([np.nan, np.nan]))


def test_one_particle_runs():
    spec, obs, *_ = tiny_problem(seed=8)
    state, infos = pf.run(np.random.default_rng(0), spec, obs, range(4), 1)
    assert state.weights().tolist() == [1.0]
    assert all(i.ess == pytest.approx(1.0) for i in infos)


def test_systematic_resampling_counts():
    w = np.array([0.5, 0.25, 0.125, 0.125])
    idx = pf.systematic_resample(np.random.default_rng(0), w)
    counts = np.bincount(idx, minlength=4)
    # systematic resampling gives each particle floor(R w) or ceil(R w) copies
    assert np.all(np.abs(counts - 4 * w) < 1.0)


def test_same_seed_same_particles():
    spec, obs, *_ = tiny_problem(seed=9)
    a, _ = pf.run(np.random.default_rng(42), spec, obs, range(4), 20)
    b, _ = pf.run(np.random.default_rng(42), spec, obs, range(4), 20)
    assert np.array_equal(a.C, b.C) and np.array_equal(a.log_w, b.log_w)


@pytest.mark.parametrize("fixed", [None, [0, 1, 0, -1]])
def test_absorbing_an_answer_matches_exact_enumeration(fixed):
    """Filter without the answers, then absorb them one by one: the exact posterior with them."""
    answers = [1, -1, 0, 2]
    spec, obs, x, o, w, fx = tiny_problem(seed=4, answers=answers, fixed=fixed)
    co_exact, own_exact = exact_estimates(spec, x, o, w, fx)
    none = np.full(4, -1)
    co, own = [], []
    for seed in range(8):
        rng = np.random.default_rng(seed)
        state, _ = pf.run(rng, spec, obs.with_answers(none, np.zeros(4)), range(4), 3000)
        current = none.copy()
        for n in (0, 2, 3):
            current[n] = answers[n]
            step_obs = obs.with_answers(current, np.where(current >= 0, 1.0, 0.0))
            state, _ = pf.absorb_answer(rng, spec, state, step_obs, n)
        wts = state.weights()
        co.append(
            np.einsum("r,rab->ab", wts, (state.C[:, :, None] == state.C[:, None, :]).astype(float))
        )
        own.append(owner_marginals(spec, state, step_obs))
    for est, exact in ((np.array(co), co_exact), (np.array(own), own_exact)):
        se = est.std(0, ddof=1) / np.sqrt(len(est))
        assert np.all(np.abs(est.mean(0) - exact) <= 5 * se + 0.01), np.max(
            np.abs(est.mean(0) - exact)
        )


def test_a_gibbs_sweep_draws_each_object_from_its_exact_conditional():
    """From R copies of one particle, sweeping one object gives R draws of its (C_n, i_n)
    from the conditional given the others (the plain-loop table), whichever concept it was
    in; a full sweep moves every object, those of concept 0 included."""
    N, L, K = 5, 3, 2
    spec, obs, *_ = tiny_problem(seed=7, N=N, L=L, K=K, answers=[0, -1, 1, -1, 0])
    one, _ = pf.run(np.random.default_rng(0), spec, obs, range(N), 1)
    assert 0 in one.C[0] and one.C[0, 0] == 1  # objects in concept 0, and in another
    R = 4000
    copies = one.take(np.zeros(R, dtype=int))
    for n in range(N):
        table = loop_table(spec, one, obs, n)[0].reshape(-1)
        target = np.exp(table - logsumexp(table))
        swept = pf.gibbs_sweep(np.random.default_rng(n), spec, copies, obs, order=[n])
        freq = np.bincount(swept.C[:, n] * K + swept.I[:, n], minlength=L * K) / R
        se = np.sqrt(np.maximum(target, 1.0 / R) / R)
        assert np.all(np.abs(freq - target) <= 5 * se), (n, freq, target)
        others = np.arange(N) != n
        np.testing.assert_array_equal(swept.C[:, others], copies.C[:, others])
    swept = pf.gibbs_sweep(np.random.default_rng(9), spec, copies, obs)
    for n in range(N):
        assert np.mean(swept.C[:, n] != one.C[0, n]) > 0.05, n  # 12 % to 67 % move
    assert swept.n_assigned == N


def test_an_object_is_processed_once():
    spec, obs, *_ = tiny_problem(seed=2, answers=[0, -1, 1, -1])
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(3), 10)
    before = state.copy()
    with pytest.raises(pf.FilterError, match="object #1 was already processed"):
        pf.step(np.random.default_rng(1), spec, state, obs, 1)
    for name in state.__dataclass_fields__:
        np.testing.assert_array_equal(getattr(state, name), getattr(before, name), err_msg=name)
    stepped, _ = pf.step(np.random.default_rng(1), spec, state, obs, 3)  # the one left
    assert stepped.n_assigned == 4 and np.all(stepped.n_l.sum(axis=1) == 4)


def test_absorb_answer_refuses_misuse():
    spec, obs, *_ = tiny_problem(seed=1)
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(4), 5)
    with pytest.raises(ValueError, match="no answer"):
        pf.absorb_answer(np.random.default_rng(0), spec, state, obs, 0)


def test_vectorised_table_with_answer_evidence_equals_plain_loop():
    """Several, possibly wrong, answers per object: L_n(z) = Π_j (ρ [z = w_j] + (1 − ρ)/W)."""
    spec, obs, *_ = tiny_problem(seed=12, N=6, L=3, K=2, W=3, D=5, answers=[0, 1, -1, 2, 0, -1])
    rho = 0.8
    ev = np.ones((6, 3))
    for n, answers in {0: [0], 1: [1, 2], 3: [2, 2], 4: [0, 1]}.items():
        for w in answers:
            ev[n] *= rho * (np.arange(3) == w) + (1 - rho) / 3
    obs = obs.with_answers(obs.answers, np.where(obs.answers >= 0, 5.0, 0.0), None, ev)
    rng = np.random.default_rng(3)
    state = pf.init_state(spec, 12, 6)
    for n in range(5):
        state, _ = pf.step(rng, spec, state, obs, n)
        table = pf.object_table(spec, state, obs, n + 1)
        np.testing.assert_allclose(
            table, loop_table(spec, state, obs, n + 1), rtol=1e-10, atol=1e-10
        )
    # the statistics hold the normalised evidence as fractional counts
    for r in range(12):
        expected = np.zeros((spec.n_concepts, 3))
        for n in range(5):
            if obs.answers[n] >= 0:
                expected[state.C[r, n]] += ev[n] / ev[n].sum()
        np.testing.assert_allclose(state.n_lw[r], expected, atol=1e-12)


def test_one_hot_evidence_is_the_trusted_answer():
    spec, obs, *_ = tiny_problem(seed=13, answers=[0, -1, 2, 1])
    onehot = np.eye(3)[np.where(obs.answers >= 0, obs.answers, 0)]
    explicit = obs.with_answers(obs.answers, obs.answer_weight, None, onehot)
    a, _ = pf.run(np.random.default_rng(5), spec, obs, range(4), 30)
    b, _ = pf.run(np.random.default_rng(5), spec, explicit, range(4), 30)
    np.testing.assert_allclose(a.log_w, b.log_w, rtol=1e-12)
    np.testing.assert_allclose(
        owner_marginals(spec, a, obs), owner_marginals(spec, b, explicit), rtol=1e-10
    )


def test_vectorised_table_with_observed_use_equals_plain_loop():
    spec, obs, *_ = tiny_problem(seed=14, N=6, L=3, K=2, W=3, D=5, answers=[0, -1, 1, -1, -1, 2])
    spec = pf.ModelSpec(**{**spec.__dict__, "w_use": 0.7, "n_users": 2})
    seen = np.array([[2, 0], [1, 0], [0, 3], [0, 0], [1, 1], [0, 1]], dtype=float)
    from dataclasses import replace

    obs = replace(obs, sightings=seen)
    rng = np.random.default_rng(4)
    state = pf.init_state(spec, 10, 6)
    for n in range(5):
        state, _ = pf.step(rng, spec, state, obs, n)
        np.testing.assert_allclose(
            pf.object_table(spec, state, obs, n + 1),
            loop_table(spec, state, obs, n + 1),
            rtol=1e-10,
            atol=1e-10,
        )
    state, _ = pf.step(rng, spec, state, obs, 5)
    for r in range(10):
        for l in range(3):
            np.testing.assert_allclose(state.n_lu[r, l], seen[state.C[r] == l].sum(0))
