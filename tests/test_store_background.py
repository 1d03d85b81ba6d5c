"""Edits that rewrite the past, rebuilt in the background: answers go on meanwhile.

A store opened with ``background=True`` (``actowl serve``) commits such an edit at once and
serves a provisional state (a stand-in learner) while the rebuild from the log runs in a
worker thread; answers committed meanwhile are committed at once, as one batch queued
behind the rebuild. When the rebuild is swapped in, the live learner is the replay of the
whole log, bit for bit. A rebuild another process claimed is waited for and its snapshot
adopted, not made again. Another process's lock is waited for briefly, then 503 with
``Retry-After``.

The full rebuilds are held at a gate (the tests open it), so that the answers arrive while
the rebuild is under way; on the code before this, the edit itself waited at the gate with
the store's write lock held, and the helper :func:`returns` reports that as a failure.
"""

from __future__ import annotations

import json
import os
import sqlite3
import subprocess
import sys
import threading
from collections.abc import Callable
from datetime import UTC, datetime, timedelta
from typing import Any

import httpx
import pytest

import actowl.app.live as live_mod
from actowl.app.rebuild import open_background
from actowl.app.replay import ownership_json
from actowl.app.server import create_app, running
from actowl.app.session import Session
from actowl.app.store import (
    Append,
    Store,
    StoreConfig,
    StoreError,
    StoreUnavailable,
    answer_event,
    check_batches,
    rebuild_learner,
    valid_log,
)
from actowl.engine.settings import Settings
from actowl.language.registry import get_backend
from test_store_live import same  # the learners agree in every read-out

PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}
#: Path-dependent settings (the rebuild replays every answer): those of ``recommended``.
SETTINGS = Settings(particles=20, weights="auto", calibration="deviation", selector="hybrid",
                    elimination=3.0)  # fmt: skip
FIRST = [("cup-1", "hanako"), ("cup-2", "jiro"), ("ball-1", "jiro"), ("laptop-1", "taro"),
         ("glasses-1", "taro"), ("book-1", "hanako")]  # fmt: skip
EDITS: dict[str, Callable[[Store], Any]] = {
    "move": lambda st: st.move_object("cup-1", 6.0, 0.0, "kitchen"),
    "undo": lambda st: st.record_undo(),
    "owner": lambda st: st.change_owner("cup-2", "taro"),
    "add": lambda st: st.add_object(
        {"id": "bag-2", "class": "Backpack", "x": 0.9, "y": -2.4, "color": "green"}
    ),
    "remove": lambda st: st.remove_object("clock-1"),
}
#: The meta key of a rebuild claim (:data:`actowl.app.store.REBUILD_CLAIM`).
REBUILD_CLAIM = "rebuilding"
#: How long a helper waits for what must not wait (a liveness bound, not a speed target).
BOUND = 60.0


class Gate:
    """Holds every full rebuild from the log (``rebuild_learner`` without ``approximate``)
    made in a thread named in ``threads`` (default: any thread), until :meth:`open`."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch, threads: tuple[str, ...] = ()):
        self.opened = threading.Event()
        self.reached = threading.Event()
        self.calls = 0
        original = live_mod.rebuild_learner

        def gated(*args: Any, **kwargs: Any) -> Any:
            mine = not threads or threading.current_thread().name in threads
            if mine and not kwargs.get("approximate"):
                self.calls += 1
                self.reached.set()
                assert self.opened.wait(BOUND), "the gate was never opened"
            return original(*args, **kwargs)

        monkeypatch.setattr(live_mod, "rebuild_learner", gated)

    def open(self) -> None:
        self.opened.set()


def returns(func: Callable[[], Any], name: str = "writer") -> Any:
    """``func()`` in a thread of its own; fails when it does not return within
    :data:`BOUND` (it waits behind the held rebuild)."""
    out: dict[str, Any] = {}

    def run() -> None:
        try:
            out["value"] = func()
        except BaseException as exc:  # handed to the test
            out["error"] = exc

    thread = threading.Thread(target=run, name=name, daemon=True)
    thread.start()
    thread.join(BOUND)
    assert not thread.is_alive(), "it waited for the rebuild"
    if "error" in out:
        raise out["error"]
    return out["value"]


def full_replay(store: Store, now: datetime | None = None) -> Any:
    """The reference: a fresh learner told every answer in effect, one update each (the
    answers of a batch with one)."""
    kept, _ = valid_log(store.base_scene, store.events())
    return rebuild_learner(store.base_scene, store.config, store.seed, kept, now=now)


def answer(store: Store, object_id: str, owner: str) -> Any:
    return store.record_answer(object_id, text=owner, responder=None, owner=owner,
                               confidence=1.0, effect="tell")  # fmt: skip


def item(object_id: str, owner: str) -> Append:
    return answer_event(object_id, text=owner, responder=None, owner=owner, confidence=1.0,
                        effect="tell")  # fmt: skip


@pytest.fixture
def db(tmp_path, example_scene):
    path = tmp_path / "h.sqlite"
    with Store.create(path, example_scene, StoreConfig(settings=SETTINGS, priors=PRIORS),
                      seed=3) as st:  # fmt: skip
        for oid, owner in FIRST:
            answer(st, oid, owner)
    return path


@pytest.mark.parametrize("edit", sorted(EDITS))
def test_answers_are_committed_while_the_edit_is_rebuilt(db, monkeypatch, edit):
    gate = Gate(monkeypatch)
    store = open_background(db)
    try:
        event = returns(lambda: EDITS[edit](store))
        assert gate.reached.wait(BOUND)  # the rebuild is under way, held at the gate
        live = store.live()
        assert live.pending == event.seq  # served provisionally: the stand-in learner
        scene = live.scene
        assert live.learner.scene.object_ids == scene.object_ids  # of the scene after the edit
        stand_in = rebuild_learner(store.base_scene, store.config, store.seed, list(live.kept),
                                   approximate=True)  # fmt: skip
        same(live.learner, stand_in)
        # answers meanwhile: one, two together, a skip, one more; none waits
        a1 = returns(lambda: answer(store, "cup-3", "taro"))
        a2, a3 = returns(lambda: store.append_many([item("ball-1", "hanako"),
                                                    item("cup-2", "jiro")]))  # fmt: skip
        skip = returns(lambda: store.record_skip("book-1"))
        a4 = returns(lambda: answer(store, "laptop-1", "taro"))
        assert store.live().pending == event.seq
        marks = [(e.data.get("batch"), e.data.get("queued")) for e in (a1, a2, a3, a4)]
        # the answers queued behind the rebuild are one batch until another event ends it
        assert marks == [(a1.seq, True), (a1.seq, True), (a1.seq, True), (a4.seq, True)]
        assert "batch" not in skip.data
        gate.open()
        assert store.settle(BOUND)
        assert store.live().pending is None
        same(store.live().learner, full_replay(store))
        after = answer(store, "glasses-1", "jiro")  # the rebuild is in: alone again
        assert "batch" not in after.data and store.live().pending is None
        same(store.live().learner, full_replay(store))
        data = store.export()
    finally:
        store.close()
    with Store.open(db) as again:  # from the snapshot the worker saved, and the events after
        same(again.live().learner, full_replay(again))
    imported = Store.import_data(db.parent / "copy.sqlite", data)  # the marks pass the import
    with imported:
        same(imported.live().learner, full_replay(imported))


def test_the_served_state_is_marked_and_made_whole_over_http(db, monkeypatch):
    gate = Gate(monkeypatch)
    app = create_app(db)
    store = app.state.store
    try:
        with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=BOUND) as http:
            moved = {"x": 6.0, "y": 0.0, "area": "kitchen"}
            r = returns(lambda: http.patch("/api/objects/cup-1", json=moved))
            assert r.status_code == 200 and r.json()["rebuilding"] is True
            assert r.json()["stale"]["status"] == "moved"
            replies = [returns(lambda o=o: http.post("/api/answer", json={"object": o,
                                                                          "answer": "taro"}))
                       for o in ("cup-3", "cup-1", "laptop-1")]  # fmt: skip
            for reply in replies:
                body = reply.json()
                assert reply.status_code == 200 and body["rebuilding"] is True
                assert body["question"]["rebuilding"] is True and body["effect"] == "tell"
            assert [reply.json()["seq"] for reply in replies] == [8, 9, 10]
            assert http.get("/api/ownership").json()["rebuilding"] is True
            gate.open()
            assert store.settle(BOUND)
            own = http.get("/api/ownership").json()  # no write needed to serve the new state
            assert own["rebuilding"] is False and http.get("/api/question").json()[
                "rebuilding"] is False  # fmt: skip
            keys = ("id", "owner", "confidence", "probabilities", "conformal_set")  # + map fields
            assert [{k: o[k] for k in keys} for o in own["objects"]] == ownership_json(
                full_replay(store)
            )["objects"]
    finally:
        store.close()


def test_a_rebuild_claimed_by_another_process_is_adopted_not_made_again(db, monkeypatch):
    gate = Gate(monkeypatch, threads=("editor",))  # only the other "process" is held
    served = open_background(db)
    editor = Store.open(db)  # as actowl edit: it rebuilds after its commit, claiming it
    hold = threading.Event()  # the served store looks for a snapshot only once the editor
    adopted = served._worker._adopted  # has closed, as when its poll comes late

    def late(live: Any) -> Any:
        assert hold.wait(BOUND)
        return adopted(live)

    monkeypatch.setattr(served._worker, "_adopted", late)

    def edit() -> None:  # as actowl edit: the edit, then a look at the log, then close
        EDITS["move"](editor)
        editor.live()  # it reads the answers the served store queued meanwhile
        editor.close()  # and must not save a snapshot in the middle of their batch

    try:
        served.live()
        thread = threading.Thread(target=edit, name="editor")
        thread.start()
        assert gate.reached.wait(BOUND)  # committed, claimed, and rebuilding
        claim = served.rebuild_claim()
        assert claim is not None and claim["pid"] == os.getpid()
        live = served.live()  # the served store notices the edit in the file
        assert live.pending == claim["seq"]
        a1 = returns(lambda: answer(served, "cup-3", "taro"))
        a2 = returns(lambda: answer(served, "cup-1", "hanako"))
        assert a1.data["queued"] and a2.data["batch"] == a1.seq
        gate.open()
        thread.join(BOUND)
        assert not thread.is_alive()
        hold.set()
        assert served.settle(BOUND)
        assert served._worker.built == 0 and served._worker.adopted == 1
        assert served.rebuild_claim() is None  # dropped with the editor's snapshot
        same(served.live().learner, full_replay(served))
    finally:
        editor.close()
        served.close()


def test_the_claim_of_a_process_that_is_gone_is_not_waited_for(db, monkeypatch):
    editor = Store.open(db)
    monkeypatch.setattr(editor, "_rebuild_now", lambda live, now: None)  # killed after commit
    event = EDITS["undo"](editor)
    editor.close()
    gone = subprocess.Popen(["true"])
    gone.wait()
    raw = sqlite3.connect(db)
    claim = json.loads(raw.execute("SELECT value FROM meta WHERE key = ?",
                                   (REBUILD_CLAIM,)).fetchone()[0])  # fmt: skip
    assert claim["seq"] == event.seq
    with raw:
        raw.execute("UPDATE meta SET value = ? WHERE key = ?",
                    (json.dumps({**claim, "pid": gone.pid}), REBUILD_CLAIM))  # fmt: skip
    raw.close()
    served = open_background(db)
    try:
        assert served.live().pending == event.seq
        assert served.settle(BOUND)
        assert served._worker.built == 1 and served._worker.adopted == 0
        same(served.live().learner, full_replay(served))
    finally:
        served.close()


def test_a_reader_that_saw_part_of_a_queued_batch_does_not_split_it(db, monkeypatch):
    """Another process reads the log while answers are queued behind a rebuild: it must not
    tell the rest of that batch as an update of its own (a replay tells it with one)."""
    gate = Gate(monkeypatch, threads=("actowl-rebuild",))
    served = open_background(db)
    try:
        returns(lambda: EDITS["move"](served))
        answer(served, "cup-3", "taro")
        reader = Store.open(db)  # a second process: it rebuilds the log as it is
        try:
            same(reader.live().learner, full_replay(reader))
            more = answer(served, "laptop-1", "hanako")  # the same queued batch
            assert more.data["queued"]
            same(reader.live().learner, full_replay(reader))
        finally:
            reader.close()
        gate.open()
        assert served.settle(BOUND)
        same(served.live().learner, full_replay(served))
    finally:
        gate.open()
        served.close()


def test_answers_that_age_are_rebuilt_in_the_background(tmp_path, example_scene, monkeypatch):
    path = tmp_path / "aged.sqlite"
    config = StoreConfig(settings=SETTINGS, priors=PRIORS, max_age_days=10)
    start = datetime.now(UTC)
    with Store.create(path, example_scene, config, seed=2) as st:
        for n, (oid, owner) in enumerate(FIRST):  # seen 5, 4, ..., 0 days ago
            st.record_answer(oid, text=owner, responder=None, owner=owner, confidence=1.0,
                             effect="tell", seen_at=start - timedelta(days=5 - n))  # fmt: skip
    gate = Gate(monkeypatch)
    store = open_background(path)
    try:
        assert store.live().pending is None  # from the snapshot: nothing aged yet
        later = start + timedelta(days=7, hours=12)  # the first three answers aged
        monkeypatch.setattr(store, "_clock", lambda: later)
        live = store.live(later)
        assert live.pending == live.seq and len(live.learner.answers) == 3
        returns(lambda: store.record_answer("cup-3", text="taro", responder=None,
                                            owner="taro", confidence=1.0, effect="tell",
                                            seen_at=later))  # fmt: skip
        gate.open()
        assert store.settle(BOUND)
        whole = store.live(later)
        assert whole.pending is None
        same(whole.learner, full_replay(store, later))
    finally:
        store.close()


def test_closing_during_a_rebuild_saves_no_stand_in(db, monkeypatch):
    gate = Gate(monkeypatch, threads=("actowl-rebuild",))
    store = open_background(db)
    try:
        returns(lambda: EDITS["owner"](store))
        answer(store, "cup-3", "taro")
        before = store.read_snapshot_seq()
    finally:
        store.close()
        gate.open()
    with Store.open(db) as again:
        assert again.read_snapshot_seq() == before  # the provisional state was not saved
        same(again.live().learner, full_replay(again))


def test_a_busy_store_answers_503_with_retry_after_at_once(db):
    app = create_app(db)
    store = app.state.store
    lock = sqlite3.connect(db, isolation_level=None)
    try:
        with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=10) as http:
            lock.execute("BEGIN IMMEDIATE")  # another process holds the write lock
            replies: list[Any] = []

            def post(object_id: str) -> None:
                replies.append(http.post("/api/answer", json={"object": object_id,
                                                               "answer": "taro"}))  # fmt: skip

            threads = [
                threading.Thread(target=post, args=(o,))
                for o in ("cup-1", "cup-2", "cup-3", "ball-1")
            ]
            for t in threads:
                t.start()
            for t in threads:
                t.join(BOUND)
            assert [r.status_code for r in replies] == [503] * 4  # never the client's timeout
            assert all(r.headers["Retry-After"] == "1" for r in replies)
            assert "in use by another process" in replies[0].json()["error"]
            lock.execute("ROLLBACK")
            r = http.post("/api/answer", json={"object": "cup-1", "answer": "taro"})
            assert r.status_code == 200
            schema = http.get("/openapi.json").json()  # declared for every operation
            for path, operations in schema["paths"].items():
                for method, operation in operations.items():
                    busy = operation["responses"]["503"]
                    assert "Retry-After" in busy["headers"], (method, path)
    finally:
        lock.close()
        store.close()


def test_check_batches_takes_queued_batches_and_refuses_forged_ones(db):
    from actowl.app.events import Event

    def ev(seq: int, time: str = "t", **data: Any) -> Event:
        return Event(seq, "answer", "cup-1", {"owner": "taro", **data}, time, time)

    check_batches([ev(1, batch=1, queued=True)])  # one answer: allowed when queued
    check_batches([ev(1, "a", batch=1, queued=True), ev(2, "b", batch=1, queued=True), ev(3)])
    for events in (
        [ev(1, batch=1, queued=True), ev(3, batch=1, queued=True)],  # not next in the log
        [ev(1, batch=1, queued=True), ev(2, batch=1)],  # a member not queued
        [ev(1, batch=1), ev(2, batch=1, queued=True)],  # a normal batch with a queued member
        [ev(2, batch=1, queued=True)],  # the mark is not the first's seq
        [ev(1, queued=True)],  # queued without a batch
        [ev(1, batch=1, queued=False)],
    ):
        with pytest.raises(StoreError):
            check_batches(events)


def test_a_session_serves_the_rebuilt_state_without_a_write(db, monkeypatch):
    gate = Gate(monkeypatch)
    store = open_background(db)
    session = Session(store, get_backend("rules"))
    try:
        returns(lambda: session.move_object("cup-1", 6.0, 0.0, "kitchen"))
        provisional = session.current()
        assert provisional is not None and provisional.pending is not None
        gate.open()
        assert store.settle(BOUND)
        assert session.current() is None  # replaced: the next read syncs
        session.sync()
        assert session.current() is store.latest() and store.latest().pending is None
    finally:
        store.close()


def test_replay_tells_a_stand_in_with_one_update(example_scene, monkeypatch):
    """``approximate`` updates the model once; without it the path-dependent settings
    replay each answer with its own update."""
    from actowl.app.events import Event

    events = [Event(n + 1, "answer", oid, {"owner": w, "effect": "tell", "confidence": 1.0,
                                           "text": w, "responder": None}, "t", "t")
              for n, (oid, w) in enumerate(FIRST)]  # fmt: skip
    config = StoreConfig(settings=SETTINGS, priors=PRIORS)
    from actowl.engine import update as update_mod

    calls: list[int] = []
    original = update_mod._update_model

    def counting(work: Any) -> Any:
        calls.append(1)
        return original(work)

    monkeypatch.setattr(update_mod, "_update_model", counting)
    rebuild_learner(example_scene, config, 0, events, approximate=True)
    quick = len(calls)
    calls.clear()
    rebuild_learner(example_scene, config, 0, events)
    assert (quick, len(calls)) == (2, 2 + len(FIRST))


def test_a_store_opened_while_another_process_writes_uses_the_snapshot(db, monkeypatch):
    """Another process appends and saves a newer snapshot between the reads of the log and
    of the snapshot: the snapshot read is still usable, not a reason to rebuild the whole
    log (an ``actowl edit`` run while ``serve`` answered then paid for the rebuild twice)."""
    other = Store.open(db)
    reader = Store.open(db)
    original = reader.events
    done: list[int] = []

    def events(after: int = 0) -> Any:
        out = original(after)
        if not done:  # right after the first read of the log
            done.append(1)
            answer(other, "cup-3", "taro")
            assert other.save_snapshot()
        return out

    monkeypatch.setattr(reader, "events", events)
    try:
        live = reader.live()
        assert done and live.source == "snapshot" and live.rebuilds == 0
        same(reader.live().learner, full_replay(reader))
    finally:
        reader.close()
        other.close()


def test_the_store_does_not_import_its_worker() -> None:
    """actowl.app.rebuild is built on actowl.app.store, never the other way (no import cycle):
    a fresh interpreter importing the store has not loaded the worker's module."""
    out = subprocess.run(
        [sys.executable, "-c", "import sys, actowl.app.store; print('actowl.app.rebuild' in sys.modules)"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert out.stdout.strip() == "False"


def test_a_worker_is_attached_once_and_never_to_a_read_only_store(db) -> None:
    store = open_background(db)
    try:
        with pytest.raises(StoreError, match="already attached"):
            store.attach_worker(store._worker)
    finally:
        store.close()
    reader = Store.open(db, readonly=True)
    try:
        with pytest.raises(StoreUnavailable, match="read-only"):
            reader.attach_worker(object())  # type: ignore[arg-type]
    finally:
        reader.close()
