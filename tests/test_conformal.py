"""Conformal owner sets: the threshold's rank, the sets, the coverage guarantee, the stop."""

import math

import numpy as np
import pytest

from actowl.policies import conformal as cf


def test_threshold_is_the_ceil_n_plus_one_rank():
    scores = np.array([0.5, 0.1, 0.3, 0.2, 0.4, 0.0, 0.6, 0.7, 0.8])  # n = 9
    # ⌈10 · 0.9⌉ = 9 → the largest; ⌈10 · 0.8⌉ = 8 → the 8th smallest
    assert cf.threshold(scores, 0.9) == 0.8
    assert cf.threshold(scores, 0.8) == 0.7
    assert cf.threshold(scores[:8], 0.9) == math.inf  # ⌈9 · 0.9⌉ = 9 > 8
    assert cf.threshold(np.array([]), 0.5) == math.inf
    for bad in (0.0, 1.0, float("nan"), -1):
        with pytest.raises(ValueError, match="level"):
            cf.threshold(scores, bad)


def test_sets_hold_labels_within_the_threshold_and_always_the_top():
    probs = np.array([[0.6, 0.3, 0.1], [0.2, 0.2, 0.6], [0.4, 0.35, 0.25]])
    member = cf.sets(probs, 0.7)  # p ≥ 0.3
    assert member.tolist() == [[True, True, False], [False, False, True], [True, True, False]]
    assert cf.sets(probs, 0.0).sum(axis=1).tolist() == [1, 1, 1]  # top only, never empty
    assert not cf.all_singletons(probs, 0.7)
    assert cf.all_singletons(probs, 0.5)
    assert cf.all_singletons(probs[:0], 0.5)


def test_coverage_is_at_least_the_level_on_exchangeable_draws():
    rng = np.random.default_rng(0)
    level, n, trials, W = 0.8, 40, 4000, 4
    hits = 0
    for _ in range(trials):
        probs = rng.dirichlet(np.ones(W), size=n + 1)
        labels = np.array([rng.choice(W, p=p) for p in probs])
        scores = 1 - probs[np.arange(n), labels[:n]]
        q = cf.threshold(scores, level)
        hits += bool(cf.sets(probs[n:], q)[0, labels[n]])
    cover = hits / trials
    se = math.sqrt(level * (1 - level) / trials)
    # ≥ 1 − α, and at most 1 − α + 1/(n + 1) for continuous scores (plus 4 s.e.)
    assert cover >= level - 4 * se
    assert cover <= level + 1 / (n + 1) + 4 * se


def test_the_learner_stops_when_every_set_is_one_owner(tiny_scene=None):
    from actowl.engine.learner import Learner
    from actowl.engine.settings import Settings
    from actowl.experiments.benchmark import _priors, _scene, suite

    spec = suite(quick=True)[0]
    scene = _scene(spec)
    truth = scene.ground_truth()
    learner = Learner(scene, Settings(stop_level=0.9), 0)
    learner.preclassify(dict(_priors(spec)))
    assert learner.conformal_threshold(0.9) == math.inf  # no answers: no guarantee
    assert learner.stop_reason(None) is None
    reasons = []
    while (reason := learner.stop_reason(None)) is None:
        q = learner.ask()
        learner.tell(q.object_id, truth[q.object_id])
        reasons.append(learner.singletons(0.9))
    assert reason in ("singletons", "no-candidates")
    if reason == "singletons":
        sets = learner.conformal_sets(0.9, learner.candidates())
        assert all(len(s) == 1 for s in sets.values())
    assert len(learner.record.predictions) == len(learner.answers)
