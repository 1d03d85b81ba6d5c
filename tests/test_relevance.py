"""Feature relevance learned from the answers: the score and the weights it picks."""

import numpy as np
import pytest
from scipy.special import logsumexp

from actowl.core.model import Hyperparameters
from actowl.engine.learner import Learner, LearnerConfig
from actowl.policies.relevance import GRID, learn_weights, loo_score_terms, score
from actowl.scenes.scene import COLORS, SHAPES, SIZES, load_scene
from reference import log_niw_marginal


def misleading_class_scene():
    """Two owners, each with a cup, a book and a bag: the class says nothing, colour and place do."""
    objects = []
    for j, (owner, color, x0) in enumerate((("ann", "red", 0.0), ("bob", "blue", 6.0))):
        for k, cls in enumerate(("Cup", "Book", "Backpack", "Cup")):
            objects.append(
                {
                    "id": f"{owner}-{k}",
                    "class": cls,
                    "x": x0 + 0.3 * k,
                    "y": 0.2 * j,
                    "color": color,
                    "size": "small",
                    "shape": "round",
                    "owner": owner,
                }
            )
    return load_scene(
        {
            "name": "t",
            "environment": "household",
            "owners": ["ann", "bob"],
            "model": {"concepts": 3, "position_components": 3},
            "objects": objects,
        }
    )


def reference_score(scene, learner, answered, w):
    """The leave-one-out score recomputed from the scene and the particles' raw assignments.

    Plain loops and closed forms only (the NIW marginal ratio, counts of block values), so it
    shares nothing with :func:`loo_score_terms`: for each particle r, answered object a and
    concept l, with every statistic counted over the other objects,

        logit_l = log (n_l + γ/L)/(N − 1 + γ) + w_pos log Σ_k (n_lk + λ/K)/(n_l + λ) p(x_a | k)
                  + Σ_b w_b log (α + n_{l, v_ab})/(n_{l, b} + α |b|)

    and score = Σ_a log Σ_r ω_r Σ_l softmax(logit)_l (n_{l, w_a} + β)/(n_l^(w) + Wβ).
    """
    h = Hyperparameters()
    objs = scene.objects
    N, L, K = len(objs), scene.model.concepts, scene.model.position_components
    x = np.array([[o.x, o.y] for o in objs])
    m0, v0 = x.mean(axis=0), h.v0 * np.eye(2)
    blocks = [
        (lambda o: o.class_, len(scene.classes)),
        (lambda o: o.color, len(COLORS)),
        (lambda o: o.size, len(SIZES)),
        (lambda o: o.shape, len(SHAPES)),
    ]
    words = scene.answer_words
    told = {scene.index_of(o): words.index(u) for o, u in learner.answers.items()}
    C, I = learner.state.C, learner.state.I
    particle_weights = learner.state.weights()
    total = 0.0
    for a in answered:
        others = [m for m in range(N) if m != a]
        p_a = 0.0
        for r in range(C.shape[0]):
            logits, lik = np.zeros(L), np.zeros(L)
            for l in range(L):
                mem = [m for m in others if C[r, m] == l]
                logits[l] = np.log(len(mem) + h.gamma / L) - np.log(N - 1 + h.gamma)
                pos = []
                for k in range(K):
                    n_lk = sum(1 for m in mem if I[r, m] == k)
                    pts = x[[m for m in others if I[r, m] == k]].reshape(-1, 2)
                    log_px = log_niw_marginal(
                        np.vstack([pts, x[a]]), m0, h.kappa0, v0, h.nu0
                    ) - log_niw_marginal(pts, m0, h.kappa0, v0, h.nu0)
                    pos.append(np.log((n_lk + h.lam / K) / (len(mem) + h.lam)) + log_px)
                logits[l] += w[0] * logsumexp(pos)
                for wb, (value, size) in zip(w[1:], blocks, strict=True):
                    same = sum(1 for m in mem if value(objs[m]) == value(objs[a]))
                    given = sum(1 for m in mem if value(objs[m]) is not None)
                    logits[l] += wb * np.log((h.alpha + same) / (given + h.alpha * size))
                hits = sum(1 for m in mem if told.get(m) == told[a])
                answers = sum(1 for m in mem if m in told)
                lik[l] = (hits + h.beta) / (answers + len(words) * h.beta)
            q = np.exp(logits - logsumexp(logits))
            p_a += particle_weights[r] * float(q @ lik)
        total += np.log(p_a)
    return total


@pytest.mark.parametrize(
    "w", [[0.3, 1.0, 0.1, 3.0, 0.0], [1.0, 1.0, 1.0, 1.0, 1.0], [3, 0, 0.3, 1, 1]]
)
def test_score_equals_a_plain_loop(w):
    scene = misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights="auto", particles=20), seed=0)
    for oid in ("ann-0", "bob-0", "ann-1"):
        learner.tell(oid, scene.object(oid).owner)
    spec, state, obs = learner.spec, learner.state, learner.observations()
    idx = np.array([scene.index_of(o) for o in ("ann-0", "bob-0", "ann-1")])
    terms = loo_score_terms(spec, state, obs, idx)
    w = np.array(w, dtype=float)
    assert spec.block_weights.size == 4  # class, colour, size, shape
    expected = reference_score(scene, learner, idx, w)
    assert score(w, terms, state.weights()) == pytest.approx(expected, rel=1e-10)


def look_alike_scene():
    """A laboratory in miniature: every object looks the same, only the desk says whose it is."""
    objects = []
    for j, owner in enumerate(("ann", "bob", "cho")):
        for k, cls in enumerate(("Cup", "Laptop", "Cup", "Laptop")):
            objects.append(
                {
                    "id": f"{owner}-{k}",
                    "class": cls,
                    "x": 4.0 * j + 0.3 * k,
                    "y": 0.0,
                    "color": "white",
                    "size": "small",
                    "shape": "square",
                    "area": f"desk{j}",
                    "owner": owner,
                }
            )
    areas = [{"name": f"desk{j}", "box": [4.0 * j - 1, -1, 4.0 * j + 2, 1]} for j in range(3)]
    return load_scene(
        {
            "name": "lab",
            "environment": "laboratory",
            "owners": ["ann", "bob", "cho"],
            "areas": areas,
            "model": {"concepts": 4},
            "objects": objects,
        }
    )


def test_auto_weights_follow_the_evidence_and_raise_the_score():
    scene = look_alike_scene()
    learner = Learner(scene, LearnerConfig(weights="auto"), seed=1)
    for oid in ("ann-0", "bob-1", "cho-2", "ann-3", "bob-0", "cho-1"):
        learner.tell(oid, scene.object(oid).owner)
    weights = learner.learned_weights
    assert set(weights) == {"position", "class", "color", "size", "shape"}
    # classes are shared across owners (misleading), the desks are not: position goes to the
    # top of the grid
    assert weights["position"] == max(GRID)
    spec, state, obs = learner.spec, learner.state, learner.observations()
    idx = np.array([scene.index_of(o) for o in learner.answers])
    terms = loo_score_terms(spec, state, obs, idx)
    learned = np.array(
        [weights["position"], weights["class"], weights["color"], weights["size"], weights["shape"]]
    )
    pw = state.weights()
    best = score(learned, terms, pw)
    assert best > score(np.ones(5), terms, pw) + 0.5 * np.log(idx.size)  # beat the BIC price
    # where coordinate ascent stopped, no single move on the grid gains the price
    for j in range(learned.size):
        for value in GRID:
            trial = learned.copy()
            trial[j] = value
            assert score(trial, terms, pw) <= best + 0.5 * np.log(idx.size)
    own = learner.ownership()
    for oid in ("ann-1", "bob-2", "cho-3"):
        assert own[oid].owner == oid.split("-")[0]


def test_weights_stay_put_without_enough_answers():
    scene = misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights="auto"), seed=0)
    learner.tell("ann-0", "ann")
    assert all(v == 1.0 for v in learner.learned_weights.values())
    spec = learner.spec
    new, s = learn_weights(spec, learner.state, learner.observations(), np.array([0]))
    assert np.isnan(s) and np.all(new == 1.0)


def test_explicit_block_weights_and_bad_names():
    scene = misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights={"class": 0.0, "color": 2.0}), seed=0)
    assert learner.learned_weights["class"] == 0.0 and learner.learned_weights["color"] == 2.0
    with pytest.raises(ValueError, match="unknown modality weight"):
        Learner(scene, LearnerConfig(weights={"colour": 1.0}), seed=0)
    with pytest.raises(ValueError, match="auto"):
        LearnerConfig(weights="learned")


def plain_coordinate_ascent(spec, state, obs, answered, start, sweeps=3, score=score):
    """learn_weights as the method reads: one score per move, the moves in grid order
    (``score``: the formula to use; benchmarks/relearn_equivalence.py passes the former one)."""
    terms = loo_score_terms(spec, state, obs, answered)
    pw = state.weights()
    current = np.asarray(start, dtype=float).copy()
    best = score(current, terms, pw)
    price = 0.5 * np.log(answered.size)
    for _ in range(sweeps):
        moved = False
        for j in range(current.size):
            for value in GRID:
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


@pytest.mark.parametrize("seed", range(4))
def test_learn_weights_takes_the_moves_of_a_plain_coordinate_ascent(seed):
    """The moves of a coordinate scored together give the weights of one score per move."""
    rng = np.random.default_rng(seed)
    scene = look_alike_scene() if seed % 2 else misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights="auto"), seed=seed)
    ids = list(scene.object_ids)
    rng.shuffle(ids)
    for oid in ids[:7]:  # some wrong answers, so that the weights have something to weigh
        learner.tell(oid, scene.object(oid).owner if rng.random() < 0.8 else scene.owners[0])
    spec, state, obs = learner.spec, learner.state, learner.observations()
    answered = np.array([scene.index_of(o) for o in learner.answers])
    moved = 0
    for start in ([1.0] * 5, rng.choice(GRID, size=5), [0.0, 3.0, 0.1, 1.0, 0.3]):
        got, got_score = learn_weights(spec, state, obs, answered, start=np.array(start))
        want, want_score = plain_coordinate_ascent(spec, state, obs, answered, start)
        np.testing.assert_array_equal(got, want)
        assert got_score == pytest.approx(want_score, rel=1e-12, abs=1e-12)
        moved += not np.array_equal(got, start)
    assert moved  # the comparison covers accepted moves, not only a stay


def test_each_move_scores_as_the_whole_vector():
    """The score of a move, from the other coordinates' logits summed once, is the score of
    the whole weight vector."""
    from actowl.policies.relevance import _features, _scores_along

    scene = misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights="auto", particles=30), seed=2)
    for oid in ("ann-0", "bob-0", "ann-1", "bob-2"):
        learner.tell(oid, scene.object(oid).owner)
    spec, state, obs = learner.spec, learner.state, learner.observations()
    idx = np.array([scene.index_of(o) for o in learner.answers])
    terms = loo_score_terms(spec, state, obs, idx)
    pw = state.weights()
    weights = np.array([0.3, 1.0, 0.0, 3.0, 0.1])
    values = np.array(GRID)
    for j in range(weights.size):
        got = _scores_along(weights, j, values, terms, _features(terms), pw)
        for v, s in zip(values, got, strict=True):
            trial = weights.copy()
            trial[j] = v
            assert s == pytest.approx(reference_score(scene, learner, idx, trial), rel=1e-10)


@pytest.mark.parametrize("coordinate", [0, 1, 4])
@pytest.mark.parametrize("share,moves", [(0.9, False), (1.1, True)])
def test_a_move_must_gain_the_bic_price(monkeypatch, share, moves, coordinate):
    """A move is taken only when it gains more than ½·log(A) nats: here the one better value
    of one weight (position, the first block, the last block) gains ``share`` times that
    price."""
    from actowl.policies import relevance

    scene = misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights="auto"), seed=0)
    for oid in ("ann-0", "bob-0", "ann-1", "bob-1", "ann-2", "bob-2"):
        learner.tell(oid, scene.object(oid).owner)
    answered = np.array([scene.index_of(o) for o in learner.answers])
    price = 0.5 * np.log(answered.size)

    def fake_scores(weights, j, values, terms, features, pw):
        trial = np.repeat(np.asarray(weights, dtype=float)[None], len(values), axis=0)
        trial[:, j] = values
        return np.where(trial[:, coordinate] == 0.3, share * price, 0.0)

    monkeypatch.setattr(relevance, "_scores_along", fake_scores)
    spec = learner.spec
    assert spec.use_position
    got, best = learn_weights(
        spec, learner.state, learner.observations(), answered, start=np.ones(5)
    )
    want = np.ones(5)
    if moves:
        want[coordinate] = 0.3
    np.testing.assert_array_equal(got, want)
    assert best == pytest.approx(share * price if moves else 0.0)
