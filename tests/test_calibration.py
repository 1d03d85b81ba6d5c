"""The deviation calibration of the read-out: the EM estimate, the mixture, the learner's record."""

import numpy as np
import pytest

from actowl.engine.learner import Learner, LearnerConfig
from actowl.policies.calibration import calibrate, deviation_rate
from test_readout import loop_read_out


def _objective(eps, p, ok, W, mean, strength):
    """The penalised log-likelihood deviation_rate maximises (Beta(m·s + 1, (1 − m)·s + 1))."""
    eps = eps[:, None]
    q = (1 - eps) * p[None] + eps * (1 - p[None]) / (W - 1)  # P(the guess is right)
    lik = np.where(ok[None], q, 1 - q)
    return np.sum(np.log(lik), axis=1) + strength * (
        mean * np.log(eps[:, 0]) + (1 - mean) * np.log(1 - eps[:, 0])
    )


@pytest.mark.parametrize("seed", range(5))
def test_em_finds_the_maximum_of_the_penalised_likelihood(seed):
    rng = np.random.default_rng(seed)
    K, W = int(rng.integers(1, 40)), int(rng.integers(2, 9))
    p = rng.uniform(1.0 / W, 1.0, K)
    ok = rng.random(K) < 0.8
    mean, strength = float(rng.uniform(0.02, 0.3)), float(rng.uniform(1, 20))
    eps = deviation_rate(p, ok, W, (mean, strength))
    grid = np.linspace(1e-5, 1 - 1e-5, 200_001)
    best = grid[np.argmax(_objective(grid, p, ok, W, mean, strength))]
    assert eps == pytest.approx(best, abs=2e-5)


def test_without_answers_the_rate_is_the_prior_mean():
    assert deviation_rate(np.array([]), np.array([], dtype=bool), 5, (0.12, 7.0)) == (
        pytest.approx(0.12)
    )


def test_sure_mistakes_raise_the_rate_and_sure_hits_lower_it():
    prior = (0.1, 10.0)
    sure = np.full(20, 0.98)
    hits = deviation_rate(sure, np.ones(20, dtype=bool), 4, prior)
    misses = deviation_rate(sure, np.zeros(20, dtype=bool), 4, prior)
    # an unsure guess (p = 1/W) is right with probability 1/W whether or not it deviates
    unsure = deviation_rate(np.full(20, 0.25), np.arange(20) % 4 == 0, 4, prior)
    assert hits < 0.1 < misses
    assert unsure == pytest.approx(0.1, abs=1e-6)


def test_bad_prior_is_refused():
    with pytest.raises(ValueError, match="deviation prior"):
        deviation_rate(np.array([0.5]), np.array([True]), 3, (0.0, 5.0))
    with pytest.raises(ValueError, match="deviation prior"):
        LearnerConfig(deviation_prior=(0.1, -1.0))
    with pytest.raises(ValueError, match=r"--calibration: .platt. is not one of"):
        LearnerConfig(calibration="platt")


def test_calibrate_mixes_only_unanswered_rows_and_keeps_the_most_probable_owner():
    rng = np.random.default_rng(3)
    probs = rng.dirichlet(np.ones(4), size=6)
    unanswered = np.array([True, False, True, True, False, True])
    out = calibrate(probs, 0.2, unanswered)
    np.testing.assert_allclose(out.sum(axis=1), 1.0)
    np.testing.assert_array_equal(out[~unanswered], probs[~unanswered])
    np.testing.assert_allclose(
        out[unanswered], 0.8 * probs[unanswered] + 0.2 * (1 - probs[unanswered]) / 3
    )
    np.testing.assert_array_equal(out.argmax(axis=1), probs.argmax(axis=1))


def read_out(learner):
    """The uncalibrated read-out recomputed with plain loops from the learner's particles."""
    return loop_read_out(learner.spec, learner.state, learner.observations())


def grid_rate(p_top, right, W, prior):
    """The maximiser of the penalised likelihood on a fine grid (independent of the EM)."""
    grid = np.linspace(1e-5, 1 - 1e-5, 200_001)
    return grid[np.argmax(_objective(grid, np.array(p_top), np.array(right), W, *prior))]


def test_the_learner_records_its_prediction_before_each_first_answer(example_scene):
    config = LearnerConfig(particles=30, calibration="deviation")
    learner = Learner(example_scene, config, seed=4)
    truth = example_scene.ground_truth()
    words = example_scene.answer_words
    expected = []
    for _ in range(4):
        q = learner.ask()
        row = read_out(learner)[example_scene.object_ids.index(q.object_id)]
        w = words.index(truth[q.object_id])
        top = int(np.argmax(row))
        expected.append((q.object_id, truth[q.object_id], row[w], row[top], top == w))
        learner.tell(q.object_id, truth[q.object_id])
    # a second answer about an already answered object adds no record
    learner.tell(expected[0][0], expected[0][1])
    record = learner.prequential
    assert [r[0] for r in record] == [e[0] for e in expected]
    assert [r[1] for r in record] == [e[1] for e in expected]
    assert [r[4] for r in record] == [e[4] for e in expected]
    np.testing.assert_allclose([r[2:4] for r in record], [e[2:4] for e in expected], rtol=1e-9)

    W = len(words)
    eps = learner.deviation
    p_top, right = [e[3] for e in expected], [e[4] for e in expected]
    assert eps == pytest.approx(grid_rate(p_top, right, W, config.deviation_prior), abs=2e-5)
    raw = read_out(learner)
    probs = learner.owner_probabilities()
    answered = [example_scene.object_ids.index(e[0]) for e in expected]
    mask = np.ones(len(probs), dtype=bool)
    mask[answered] = False
    np.testing.assert_allclose(
        probs[mask], (1 - eps) * raw[mask] + eps * (1 - raw[mask]) / (W - 1), rtol=1e-9
    )
    np.testing.assert_allclose(probs[answered], raw[answered], rtol=1e-9)
    assert learner.ownership()[expected[1][0]].owner == expected[1][1]


def test_without_calibration_the_read_out_is_the_model(example_scene):
    learner = Learner(example_scene, LearnerConfig(particles=30), seed=1)
    q = learner.ask()
    learner.tell(q.object_id, example_scene.ground_truth()[q.object_id])
    assert learner.deviation is None
    assert learner.prequential == []  # nothing recorded, no extra read-out per answer
    np.testing.assert_allclose(learner.owner_probabilities(), read_out(learner), rtol=1e-9)
