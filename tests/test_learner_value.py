"""The learner's state as a value: update(seed, model, state, event) -> (state, info).

A state is never changed by an update, by a copy of the learner that holds it, or by the
questions asked of it; folding a log gives, byte for byte, the learner that was told the
same answers one by one; the learned weights live in the state; ``tell`` returns the
filter's step diagnostics.
"""

from __future__ import annotations

import copy
from dataclasses import fields, replace

import numpy as np
import pytest

from actowl.core import filter as pf
from actowl.engine import update as up
from actowl.engine.learner import Learner
from actowl.engine.settings import Settings
from actowl.engine.snapshot import dumps
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SceneError, load_scene

HOUSE = load_scene(bundled_scene_path("exp2-small-house"))
TRUTH = HOUSE.ground_truth()
PRIORS = {"Cup": 0.9, "Book": 0.8, "Clock": 0.1, "Plant": 0.1}

#: Settings that take every path of an update: rebuilds, incremental absorbs and weight
#: moves (retargeted beyond MOVE_REBUILD_MAX_OBJECTS), EM of reliabilities, calibration.
SETTINGS = {
    "paper": Settings(particles=12),
    "auto-weights": Settings(particles=12, weights="auto"),
    "incremental": Settings(particles=12, weights="auto", update="incremental"),
    "learn": Settings(particles=12, reliability="learn", calibration="deviation"),
    "rejuvenation": Settings(particles=8, rejuvenation=1, selector="lookahead"),
}


def answers(k: int) -> list[tuple[str, str]]:
    return [(oid, TRUTH[oid]) for oid in HOUSE.object_ids[:k]]


def value_bytes(state: up.LearnerState) -> bytes:
    """Every number of a state, as the snapshot format writes it (arrays and JSON)."""
    return dumps(state)


def test_an_update_leaves_the_state_it_was_given_as_it_was():
    learner = Learner(HOUSE, SETTINGS["incremental"], seed=3)
    learner.preclassify(PRIORS)
    before = learner.value
    frozen = value_bytes(before)
    for oid, owner in answers(6):
        up.update(learner.seed, learner.model, before, up.Told(oid, owner))
    up.update(
        learner.seed, learner.model, before, up.Batch(tuple(up.Told(o, w) for o, w in answers(4)))
    )
    assert value_bytes(before) == frozen


def test_a_state_is_read_only():
    learner = Learner(HOUSE, SETTINGS["auto-weights"], seed=0)
    for oid, owner in answers(5):
        learner.tell(oid, owner)
    value = learner.value
    for part in (value.particles, value.obs, value.record):
        for f in fields(part):
            a = getattr(part, f.name)
            if isinstance(a, np.ndarray):
                assert not a.flags.writeable, f.name
    with pytest.raises(ValueError, match="read-only"):
        learner.state.log_w[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        learner.state.n_lw[...] += 1.0
    with pytest.raises(ValueError, match="read-only"):
        learner._model_probabilities()[0, 0] = 1.0  # the read-out cache copies share


@pytest.mark.parametrize("name", sorted(SETTINGS))
def test_a_copy_taught_and_asked_never_changes_the_original(name):
    """Including the read-out caches and the predictive's work memory (which a shallow copy
    once shared and wrote in place)."""
    learner = Learner(HOUSE, SETTINGS[name], seed=1)
    learner.preclassify(PRIORS)
    for oid, owner in answers(3):
        learner.tell(oid, owner)
    learner.ask()
    learner.owner_probabilities()
    learner.contradictions()
    frozen = value_bytes(learner.value)
    probs = learner.owner_probabilities()
    question = learner.ask()
    other = copy.copy(learner)
    assert other.value is learner.value  # shared by reference: a value
    other.ask()
    for oid, owner in answers(7)[3:]:
        other.tell(oid, owner)
        other.ask()
    other.owner_probabilities()
    assert value_bytes(learner.value) == frozen
    assert np.array_equal(learner.owner_probabilities(), probs)
    again = learner.ask()
    assert (again.object_id, again.utility, again.utilities) == (
        question.object_id,
        question.utility,
        question.utilities,
    )


def test_a_copy_has_work_memory_of_its_own(monkeypatch):
    from actowl.engine import learner as learner_module

    monkeypatch.setattr(learner_module, "KEEP_PREDICTIVE", 1)  # keep it at any size
    learner = Learner(HOUSE, Settings(particles=10), seed=0)
    learner.ask()
    kept = learner._predictive_memory
    assert kept is not None
    other = copy.copy(learner)
    assert other._predictive_memory is None
    other.ask()
    assert other._predictive_memory is not None and other._predictive_memory is not kept
    assert learner._predictive_memory is kept


@pytest.mark.parametrize("name", sorted(SETTINGS))
def test_fold_over_a_log_equals_sequential_tells(name):
    settings = SETTINGS[name]
    told = Learner(HOUSE, settings, seed=5)
    told.preclassify(PRIORS)
    plan = answers(8)
    told.skip(plan[2][0])
    for oid, owner in plan[:5]:
        told.tell(oid, owner, responder="taro" if oid.startswith("c") else None)
    told.tell(plan[0][0], "shared", replace_old=True)
    told.forget(plan[1][0])
    told.observe_use(plan[6][0], "hanako")
    base = Learner(HOUSE, settings, seed=5)
    log = [
        up.preclassified(base.model, PRIORS),
        up.Skipped(plan[2][0]),
        *(up.Told(o, w, "taro" if o.startswith("c") else None) for o, w in plan[:5]),
        up.Told(plan[0][0], "shared", replace_old=True),
        up.Forgotten(plan[1][0]),
        up.Seen(plan[6][0], "hanako"),
    ]
    folded = base.folded(log)
    assert value_bytes(folded.value) == value_bytes(told.value)
    assert value_bytes(base.value) == value_bytes(Learner(HOUSE, settings, seed=5).value)
    assert np.array_equal(folded.owner_probabilities(), told.owner_probabilities())
    qa, qb = folded.ask(), told.ask()
    assert (qa.object_id, qa.utility) == (qb.object_id, qb.utility)


def test_a_path_free_fold_updates_once_and_gives_the_same_state(monkeypatch):
    model = Learner(HOUSE, SETTINGS["paper"], seed=2)
    assert up.path_free(model.model)
    log = [up.Told(o, w) for o, w in answers(6)]
    calls = []
    inner = up._update_model

    def counted(work):
        calls.append(1)
        return inner(work)

    monkeypatch.setattr(up, "_update_model", counted)
    once = model.folded(log)
    assert len(calls) == 1
    monkeypatch.setattr(up, "path_free", lambda m: False)
    each = model.folded(log)
    assert len(calls) == 1 + len(log)
    assert value_bytes(once.value) == value_bytes(each.value)


def test_a_batch_is_one_update():
    learner = Learner(HOUSE, SETTINGS["auto-weights"], seed=0)
    events = tuple(up.Told(o, w) for o, w in answers(4))
    state, info = up.update(learner.seed, learner.model, learner.value, up.Batch(events))
    assert info.path == "rebuild" and info.steps == len(HOUSE.objects)
    assert state.record.n_answers == 4


def test_a_refused_event_changes_nothing():
    learner = Learner(HOUSE, SETTINGS["paper"], seed=0)
    learner.tell(*answers(1)[0])
    value, info = learner.value, learner.last_update
    with pytest.raises(SceneError):
        learner.tell("no-such-object", "taro")
    with pytest.raises(SceneError):
        learner.tell(HOUSE.object_ids[1], "nobody")
    with pytest.raises(SceneError):
        learner.update(up.Batch((up.Told(HOUSE.object_ids[2], "taro"), up.Told("nope", "taro"))))
    assert learner.value is value and learner.last_update is info


def test_learned_weights_live_in_the_state_not_the_model():
    learner = Learner(HOUSE, SETTINGS["auto-weights"], seed=0)
    fixed = learner.model.spec
    start = np.concatenate([[fixed.w_position], fixed.block_weights])
    for oid, owner in answers(10):
        learner.tell(oid, owner)
    assert learner.value.weights is not None  # they moved
    assert learner.model.spec is fixed  # the fixed model is never replaced
    assert np.array_equal(np.concatenate([[fixed.w_position], fixed.block_weights]), start)
    spec = learner.spec
    assert spec.w_position == spec.w_phi == learner.value.weights[0]
    assert np.array_equal(spec.block_weights, learner.value.weights[1:])
    assert learner.learned_weights["position"] == learner.value.weights[0]
    # another learner on the same model starts from the starting weights again
    fresh = Learner.of_state(learner.model, 0, up.initial(0, learner.model)[0])
    assert fresh.spec is fixed


def test_tell_returns_the_filters_step_diagnostics():
    learner = Learner(HOUSE, Settings(particles=12), seed=0)
    oid, owner = answers(1)[0]
    info = learner.tell(oid, owner)
    assert learner.last_update is info and info.path == "rebuild"
    N, R = len(HOUSE.objects), 12
    assert info.steps == N and info.ess.shape == info.resampled.shape == (N,)
    assert np.all((info.ess >= 1.0 - 1e-9) & (info.ess <= R + 1e-9))
    # the same numbers the filter's own run gives for this record
    obs = learner.observations()
    rng = up.generator(0, up.Stream.REBUILD, 1, 0)
    _, steps = pf.run(rng, learner.spec, obs, learner.record.order(N), R)
    assert info.ess.tolist() == [s.ess for s in steps]
    assert info.resampled.tolist() == [s.resampled for s in steps]
    assert info.log_evidence.tolist() == pytest.approx([s.log_evidence for s in steps])
    assert info.n_resampled == sum(s.resampled for s in steps)
    assert learner.skip(HOUSE.object_ids[1]) is None and learner.last_update.path == "none"


def test_an_absorbed_answer_reports_its_step():
    learner = Learner(HOUSE, Settings(particles=12, update="incremental"), seed=0)
    info = learner.tell(*answers(1)[0])
    assert info.path == "absorb" and info.steps == 1
    assert 1.0 <= info.ess[0] <= 12.0


def test_a_move_beyond_the_limit_reports_the_retarget(monkeypatch):
    monkeypatch.setattr(up, "MOVE_REBUILD_MAX_OBJECTS", 1)
    learner = Learner(HOUSE, SETTINGS["incremental"], seed=1)
    moved = []
    for oid, owner in answers(12):
        info = learner.tell(oid, owner)
        if info.weights_moved:
            moved.append(info)
    assert moved, "no answer moved the weights"
    assert all(i.path == "absorb" and i.steps == 2 for i in moved)


def test_the_shell_keeps_the_public_interface():
    learner = Learner(HOUSE, Settings(particles=8), seed=0)
    assert learner.config is learner.settings is learner.model.settings
    assert learner.scene is HOUSE and learner.seed == 0
    assert learner.record is learner.value.record and learner.state is learner.value.particles
    q = learner.ask()
    learner.tell(q.object_id, TRUTH[q.object_id])
    assert learner.answers == {q.object_id: TRUTH[q.object_id]}
    assert set(learner.ownership()) == set(HOUSE.object_ids)
    with pytest.raises(AttributeError):
        learner.spec = replace(learner.spec, w_position=0.0)  # the spec is the state's
