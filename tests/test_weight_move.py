"""A move of the learned weights as a change of the particles' target (``filter.retarget``).

With every particle's assignment (C, i) kept, the log joint under new modality weights is read
from the particle's statistics; the tests compare it with the joint recomputed from the raw
assignments by plain loops (``reference.log_joint``), the reweighted particles with the exact
posterior under the new weights (enumeration), and the learner's incremental path: a move
rebuilds the particles up to ``MOVE_REBUILD_MAX_OBJECTS`` objects and reweights them beyond.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from actowl.core import filter as pf
from actowl.core.model import (
    Hyperparameters,
    block_log_predictive,
    log_component_given_concept,
    log_component_marginal,
    log_gamma_ratio,
    log_rising,
    niw_log_marginal,
    niw_log_predictive,
    polya_log_marginal,
)
from actowl.core.predictive import owner_marginals
from reference import enumerate_posterior, exact_marginals, log_joint, log_niw_marginal
from test_paper_guards import _blockwise_problem

BLOCKS = np.array([0, 0, 1, 1, 1])
# weights before and after a move: position (and with it φ) and the two attribute blocks
OLD = dict(w_position=0.7, w_phi=0.7, block_weights=np.array([2.5, 0.2]))
NEW = dict(w_position=3.0, w_phi=3.0, block_weights=np.array([0.1, 1.0]))


def problem(fixed=None, **weights):
    """The blockwise tiny scene (4 objects, 3 concepts, 2 components) with these weights."""
    spec, obs, x, o, w = _blockwise_problem()
    spec = replace(spec, **{**OLD, **weights})
    if fixed is not None:
        obs = replace(obs, fixed_area=np.asarray(fixed))
    return spec, obs, x, o, w


def reference_joint(spec, obs, x, o, w, C, I):
    """The tempered joint of one assignment, from the raw assignment with plain loops."""
    return log_joint(
        C, I, x, list(o), list(w), L=spec.n_concepts, K=spec.n_components, W=spec.n_words,
        h=spec.hyper, m0=spec.m0, v0=spec.v0, w_position=spec.w_position, w_phi=spec.w_phi,
        w_answer=5.0, block_of_dim=list(BLOCKS), block_weights=list(spec.block_weights),
    )  # fmt: skip


def assigned(spec, obs, C, I, log_w, log_joint):
    """A particle state holding exactly the assignments (C, I) (R, N), built object by object
    as the filter adds them, with the given log-weights and joints."""
    R, N = C.shape
    s = pf.init_state(spec, R, N)
    rows = np.arange(R)
    for n in range(N):
        pf._move(spec, s, obs, n, rows, C[:, n], I[:, n], +1.0)
    s.C[:] = C
    s.I[:] = I
    s.log_w[:] = log_w
    s.log_joint[:] = log_joint
    return replace(s, n_assigned=N)


# -- the marginal likelihoods --------------------------------------------------------------
def test_log_gamma_ratio_is_lgamma_and_the_rising_factorial():
    x = np.array([0.01, 0.5, 1.0, 2.5, 7.0])
    for m in (0, 1, 3, 8, 250, 10_000):
        got = log_gamma_ratio(x, m)
        want = [math.lgamma(v + m) - math.lgamma(v) for v in x]
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-9)
        if m <= 8:
            np.testing.assert_allclose(got, log_rising(x, m), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(log_gamma_ratio(2.0, 0.5), math.lgamma(2.5) - math.lgamma(2.0))
    assert log_gamma_ratio(x, 0).tolist() == [0.0] * 5
    with pytest.raises(ValueError):
        log_gamma_ratio(1.0, -1.0)


def test_marginals_are_the_products_of_the_predictives_in_any_order():
    """φ, one attribute block and the positions of a component: the sum of each object's
    predictive given the objects before it (a plain loop, in two orders) is the marginal."""
    rng = np.random.default_rng(3)
    lam, alpha, L, K, S = 1.0, 1.0, 3, 4, 5
    concept, component = rng.integers(0, L, 40), rng.integers(0, K, 40)
    value = rng.integers(0, S, 40)
    x = rng.normal(size=(40, 2))
    m0, v0, kappa0, nu0 = np.array([0.2, -0.1]), 0.1 * np.eye(2), 1.0, 5.0
    for order in (np.arange(40), rng.permutation(40)):
        n_lk, n_ld = np.zeros((L, K)), np.zeros((L, S))
        phi = attr = pos = 0.0
        points: list[np.ndarray] = []
        for n in order:
            l, k = concept[n], component[n]
            phi += float(
                log_component_given_concept(n_lk[l : l + 1], n_lk[l : l + 1].sum(1), lam)[0, k]
            )
            attr += float(block_log_predictive(n_ld[l, value[n]], n_ld[l].sum(), alpha, S))
            if k == 0:
                xs = np.array(points).reshape(-1, 2)
                pos += float(
                    niw_log_predictive(
                        x[n], float(len(xs)), xs.sum(0), xs.T @ xs, m0, kappa0, v0, nu0
                    )
                )
                points.append(x[n])
            n_lk[l, k] += 1
            n_ld[l, value[n]] += 1
        assert log_component_marginal(n_lk, n_lk.sum(1), lam) == pytest.approx(phi, abs=1e-9)
        assert polya_log_marginal(n_ld, alpha).sum() == pytest.approx(attr, abs=1e-9)
        xs = np.array(points)
        closed = niw_log_marginal(float(len(xs)), xs.sum(0), xs.T @ xs, m0, kappa0, v0, nu0)
        assert closed == pytest.approx(pos, abs=1e-9)
        assert closed == pytest.approx(log_niw_marginal(xs, m0, kappa0, v0, nu0), abs=1e-9)
    assert niw_log_marginal(0.0, np.zeros(2), np.zeros((2, 2)), m0, kappa0, v0, nu0) == 0.0


# -- the log joint under other weights ------------------------------------------------------
@pytest.mark.parametrize(
    "fixed", [None, [0, 1, -1, 1], [1, 1, 0, 0]], ids=["latent", "mixed", "fixed"]
)
def test_the_weight_log_ratio_is_the_change_of_each_particles_tempered_joint(fixed):
    spec, obs, x, o, w = problem(fixed)
    new = replace(spec, **NEW)
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(4), 40)
    delta = pf.weight_log_ratio(spec, new, state)
    moved, info = pf.retarget(np.random.default_rng(1), spec, new, state, resample=False)
    for r in range(40):
        before = reference_joint(spec, obs, x, o, w, state.C[r], state.I[r])
        after = reference_joint(new, obs, x, o, w, state.C[r], state.I[r])
        assert state.log_joint[r] == pytest.approx(before, abs=1e-9)
        assert delta[r] == pytest.approx(after - before, abs=1e-9)
        assert moved.log_joint[r] == pytest.approx(after, abs=1e-9)
    np.testing.assert_array_equal(moved.log_w, state.log_w + delta)
    np.testing.assert_array_equal(info.increment, delta)
    assert info.ess == pytest.approx(pf.effective_sample_size(state.log_w + delta))
    for name in ("C", "I", "n_l", "n_lk", "n_ld", "n_lw", "n_k", "sx", "sxx"):
        np.testing.assert_array_equal(getattr(moved, name), getattr(state, name), err_msg=name)


def test_only_the_moved_weights_enter():
    spec, obs, *_ = problem([0, 1, -1, 1])
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(4), 10)
    assert not pf.weight_log_ratio(spec, spec, state).any()
    parts = pf.modality_log_marginals(spec, state)  # φ, positions, block 0, block 1
    one = replace(spec, block_weights=np.array([2.5, 1.2]))  # block 1: 0.2 → 1.2
    np.testing.assert_allclose(pf.weight_log_ratio(spec, one, state), parts[:, 3])
    phi = replace(spec, w_phi=1.7)  # φ alone: 0.7 → 1.7
    np.testing.assert_allclose(pf.weight_log_ratio(spec, phi, state), parts[:, 0])
    # ablated positions: nothing of φ or x in the joint, whatever their weights
    flat = replace(spec, use_position=False, n_components=1)
    state, _ = pf.run(
        np.random.default_rng(0), flat, replace(obs, fixed_area=np.zeros(4, int)), range(4), 10
    )
    assert not pf.weight_log_ratio(flat, replace(flat, w_position=3.0, w_phi=3.0), state).any()


@pytest.mark.parametrize(
    "change",
    [
        dict(w_answer=1.0),
        dict(w_attribute=0.5),
        dict(hyper=Hyperparameters(gamma=2.0)),
        dict(block_weights=None),
    ],
    ids=["answer", "attribute", "hyper", "blocks"],
)
def test_retarget_refuses_other_changes(change):
    spec, obs, *_ = problem()
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(4), 5)
    with pytest.raises(ValueError, match="retarget"):
        pf.retarget(np.random.default_rng(0), spec, replace(spec, **change), state)


def test_retarget_resamples_below_half_the_particles():
    spec, obs, *_ = problem([0, 1, -1, 1])
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(4), 50)
    far = replace(spec, w_position=0.0, w_phi=0.0, block_weights=np.array([30.0, 30.0]))
    assert pf.effective_sample_size(state.log_w + pf.weight_log_ratio(spec, far, state)) < 25
    moved, info = pf.retarget(np.random.default_rng(4), spec, far, state)
    assert info.resampled and info.ess < 25
    assert not moved.log_w.any()
    kept, _ = pf.retarget(np.random.default_rng(4), spec, far, state, resample=False)
    ancestors = pf.systematic_resample(np.random.default_rng(4), kept.weights())
    np.testing.assert_array_equal(moved.C, state.C[ancestors])
    np.testing.assert_array_equal(moved.log_joint, kept.log_joint[ancestors])
    np.testing.assert_array_equal(moved.n_ld, state.n_ld[ancestors])


# -- against enumeration ---------------------------------------------------------------------
def every_assignment(spec, obs):
    """Every (C, i) of the tiny scene as one particle each: (C, I) of shape (R, N)."""
    import itertools

    N = obs.positions.shape[0]
    choices = [
        [int(obs.fixed_area[n])] if obs.fixed_area[n] >= 0 else range(spec.n_components)
        for n in range(N)
    ]
    rows = [
        (C, I)
        for C in itertools.product(range(spec.n_concepts), repeat=N)
        for I in itertools.product(*choices)
    ]
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])


@pytest.mark.parametrize("fixed", [None, [0, 1, -1, 1]], ids=["latent", "mixed"])
def test_reweighted_exact_posterior_is_the_exact_posterior_of_the_new_weights(fixed):
    """Weighted by the old target, the set of every assignment is the old posterior exactly;
    reweighted, it is the new weights' posterior, assignment by assignment (the weights a
    fresh enumeration gives the same assignments under the new weights, normalised)."""
    spec, obs, x, o, w = problem(fixed)
    new = replace(spec, **NEW)
    C, I = every_assignment(spec, obs)
    old_joint = [reference_joint(spec, obs, x, o, w, c, i) for c, i in zip(C, I, strict=True)]
    state = assigned(spec, obs, C, I, np.array(old_joint), np.array(old_joint))
    moved, info = pf.retarget(np.random.default_rng(0), spec, new, state, resample=False)
    weights = {"w_position": new.w_position, "w_phi": new.w_phi, "w_answer": 5.0}
    exact = enumerate_posterior(
        x, list(o), list(w), L=spec.n_concepts, K=spec.n_components, W=spec.n_words,
        h=spec.hyper, m0=spec.m0, v0=spec.v0, fixed=fixed, block_of_dim=list(BLOCKS),
        block_weights=list(new.block_weights), **weights,
    )  # fmt: skip
    assert len(exact) == state.n_particles
    # enumerate_posterior lists the assignments in the same order as every_assignment
    np.testing.assert_array_equal([r[0] for r in exact], C)
    np.testing.assert_allclose(moved.weights(), [r[2] for r in exact], rtol=1e-9, atol=1e-15)
    assert not info.resampled
    new_joint = [reference_joint(new, obs, x, o, w, c, i) for c, i in zip(C, I, strict=True)]
    np.testing.assert_allclose(moved.log_joint, new_joint, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("fixed", [None, [0, 1, -1, 1]], ids=["latent", "mixed"])
def test_a_retargeted_filter_estimates_the_new_posterior(fixed):
    """Filters run under the old weights and retargeted estimate the new weights' owner
    marginals and co-clustering, within 5 Monte-Carlo standard errors (plus the O(1/R)
    floor of the untempered test), though the old weights' posterior is far from them."""
    spec, obs, x, o, w = problem(fixed)
    new = replace(spec, **NEW)
    kw = dict(
        L=spec.n_concepts, K=spec.n_components, W=spec.n_words, h=spec.hyper, m0=spec.m0,
        v0=spec.v0, fixed=fixed, block_of_dim=list(BLOCKS), w_answer=5.0,
    )  # fmt: skip

    def exact(s):
        rows = enumerate_posterior(
            x, list(o), list(w), w_position=s.w_position, w_phi=s.w_phi,
            block_weights=list(s.block_weights), **kw,
        )  # fmt: skip
        return exact_marginals(rows, list(w), spec.n_words, spec.hyper.beta)

    (co_new, own_new), (co_old, own_old) = exact(new), exact(spec)
    assert max(np.abs(co_new - co_old).max(), np.abs(own_new - own_old).max()) > 0.05
    co, own = [], []
    for seed in range(8):
        state, _ = pf.run(np.random.default_rng(seed), spec, obs, range(4), 3000)
        state, _ = pf.retarget(np.random.default_rng(100 + seed), spec, new, state)
        wts = state.weights()
        co.append(np.einsum("r,rab->ab", wts, (state.C[:, :, None] == state.C[:, None, :])))
        own.append(owner_marginals(new, state, obs))
    for est, ex in ((np.array(co), co_new), (np.array(own), own_new)):
        se = est.std(0, ddof=1) / np.sqrt(len(est))
        err = np.abs(est.mean(0) - ex)
        assert np.all(err <= 5 * se + 0.01), err.max()


# -- the learner's incremental path ----------------------------------------------------------
def moving_learner(**settings):
    """exp2's house on the incremental path with learned weights, after answers that moved
    them (the ninth answer names an owner named before: a re-fit)."""
    from actowl.engine.learner import Learner, LearnerConfig
    from actowl.scenes.bundled import bundled_scene_path
    from actowl.scenes.scene import load_scene

    scene = load_scene(bundled_scene_path("exp2-small-house"))
    truth = scene.ground_truth()
    config = LearnerConfig(weights="auto", update="incremental", **settings)
    learner = Learner(scene, config, seed=1)
    by_owner: dict[str, list[str]] = {}
    for oid, owner in truth.items():
        by_owner.setdefault(owner, []).append(oid)
    for owner in ["hanako", "jiro", "hanako", "taro", "jiro", "shared", "taro", "hanako"]:
        learner.tell(by_owner[owner].pop(0), owner)
    return learner, by_owner


def after_a_move(learner, weights):
    """What the update's move_weights does with the current particles when the learned
    weights move to ``weights`` ([w_pos, w_class, w_color, w_size, w_shape]), the parts of
    it, and the update's working state (with the new weights)."""
    from actowl.core.streams import Stream, generator
    from actowl.engine import update as up

    before, state, obs = learner.spec, learner.state, learner.current_observations
    work = up._Work(
        learner.seed, learner.model, learner.record, state, obs, np.array(weights, dtype=float)
    )
    work.last = ("absorb", [])
    rng = generator(learner.seed, Stream.RETARGET, len(learner.record.answers))
    moved, info = pf.retarget(rng, before, work.spec, state)
    return up.move_weights(work, before, state, obs), moved, info, work


def same_state(a, b):
    for name in a.__dataclass_fields__:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_up_to_the_limit_a_move_rebuilds_the_particles():
    learner, _ = moving_learner()
    from actowl.engine import update as up

    got, _, _, work = after_a_move(learner, [0.0, 3.0, 0.0, 3.0, 0.0])
    # the rebuild UPDATE-MODEL makes, with the new weights
    same_state(got, up._rebuild(work, learner.current_observations)[0])


@pytest.mark.parametrize("move", ["mild", "far"])
def test_beyond_the_limit_a_move_reweights_and_reinserts(move, monkeypatch):
    """Beyond the limit a move reweights the particles (retarget) and then puts their
    unanswered fixed-area objects back around the answers (reinsert), on one stream; the
    other objects keep the reweighted particles' assignments."""
    from actowl.core.rejuvenation import reinsert, sweepable
    from actowl.core.streams import Stream, generator
    from actowl.engine import update as update_module

    learner, _ = moving_learner()
    # as if the 20 objects were beyond MOVE_REBUILD_MAX_OBJECTS
    monkeypatch.setattr(update_module, "MOVE_REBUILD_MAX_OBJECTS", 19)
    start = [learner.spec.w_position, *learner.spec.block_weights]
    weights = [start[0] * 1.02, *start[1:]] if move == "mild" else [0.0, 3.0, 0.0, 3.0, 0.0]
    before, state, obs = learner.spec, learner.state, learner.current_observations
    got, moved, info, work = after_a_move(learner, weights)
    if move == "mild":  # the same assignments, reweighted
        assert info.ess >= 0.5 * learner.state.n_particles and not info.resampled
        np.testing.assert_array_equal(moved.C, state.C)
    else:  # collapsed, resampled
        assert info.ess < 0.5 * learner.state.n_particles and info.resampled
    rng = generator(learner.seed, Stream.RETARGET, len(learner.record.answers))
    again, _ = pf.retarget(rng, before, work.spec, state)
    idx = sweepable(work.spec, obs, again)
    assert 0 < idx.size < state.C.shape[1]
    largest = math.ceil(update_module.MOVE_LARGEST_BATCH * idx.size)
    same_state(got, reinsert(rng, work.spec, again, obs, idx, largest))
    kept = np.setdiff1d(np.arange(state.C.shape[1]), idx)
    rows = {tuple(r) for r in moved.C[:, kept]}
    assert all(tuple(r) in rows for r in got.C[:, kept])


def test_the_incremental_path_is_reproducible_with_its_moves(monkeypatch):
    from actowl.engine import update as update_module

    monkeypatch.setattr(update_module, "MOVE_REBUILD_MAX_OBJECTS", 19)  # moves reweight
    calls = []
    retarget = pf.retarget

    def counted(*args, **kwargs):
        calls.append(1)
        return retarget(*args, **kwargs)

    monkeypatch.setattr(pf, "retarget", counted)
    (a, rest), (b, _) = moving_learner(), moving_learner()
    assert calls and len(calls) % 2 == 0
    same_state(a.state, b.state)
    oid = rest["taro"][0]
    for learner in (a, b):
        learner.tell(oid, "taro")
    same_state(a.state, b.state)
    assert a.ownership() == b.ownership()


def test_rebuilding_updates_never_reweight(monkeypatch):
    """Up to 200 objects (update="rebuild", the paper's settings and the bundled scenes) a
    move of the weights rebuilds the particles as before: retarget is never called."""

    def refused(*args, **kwargs):
        raise AssertionError("retarget on a rebuilding update")

    monkeypatch.setattr(pf, "retarget", refused)
    from actowl.engine.learner import Learner, LearnerConfig
    from actowl.scenes.bundled import bundled_scene_path
    from actowl.scenes.scene import load_scene

    scene = load_scene(bundled_scene_path("exp2-small-house"))
    learner = Learner(scene, LearnerConfig(weights="auto"), seed=1)
    start = learner.spec
    for oid, owner in list(scene.ground_truth().items())[:10]:
        learner.tell(oid, owner)
    assert learner.spec is not start  # the weights moved, and no retarget was asked for


# -- re-placing objects after a move (rejuvenation.sweep_concepts) ---------------------------
def household_state(objects=60, owners=4, seed=3):
    """A generated household's particles after the pre-classification and a few answers (fixed
    areas, per-block attributes, pseudo-answers: what a move's sweep meets)."""
    from actowl.engine.learner import Learner, LearnerConfig
    from actowl.experiments.simulation import class_priors
    from actowl.scenes.generate import generate_scene
    from actowl.scenes.scene import load_scene

    scene = load_scene(generate_scene("household", owners=owners, objects=objects, seed=seed))
    config = LearnerConfig(weights="auto", update="incremental", elimination=3.0)
    learner = Learner(scene, config, seed=seed)
    learner.preclassify(class_priors(scene))
    truth = scene.ground_truth()
    for oid in scene.object_ids[:6]:
        learner.tell(oid, truth[oid])
    return learner.spec, learner.state, learner.current_observations


def rebuilt_statistics(spec, obs, s):
    """The statistics of s's assignments, added object by object as the filter adds them."""
    return assigned(spec, obs, s.C, s.I, s.log_w, s.log_joint)


def test_sweepable_objects_change_only_their_concept():
    from actowl.core.rejuvenation import sweepable

    spec, s, obs = household_state()
    idx = sweepable(spec, obs, s)
    assert 0 < idx.size < s.C.shape[1]
    assert np.all(obs.answers[idx] == pf.NO_ANSWER)
    assert np.all(obs.fixed_area[idx] >= 0)
    rest = np.setdiff1d(np.arange(s.C.shape[1]), idx)
    assert np.all((obs.answers[rest] != pf.NO_ANSWER) | (obs.fixed_area[rest] < 0))
    # latent areas and sightings are left to the exact moves
    latent = replace(obs, fixed_area=np.where(np.arange(obs.fixed_area.size) % 2, -1, 0))
    assert np.all(sweepable(spec, latent, s) % 2 == 0)
    seen = np.zeros((obs.fixed_area.size, 2))
    seen[idx[0], 1] = 1.0
    assert idx[0] not in sweepable(spec, replace(obs, sightings=seen), s)


def test_one_object_a_batch_is_the_gibbs_sweep():
    """batch=1 draws each object from its exact conditional after the earlier ones moved:
    the Gibbs sweep, draw for draw from the same stream."""
    from actowl.core.rejuvenation import sweep_concepts, sweepable

    spec, s, obs = household_state()
    order = sweepable(spec, obs, s)
    a = sweep_concepts(np.random.default_rng(5), spec, s, obs, order, batch=1)
    b = pf.gibbs_sweep(np.random.default_rng(5), spec, s, obs, order=order.tolist())
    assert np.any(a.C != s.C)  # something moved
    np.testing.assert_array_equal(a.C, b.C)
    np.testing.assert_array_equal(a.I, s.I)
    np.testing.assert_array_equal(a.log_w, s.log_w)  # a move, not a reweighting
    for name in ("n_l", "n_lk", "n_ld", "tok_l", "n_lw", "n_k"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    np.testing.assert_allclose(a.log_joint, b.log_joint, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("batch", [2, 7, 1000])
def test_a_batch_moves_the_statistics_with_the_assignments(batch):
    from actowl.core.rejuvenation import sweep_concepts, sweepable

    spec, s, obs = household_state()
    got = sweep_concepts(np.random.default_rng(2), spec, s, obs, sweepable(spec, obs, s), batch)
    assert np.any(got.C != s.C)
    ref = rebuilt_statistics(spec, obs, got)
    for name in ("n_l", "n_lk", "n_ld", "tok_l", "n_lw", "n_lu", "n_k", "sx", "sxx"):
        np.testing.assert_allclose(getattr(got, name), getattr(ref, name), err_msg=name, atol=1e-9)
    assert got.n_assigned == s.n_assigned


def test_a_redrawn_concept_follows_the_exact_conditional():
    """One object redrawn many times from the same particles: the frequencies of its concept
    are the filter's own table for it (the object taken out), within 5 standard errors."""
    from actowl.core.rejuvenation import sweep_concepts, sweepable

    spec, s, obs = household_state()
    n = int(sweepable(spec, obs, s)[0])
    out = s.copy()
    rows = np.arange(s.n_particles)
    pf._move(spec, out, obs, n, rows, s.C[:, n], s.I[:, n], -1.0)
    out = replace(out, n_assigned=s.n_assigned - 1)
    table = pf.object_table(spec, out, obs, n)[:, :, int(obs.fixed_area[n])]  # (R, L)
    exact = np.exp(table - pf.logsumexp(table, axis=1)[:, None])
    draws = 400
    rng = np.random.default_rng(9)
    hits = np.zeros_like(exact)
    for _ in range(draws):
        c = sweep_concepts(rng, spec, s, obs, np.array([n]), 1).C[:, n]
        hits[rows, c] += 1
    freq = hits / draws
    se = np.sqrt(exact * (1 - exact) / draws)
    assert np.all(np.abs(freq - exact) <= 5 * se + 1e-9)


def test_a_batch_must_hold_an_object():
    from actowl.core.rejuvenation import sweep_concepts

    spec, s, obs = household_state()
    with pytest.raises(ValueError, match="at least one object"):
        sweep_concepts(np.random.default_rng(0), spec, s, obs, np.array([1]), 0)


def taken_out(spec, s, obs, idx):
    """s with objects idx taken out of every particle, one by one (the filter's own move)."""
    out = s.copy()
    rows = np.arange(s.n_particles)
    for n in idx:
        pf._move(spec, out, obs, int(n), rows, out.C[:, n], out.I[:, n], -1.0)
        out.C[:, n] = -1
        out.I[:, n] = -1
    out.log_w[:] = 0.0
    return replace(out, n_assigned=s.n_assigned - len(idx))


def test_reinserting_one_object_a_batch_is_the_sequential_filter():
    """largest=1: each object drawn from the sequential step's table given the objects before
    it, weighted and resampled as the filter does, draw for draw from the same stream."""
    from actowl.core.rejuvenation import reinsert, sweepable

    spec, s, obs = household_state()
    idx = sweepable(spec, obs, s)
    got = reinsert(np.random.default_rng(4), spec, s, obs, idx, largest=1)
    ref = taken_out(spec, s, obs, idx)
    rng = np.random.default_rng(4)
    for n in idx:
        ref, _ = pf.step(rng, spec, ref, obs, int(n))
    np.testing.assert_array_equal(got.C, ref.C)
    np.testing.assert_array_equal(got.I, ref.I)
    # the position term a fixed area gives is the same in every particle: the weights agree
    np.testing.assert_allclose(got.weights(), ref.weights(), rtol=1e-9, atol=1e-12)
    for name in ("n_l", "n_lk", "n_ld", "tok_l", "n_lw", "n_k"):
        np.testing.assert_allclose(getattr(got, name), getattr(ref, name), err_msg=name)
    assert got.n_assigned == s.n_assigned


@pytest.mark.parametrize("largest", [3, 1000])
def test_reinserting_in_batches_keeps_the_statistics_of_the_assignments(largest):
    from actowl.core.rejuvenation import reinsert, sweepable

    spec, s, obs = household_state()
    idx = sweepable(spec, obs, s)
    got = reinsert(np.random.default_rng(2), spec, s, obs, idx, largest)
    assert np.any(got.C != s.C) and np.all(got.C >= 0)
    ref = rebuilt_statistics(spec, obs, got)
    for name in ("n_l", "n_lk", "n_ld", "tok_l", "n_lw", "n_lu", "n_k", "sx", "sxx"):
        np.testing.assert_allclose(getattr(got, name), getattr(ref, name), err_msg=name, atol=1e-9)
    assert got.n_assigned == s.n_assigned


def test_the_pseudo_joint_is_the_filters_log_joint_up_to_a_constant():
    """With fixed areas (the same position term in every particle) and answers of one weight
    per concept, the order-free joint equals the filter's sequential one but for a constant."""
    from actowl.core.rejuvenation import pseudo_joint

    spec, s, obs = household_state()
    diff = pseudo_joint(spec, s, obs) - s.log_joint
    assert np.ptp(s.log_joint) > 1.0  # the particles differ
    assert np.ptp(diff) < 1e-8


def test_reinsert_refuses_what_it_cannot_do():
    from actowl.core.rejuvenation import reinsert

    spec, s, obs = household_state()
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="at least one object"):
        reinsert(rng, spec, s, obs, np.array([1]), 0)
    with pytest.raises(ValueError, match="per-block attributes"):
        reinsert(rng, replace(spec, block_weights=None), s, obs, np.array([1]), 1)


def test_every_move_of_the_automatic_incremental_path_reinserts():
    """update="auto" goes incremental above REBUILD_MAX_OBJECTS: none of its moves rebuilds."""
    from actowl.engine import update as update_module

    assert update_module.MOVE_REBUILD_MAX_OBJECTS <= update_module.REBUILD_MAX_OBJECTS
    assert 0 < update_module.MOVE_LARGEST_BATCH < 1


def test_reinserted_batches_double_from_one_object_up_to_the_largest(monkeypatch):
    from actowl.core import rejuvenation

    spec, s, obs = household_state()
    idx = rejuvenation.sweepable(spec, obs, s)
    sizes = []
    logits = rejuvenation.signature_logits

    def recorded(spec, s, obs, batch, tables):
        sizes.append(len(batch))
        return logits(spec, s, obs, batch, tables)

    monkeypatch.setattr(rejuvenation, "signature_logits", recorded)
    rejuvenation.reinsert(np.random.default_rng(0), spec, s, obs, idx, largest=5)
    assert sizes[:4] == [1, 2, 4, 5] and set(sizes[3:-1]) == {5} and sum(sizes) == idx.size
