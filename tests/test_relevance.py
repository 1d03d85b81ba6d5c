"""Feature relevance learned from the answers: the score and the weights it picks."""

import numpy as np
import pytest

from actowl.engine.learner import Learner, LearnerConfig
from actowl.policies.relevance import learn_weights, loo_score_terms, score
from actowl.scenes.scene import load_scene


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


def test_score_equals_a_plain_loop():
    scene = misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights="auto", particles=20), seed=0)
    for oid in ("ann-0", "bob-0", "ann-1"):
        learner.tell(oid, scene.object(oid).owner)
    spec, state, obs = learner.spec, learner.state, learner._obs
    idx = np.array([scene.index_of(o) for o in ("ann-0", "bob-0", "ann-1")])
    terms = loo_score_terms(spec, state, obs, idx)
    w = np.array([0.3, 1.0, 0.1, 3.0, 0.0])[: 1 + spec.block_weights.size]
    base, t_pos, t_blocks, log_answer = terms
    expected = 0.0
    pw = state.weights()
    for a in range(idx.size):
        total = 0.0
        for r in range(state.n_particles):
            logits = base[r, a] + w[0] * t_pos[r, a] + t_blocks[r, a] @ w[1:]
            q = np.exp(logits - logits.max())
            q /= q.sum()
            total += pw[r] * np.sum(q * np.exp(log_answer[r, a]))
        expected += np.log(total)
    assert score(w, terms, pw) == pytest.approx(expected, rel=1e-10)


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
    # classes are shared across owners (misleading); the desks are not
    assert weights["class"] < 1.0 or weights["position"] > 1.0
    spec, state, obs = learner.spec, learner.state, learner._obs
    idx = np.array([scene.index_of(o) for o in learner.answers])
    terms = loo_score_terms(spec, state, obs, idx)
    learned = np.array(
        [weights["position"], weights["class"], weights["color"], weights["size"], weights["shape"]]
    )
    assert score(learned, terms, state.weights()) > score(np.ones(5), terms, state.weights())
    own = learner.ownership()
    for oid in ("ann-1", "bob-2", "cho-3"):
        assert own[oid].owner == oid.split("-")[0]


def test_weights_stay_put_without_enough_answers():
    scene = misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights="auto"), seed=0)
    learner.tell("ann-0", "ann")
    assert all(v == 1.0 for v in learner.learned_weights.values())
    spec = learner.spec
    new, s = learn_weights(spec, learner.state, learner._obs, np.array([0]))
    assert np.isnan(s) and np.all(new == 1.0)


def test_explicit_block_weights_and_bad_names():
    scene = misleading_class_scene()
    learner = Learner(scene, LearnerConfig(weights={"class": 0.0, "color": 2.0}), seed=0)
    assert learner.learned_weights["class"] == 0.0 and learner.learned_weights["color"] == 2.0
    with pytest.raises(ValueError, match="unknown modality weight"):
        Learner(scene, LearnerConfig(weights={"colour": 1.0}), seed=0)
    with pytest.raises(ValueError, match="auto"):
        LearnerConfig(weights="learned")
