"""The look-ahead with the elimination prior: the sums over particles against the table itself.

:func:`lookahead_gain` with ``elimination=(beta, s)`` describes how one more answer changes
the elimination table by a few rules (:class:`ClaimEvents`) instead of recomputing it. Here
those rules are checked against :func:`word_probabilities` on random counts with ties, and
the whole gain against a plain loop and against the path that recomputes every table.
"""

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from actowl.core.predictive import word_probabilities
from actowl.policies import selection
from actowl.policies.selection import claim_events, lookahead_gain
from test_selection import brute_force_lookahead

BETA, STRENGTH = 0.4, 2.0
SPEC = SimpleNamespace(hyper=SimpleNamespace(beta=BETA), elimination=STRENGTH)


@pytest.fixture
def claim_path(monkeypatch):
    """Take the claim path whatever it costs (lookahead_gain picks the cheaper path)."""
    monkeypatch.setattr(selection, "_claims_pay_off", lambda *args: True)


def table(counts):
    return word_probabilities(SPEC, counts)


def random_counts(rng, R, L, W):
    """Small integer counts: many ties, empty concepts and words claimed 0, 1, 2, 3 times."""
    counts = rng.integers(0, 3, size=(R, L, W)).astype(float)
    counts *= rng.random((R, L, 1)) < 0.6  # about 40 % of the concepts without an answer
    return counts


def random_problem(seed, R=6, L=4, W=4, N=7, A=5):
    rng = np.random.default_rng(seed)
    counts = random_counts(rng, R, L, W)
    q_all = rng.dirichlet(np.ones(L) * 0.7, size=(R, N))
    cand = rng.choice(N, size=A, replace=False)
    c_cand = rng.integers(0, L, size=(R, A))
    pred = rng.dirichlet(np.ones(W), size=(R, A))
    weights = rng.dirichlet(np.ones(R))
    return weights, pred, q_all, counts, c_cand, cand, table


def test_claim_events_describe_the_table_after_one_more_answer():
    """Every (particle, concept, answer) of random counts, against word_probabilities."""
    rng = np.random.default_rng(0)
    counts = random_counts(rng, 60, 4, 4)
    R, L, W = counts.shape
    ev = claim_events(counts, BETA, STRENGTH)
    now = table(counts)
    seen = dict.fromkeys(["bulk_w", "single_w", "bulk_t", "single_t", "both", "none"], 0)
    for r in range(R):
        for c in range(L):
            t = ev.top[r, c]
            for w in range(W):
                new = counts[r].copy()
                new[c, w] += 1.0
                after = table(new)
                e_w, e_t = np.eye(W)[w], np.eye(W)[t]
                expected = now[r].copy()
                # row c: its own prior does not move, the answer adds one count
                expected[c] = now[r, c] + (e_w - now[r, c]) / (ev.Z[r, c] + 1.0)
                kinds = [k for k in seen if k in ("bulk_w", "single_w", "bulk_t", "single_t")
                         and getattr(ev, k)[r, c, w]]  # fmt: skip
                assert len(kinds) <= 2 and not {"bulk_w", "single_w"} <= set(kinds)
                for k in kinds:
                    seen[k] += 1
                seen["both" if len(kinds) == 2 else "none" if not kinds else kinds[0]] += 0
                if len(kinds) == 2:
                    seen["both"] += 1
                if not kinds:
                    seen["none"] += 1
                for l in range(L):
                    if l == c:
                        continue
                    s_w = ev.bulk_w[r, c, w] or (ev.single_w[r, c, w] and l == ev.claimer_w[r, w])
                    s_t = ev.bulk_t[r, c, w] or (ev.single_t[r, c, w] and l == ev.claimer_t[r, c])
                    if s_w and s_t:
                        expected[l] = now[r, l] + ev.kappa_zero[r, l] * (e_t - e_w)
                    elif s_w:
                        expected[l] = now[r, l] + ev.kappa_minus[r, l] * (now[r, l] - e_w)
                    elif s_t:
                        expected[l] = now[r, l] + ev.kappa_plus[r, l] * (e_t - now[r, l])
                np.testing.assert_allclose(after, expected, rtol=1e-13, atol=1e-15)
    assert min(seen.values()) >= 20, seen  # every rule is exercised


@pytest.mark.parametrize("criterion", ["entropy", "accuracy"])
@pytest.mark.parametrize("seed", range(6))
def test_claim_path_equals_a_plain_loop_and_the_table_path(criterion, seed, claim_path):
    args = random_problem(seed)
    fast = lookahead_gain(*args, criterion=criterion, elimination=(BETA, STRENGTH))
    np.testing.assert_allclose(
        fast, brute_force_lookahead(*args, criterion), rtol=1e-10, atol=1e-12
    )
    np.testing.assert_allclose(
        fast, lookahead_gain(*args, criterion=criterion), rtol=1e-12, atol=1e-13
    )


def test_the_random_problems_exercise_every_rule():
    """The problems above contain candidates whose answers take each rule (no branch idle)."""
    kinds = np.zeros(6, dtype=int)
    for seed in range(6):
        _, _, _, counts, c_cand, *_ = random_problem(seed)
        ev = claim_events(counts, BETA, STRENGTH)
        at = (np.arange(counts.shape[0])[:, None], c_cand)
        bw, bt, sw, st = ev.bulk_w[at], ev.bulk_t[at], ev.single_w[at], ev.single_t[at]
        for k, flags in enumerate((bw & ~bt, bt & ~bw, bw & bt, sw & bt, sw & ~bt, st)):
            kinds[k] += int(flags.sum())
    assert np.all(kinds > 0), kinds


def test_claim_path_in_blocks_equals_one_block(claim_path):
    args = random_problem(3, N=9, A=6)
    whole = lookahead_gain(*args, elimination=(BETA, STRENGTH))
    np.testing.assert_allclose(whole, lookahead_gain(*args), rtol=1e-12, atol=1e-13)
    for block, chunk in ((1, 1), (4, 2), (2, 5)):
        np.testing.assert_allclose(
            lookahead_gain(*args, elimination=(BETA, STRENGTH), object_block=block, chunk=chunk),
            whole,
            rtol=1e-12,
            atol=1e-13,
        )


def test_claim_path_refuses_what_it_cannot_describe():
    args = random_problem(0)
    with pytest.raises(ValueError, match="local and elimination"):
        lookahead_gain(*args, local=True, elimination=(BETA, STRENGTH))
    with pytest.raises(ValueError, match="must be positive"):
        lookahead_gain(*args, elimination=(BETA, 0.0))


def test_learner_takes_the_claim_path_with_the_same_utilities(example_scene, claim_path):
    """ask() with elimination: the model carries (β, s), and the gain is the table path's."""
    from actowl.engine.learner import Learner, LearnerConfig

    learner = Learner(
        example_scene, LearnerConfig(selector="lookahead", elimination=3.0, particles=30), seed=0
    )
    truth = example_scene.ground_truth()
    for oid in example_scene.object_ids[:3]:
        learner.tell(oid, truth[oid])
    idx = np.array([learner._index_of(o) for o in learner.candidates()])
    model = learner._lookahead(idx)
    assert model.elimination == (learner.spec.hyper.beta, 3.0)
    from actowl.core.predictive import answer_predictive

    pred = answer_predictive(learner.spec, learner.state, learner._obs, idx)
    common = (learner.state.weights(), pred, model.q_all, model.counts, model.concepts, idx)
    for criterion in ("entropy", "accuracy"):
        np.testing.assert_allclose(
            lookahead_gain(
                *common, model.word_probs, criterion=criterion, elimination=model.elimination
            ),
            lookahead_gain(*common, model.word_probs, criterion=criterion),
            rtol=1e-11,
            atol=1e-12,
        )
    plain = replace(learner.config, elimination=None)
    assert Learner(example_scene, plain, seed=0)._lookahead(idx).elimination is None


def test_the_cheaper_path_is_taken():
    """Claims when the K pairs outnumber the particle terms, tables when particles use few
    concepts; either way the gain of the plain loop."""
    R, L, W, A = 10, 8, 8, 20
    rng = np.random.default_rng(0)
    fresh = claim_events(np.zeros((R, L, W)), BETA, STRENGTH)  # every answer a first claim
    assert selection._claims_pay_off(fresh, rng.integers(0, L, size=(R, A)))
    assert not selection._claims_pay_off(fresh, np.zeros((R, A), dtype=int))  # K = R
    args = random_problem(1)
    expected = brute_force_lookahead(*args, "entropy")
    np.testing.assert_allclose(
        lookahead_gain(*args, elimination=(BETA, STRENGTH)), expected, rtol=1e-10, atol=1e-12
    )


@pytest.mark.parametrize("elimination", [None, 3.0])
def test_the_look_ahead_reads_the_candidates_posterior_the_predictive_kept(elimination):
    """Learner.ask keeps the candidates' concept posterior for a look-ahead selector: the
    rows it reuses are the ones the look-ahead would compute, bit for bit (a candidate with a
    soft pre-classification among them)."""
    from actowl.core.predictive import answer_predictive, concept_posterior
    from actowl.engine.learner import Learner, LearnerConfig
    from actowl.scenes.bundled import bundled_scene_path
    from actowl.scenes.scene import load_scene

    scene = load_scene(bundled_scene_path("exp3-laboratory"))
    truth = scene.ground_truth()
    learner = Learner(scene, LearnerConfig(elimination=elimination, selector="lookahead"), seed=2)
    learner.add_shared_pseudo_answers([scene.object_ids[-1]], fraction=0.5, ask=True)
    for oid in scene.object_ids[:6]:
        learner.tell(oid, truth[oid])
    idx = np.array([scene.index_of(o) for o in learner.candidates()])
    assert np.any(learner._obs.answers[idx] >= 0)  # a pre-classified candidate
    spec, state, obs = learner.spec, learner.state, learner._obs
    kept = np.full((state.n_particles, idx.size, spec.n_concepts), np.nan)
    pred = answer_predictive(spec, state, obs, idx, posterior=kept)
    np.testing.assert_array_equal(pred, answer_predictive(spec, state, obs, idx))
    np.testing.assert_array_equal(kept, concept_posterior(spec, state, obs, idx, with_answer=True))
    reused, fresh = learner._lookahead(idx, kept), learner._lookahead(idx)
    np.testing.assert_array_equal(reused.q_all, fresh.q_all)
    q = learner.ask()
    assert q is not None and q.object_id in learner.candidates()
