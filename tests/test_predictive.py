"""The leave-one-out conditionals and the read-out against the filter's own table and loops.

The conditionals read every term from per-state tables and correct it at the object's own
concept, chunk by chunk; the references take the object out of a copy of each particle and
ask the filter's sequential table (tested against plain loops in test_filter.py), or loop
over particles, objects and concepts.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from actowl.core import filter as pf
from actowl.core import predictive
from actowl.core.model import Hyperparameters
from actowl.core.predictive import (
    answer_predictive,
    block_attribute_terms,
    concept_posterior,
    loo_answer_predictive,
    owner_marginals,
    weighted_block_term,
    word_probabilities,
)

H = Hyperparameters()


def problem(
    seed=0,
    *,
    blockwise=True,
    sightings=True,
    elimination=0.0,
    N=14,
    L=3,
    K=3,
    U=3,
    fixed_share=0.6,
    use_position=True,
):
    """A small scene: four attribute blocks, fixed and latent areas, answers, sightings."""
    rng = np.random.default_rng(seed)
    sizes = (4, 3, 2, 2)  # class, colour, size, shape
    D = sum(sizes)
    block_of_dim = np.repeat(np.arange(4), sizes)
    starts = np.cumsum((0,) + sizes[:-1])
    active = np.full((N, 4), D)
    n_tokens = np.zeros(N, dtype=int)
    for n in range(N):
        dims = [
            s + rng.integers(z) for s, z in zip(starts, sizes, strict=True) if rng.random() < 0.8
        ]
        active[n, : len(dims)] = dims
        n_tokens[n] = len(dims)
    W = U + 1
    # five objects say word 0 (a group larger than L), two more say 1 and 2, the rest unknown
    answers = np.array([0, 0, 0, 0, 0, 1, 2] + [-1] * (N - 7))
    fixed = np.where(rng.random(N) < fixed_share, rng.integers(0, K, N), -1)
    spec = pf.ModelSpec(
        n_concepts=L,
        n_components=K,
        n_words=W,
        n_dims=D,
        hyper=H,
        m0=np.zeros(2),
        v0=0.1 * np.eye(2),
        w_position=0.7,
        w_attribute=0.5,
        w_answer=2.0,
        w_use=1.0,
        n_users=U,
        use_position=use_position,
        elimination=elimination,
        block_of_dim=block_of_dim if blockwise else None,
        block_weights=np.array([1.0, 3.0, 0.3, 0.0]) if blockwise else None,
        w_phi=0.7 if blockwise else 1.0,
    )
    seen = np.zeros((N, U))
    if sightings:
        seen[rng.random(N) < 0.4, rng.integers(0, U)] = 1.0
        seen[0, :] = [2.0, 0.0, 1.0]
    obs = pf.Observations(
        positions=rng.normal(size=(N, 2)),
        active=active,
        n_tokens=n_tokens,
        fixed_area=fixed,
        answers=answers,
        answer_weight=np.where(answers >= 0, spec.w_answer, 0.0),
        sightings=seen if sightings else None,
    )
    state, _ = pf.run(np.random.default_rng(seed + 1), spec, obs, range(N), 12)
    state = replace(state, log_w=np.random.default_rng(seed + 2).normal(size=12))
    return spec, obs, state


def reference_posterior(spec, state, obs, a, with_answer):
    """p(C_a = l | the rest) from the filter's table with a taken out of every particle."""
    s = state.copy()
    rows = np.arange(s.n_particles)
    pf._move(spec, s, obs, a, rows, s.C[:, a], s.I[:, a], -1.0)
    s = replace(s, n_assigned=s.n_assigned - 1)
    view = obs if with_answer else obs.without_answer(a)
    t = pf.object_table(spec, s, view, a)
    t = pf.logsumexp(t, axis=2)
    return np.exp(t - pf.logsumexp(t, axis=1, keepdims=True))


CASES = [
    dict(blockwise=True, sightings=True),
    dict(blockwise=False, sightings=True),
    dict(blockwise=True, sightings=False, elimination=3.0),
    dict(blockwise=False, sightings=False, elimination=3.0),
    # every area known: the conditionals are read from the per-area and per-vector tables
    dict(blockwise=True, sightings=True, fixed_share=1.0),
    dict(blockwise=True, sightings=False, fixed_share=1.0, use_position=False, elimination=3.0),
]


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("with_answer", [False, True])
def test_conditionals_match_the_filter_table(case, with_answer):
    spec, obs, state = problem(**case)
    idx = np.arange(obs.positions.shape[0])
    q = concept_posterior(spec, state, obs, idx, with_answer=with_answer)
    for a in idx:
        np.testing.assert_allclose(
            q[:, a], reference_posterior(spec, state, obs, a, with_answer), rtol=1e-10, atol=1e-13
        )


@pytest.mark.parametrize("case", CASES)
def test_chunks_give_the_same_answer(case, monkeypatch):
    spec, obs, state = problem(**case)
    idx = np.arange(obs.positions.shape[0])
    whole = (
        concept_posterior(spec, state, obs, idx, with_answer=True),
        answer_predictive(spec, state, obs, idx),
        owner_marginals(spec, state, obs),
    )
    monkeypatch.setattr(predictive, "_CHUNK_ELEMENTS", 1)
    one_by_one = (
        concept_posterior(spec, state, obs, idx, with_answer=True),
        answer_predictive(spec, state, obs, idx),
        owner_marginals(spec, state, obs),
    )
    for x, y in zip(whole, one_by_one, strict=True):
        np.testing.assert_allclose(x, y, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize(
    "case",
    [
        dict(fixed_share=1.0),
        dict(fixed_share=1.0, sightings=False, elimination=3.0),
        dict(use_position=False, blockwise=True),
        dict(fixed_share=1.0, blockwise=True, L=5, K=2),
    ],
)
def test_area_and_vector_tables_give_the_numbers_of_the_per_object_terms(case, monkeypatch):
    # 60 objects over few areas and attribute vectors, so that rows are shared
    spec, obs, state = problem(seed=4, N=60, **case)
    idx = np.arange(obs.positions.shape[0])
    base = predictive.signature_logits(spec, state, obs, idx, predictive.state_tables(spec, state))
    assert base is not None
    assert base.by_vector is not None and base.by_vector.shape[1] < idx.size

    def outputs():
        return [
            predictive.concept_logits(spec, state, obs, idx, with_answer=True),
            predictive.concept_logits(spec, state, obs, idx[::-1], with_answer=False),
            answer_predictive(spec, state, obs, idx),
            owner_marginals(spec, state, obs),
        ]

    fast = outputs()
    monkeypatch.setattr(predictive, "signature_logits", lambda *args: None)
    for x, y in zip(fast, outputs(), strict=True):
        np.testing.assert_array_equal(x, y)


def test_area_and_vector_tables_only_where_every_term_is_per_area_or_vector():
    for case, expected in [
        (dict(fixed_share=1.0), True),
        (dict(fixed_share=0.6), False),  # a latent area: the position term is per object
        (dict(fixed_share=1.0, blockwise=False), False),  # the plain attribute model
    ]:
        spec, obs, state = problem(**case)
        idx = np.arange(obs.positions.shape[0])
        tables = predictive.state_tables(spec, state)
        assert (predictive.signature_logits(spec, state, obs, idx, tables) is not None) == expected


def test_weighted_block_term_is_the_weighted_sum_of_block_terms():
    spec, obs, state = problem(blockwise=True)
    idx = np.arange(obs.positions.shape[0])
    c_a = state.C[:, idx]
    terms = block_attribute_terms(spec, state, obs, idx, c_a)
    np.testing.assert_allclose(
        weighted_block_term(spec, state, obs, idx, c_a),
        np.einsum("ralb,b->ral", terms, spec.block_weights),
        rtol=1e-12,
    )


def own_counts_loop(state, obs, r, a, W):
    """Answer counts per concept in particle r from raw assignments, object a left out."""
    counts = np.zeros((state.n_l.shape[1], W))
    for m in range(obs.positions.shape[0]):
        if m != a and obs.answers[m] >= 0:
            counts[state.C[r, m], obs.answers[m]] += 1.0
    return counts


@pytest.mark.parametrize("elimination", [0.0, 3.0])
def test_read_out_and_predictives_match_loops(elimination):
    spec, obs, state = problem(blockwise=True, elimination=elimination)
    N, W, L = obs.positions.shape[0], spec.n_words, spec.n_concepts
    idx = np.arange(N)
    q_with = concept_posterior(spec, state, obs, idx, with_answer=True)
    q_without = concept_posterior(spec, state, obs, idx, with_answer=False)
    weights = state.weights()
    marg = np.zeros((N, W))
    pred = np.zeros((state.n_particles, N, W))
    loo = np.zeros((state.n_particles, N, W))
    for a in idx:
        answered = obs.answers[a] >= 0
        for r in range(state.n_particles):
            rest = own_counts_loop(state, obs, r, a, W)
            own = np.eye(W)[obs.answers[a]] if answered else np.zeros(W)
            # the read-out counts a's answer at whichever concept a takes
            pw_read = word_probabilities(spec, rest + own)
            pw_rest = word_probabilities(spec, rest)
            pw_full = word_probabilities(spec, state.n_lw[r])
            for l in range(L):
                marg[a] += weights[r] * q_with[r, a, l] * (pw_read[l] if answered else pw_full[l])
                q = q_with if answered else q_without
                pred[r, a] += q[r, a, l] * (pw_rest[l] if answered else pw_full[l])
                loo[r, a] += q_without[r, a, l] * (pw_rest[l] if answered else pw_full[l])
    marg /= marg.sum(axis=1, keepdims=True)
    np.testing.assert_allclose(owner_marginals(spec, state, obs), marg, rtol=1e-10)
    # the read-out of some objects only: each row is that object's, in the order asked
    for a in idx:
        np.testing.assert_allclose(owner_marginals(spec, state, obs, [a])[0], marg[a], rtol=1e-10)
    some = np.array([9, 0, 6, 3, 12])  # answered (0, 3, 6) and unanswered, not sorted
    np.testing.assert_allclose(owner_marginals(spec, state, obs, some), marg[some], rtol=1e-10)
    np.testing.assert_allclose(answer_predictive(spec, state, obs, idx), pred, rtol=1e-10)
    np.testing.assert_allclose(loo_answer_predictive(spec, state, obs, idx), loo, rtol=1e-10)


def word_probabilities_loop(counts, beta, strength):
    """p(w | l) with the elimination prior, one concept and word at a time."""
    L, W = counts.shape
    claims = [int(np.argmax(counts[l])) if counts[l].max() > 0 else None for l in range(L)]
    out = np.zeros((L, W))
    for l in range(L):
        b = np.array(
            [
                beta * np.exp(-strength)
                if any(claims[m] == w for m in range(L) if m != l)
                else beta
                for w in range(W)
            ]
        )
        out[l] = (counts[l] + b) / (counts[l].sum() + b.sum())
    return out


@pytest.mark.parametrize("seed", range(20))
def test_elimination_word_probabilities_match_a_loop(seed):
    rng = np.random.default_rng(seed)
    counts = rng.integers(0, 3, size=(4, 5, 6)).astype(float) * (rng.random((4, 5, 1)) < 0.6)
    spec = replace(problem()[0], elimination=2.5)
    got = word_probabilities(spec, counts)
    for t in range(counts.shape[0]):
        np.testing.assert_allclose(
            got[t], word_probabilities_loop(counts[t], H.beta, 2.5), rtol=1e-14
        )


def test_softmax_in_place_gives_the_numbers_of_exp_minus_logsumexp():
    logits = np.random.default_rng(5).normal(scale=30.0, size=(4, 6, 5))
    logits[0, 1, 2] = -np.inf  # one concept impossible
    expected = np.exp(logits - pf.logsumexp(logits, axis=2, keepdims=True))
    got = predictive._softmax_in_place(logits.copy())
    np.testing.assert_array_equal(got, expected)
    np.testing.assert_allclose(got.sum(axis=2), 1.0, rtol=1e-12)


def test_predictive_of_unanswered_objects_alone_is_their_rows_of_a_mixed_call():
    spec, obs, state = problem(fixed_share=1.0)
    idx = np.arange(obs.positions.shape[0])
    unanswered = np.flatnonzero(obs.answers < 0)  # written in place, no answered object
    np.testing.assert_array_equal(
        answer_predictive(spec, state, obs, unanswered),
        answer_predictive(spec, state, obs, idx)[:, unanswered],
    )


def household_learner(objects=120, owners=4, answers=0, **settings):
    """A generated household (fixed areas, many objects of a kind) after its pre-classification,
    told the true owners of its first ``answers`` candidates (recommended settings, with
    ``settings`` changed)."""
    from actowl.engine.learner import Learner
    from actowl.engine.settings import PRESETS
    from actowl.experiments.simulation import class_priors
    from actowl.scenes.generate import generate_scene
    from actowl.scenes.scene import load_scene

    scene = load_scene(generate_scene("household", owners=owners, objects=objects, seed=0))
    learner = Learner(scene, PRESETS["recommended"].with_changes(**settings), seed=0)
    learner.preclassify(class_priors(scene))
    truth = scene.ground_truth()
    for oid in learner.candidates()[:answers]:
        learner.tell(oid, truth[oid])
    return learner


def test_alike_objects_are_alike_in_area_attributes_and_every_particle():
    learner = household_learner()
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    idx = np.array([learner.scene.index_of(o) for o in learner.candidates()])
    reps, kind = predictive.distinct_objects(spec, state, obs, idx)
    assert 1 < reps.size < idx.size  # some candidates are alike, not all
    assert list(reps) == sorted(reps, key=list(idx).index)  # the first of each kind, in order
    assert np.array_equal(reps[kind[np.searchsorted(idx, reps)]], reps)
    for g in range(reps.size):
        members = idx[kind == g]
        rep = reps[g]
        for a in members:
            assert obs.fixed_area[a] == obs.fixed_area[rep]
            assert np.array_equal(obs.active[a], obs.active[rep])
            assert np.array_equal(state.C[:, a], state.C[:, rep])
        # and objects of different kinds differ in one of them
    keys = {(obs.fixed_area[a], tuple(obs.active[a]), tuple(state.C[:, a])) for a in reps}
    assert len(keys) == reps.size


def test_the_predictive_of_alike_objects_is_each_objects_own(monkeypatch):
    learner = household_learner()
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    N = obs.positions.shape[0]
    candidates = np.array([learner.scene.index_of(o) for o in learner.candidates()])
    # the candidates alone, and every object (pseudo-answered ones among them), shuffled
    for idx in (candidates, np.random.default_rng(0).permutation(N)):
        kept = np.full((state.n_particles, idx.size, spec.n_concepts), np.nan)
        got = answer_predictive(spec, state, obs, idx, posterior=kept)
        np.testing.assert_allclose(
            kept, concept_posterior(spec, state, obs, idx, with_answer=True), rtol=1e-12, atol=1e-15
        )
        for j, a in enumerate(idx):  # one object at a time: no kinds to share
            np.testing.assert_allclose(
                got[:, j], answer_predictive(spec, state, obs, [a])[:, 0], rtol=1e-12, atol=1e-15
            )
        monkeypatch.setattr(predictive, "distinct_objects", lambda *args, **kwargs: None)
        np.testing.assert_allclose(
            got, answer_predictive(spec, state, obs, idx), rtol=1e-12, atol=1e-15
        )
        monkeypatch.undo()


def test_the_read_out_of_alike_objects_is_each_objects_own(monkeypatch):
    learner = household_learner(answers=3)  # answered objects among them too
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    N = obs.positions.shape[0]
    everyone = owner_marginals(spec, state, obs)
    assert predictive.distinct_objects(spec, state, obs, np.flatnonzero(obs.answers < 0))
    for a in range(N):  # one object at a time: no kinds to share
        np.testing.assert_allclose(
            everyone[a], owner_marginals(spec, state, obs, [a])[0], rtol=1e-12, atol=1e-15
        )
    some = np.random.default_rng(1).permutation(N)[: N // 2]
    np.testing.assert_allclose(
        owner_marginals(spec, state, obs, some), everyone[some], rtol=1e-12, atol=1e-15
    )
    monkeypatch.setattr(predictive, "distinct_objects", lambda *args, **kwargs: None)
    np.testing.assert_allclose(owner_marginals(spec, state, obs), everyone, rtol=1e-12, atol=1e-15)


def test_objects_are_alike_only_where_their_conditionals_read_nothing_else():
    learner = household_learner()
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    idx = np.array([learner.scene.index_of(o) for o in learner.candidates()])
    reps, kind = predictive.distinct_objects(spec, state, obs, idx)
    g = int(np.argmax(np.bincount(kind)))  # a kind of several objects
    a, b = idx[kind == g][:2]
    # someone was seen using a: a and b are alike no more (when sightings count)
    seen = np.zeros((obs.positions.shape[0], len(learner.scene.owners)))
    seen[a, 0] = 1.0
    watched = replace(obs, sightings=seen)
    reps2, kind2 = predictive.distinct_objects(replace(spec, w_use=1.0), state, watched, idx)
    pos = {o: j for j, o in enumerate(idx)}
    assert kind2[pos[a]] != kind2[pos[b]] and reps2.size == reps.size + 1
    assert predictive.distinct_objects(replace(spec, w_use=0.0), state, watched, idx)[0].size == (
        reps.size
    )
    # an answered object, a latent area, or a single object: no kinds
    answered = np.flatnonzero(obs.answers >= 0)
    assert predictive.distinct_objects(spec, state, obs, np.r_[idx, answered[:1]]) is None
    latent = replace(
        obs, fixed_area=np.where(np.arange(obs.fixed_area.size) == a, -1, obs.fixed_area)
    )
    assert predictive.distinct_objects(spec, state, latent, idx) is None
    assert predictive.distinct_objects(spec, state, obs, idx[:1]) is None
    # every object of its own kind: None, the predictive is computed object by object
    assert predictive.distinct_objects(spec, state, obs, reps) is None


@pytest.mark.parametrize("bound,width", [(30, 4), (3, 1), (1000, 7), (2**20, 4)])
def test_distinct_rows_are_numpys_unique_rows(bound, width):
    """The rows read as numbers give numpy's distinct rows and the same inverse (the last case
    does not fit in 62 bits and goes to numpy itself)."""
    rng = np.random.default_rng(bound)
    rows = rng.integers(0, bound + 1, size=(200, width))
    rows[100:] = rows[:100]  # repeats
    rows[:, -1] = np.where(rng.random(200) < 0.5, bound, rows[:, -1])  # the padding value
    if width > 1:  # rows that one digit too few would carry into each other
        rows[0], rows[1] = 0, 0
        rows[0, 0], rows[1, 1] = bound, 1
    got, got_inv = predictive._distinct_rows(rows, bound)
    want = np.unique(rows, axis=0)
    assert {tuple(r) for r in got} == {tuple(r) for r in want} and len(got) == len(want)
    np.testing.assert_array_equal(got[got_inv], rows)
    assert np.unique(got_inv).size == len(want)


def one_row_per_object(monkeypatch, spec, state, obs, idx):
    """answer_predictive computed object by object in every chunk: no kinds."""
    with monkeypatch.context() as m:
        m.setattr(predictive, "distinct_objects", lambda *args, **kwargs: None)
        return answer_predictive(spec, state, obs, idx)


def test_the_predictive_by_kind_is_the_predictive_row_for_row(monkeypatch):
    learner = household_learner(answers=2)
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    N = obs.positions.shape[0]
    candidates = np.array([learner.scene.index_of(o) for o in learner.candidates()])
    # the candidates, and every object shuffled (the answered ones among them)
    for idx in (candidates, np.random.default_rng(2).permutation(N)):
        got = predictive.answer_predictive_by_kind(spec, state, obs, idx)
        assert got is not None
        pred, kind = got
        assert kind.shape == idx.shape and pred.shape[1] == kind.max() + 1 < idx.size
        want = one_row_per_object(monkeypatch, spec, state, obs, idx)
        np.testing.assert_array_equal(pred[:, kind], want)  # the same numbers, row for row
        np.testing.assert_array_equal(answer_predictive(spec, state, obs, idx), want)
        # objects with an answer share rows only with objects of the same answer
        answered = np.flatnonzero(obs.answers[idx] != pf.NO_ANSWER)
        assert (answered.size == 0) if idx is candidates else (answered.size >= 2)
        assert not np.isin(kind[answered], np.delete(kind, answered)).any()
        for g in np.unique(kind[answered]):
            assert np.unique(obs.answers[idx[kind == g]]).size == 1


def test_no_predictive_by_kind_without_alike_objects():
    from actowl.engine.learner import Learner
    from actowl.scenes.bundled import bundled_scene_path
    from actowl.scenes.scene import load_scene

    learner = Learner(load_scene(bundled_scene_path("exp3-laboratory")), seed=0)
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    idx = np.array([learner.scene.index_of(o) for o in learner.candidates()])
    assert predictive.answer_predictive_by_kind(spec, state, obs, idx) is None  # all differ
    household = household_learner()
    first = household.scene.index_of(household.candidates()[0])
    spec, state, obs = household.spec, household.state, household.current_observations
    assert predictive.answer_predictive_by_kind(spec, state, obs, [first]) is None


def test_answered_objects_are_alike_only_with_the_same_answer():
    learner = household_learner(answers=4)
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    answered = np.flatnonzero(obs.answers != pf.NO_ANSWER)
    reps, kind = predictive.distinct_objects(spec, state, obs, answered, answered=True)
    assert 1 < reps.size < answered.size
    for g in range(reps.size):
        for a in answered[kind == g]:
            rep = reps[g]
            assert obs.answers[a] == obs.answers[rep]
            assert obs.answer_weight[a] == obs.answer_weight[rep]
            assert obs.count(a) == obs.count(rep)
            assert np.array_equal(state.C[:, a], state.C[:, rep])
            assert np.array_equal(obs.active[a], obs.active[rep])
    # unanswered objects among them, or answered ones without the flag: no kinds
    mixed = np.concatenate([answered, np.flatnonzero(obs.answers == pf.NO_ANSWER)[:3]])
    assert predictive.distinct_objects(spec, state, obs, mixed, answered=True) is None
    assert predictive.distinct_objects(spec, state, obs, answered) is None
    # a different weight of one member's answer makes it a kind of its own
    g = int(np.argmax(np.bincount(kind)))
    a = answered[kind == g][1]
    weight = obs.answer_weight.copy()
    weight[a] *= 0.5
    heavier = replace(obs, answer_weight=weight)
    reps2, _ = predictive.distinct_objects(spec, state, heavier, answered, answered=True)
    assert reps2.size == reps.size + 1 and a in reps2
    words = obs.answers.copy()
    words[a] = (words[a] + 1) % spec.n_words  # another owner
    other = replace(obs, answers=words)
    reps4, _ = predictive.distinct_objects(spec, state, other, answered, answered=True)
    assert reps4.size == reps.size + 1 and a in reps4
    evidence = obs.likelihood(np.arange(obs.answers.size), spec.n_words)
    assert (
        predictive.distinct_objects(
            spec, state, replace(obs, evidence=evidence), answered, answered=True
        )[0].size
        == reps.size
    )  # the same evidence as without it
    evidence[a] = 0.5 * evidence[a] + 0.5 / spec.n_words  # an answer that may be wrong
    doubted = replace(obs, evidence=evidence)
    reps5, _ = predictive.distinct_objects(spec, state, doubted, answered, answered=True)
    assert reps5.size == reps.size + 1 and a in reps5
    count = np.where(obs.answers != pf.NO_ANSWER, 1.0, 0.0)
    count[a] = 0.5
    softer = replace(obs, answer_count=count)
    reps3, _ = predictive.distinct_objects(spec, state, softer, answered, answered=True)
    assert reps3.size == reps.size + 1 and a in reps3


def test_the_read_out_of_alike_answered_objects_is_the_read_out(monkeypatch):
    learner = household_learner(answers=5)
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    got = owner_marginals(spec, state, obs)
    alike = predictive.distinct_objects
    monkeypatch.setattr(
        predictive,
        "distinct_objects",
        lambda *args, answered=False: None if answered else alike(*args),
    )
    np.testing.assert_array_equal(got, owner_marginals(spec, state, obs))


def test_soft_pseudo_answered_candidates_are_kinds_by_their_answer(monkeypatch):
    """With soft pre-classification the pseudo-answered objects stay candidates."""
    learner = household_learner(answers=2, sharedness="soft")
    spec, state, obs = learner.spec, learner.state, learner.current_observations
    idx = np.array([learner.scene.index_of(o) for o in learner.candidates()])
    hinted = np.flatnonzero(obs.answers[idx] != pf.NO_ANSWER)
    assert hinted.size > 2
    pred, kind = predictive.answer_predictive_by_kind(spec, state, obs, idx)
    want = one_row_per_object(monkeypatch, spec, state, obs, idx)
    np.testing.assert_array_equal(pred[:, kind], want)
    np.testing.assert_array_equal(answer_predictive(spec, state, obs, idx), want)
    assert 1 < np.unique(kind[hinted]).size < hinted.size  # alike pseudo-answers share rows
    # plain candidates all different, pseudo-answered ones alike: still rows by kind
    plain = idx[obs.answers[idx] == pf.NO_ANSWER]
    one_of_each = plain[np.unique(kind[obs.answers[idx] == pf.NO_ANSWER], return_index=True)[1]]
    some = np.concatenate([one_of_each, idx[hinted]])
    pred, kind = predictive.answer_predictive_by_kind(spec, state, obs, some)
    want = one_row_per_object(monkeypatch, spec, state, obs, some)
    np.testing.assert_array_equal(pred[:, kind], want)
    assert np.unique(kind[: one_of_each.size]).size == one_of_each.size
