"""Question kinds: reply distributions, IG and EPIG against plain loops over every reply."""

import itertools
import math

import numpy as np
import pytest

from actowl.policies import kinds as qk


def problem(seed=0, R=7, A=5, W=4):
    rng = np.random.default_rng(seed)
    pred = rng.dirichlet(np.ones(W) * 0.7, size=(R, A))
    w = rng.dirichlet(np.ones(R))
    return pred, w


def questions(A, W, k=3):
    return {
        "whose": qk.Questions("whose", np.arange(A)[:, None], np.full(A, -1), np.full(A, -1),
                              np.ones(A)),
        "confirm-owner": qk.Questions("confirm-owner", np.array([[0], [2], [4]]),
                                      np.array([1, 0, 3]), np.full(3, -1), np.ones(3)),
        "which-mine": qk.Questions("which-mine", np.array([[0, 1, 3], [2, 4, -1]]),
                                   np.array([2, 1]), np.full(2, -1), np.ones(2)),
    }  # fmt: skip


def reply_loop(kind, objs, word, pred_r, rho, W):
    """{reply: P(reply | particle)} by enumerating every true word of every object."""
    out = {}
    for truth in itertools.product(range(W), repeat=len(objs)):
        p_truth = math.prod(pred_r[a, t] for a, t in zip(objs, truth, strict=True))
        for said in itertools.product(range(W), repeat=len(objs)):
            p_said = math.prod(
                rho if s == t else (1 - rho) / (W - 1) for s, t in zip(said, truth, strict=True)
            )
            if kind == "whose":
                reply = said[0]
            elif kind == "confirm-owner":
                reply = 0 if said[0] == word else 1
            else:
                reply = sum(1 << i for i, s in enumerate(said) if s == word)
            out[reply] = out.get(reply, 0.0) + p_truth * p_said
    return out


@pytest.mark.parametrize("rho", [1.0, 0.8])
@pytest.mark.parametrize("kind", ["whose", "confirm-owner", "which-mine"])
def test_reply_probabilities_equal_enumeration(kind, rho):
    pred, _ = problem()
    R, A, W = pred.shape
    q = questions(A, W)[kind]
    got = qk.outcome_probabilities(q, pred, rho)
    for m in range(q.size):
        objs = [int(o) for o in q.objects[m] if o >= 0]
        for r in range(R):
            ref = reply_loop(kind, objs, int(q.words[m]), pred[r], rho, W)
            for o in range(got.shape[2]):
                assert got[r, m, o] == pytest.approx(ref.get(o, 0.0), abs=1e-12)
    np.testing.assert_allclose(got.sum(axis=2), 1.0, atol=1e-12)


def mi_loop(joint):
    """I(X; Y) of a dict {(x, y): p} with plain loops."""
    px, py = {}, {}
    for (x, y), p in joint.items():
        px[x] = px.get(x, 0.0) + p
        py[y] = py.get(y, 0.0) + p
    return sum(p * math.log(p / (px[x] * py[y])) for (x, y), p in joint.items() if p > 0)


@pytest.mark.parametrize("rho", [1.0, 0.7])
@pytest.mark.parametrize("kind", ["whose", "confirm-owner", "which-mine"])
def test_information_gain_and_epig_equal_their_definitions(kind, rho):
    pred, w = problem(3)
    R, A, W = pred.shape
    q = questions(A, W)[kind]
    request = np.random.default_rng(5).dirichlet(np.ones(A))
    ig = qk.information_gain(qk.outcome_probabilities(q, pred, rho), w)
    ep = qk.epig_of(q, pred, w, rho, request)
    for m in range(q.size):
        objs = [int(o) for o in q.objects[m] if o >= 0]
        word = int(q.words[m])
        # I(Z; O): the joint of the particle and the reply
        joint = {}
        for r in range(R):
            for o, p in reply_loop(kind, objs, word, pred[r], rho, W).items():
                joint[(r, o)] = w[r] * p
        assert ig[m] == pytest.approx(mi_loop(joint), abs=1e-10)
        # EPIG: Σ_t π_t I(Y_t; O), the joint of reply and target owner by enumeration
        total = 0.0
        for t in range(A):
            jt = {}
            for r in range(R):
                every = sorted(set(objs) | {t})
                for truth in itertools.product(range(W), repeat=len(every)):
                    tr = dict(zip(every, truth, strict=True))
                    p_truth = math.prod(pred[r, a, tr[a]] for a in every)
                    for said in itertools.product(range(W), repeat=len(objs)):
                        p_said = math.prod(
                            rho if s == tr[a] else (1 - rho) / (W - 1)
                            for s, a in zip(said, objs, strict=True)
                        )
                        if kind == "whose":
                            o = said[0]
                        elif kind == "confirm-owner":
                            o = 0 if said[0] == word else 1
                        else:
                            o = sum(1 << i for i, s in enumerate(said) if s == word)
                        key = (o, tr[t])
                        jt[key] = jt.get(key, 0.0) + w[r] * p_truth * p_said
            total += request[t] * mi_loop(jt)
        assert ep[m] == pytest.approx(total, abs=1e-10)


def test_denial_conditioning_is_bayes_rule_per_particle():
    pred, _w = problem(7, A=3)
    W = pred.shape[2]
    lik = np.ones((3, W))
    lik[1] = qk.denial_likelihood(W, [(2, 1.0)])  # "not word 2", trusted
    lik[2] = qk.denial_likelihood(W, [(0, 0.8), (1, 0.9)])
    cond, log_lik = qk.conditioned(pred, lik)
    for r in range(pred.shape[0]):
        total = 0.0
        for a in range(3):
            z = sum(pred[r, a, v] * lik[a, v] for v in range(W))
            total += math.log(z)
            for v in range(W):
                assert cond[r, a, v] == pytest.approx(pred[r, a, v] * lik[a, v] / z)
        assert log_lik[r] == pytest.approx(total)
    assert np.all(cond[:, 1, 2] == 0.0)
    # P(not saying 0 | v) of a responder of reliability 0.8 with W words
    assert lik[2, 0] == pytest.approx((1 - 0.8) * (1 - 0.1 / (W - 1)))


def test_choose_takes_the_largest_gain_per_person_second_and_the_cheapest_responder():
    pred, w = problem(11, A=4)
    groups = qk.generate(
        ["whose", "confirm-owner", "which-mine"], pred, w, owners=[0, 1],
        areas=np.array([0, 0, 1, 1]), references={}, subset_size=2,
    )  # fmt: skip
    people = [qk.Responder("a", 0, 1.0, 2.0), qk.Responder("b", 1, 1.0, 1.0)]
    c = qk.choose(np.random.default_rng(0), groups, pred, w, people)
    best = -1.0
    for q in groups:
        for who in people:
            ok = q.words == who.word if q.kind == "which-mine" else np.ones(q.size, bool)
            gains = qk.epig_of(q, pred, w, who.reliability, np.full(4, 0.25))
            rate = gains[ok] / (q.costs[ok] * who.cost_factor)
            best = max(best, rate.max(initial=-1.0))
    assert c.utility == pytest.approx(best)
    if c.kind != "which-mine":
        assert c.responder == "b"  # the same gain from either person, b costs half
    with pytest.raises(ValueError, match="nobody"):
        qk.choose(np.random.default_rng(0), groups, pred, w, [])


def test_costs_are_the_documented_defaults_and_configurable():
    assert qk.cost_of("whose", 1) == 5.0
    assert qk.cost_of("which-mine", 3) == 2.0 + 3 * qk.PER_OBJECT_SECONDS
    assert qk.cost_of("confirm-owner", 1, {"confirm-owner": 1.5}) == 1.5


def test_epig_batch_of_several_groups_equals_each_group_alone(monkeypatch):
    """One product for every group (in blocks that split questions) gives each group's EPIG;
    a Monte-Carlo sample of targets (with repeats) is the request of its frequencies."""
    pred, w = problem(13, A=5)
    A = pred.shape[1]
    qs = questions(A, pred.shape[2])
    sample = np.array([0, 2, 2, 4, 1, 2])
    freq = np.bincount(sample, minlength=A) / sample.size
    parts = [(qs[k], qk.outcome_probabilities(qs[k], pred, rho), rho)
             for k, rho in (("whose", 0.9), ("confirm-owner", 1.0), ("which-mine", 0.7))]  # fmt: skip
    alone = [qk.epig_of(q, pred, w, rho, freq) for q, _, rho in parts]
    monkeypatch.setattr(qk, "JOINT_BLOCK", 7)
    batched = qk.epig_batch(parts, pred, w, np.full(A, 1.0 / A), sample)
    for want, got in zip(alone, batched, strict=True):
        assert got == pytest.approx(want, abs=1e-12)
