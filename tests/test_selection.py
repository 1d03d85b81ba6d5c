"""Question selection: exact IG against brute force, the paper's estimator against exact."""

import numpy as np
import pytest
from scipy.special import logsumexp

from actowl.core import filter as pf
from actowl.core.predictive import answer_predictive, concept_posterior
from actowl.policies.selection import exact_ig, paper_ig, rand_argmax, select
from test_filter import H, loop_table, tiny_problem


def brute_force_predictive(spec, state, obs, a):
    R = state.n_particles
    out = np.zeros((R, spec.n_words))
    table = loop_table(spec, state, obs, a)
    for r in range(R):
        q = logsumexp(table[r], axis=1)
        q = np.exp(q - logsumexp(q))
        for l in range(spec.n_concepts):
            counts = np.zeros(spec.n_words)
            for m in range(obs.positions.shape[0]):
                if state.C[r, m] == l and obs.answers[m] >= 0:
                    counts[obs.answers[m]] += 1
            out[r] += q[l] * (counts + H.beta) / (counts.sum() + spec.n_words * H.beta)
    return out


def brute_force_ig(pred, weights):
    R, A, W = pred.shape
    ig = np.zeros(A)
    for a in range(A):
        mix = [sum(weights[r] * pred[r, a, w] for r in range(R)) for w in range(W)]
        for r in range(R):
            for w in range(W):
                if pred[r, a, w] > 0:
                    ig[a] += weights[r] * pred[r, a, w] * np.log(pred[r, a, w] / mix[w])
    return ig


@pytest.fixture(scope="module")
def problem():
    spec, obs, *_ = tiny_problem(
        seed=11,
        N=7,
        L=3,
        K=2,
        W=3,
        D=5,
        answers=[0, 1, -1, 2, -1, -1, -1],
        fixed=[-1, 0, -1, 1, -1, 0, -1],
    )
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(7), 40)
    # make the weights unequal so that the weighting is exercised
    state = pf.ParticleState(
        **{**state.__dict__, "log_w": np.random.default_rng(1).normal(size=40)}
    )
    return spec, obs, state


def test_predictive_matches_brute_force(problem):
    spec, obs, state = problem
    cand = np.array([2, 4, 5, 6])
    pred = answer_predictive(spec, state, obs, cand)
    for j, a in enumerate(cand):
        np.testing.assert_allclose(
            pred[:, j], brute_force_predictive(spec, state, obs, a), rtol=1e-9, atol=1e-12
        )


def test_concept_posterior_with_answer_matches_loop(problem):
    spec, obs, state = problem
    idx = np.array([0, 1, 3])  # answered objects: the read-out includes their own answer
    q = concept_posterior(spec, state, obs, idx, with_answer=True)
    for j, a in enumerate(idx):
        t = logsumexp(loop_table(spec, state, obs, a), axis=2)
        np.testing.assert_allclose(
            q[:, j], np.exp(t - logsumexp(t, axis=1, keepdims=True)), rtol=1e-9
        )


def test_exact_ig_equals_brute_force(problem):
    spec, obs, state = problem
    pred = answer_predictive(spec, state, obs, np.array([2, 4, 5, 6]))
    w = state.weights()
    np.testing.assert_allclose(exact_ig(pred, w), brute_force_ig(pred, w), rtol=1e-9, atol=1e-12)


def test_exact_ig_in_blocks_of_candidates_gives_the_same_numbers(problem, monkeypatch):
    from actowl.policies import selection

    spec, obs, state = problem
    pred = answer_predictive(spec, state, obs, np.array([2, 4, 5, 6, 0]))
    w = state.weights()
    whole = exact_ig(pred, w)
    for block in (1, 2 * pred.shape[0] * pred.shape[2]):  # one candidate, then two, per block
        monkeypatch.setattr(selection, "_IG_BLOCK_ELEMENTS", block)
        np.testing.assert_array_equal(exact_ig(pred, w), whole)
        np.testing.assert_allclose(exact_ig(pred, w), brute_force_ig(pred, w), rtol=1e-9)


def test_paper_ig_converges_to_exact_as_one_over_sqrt_j(problem):
    spec, obs, state = problem
    pred = answer_predictive(spec, state, obs, np.array([2, 4, 5, 6]))
    w = state.weights()
    exact = exact_ig(pred, w)
    rmse = {}
    for J in (4, 64, 1024):
        est = np.array([paper_ig(np.random.default_rng(s), pred, w, J) for s in range(40)])
        assert np.abs(est.mean(0) - exact).max() < 4 * est.std(0).max() / np.sqrt(40) + 1e-9
        rmse[J] = np.sqrt(np.mean((est - exact) ** 2))
    # 16x more samples: the error shrinks about 4x (allow 2.5x-6.5x)
    for a, b in ((4, 64), (64, 1024)):
        assert 2.5 < rmse[a] / rmse[b] < 6.5, rmse


def test_hybrid_is_exact_ig_plus_the_chance_the_guess_is_wrong_with_plain_loops(problem):
    from actowl.policies.selection import hybrid_utility

    spec, obs, state = problem
    pred = answer_predictive(spec, state, obs, np.array([2, 4, 5, 6]))
    w = state.weights()
    R, A, W = pred.shape
    ig_loop, wrong_loop = [], []
    for a in range(A):
        mix = [sum(w[r] * pred[r, a, u] for r in range(R)) for u in range(W)]
        ig_loop.append(
            sum(
                w[r] * pred[r, a, u] * np.log(pred[r, a, u] / mix[u])
                for r in range(R)
                for u in range(W)
                if pred[r, a, u] > 0
            )
        )
        wrong_loop.append(1.0 - max(mix))
    expected = np.array(ig_loop) + np.array(wrong_loop)
    np.testing.assert_allclose(hybrid_utility(pred, w), expected, rtol=1e-9)
    s = select(np.random.default_rng(0), "hybrid", pred, w)
    assert s.index == int(np.argmax(expected))
    # the built-in selector (the recommended preset's) weighs one nat of IG as one object
    np.testing.assert_allclose(s.utilities, expected, rtol=1e-9)
    from actowl.policies.selection import Hybrid, SelectionContext

    ctx = SelectionContext(np.arange(A), pred, w)
    for k in (0.5, 2.0):  # the IG term weighted: k · IG + the chance the guess is wrong
        got = Hybrid(k).utilities(np.random.default_rng(0), ctx)
        np.testing.assert_allclose(got, k * np.array(ig_loop) + wrong_loop, rtol=1e-9)


def test_rand_argmax_breaks_ties_with_the_generator():
    values = np.array([0.0, 1.0, 1.0, 0.5, 1.0])
    picks = {rand_argmax(np.random.default_rng(s), values)[0] for s in range(50)}
    assert picks == {1, 2, 4}
    assert rand_argmax(np.random.default_rng(0), values)[1] == 3
    assert rand_argmax(np.random.default_rng(0), np.array([0.1, 0.3])) == (1, 1)


def test_selectors_return_every_utility(problem):
    spec, obs, state = problem
    pred = answer_predictive(spec, state, obs, np.array([2, 4, 5, 6]))
    w = state.weights()
    for name in ("paper-ig", "exact-ig", "ig-min", "random"):
        s = select(np.random.default_rng(0), name, pred, w)
        assert s.utilities.shape == (4,) and 0 <= s.index < 4
    ig = exact_ig(pred, w)
    assert select(np.random.default_rng(0), "exact-ig", pred, w).index == int(np.argmax(ig))
    assert select(np.random.default_rng(0), "ig-min", pred, w).index == int(np.argmin(ig))
    with pytest.raises(ValueError, match="unknown selector"):
        select(np.random.default_rng(0), "best", pred, w)


def brute_force_lookahead(weights, pred, q_all, counts, c_cand, cand_index, word_probs, criterion):
    R, A, W = pred.shape
    N, L = q_all.shape[1], q_all.shape[2]

    def score(P):
        if criterion == "entropy":
            return sum(p * np.log(p) for row in P for p in row if p > 0)
        return sum(max(row) for row in P)

    def marginals(table, wts):
        P = np.zeros((N, W))
        for r in range(R):
            for m in range(N):
                for u in range(W):
                    P[m, u] += wts[r] * sum(q_all[r, m, l] * table[r][l][u] for l in range(L))
        return P

    now = score(marginals(word_probs(counts), weights))
    out = np.zeros(A)
    for a in range(A):
        mix = [sum(weights[r] * pred[r, a, w] for r in range(R)) for w in range(W)]
        expected = 0.0
        for w in range(W):
            wn = [weights[r] * pred[r, a, w] / mix[w] for r in range(R)]
            table = []
            for r in range(R):
                new = counts[r].copy()
                new[c_cand[r, a], w] += 1.0
                table.append(word_probs(new))
            P = marginals(table, wn)
            P[cand_index[a]] = 0.0
            P[cand_index[a], 0] = 1.0  # the asked object becomes certain
            expected += mix[w] * score(P)
        out[a] = expected - now
    return out


@pytest.mark.parametrize("criterion", ["entropy", "accuracy"])
@pytest.mark.parametrize("elimination", [0.0, 3.0])
def test_lookahead_equals_its_definition_with_plain_loops(problem, criterion, elimination):
    from dataclasses import replace

    from actowl.core.predictive import word_probabilities
    from actowl.policies.selection import lookahead_gain

    spec, obs, state = problem
    spec = replace(spec, elimination=elimination)
    cand = np.array([2, 4, 5, 6])
    pred = answer_predictive(spec, state, obs, cand)
    q_all = concept_posterior(spec, state, obs, np.arange(7), with_answer=True)
    w = state.weights()

    def word_probs(counts):
        return word_probabilities(spec, counts)

    args = (w, pred, q_all, state.n_lw, state.C[:, cand], cand, word_probs)
    expected = brute_force_lookahead(*args, criterion)
    np.testing.assert_allclose(
        lookahead_gain(*args, criterion=criterion, chunk=3), expected, rtol=1e-8, atol=1e-10
    )
    if elimination == 0.0:  # each row of p(u | l) from its own counts: the cheap path
        np.testing.assert_allclose(
            lookahead_gain(*args, criterion=criterion, local=True, chunk=3),
            expected,
            rtol=1e-8,
            atol=1e-10,
        )


def test_lookahead_gain_is_at_most_the_entropy_there_is(problem):
    """A valid P' for every answer: the entropy gain never exceeds the entropy now."""
    from dataclasses import replace

    from actowl.core.predictive import word_probabilities
    from actowl.policies.selection import lookahead_gain

    spec, obs, state = problem
    spec = replace(spec, elimination=3.0)
    cand = np.array([2, 4, 5, 6])
    q_all = concept_posterior(spec, state, obs, np.arange(7), with_answer=True)
    pw = word_probabilities(spec, state.n_lw)
    now = np.einsum("r,rml,rlu->mu", state.weights(), q_all, pw)
    h_now = -np.sum(now * np.log(now))
    gain = lookahead_gain(
        state.weights(),
        answer_predictive(spec, state, obs, cand),
        q_all,
        state.n_lw,
        state.C[:, cand],
        cand,
        lambda c: word_probabilities(spec, c),
    )
    assert np.all(gain <= h_now + 1e-9)


def test_lookahead_selector_reads_the_model_only_when_it_needs_it(problem):
    from dataclasses import replace

    from actowl.core.predictive import word_probabilities
    from actowl.policies.selection import (
        LookaheadModel,
        SelectionContext,
        choose,
        get_selector,
        lookahead_gain,
    )

    spec, obs, state = problem
    spec = replace(spec, elimination=3.0)
    cand = np.array([2, 4, 5, 6])
    pred = answer_predictive(spec, state, obs, cand)
    built = []

    def model():
        built.append(1)
        return LookaheadModel(
            q_all=concept_posterior(spec, state, obs, np.arange(7), with_answer=True),
            counts=state.n_lw,
            concepts=state.C[:, cand],
            word_probs=lambda c: word_probabilities(spec, c),
            local=False,
        )

    ctx = SelectionContext(cand, pred, state.weights(), 10, model)
    for name in ("paper-ig", "exact-ig", "ig-min", "random", "hybrid"):
        choose(np.random.default_rng(0), name, ctx)
    assert built == []  # the IG selectors never pay for the look-ahead's inputs
    index, utilities = get_selector("lookahead").query(
        np.random.default_rng(0), ctx, return_utilities=True
    )
    m = model()
    expected = lookahead_gain(
        state.weights(), pred, m.q_all, m.counts, m.concepts, cand, m.word_probs
    )
    np.testing.assert_array_equal(utilities, expected)
    assert index == int(np.argmax(expected))
    assert get_selector("expected-accuracy").query(np.random.default_rng(0), ctx) >= 0
    assert built == [1, 1]  # once for the context (cached), once above
    bare = SelectionContext(cand, pred, state.weights())
    with pytest.raises(ValueError, match="no look-ahead model"):
        choose(np.random.default_rng(0), "lookahead", bare)


def test_lookahead_in_object_blocks_equals_one_block(problem):
    from dataclasses import replace

    from actowl.core.predictive import word_probabilities
    from actowl.policies.selection import lookahead_gain

    spec, obs, state = problem
    spec = replace(spec, elimination=3.0)
    cand = np.array([2, 4, 5, 6])
    args = (
        state.weights(),
        answer_predictive(spec, state, obs, cand),
        concept_posterior(spec, state, obs, np.arange(7), with_answer=True),
        state.n_lw,
        state.C[:, cand],
        cand,
        lambda c: word_probabilities(spec, c),
    )
    for criterion in ("entropy", "accuracy"):
        whole = lookahead_gain(*args, criterion=criterion)
        for block, chunk in ((1, 1), (3, 2), (2, 4)):
            np.testing.assert_allclose(
                lookahead_gain(*args, criterion=criterion, object_block=block, chunk=chunk),
                whole,
                rtol=1e-12,
                atol=1e-12,
            )


def test_tie_count_matches_rand_argmax_for_maxima_and_minima():
    from actowl.policies.selection import tie_count

    values = np.array([0.0, 1.0, 1.0 - 5e-10, 0.5, 1.0, 5e-10])
    index, tied = rand_argmax(np.random.default_rng(0), values)
    assert tie_count(values, index) == tied == 3
    index, tied = rand_argmax(np.random.default_rng(0), -values)
    assert tie_count(values, index) == tied == 2
    assert tie_count(values, 3) == 1
    assert tie_count(np.full(4, 0.25), 2) == 4


def test_paper_ig_draws_follow_the_predictive(problem):
    """The pseudo-answers of the estimator are distributed as p_r (plain-loop inverse cdf)."""
    from actowl.policies.selection import paper_ig

    spec, obs, state = problem
    pred = answer_predictive(spec, state, obs, np.array([2, 4, 5, 6]))
    w = state.weights()
    R, A, W = pred.shape
    J = 7
    u = np.random.default_rng(3).random((R, A, J))
    expected = np.zeros(A)
    for a in range(A):
        mix = [sum(w[r] * pred[r, a, k] for r in range(R)) for k in range(W)]
        for r in range(R):
            cdf = np.cumsum(pred[r, a])
            total = 0.0
            for j in range(J):
                x = u[r, a, j] * cdf[-1]
                k = min(sum(1 for v in cdf if v < x), W - 1)
                total += np.log(pred[r, a, k]) - np.log(mix[k])
            expected[a] += w[r] * total / J
    got = paper_ig(np.random.default_rng(3), pred, w, J)
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-12)


def test_concept_posterior_with_observed_use_matches_loop(problem):
    from dataclasses import replace

    spec, obs, state = problem
    spec = pf.ModelSpec(**{**spec.__dict__, "w_use": 1.3, "n_users": 2})
    seen = np.random.default_rng(7).integers(0, 3, size=(7, 2)).astype(float)
    obs = replace(obs, sightings=seen)
    # rebuild so that the statistics hold the sightings
    state, _ = pf.run(np.random.default_rng(1), spec, obs, range(7), 25)
    idx = np.arange(7)
    q = concept_posterior(spec, state, obs, idx, with_answer=True)
    for a in idx:
        t = logsumexp(loop_table(spec, state, obs, a), axis=2)
        np.testing.assert_allclose(
            q[:, a], np.exp(t - logsumexp(t, axis=1, keepdims=True)), rtol=1e-9
        )


# -- contexts with one predictive row per kind of alike candidates ---------------------------
def kinds_context():
    """A context with kinds, random rows, and the same context with a row per candidate."""
    from actowl.policies.selection import SelectionContext

    rng = np.random.default_rng(5)
    R, G, W = 7, 5, 4
    rows = rng.dirichlet(np.ones(W), size=(R, G))
    kinds = np.array([3, 0, 0, 4, 1, 3, 2, 0, 4])
    weights = rng.dirichlet(np.ones(R))
    by_kind = SelectionContext(np.arange(kinds.size) + 10, rows, weights, kinds=kinds)
    return by_kind, SelectionContext(by_kind.candidates, rows[:, kinds], weights)


@pytest.mark.parametrize(
    "name", ["exact-ig", "ig-min", "hybrid", "paper-ig", "random", "lookahead-free"]
)
def test_a_context_by_kind_chooses_as_its_expanded_context(name, monkeypatch):
    from actowl.policies import selection

    by_kind, full = kinds_context()
    if name == "lookahead-free":  # a selector without by_kind reads one row per candidate
        seen = []

        class Reader:
            def query(self, rng, context, return_utilities=False):
                seen.append(context.pred)
                u = selection.exact_ig(context.pred, context.weights)
                return (int(np.argmax(u)), u) if return_utilities else int(np.argmax(u))

        monkeypatch.setattr(selection, "_registered", {})
        selection.register_selector(name, Reader())
    got = selection.choose(np.random.default_rng(1), name, by_kind)
    want = selection.choose(np.random.default_rng(1), name, full)
    assert (got.index, got.tied) == (want.index, want.tied)
    np.testing.assert_array_equal(got.utilities, want.utilities)
    assert got.utilities.shape == (by_kind.n_candidates,) == (9,)
    if name == "lookahead-free":
        np.testing.assert_array_equal(seen[0], full.pred)
    if name in ("exact-ig", "hybrid"):  # alike candidates tie
        assert got.tied == np.count_nonzero(by_kind.kinds == by_kind.kinds[got.index])


def test_a_context_by_kind_refuses_kinds_outside_its_rows():
    from actowl.policies.selection import SelectionContext

    by_kind, _ = kinds_context()
    for bad in ([0, 1, 5], [0, -1, 2], [0.0, 1.0, 2.0], [[0, 1]]):
        with pytest.raises(ValueError, match=r"kinds must be one integer in 0\.\.4"):
            SelectionContext(np.arange(3), by_kind.pred, by_kind.weights, kinds=np.array(bad))
    with pytest.raises(ValueError, match="9 candidates in pred but 3 indices"):
        SelectionContext(np.arange(3), by_kind.pred, by_kind.weights, kinds=by_kind.kinds)


def test_ask_by_kind_asks_what_one_row_per_candidate_asks(monkeypatch):
    """A generated household (alike objects): the same question and utilities either way."""
    from actowl.engine import learner as learner_module
    from test_predictive import household_learner

    taken = []

    def spy(*args, **kwargs):
        got = by_kind(*args, **kwargs)
        taken.append(got is not None)
        return got

    by_kind = learner_module.answer_predictive_by_kind
    monkeypatch.setattr(learner_module, "answer_predictive_by_kind", spy)
    for selector in ("hybrid", "exact-ig"):
        learner = household_learner()
        truth = learner.scene.ground_truth()
        for _ in range(3):
            q = learner.ask(selector)
            with monkeypatch.context() as m:
                m.setattr(learner_module, "answer_predictive_by_kind", lambda *a, **k: None)
                full = learner.ask(selector)
            assert (q.object_id, q.tied, q.utility) == (full.object_id, full.tied, full.utility)
            assert q.utilities == full.utilities
            learner.tell(q.object_id, truth[q.object_id])
    assert taken == [True] * 6  # the questions by kind, not the ones with the path removed


def test_a_plugin_declaring_by_kind_reads_rows_by_kind(monkeypatch):
    from actowl.policies import selection

    by_kind, full = kinds_context()
    seen = []

    class ByKind:
        by_kind = True

        def query(self, rng, context, return_utilities=False):
            seen.append(context.pred.shape)
            u = context.per_candidate(selection.exact_ig(context.pred, context.weights))
            return (int(np.argmax(u)), u) if return_utilities else int(np.argmax(u))

    monkeypatch.setattr(selection, "_registered", {})
    selection.register_selector("by-kind", ByKind())
    got = selection.choose(np.random.default_rng(1), "by-kind", by_kind)
    assert seen == [by_kind.pred.shape] and selection.reads_kinds("by-kind")
    np.testing.assert_array_equal(got.utilities, selection.exact_ig(full.pred, full.weights))


@pytest.mark.parametrize("index", [-1, 3, 4])
def test_a_plugin_choosing_outside_the_candidates_is_refused(index, monkeypatch):
    from actowl.policies import selection

    class Chooses:
        def query(self, rng, context, return_utilities=False):
            return (index, np.zeros(context.n_candidates)) if return_utilities else index

    monkeypatch.setattr(selection, "_registered", {})
    selection.register_selector("chooses", Chooses())
    ctx = selection.SelectionContext(np.arange(3), np.full((2, 3, 2), 0.5), np.full(2, 0.5))
    message = f"selector 'chooses' chose {index}, not a candidate position 0..2"
    with pytest.raises(selection.SelectorError) as err:
        selection.choose(np.random.default_rng(0), "chooses", ctx)
    assert str(err.value) == message


def test_a_plugin_may_choose_the_last_candidate(monkeypatch):
    from actowl.policies import selection

    class Last:
        def query(self, rng, context, return_utilities=False):
            u = np.arange(context.n_candidates, dtype=float)
            return (context.n_candidates - 1, u) if return_utilities else context.n_candidates - 1

    monkeypatch.setattr(selection, "_registered", {})
    selection.register_selector("last", Last())
    ctx = selection.SelectionContext(np.arange(3), np.full((2, 3, 2), 0.5), np.full(2, 0.5))
    got = selection.choose(np.random.default_rng(0), "last", ctx)
    assert (got.index, got.tied) == (2, 1)
    np.testing.assert_array_equal(got.utilities, [0.0, 1.0, 2.0])
