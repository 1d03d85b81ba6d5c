"""The live learner: one update per event, the same learner as a fresh replay of the log.

The reference is :func:`rebuild_learner` with the one-update shortcut turned off, i.e. the
replay through every intermediate state (Learner, pre-classification, then ``tell``/``skip``
for each answer in effect, one model update each).
"""

from __future__ import annotations

import json
import pickle
import sqlite3
from datetime import UTC, datetime, timedelta

import numpy as np
import pytest

import actowl.app.live as live_mod
import actowl.app.store as store_mod
import actowl.engine.update as update_mod
from actowl.app.session import Session
from actowl.app.store import (
    LiveState,
    Store,
    StoreConfig,
    StoreUnavailable,
    rebuild_learner,
    replay_is_path_free,
    valid_log,
)
from actowl.engine.settings import Settings
from actowl.engine.snapshot import OldSnapshot, SnapshotError, dump_learner, dumps, load_learner
from actowl.language.registry import get_backend
from actowl.scenes.scene import SceneError

PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}
SETTINGS = {
    "trust": {},
    "fixed": {"reliability": "fixed"},
    "learn": {"reliability": "learn"},
    "auto-calibrated": {"weights": "auto", "calibration": "deviation", "selector": "hybrid"},
    "soft-elimination": {"sharedness": "soft", "elimination": 3.0},
}
#: A day of a household: answers, a skip, an undo, a relation told, a nudge, a move to another room, an owner
#: change, an object added and one removed, and more answers after each.
SCRIPT = [
    ("answer", "cup-1", "hanako"),
    ("answer", "cup-2", "jiro"),
    ("skip", "book-1"),
    ("answer", "ball-1", "jiro"),
    ("undo",),
    ("answer", "laptop-1", "taro"),
    ("relation", "hanako", "dad", "taro"),
    ("move", "cup-1", 1.2, -0.6, None),
    ("answer", "glasses-1", "taro"),
    ("move", "cup-2", 6.0, 0.0, "kitchen"),
    ("owner", "laptop-1", "hanako"),
    ("add", {"id": "bag-2", "class": "Backpack", "x": 0.9, "y": -2.4, "color": "green"}),
    ("answer", "bag-2", "taro"),
    ("remove", "clock-1"),
    ("answer", "cup-3", "taro"),
    ("answer", "cup-2", "hanako"),
]


def full_replay(store: Store) -> object:
    """The reference: every answer told with its own model update."""
    kept, _ = valid_log(store.base_scene, store.events())
    original = update_mod.path_free
    update_mod.path_free = lambda model: False
    try:
        return rebuild_learner(store.base_scene, store.config, store.seed, kept)
    finally:
        update_mod.path_free = original


def same(a: object, b: object) -> None:
    assert np.array_equal(a.owner_probabilities(), b.owner_probabilities())
    assert a.candidates() == b.candidates()
    assert a.answers == b.answers and a.answer_history == b.answer_history
    assert np.array_equal(a.state.weights(), b.state.weights())
    qa, qb = a.ask(), b.ask()
    assert (qa is None) == (qb is None)
    if qa is not None:
        assert (qa.object_id, qa.utility) == (qb.object_id, qb.utility)


def run_step(session: Session, step: tuple) -> None:
    kind = step[0]
    if kind == "answer":
        session.answer_structured(step[1], step[2])
    elif kind == "skip":
        session.skip(step[1])
    elif kind == "undo":
        assert session.undo() is not None
    elif kind == "move":
        session.move_object(*step[1:])
    elif kind == "owner":
        session.change_owner(step[1], step[2])
    elif kind == "add":
        session.add_object(step[1])
    elif kind == "remove":
        session.remove_object(step[1])
    elif kind == "relation":
        session.store.record_relation(*step[1:])
        session.sync()


@pytest.mark.parametrize("name", sorted(SETTINGS))
def test_the_live_learner_is_a_fresh_replay_after_every_event(tmp_path, example_scene, name):
    db = tmp_path / "h.sqlite"
    config = StoreConfig(settings=Settings(particles=20, **SETTINGS[name]), priors=PRIORS)
    Store.create(db, example_scene, config, seed=4).close()
    store = Store.open(db)
    session = Session(store, get_backend("rules"))
    for step in SCRIPT:
        run_step(session, step)
        same(session.learner, full_replay(store))
    store.close()
    with Store.open(db) as again:  # from the snapshot
        assert again.live().source == "snapshot" and again.live().rebuilds == 0
        same(again.live().learner, full_replay(again))


def test_answers_are_one_tell_and_past_changing_events_one_rebuild(tmp_path, example_scene):
    db = tmp_path / "h.sqlite"
    with Store.create(
        db, example_scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS), seed=1
    ) as st:
        start = st.live().rebuilds
        for oid, owner in (("cup-1", "hanako"), ("cup-2", "jiro"), ("ball-1", "jiro")):
            st.record_answer(oid, text=owner, responder=None, owner=owner, confidence=1.0,
                             effect="tell")  # fmt: skip
        assert st.live().rebuilds == start  # each answer was one tell on a copy
        st.record_skip("book-1")
        assert st.live().rebuilds == start
        before = st.live().learner
        st.record_relation("hanako", "dad", "taro")  # how answers are read, not the learner
        assert st.live().rebuilds == start and st.live().learner is before
        st.move_object("cup-1", 6.0, 0.0, "kitchen")  # the answer about cup-1 goes stale
        assert st.live().rebuilds == start + 1
        st.record_undo()
        assert st.live().rebuilds == start + 2


def test_the_one_update_rebuild_is_the_full_replay(tmp_path, example_scene):
    """Where the settings allow it, the rebuild updates the model once, and that changes
    nothing."""
    db = tmp_path / "h.sqlite"
    Store.create(
        db, example_scene, StoreConfig(settings=Settings(particles=25), priors=PRIORS), seed=2
    ).close()
    store = Store.open(db)
    session = Session(store, get_backend("rules"))
    for step in SCRIPT:
        run_step(session, step)
    kept, _ = valid_log(store.base_scene, store.events())
    fast = rebuild_learner(store.base_scene, store.config, store.seed, kept)
    assert replay_is_path_free(fast)
    same(fast, full_replay(store))
    calls = []
    original = update_mod._update_model

    def counting(work):
        calls.append(1)
        return original(work)

    update_mod._update_model = counting
    try:
        rebuild_learner(store.base_scene, store.config, store.seed, kept)
        quick = len(calls)
        calls.clear()
        full_replay(store)
        slow = len(calls)
    finally:
        update_mod._update_model = original
    told = [a for a in store.answer_states() if a.status == "in-effect" and a.word is not None]
    assert len(told) >= 5
    # construction + one update, against construction + pre-classification + one per answer
    assert (quick, slow) == (2, 2 + len(told))
    store.close()


def test_path_dependent_settings_are_not_shortened(example_scene):
    from actowl.engine.learner import Learner, LearnerConfig

    for settings in ({"weights": "auto"}, {"calibration": "deviation"}, {"reliability": "learn"},
                     {"update": "incremental"}):  # fmt: skip
        learner = Learner(example_scene, LearnerConfig(particles=5, **settings), 0)
        assert not replay_is_path_free(learner)
    assert replay_is_path_free(Learner(example_scene, LearnerConfig(particles=5), 0))


def test_a_snapshot_with_another_key_or_damaged_is_ignored(tmp_path, example_scene):
    db = tmp_path / "h.sqlite"
    with Store.create(
        db, example_scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS), seed=1
    ) as st:
        st.record_answer("cup-1", text="x", responder=None, owner="hanako", confidence=1.0,
                         effect="tell")  # fmt: skip
    raw = sqlite3.connect(db)
    raw.execute("UPDATE snapshot SET key = 'from-other-code'")
    raw.commit()
    with Store.open(db) as st:
        assert st.live().source == "rebuilt"
        same(st.live().learner, full_replay(st))
        assert st.save_snapshot()
    with Store.open(db) as st:
        assert st.live().source == "snapshot"
    raw.execute("UPDATE snapshot SET data = ?", (b"\x80\x05junk",))
    raw.commit()
    with Store.open(db) as st:
        assert st.live().source == "rebuilt"  # the digest no longer matches
    raw.close()


def test_the_snapshot_loader_accepts_nothing_but_a_learner(tmp_path, example_scene):
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (exec, (f"open({str(marker)!r}, 'w').write('x')",))

    with pytest.raises(OldSnapshot):  # a pickle is never read
        load_learner(pickle.dumps(Evil()))
    assert not marker.exists()
    with pytest.raises(SnapshotError, match="not a learner"):
        load_learner(dumps({"a": np.zeros(3)}))
    with pytest.raises(SnapshotError):
        load_learner(b"not a snapshot")
    from actowl.engine.learner import Learner, LearnerConfig

    learner = Learner(example_scene, LearnerConfig(particles=5), 0)
    back = load_learner(dump_learner(learner))
    assert np.array_equal(back.owner_probabilities(), learner.owner_probabilities())


def test_a_snapshot_that_does_not_match_the_log_is_rebuilt(tmp_path, example_scene):
    """An age limit makes the answers in effect depend on the clock: a snapshot taken while
    an answer was in effect is not used once it has aged."""
    db = tmp_path / "h.sqlite"
    cfg = StoreConfig(settings=Settings(particles=20), priors=PRIORS, max_age_days=10)
    now = datetime.now(UTC)
    with Store.create(db, example_scene, cfg, seed=1) as st:
        st.record_answer("cup-1", text="x", responder=None, owner="hanako", confidence=1.0,
                         effect="tell", seen_at=now - timedelta(days=1))  # fmt: skip
        assert st.save_snapshot()  # taken now: the answer is in effect
        assert st.read_snapshot()[2] == '[[1, "in-effect"]]'
    with Store.open(db) as st:
        assert st.live(now).source == "snapshot"
    with Store.open(db) as st:
        live = st.live(now + timedelta(days=30))
        assert live.source == "rebuilt" and live.learner.answers == {}


def test_a_write_is_applied_and_committed_or_neither(tmp_path, example_scene, monkeypatch):
    db = tmp_path / "h.sqlite"
    st = Store.create(
        db, example_scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS), seed=1
    )
    st.record_answer("cup-1", text="x", responder=None, owner="hanako", confidence=1.0,
                     effect="tell")  # fmt: skip
    before = st.live()

    def broken(*args, **kwargs):
        raise RuntimeError("the learner failed")

    monkeypatch.setattr(live_mod, "rebuild_learner", broken)
    with pytest.raises(RuntimeError):
        st.move_object("cup-2", 6.0, 0.0, "kitchen")
    monkeypatch.undo()
    assert st.last_seq() == 1 and st.live() is before
    st._db.execute("PRAGMA query_only = ON")  # the disk refuses the commit
    with pytest.raises(StoreUnavailable, match="read-only"):
        st.record_answer("cup-2", text="x", responder=None, owner="jiro", confidence=1.0,
                         effect="tell")  # fmt: skip
    st._db.execute("PRAGMA query_only = OFF")
    assert st.last_seq() == 1 and st.live() is before
    with pytest.raises(SceneError, match="off the map"):
        st.move_object("cup-1", 500.0, 0.0)
    assert st.last_seq() == 1 and st.live() is before
    st.close()


def test_another_process_appending_is_applied_on_the_next_read(tmp_path, example_scene):
    db = tmp_path / "h.sqlite"
    Store.create(
        db, example_scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS), seed=1
    ).close()
    a, b = Store.open(db), Store.open(db)
    sa = Session(a, get_backend("rules"))
    b.record_answer("cup-1", text="x", responder=None, owner="hanako", confidence=1.0,
                    effect="tell")  # fmt: skip
    assert sa.sync() and sa.learner.answers == {"cup-1": "hanako"}
    sa.answer_structured("cup-2", "jiro")
    assert [e.seq for e in b.live().events] == [1, 2]
    same(sa.learner, b.live().learner)
    a.close()
    b.close()


def test_live_state_is_never_changed_in_place(tmp_path, example_scene):
    db = tmp_path / "h.sqlite"
    with Store.create(
        db, example_scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS), seed=1
    ) as st:
        first = st.live()
        probs = first.learner.owner_probabilities().copy()
        st.record_answer("cup-1", text="x", responder=None, owner="hanako", confidence=1.0,
                         effect="tell")  # fmt: skip
        assert isinstance(first, LiveState) and first.learner.answers == {}
        assert np.array_equal(first.learner.owner_probabilities(), probs)
        assert st.live().learner is not first.learner


def test_idempotency_key_stores_an_answer_once_across_a_restart(tmp_path, example_scene):
    db = tmp_path / "h.sqlite"
    Store.create(
        db, example_scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS), seed=1
    ).close()
    with Store.open(db) as st:
        s = Session(st, get_backend("rules"))
        first = s.answer("cup-1", "it's mine", "hanako", idempotency_key="k-1")
        again = s.answer("cup-1", "it's mine", "hanako", idempotency_key="k-1")
        assert (first.replayed, again.replayed) == (False, True)
        assert again.event.seq == first.event.seq and again.owner == "hanako"
    with Store.open(db) as st:
        s = Session(st, get_backend("rules"))
        third = s.answer("cup-1", "it's mine", "hanako", idempotency_key="k-1")
        assert third.replayed and st.last_seq() == 1
        from actowl.app.store import IdempotencyConflict

        with pytest.raises(IdempotencyConflict):
            s.answer("cup-1", "it's Taro's", "hanako", idempotency_key="k-1")
        rows = st._db.execute("SELECT key, seq, reply FROM idempotency").fetchall()
        assert [(k, q) for k, q, _ in rows] == [("k-1", 1)]
        assert json.loads(rows[0][2])["owner"] == "hanako"


@pytest.mark.parametrize("name", sorted(SETTINGS))
def test_a_batch_of_answers_is_one_update_live_and_in_every_replay(tmp_path, example_scene, name):
    db = tmp_path / "h.sqlite"
    config = StoreConfig(settings=Settings(particles=20, **SETTINGS[name]), priors=PRIORS)
    Store.create(db, example_scene, config, seed=4).close()
    store = Store.open(db)
    store.record_answer("cup-1", text="x", responder=None, owner="hanako", confidence=1.0,
                        effect="tell")  # fmt: skip
    items = [
        store_mod.answer_event(oid, text="x", responder=None, owner=who, confidence=1.0,
                               effect="tell", idempotency=(key, oid + who, lambda e: {}))
        for oid, who, key in (("cup-2", "jiro", "a"), ("ball-1", "jiro", "b"),
                              ("laptop-1", "taro", "c"), ("ball-1", "jiro", "b"))
    ]  # fmt: skip
    items.insert(2, store_mod.answer_event("nope", text="x", responder=None, owner="taro",
                                           confidence=1.0, effect="tell"))  # fmt: skip
    updates = []
    original = update_mod._update_model

    def counted(work):
        updates.append(1)
        return original(work)

    update_mod._update_model = counted
    try:
        results = store.append_many(items)
    finally:
        update_mod._update_model = original
    events = [r for r in results if isinstance(r, store_mod.Event)]
    assert isinstance(results[2], SceneError)  # refused alone; the others are committed
    assert [e.seq for e in events] == [2, 3, 4, 3]  # the key given twice: one event
    assert [e.data.get("batch") for e in store.events()] == [None, 2, 2, 2]
    assert len(updates) == 1  # one model update for the three answers
    same(store.live().learner, full_replay(store))
    store.record_answer("cup-3", text="x", responder=None, owner="taro", confidence=1.0,
                        effect="tell")  # fmt: skip
    assert "batch" not in store.events()[-1].data  # one answer alone: no batch
    same(store.live().learner, full_replay(store))
    store.move_object("cup-1", 6.0, 0.0, "kitchen")  # a rebuild from the log, batch and all
    same(store.live().learner, full_replay(store))
    store.close()
    with Store.open(db) as again:
        same(again.live().learner, full_replay(again))
        exported = again.export()
    assert [e.get("batch") for e in exported["events"][:4]] == [None, 2, 2, 2]
    with Store.import_data(tmp_path / "copy.sqlite", exported) as copy:
        same(copy.live().learner, full_replay(copy))


def test_an_import_with_a_bad_batch_mark_is_refused(tmp_path, example_scene):
    with Store.create(tmp_path / "h.sqlite", example_scene, StoreConfig(priors=PRIORS)) as st:
        st.record_answer("cup-1", text="x", responder=None, owner="hanako", confidence=1.0,
                         effect="tell")  # fmt: skip
        data = st.export()
    for bad in (0, 5, "1", True, 1.0):
        data["events"][0]["batch"] = bad
        with pytest.raises(store_mod.StoreError, match="batch"):
            Store.import_data(tmp_path / f"bad-{bad!r}.sqlite", data)


def test_answers_at_the_same_time_are_committed_in_batches_once_each(tmp_path, example_scene):
    """Threads answering together: every answer stored once (retries with the same key
    included), some in batches, and the live learner is the replay of the log."""
    import threading

    db = tmp_path / "h.sqlite"
    config = StoreConfig(settings=Settings(particles=20, **SETTINGS["auto-calibrated"]),
                         priors=PRIORS)  # fmt: skip
    Store.create(db, example_scene, config, seed=2).close()
    store = Store.open(db)
    session = Session(store, get_backend("rules"))
    ids = [o.id for o in example_scene.objects]
    owners = list(example_scene.owners)
    outcomes = []

    def client(j: int) -> None:
        for n in range(4):
            oid, who = ids[(j * 4 + n) % len(ids)], owners[(j + n) % len(owners)]
            for _ in range(2):  # a retry with the same key
                outcomes.append(session.answer_structured(oid, who, idempotency_key=f"{j}-{n}"))

    threads = [threading.Thread(target=client, args=(j,)) for j in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    answers = [e for e in store.events() if e.kind == "answer"]
    assert len(answers) == 32 and len(outcomes) == 64
    assert sum(o.replayed for o in outcomes) == 32
    assert any("batch" in e.data for e in answers)  # some were committed together
    same(session.learner, full_replay(store))
    store.close()
