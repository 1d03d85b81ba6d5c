"""Tests that guard the paper's method where a change would otherwise go unnoticed.

The paper's constants (hyperparameters, R, J, ω_answer = 5), the ``Shared`` pseudo-answer of
the pre-classification (a full answer: count 1 and weight ω_answer), the resampling rule
(ESS < R/2) and tempering (modality weights as exponents on the log-likelihoods, the same in
the sampling table and in the particle weight) checked against exact enumeration.
"""

from dataclasses import replace

import numpy as np
import pytest

from actowl.core import filter as pf
from actowl.core.model import Hyperparameters
from actowl.core.predictive import owner_marginals
from actowl.engine.learner import Learner, LearnerConfig, soft_fraction
from actowl.policies.calibration import DEVIATION_PRIOR
from actowl.policies.selection import paper_ig, select
from actowl.scenes.scene import SHARED, load_scene
from reference import enumerate_posterior, exact_marginals, log_joint
from test_filter import tiny_problem


# -- the paper's constants ----------------------------------------------------------------
def test_hyperparameters_are_the_papers():
    h = Hyperparameters()
    # γ 5, λ 1 (METHOD.md), α 1, β 0.01, κ0 1, ν0 5, V0 = 0.1·I, m0 = the scene's mean
    assert (h.gamma, h.lam, h.alpha, h.beta) == (5.0, 1.0, 1.0, 0.01)
    assert (h.kappa0, h.nu0, h.v0, h.m0) == (1.0, 5.0, 0.1, None)


def test_particles_and_pseudo_answers_are_the_papers():
    config = LearnerConfig()
    assert config.particles == 100 and config.pseudo_answers == 10
    # select's own default J is the paper's 10 too
    pred = np.random.default_rng(0).dirichlet(np.ones(3), size=(4, 5))
    weights = np.full(4, 0.25)
    chosen = select(np.random.default_rng(7), "paper-ig", pred, weights)
    np.testing.assert_array_equal(
        chosen.utilities, paper_ig(np.random.default_rng(7), pred, weights, 10)
    )


def test_the_deviation_prior_is_one_in_ten_worth_ten_answers():
    assert DEVIATION_PRIOR == (0.1, 10.0)
    assert LearnerConfig().deviation_prior == DEVIATION_PRIOR


def _without_weights(scene):
    data = scene.to_dict()
    data["model"].pop("weights")
    return data


def test_the_default_answer_weight_is_five(example_scene):
    """ω_answer = 5 (the paper) when neither the scene nor the config gives one."""
    data = _without_weights(example_scene)
    learner = Learner(load_scene(data), seed=0)
    learner.tell("cup-1", "hanako")
    n = example_scene.object_ids.index("cup-1")
    assert learner.observations().answer_weight[n] == 5.0
    # a scene that sets only the attribute weight (the paper's Experiment 3) keeps answer 5
    data["model"]["weights"] = {"attribute": 0.1}
    learner = Learner(load_scene(data), seed=0)
    learner.tell("cup-1", "hanako")
    assert learner.observations().answer_weight[n] == 5.0
    assert learner.learned_weights["attribute"] == 0.1
    # and so does the model's own default
    spec = pf.ModelSpec(
        n_concepts=2, n_components=1, n_words=2, n_dims=0, hyper=Hyperparameters(),
        m0=np.zeros(2), v0=np.eye(2),
    )  # fmt: skip
    assert spec.w_answer == 5.0


# -- the Shared pseudo-answer ---------------------------------------------------------------
def _pseudo_rows(learner, ids):
    obs = learner.observations()
    idx = np.array([learner.scene.object_ids.index(o) for o in ids])
    return obs.answers[idx], obs.answer_weight[idx], obs.counts(idx)


@pytest.mark.parametrize(
    ("config", "weight"),
    [
        (LearnerConfig(), 5.0),  # the scene's ω_answer
        (LearnerConfig(weights={"answer": 3.0}), 3.0),  # whatever ω_answer is
        (LearnerConfig(pseudo_answer_weight=2.0), 2.0),  # unless its own weight is set
    ],
)
def test_a_shared_pseudo_answer_is_one_full_answer(example_scene, config, weight):
    """ActOwL's step 2: each shared-classified object gets the answer Shared, weight ω_answer."""
    learner = Learner(example_scene, config, seed=0)
    assert learner.preclassify({"Clock": 0.1, "Potted Plant": 0.2}) == ["clock-1", "plant-1"]
    learner.tell("cup-1", "hanako")
    shared = example_scene.answer_words.index(SHARED)
    answers, weights, counts = _pseudo_rows(learner, ["clock-1", "plant-1"])
    np.testing.assert_array_equal(answers, [shared, shared])
    np.testing.assert_array_equal(weights, [weight, weight])
    np.testing.assert_array_equal(counts, [1.0, 1.0])
    # a real answer: the scene's ω_answer, count 1
    _, w_real, c_real = _pseudo_rows(learner, ["cup-1"])
    assert w_real[0] == (3.0 if config.weights else 5.0) and c_real[0] == 1.0
    # every particle holds exactly three answers' worth of word counts
    np.testing.assert_allclose(learner.state.n_lw.sum(axis=(1, 2)), 3.0)


def test_the_pseudo_answer_hook_defaults_to_a_full_answer(example_scene):
    learner = Learner(example_scene, seed=0)
    learner.add_shared_pseudo_answers(["clock-1"])
    answers, weights, counts = _pseudo_rows(learner, ["clock-1"])
    assert answers[0] == example_scene.answer_words.index(SHARED)
    assert weights[0] == 5.0 and counts[0] == 1.0
    np.testing.assert_allclose(learner.state.n_lw.sum(axis=(1, 2)), 1.0)
    assert "clock-1" not in learner.candidates()


def test_a_soft_pseudo_answer_is_a_fraction_of_a_full_answer(example_scene):
    learner = Learner(example_scene, LearnerConfig(sharedness="soft"), seed=0)
    learner.preclassify({"Clock": 0.0, "Potted Plant": 0.1})
    f = soft_fraction(0.9)
    _, weights, counts = _pseudo_rows(learner, ["clock-1", "plant-1"])
    np.testing.assert_allclose(weights, [5.0, 5.0 * f])
    np.testing.assert_allclose(counts, [1.0, f])
    # the particles hold 1 + f answers' worth of word counts
    np.testing.assert_allclose(learner.state.n_lw.sum(axis=(1, 2)), 1.0 + f)


# -- the resampling rule ----------------------------------------------------------------------
@pytest.mark.parametrize("m", [3, 5, 12, 19, 21, 30, 40])
def test_resampling_happens_exactly_when_ess_falls_below_half_the_particles(m):
    """m of R = 40 particles carry the weight (ESS ≈ m): resampled iff m < R/2 = 20."""
    spec, obs, *_ = tiny_problem(seed=0)
    R = 40
    state = pf.init_state(spec, R, 4)
    # the first object's table is the same in every particle, so the step keeps ESS = m
    state = replace(state, log_w=np.where(np.arange(R) < m, 0.0, -60.0))
    new, info = pf.step(np.random.default_rng(0), spec, state, obs, 0)
    assert info.ess == pytest.approx(m, rel=1e-9)
    assert info.resampled == (m < R / 2)
    if m < R / 2:
        np.testing.assert_array_equal(new.log_w, np.zeros(R))  # weights reset to 1/R
    else:
        np.testing.assert_array_equal(new.log_w - new.log_w[0], state.log_w - state.log_w[0])


def test_a_run_resamples_by_the_same_rule():
    spec, obs, *_ = tiny_problem(seed=3, N=6, answers=[0, 1, -1, 2, -1, 0])
    R = 60
    _, infos = pf.run(np.random.default_rng(1), spec, obs, range(6), R)
    assert [i.resampled for i in infos] == [i.ess < R / 2 for i in infos]


# -- tempering against exact enumeration --------------------------------------------------------
TEMPERED = [
    pytest.param(
        dict(seed=1, answers=[0, -1, 1, -1]),
        dict(w_position=0.5, w_attribute=0.3, w_answer=5.0, w_phi=2.0),
        id="latent-areas",
    ),
    pytest.param(
        dict(seed=2, answers=[2, -1, -1, 2], fixed=[0, 1, 0, -1]),
        dict(w_position=2.0, w_attribute=0.1, w_answer=5.0, w_phi=0.5),
        id="fixed-areas-phi",
    ),
    pytest.param(
        dict(seed=3, N=5, L=2, K=2, W=2, answers=[0, 1, -1, -1, -1], fixed=[0, 0, 1, 1, 0]),
        dict(w_position=1.0, w_attribute=3.0, w_answer=0.4),
        id="strong-attributes",
    ),
]


def _exact(spec, x, o, w, fixed, **weights):
    rows = enumerate_posterior(
        x, list(o), list(w), L=spec.n_concepts, K=spec.n_components, W=spec.n_words,
        h=spec.hyper, m0=spec.m0, v0=spec.v0, fixed=fixed, **weights,
    )  # fmt: skip
    return exact_marginals(rows, list(w), spec.n_words, spec.hyper.beta)


def _tempered(case, weights):
    spec, obs, x, o, w, fixed = tiny_problem(**case)
    spec = replace(spec, **{k: v for k, v in weights.items() if k != "w_answer"})
    obs = obs.with_answers(w, np.where(w >= 0, weights["w_answer"], 0.0))
    return spec, obs, x, o, w, fixed


def _matches_enumeration(spec, obs, exact, plain):
    """The filter's co-clustering and owner marginals within 5 Monte-Carlo SE of ``exact``.

    ``plain`` is the untempered posterior: it must differ from ``exact`` by more than the
    tolerance somewhere, else the weights would not be tested.
    """
    (co_exact, own_exact), (co_plain, own_plain) = exact, plain
    assert max(np.abs(co_plain - co_exact).max(), np.abs(own_plain - own_exact).max()) > 0.05
    co, own = [], []
    for seed in range(8):
        state, _ = pf.run(np.random.default_rng(seed), spec, obs, range(len(obs.answers)), 3000)
        wts = state.weights()
        same = (state.C[:, :, None] == state.C[:, None, :]).astype(float)
        co.append(np.einsum("r,rab->ab", wts, same))
        own.append(owner_marginals(spec, state, obs))
    for est, ex in ((np.array(co), co_exact), (np.array(own), own_exact)):
        se = est.std(0, ddof=1) / np.sqrt(len(est))
        # 5 standard errors of the mean over independent filters, plus a floor for the
        # O(1/R) bias of a particle filter with resampling (as the untempered test)
        err = np.abs(est.mean(0) - ex)
        assert np.all(err <= 5 * se + 0.01), err.max()


@pytest.mark.parametrize(("case", "weights"), TEMPERED)
def test_tempered_filter_matches_exact_enumeration(case, weights):
    """Weights as exponents on the log-likelihoods: the filter targets the tempered joint

    p(C) p(i | C)^ω_φ p(x | i)^ω_p p(o | C)^ω_o p(w | C)^ω_w, enumerated over every (C, i).
    """
    spec, obs, x, o, w, fixed = _tempered(case, weights)
    exact = _exact(spec, x, o, w, fixed, **weights)
    _matches_enumeration(spec, obs, exact, _exact(spec, x, o, w, fixed))


def _blockwise_problem():
    """Attributes in two blocks (dims 0-1 and 2-4), one value per block, one value missing."""
    rng = np.random.default_rng(21)
    N, D = 4, 5
    x = rng.normal(size=(N, 2)) * 0.5 + rng.integers(0, 2, size=(N, 1)) * 1.0
    values = [(0, 2), (1, 4), (0, None), (1, 2)]
    o = np.zeros((N, D))
    active = np.full((N, 2), D)
    for n, dims in enumerate(values):
        dims = [d for d in dims if d is not None]
        o[n, dims] = 1
        active[n, : len(dims)] = dims
    w = np.array([0, -1, 1, -1])
    block_of_dim = np.array([0, 0, 1, 1, 1])
    spec = pf.ModelSpec(
        n_concepts=3, n_components=2, n_words=3, n_dims=D, hyper=Hyperparameters(),
        m0=x.mean(0), v0=0.1 * np.eye(2), w_position=0.7, block_of_dim=block_of_dim,
        block_weights=np.array([2.5, 0.2]),
    )  # fmt: skip
    obs = pf.Observations(
        positions=x, active=active, n_tokens=o.sum(1).astype(int), fixed_area=np.full(N, -1),
        answers=w, answer_weight=np.where(w >= 0, 5.0, 0.0),
    )  # fmt: skip
    return spec, obs, x, o, w


def test_block_weights_temper_each_block_as_enumeration_says():
    """Per-block attribute weights: p(o | C) = Π_b p(o_b | C)^ω_b, each block its own Pólya."""
    spec, obs, x, o, w = _blockwise_problem()
    blocks = dict(block_of_dim=list(spec.block_of_dim))
    exact = _exact(
        spec, x, o, w, None, w_position=0.7, w_answer=5.0, block_weights=[2.5, 0.2], **blocks
    )
    plain = _exact(spec, x, o, w, None, block_weights=[1.0, 1.0], **blocks)
    _matches_enumeration(spec, obs, exact, plain)


@pytest.mark.parametrize(("case", "weights"), TEMPERED)
def test_each_particles_log_joint_is_its_own_tempered_joint(case, weights):
    """log_joint (the MAP particle's criterion) is the tempered joint of the particle's own
    (C, i): after the sequential pass, after a Gibbs sweep, and after absorbing an answer."""
    spec, obs, x, o, w, _ = _tempered(case, weights)
    kw = dict(L=spec.n_concepts, K=spec.n_components, W=spec.n_words, h=spec.hyper)

    def check(state, answers):
        for r in range(state.n_particles):
            ref = log_joint(
                state.C[r], state.I[r], x, list(o), list(answers), m0=spec.m0, v0=spec.v0,
                **kw, **weights,
            )  # fmt: skip
            assert state.log_joint[r] == pytest.approx(ref, rel=1e-9, abs=1e-9)

    rng = np.random.default_rng(5)
    first = int(np.flatnonzero(w >= 0)[0])
    without = w.copy()
    without[first] = -1
    obs0 = obs.with_answers(without, np.where(without >= 0, weights["w_answer"], 0.0))
    state, _ = pf.run(rng, spec, obs0, range(len(w)), 20)
    check(state, without)
    state, _ = pf.absorb_answer(rng, spec, state, obs, first)
    check(state, w)
    state = pf.gibbs_sweep(rng, spec, state, obs)
    check(state, w)
