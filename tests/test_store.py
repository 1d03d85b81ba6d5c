"""The persistent store: round trips, determinism, migrations, crashes and two processes."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from actowl.app.store import (
    MIGRATIONS,
    SCHEMA_VERSION,
    Store,
    StoreBusy,
    StoreConfig,
    StoreError,
    effective_answers,
)
from actowl.engine.learner import Learner, LearnerConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SceneError, load_scene

SCENE = bundled_scene_path("example-small-house")
PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}


@pytest.fixture
def scene():
    return load_scene(SCENE)


def make(path: Path, scene, particles: int = 30) -> Store:
    return Store.create(
        path, scene, StoreConfig(settings=Settings(particles=particles), priors=PRIORS), seed=3
    )


def test_create_open_and_wal(tmp_path, scene):
    p = tmp_path / "home.sqlite"
    with make(p, scene) as st:
        assert st.schema_version == SCHEMA_VERSION
        st.record_answer("cup-1", text="mine", responder="hanako", owner="hanako",
                         confidence=0.95, effect="tell")  # fmt: skip
    db = sqlite3.connect(p)
    assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    db.close()
    with Store.open(p) as st:
        assert st.seed == 3 and st.config.settings.particles == 30
        assert st.base_scene == scene
        (e,) = st.events()
        assert (e.seq, e.kind, e.object_id, e.data["owner"], e.data["responder"]) == (
            1, "answer", "cup-1", "hanako", "hanako")  # fmt: skip


def test_create_refuses_existing_and_open_refuses_missing(tmp_path, scene):
    p = tmp_path / "home.sqlite"
    make(p, scene).close()
    with pytest.raises(StoreError, match="already exists"):
        make(p, scene)
    with pytest.raises(StoreError, match="no such store"):
        Store.open(tmp_path / "nope.sqlite")
    (tmp_path / "junk.sqlite").write_bytes(b"this is not sqlite at all" * 100)
    with pytest.raises(StoreError, match="not an actowl store"):
        Store.open(tmp_path / "junk.sqlite")


def test_learner_is_rebuilt_exactly_from_the_log(tmp_path, scene):
    """Same scene + answers + seed → the same posteriors as a learner told directly."""
    p = tmp_path / "home.sqlite"
    st = make(p, scene)
    truth = scene.ground_truth()
    direct = Learner(scene, LearnerConfig(particles=30), seed=3)
    direct.preclassify(PRIORS)
    for oid in ("ball-1", "cup-1", "laptop-1"):
        st.record_answer(oid, text=truth[oid], responder=None, owner=truth[oid], confidence=1,
                         effect="tell")  # fmt: skip
        direct.tell(oid, truth[oid])
    st.record_skip("book-1")
    direct.skip("book-1")
    st.close()
    with Store.open(p) as again:
        rebuilt = again.learner()
    np.testing.assert_array_equal(rebuilt.owner_probabilities(), direct.owner_probabilities())
    assert rebuilt.candidates() == direct.candidates()
    assert rebuilt.ask().object_id == direct.ask().object_id


def test_undo_removes_the_last_answer(tmp_path, scene):
    st = make(tmp_path / "h.sqlite", scene)
    st.record_answer("cup-1", text="a", responder=None, owner="taro", confidence=1, effect="tell")
    st.record_answer("cup-2", text="b", responder=None, owner="jiro", confidence=1, effect="tell")
    st.record_answer("cup-3", text="?", responder=None, owner="unknown", confidence=0,
                     effect="none")  # fmt: skip
    undo = st.record_undo()
    assert undo is not None and undo.data["undoes"] == 2
    assert effective_answers(st.events(), st.scene()) == [("cup-1", "taro")]
    st.record_undo()
    assert st.record_undo() is None
    assert effective_answers(st.events(), st.scene()) == []
    assert [e.kind for e in st.events()] == ["answer", "answer", "answer", "undo", "undo"]


def test_refuses_bad_answers(tmp_path, scene):
    st = make(tmp_path / "h.sqlite", scene)
    with pytest.raises(SceneError, match="unknown object"):
        st.record_answer("mug-9", text="x", responder=None, owner="taro", confidence=1,
                         effect="tell")  # fmt: skip
    with pytest.raises(SceneError, match="not an owner"):
        st.record_answer("cup-1", text="x", responder=None, owner="bob", confidence=1,
                         effect="tell")  # fmt: skip
    assert st.events() == []


def test_scene_edits_are_logged_and_replayed(tmp_path, scene):
    p = tmp_path / "h.sqlite"
    st = make(p, scene)
    st.add_object({"id": "mug-9", "class": "Cup", "x": -8.0, "y": 2.0, "color": "red",
                   "area": "bedroom"})  # fmt: skip
    st.move_object("cup-2", 6.0, 1.0, "kitchen")
    st.remove_object("clock-1")
    st.record_answer("mug-9", text="x", responder=None, owner="hanako", confidence=1,
                     effect="tell")  # fmt: skip
    with pytest.raises(SceneError):
        st.add_object({"id": "cup-1", "class": "Cup", "x": 0, "y": 0})
    with pytest.raises(SceneError):
        st.move_object("cup-1", 0.0, 0.0, "attic")
    st.close()
    with Store.open(p) as st:
        now = st.scene()
        assert "mug-9" in now.object_ids and "clock-1" not in now.object_ids
        assert now.object("cup-2").area == "kitchen" and now.object("cup-2").x == 6.0
        assert st.base_scene == scene
        learner = st.learner()
        assert learner.answers == {"mug-9": "hanako"}
        assert len(learner.ownership()) == len(scene.objects)


def test_export_import_round_trip(tmp_path, scene):
    a = tmp_path / "a.sqlite"
    st = make(a, scene)
    st.record_answer("cup-1", text="mine", responder="hanako", owner="hanako", confidence=0.95,
                     effect="tell")  # fmt: skip
    st.record_skip("book-2")
    st.record_undo()
    data = st.export()
    st.close()
    assert data["format"] == "actowl-store" and len(data["events"]) == 3
    json.dumps(data)
    b = tmp_path / "b.sqlite"
    with Store.import_data(b, data) as copy:
        assert copy.export() == data
    with pytest.raises(StoreError, match="already exists"):
        Store.import_data(b, data)
    Store.import_data(b, data, force=True).close()
    with pytest.raises(StoreError, match="not an actowl store export"):
        Store.import_data(tmp_path / "c.sqlite", {"format": "other"})


# -- schema versions --------------------------------------------------------------------
V1_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE events (seq INTEGER PRIMARY KEY, kind TEXT NOT NULL, object_id TEXT,
                     data TEXT NOT NULL, time TEXT NOT NULL);
CREATE TABLE posterior_cache (seq INTEGER PRIMARY KEY, data TEXT NOT NULL);
PRAGMA user_version = 1;
"""


def test_migrations_cover_every_version():
    assert sorted(MIGRATIONS) == list(range(SCHEMA_VERSION))


def test_opens_a_version_1_file_written_by_hand(tmp_path, scene):
    """A v1 file as the first release wrote it (fixed SQL here, not today's code) opens."""
    p = tmp_path / "v1.sqlite"
    db = sqlite3.connect(p)
    db.executescript(V1_SCHEMA)
    db.executemany("INSERT INTO meta VALUES (?, ?)", [
        ("scene", json.dumps(scene.to_dict())),
        ("config", json.dumps({"particles": 20, "selector": "paper-ig", "preclassify": True,
                               "priors": PRIORS, "backend": "rules"})),
        ("seed", "5"), ("created", "2025-01-01T00:00:00.000Z")])  # fmt: skip
    db.execute("INSERT INTO events VALUES (1, 'answer', 'cup-1', ?, '2025-01-01T00:00:01Z')",
               (json.dumps({"text": "mine", "responder": "hanako", "owner": "hanako",
                            "confidence": 0.95, "effect": "tell"}),))  # fmt: skip
    db.commit()
    db.close()
    with Store.open(p) as st:
        assert st.schema_version == SCHEMA_VERSION and st.seed == 5
        assert st.learner().answers == {"cup-1": "hanako"}


def test_refuses_a_newer_schema(tmp_path, scene):
    p = tmp_path / "h.sqlite"
    make(p, scene).close()
    db = sqlite3.connect(p)
    db.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 1}")
    db.commit()
    db.close()
    with pytest.raises(StoreError, match="newer"):
        Store.open(p)


# -- crashes and concurrency ----------------------------------------------------------
WRITER = textwrap.dedent(
    """
    import sys
    from actowl.app.store import Store
    st = Store.open(sys.argv[1])
    i = 0
    while True:
        i += 1
        st.record_answer("cup-1", text=f"answer {i}", responder="hanako", owner="hanako",
                         confidence=0.9, effect="tell")
        print(i, flush=True)
    """
)


def test_sigkill_at_random_points_loses_no_committed_answer(tmp_path, scene):
    p = tmp_path / "h.sqlite"
    make(p, scene).close()
    rng = np.random.default_rng(0)
    acknowledged = 0
    for _ in range(6):
        proc = subprocess.Popen(
            [sys.executable, "-c", WRITER, str(p)], stdout=subprocess.PIPE, text=True
        )
        assert proc.stdout is not None
        proc.stdout.readline()  # it has started committing
        time.sleep(float(rng.uniform(0.0, 0.15)))
        os.kill(proc.pid, signal.SIGKILL)
        printed = proc.stdout.read().split()
        proc.wait(timeout=10)
        with Store.open(p) as st:
            events = st.events()
            assert [e.seq for e in events] == list(range(1, len(events) + 1))
            # every answer the writer reported as committed is there (it prints after commit)
            last_printed = int(printed[-1]) if printed else 1
            assert len(events) >= acknowledged + last_printed
            acknowledged = len(events)
            db = sqlite3.connect(p)
            assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
            db.close()
    assert acknowledged > 6


def test_second_process_gets_a_clear_in_use_message(tmp_path, scene, monkeypatch):
    p = tmp_path / "h.sqlite"
    make(p, scene).close()
    holder = sqlite3.connect(p, isolation_level=None)
    holder.execute("BEGIN IMMEDIATE")  # another process holds the write lock
    monkeypatch.setattr("actowl.app.store.BUSY_TIMEOUT_MS", 300)
    st = Store.open(p)
    st._db.execute("PRAGMA busy_timeout = 300")
    with pytest.raises(StoreBusy, match="in use by another process"):
        st.record_answer("cup-1", text="mine", responder="hanako", owner="hanako",
                         confidence=0.9, effect="tell")  # fmt: skip
    holder.execute("ROLLBACK")
    holder.close()
    st.record_answer("cup-1", text="mine", responder="hanako", owner="hanako", confidence=0.9,
                     effect="tell")  # fmt: skip
    assert len(st.events()) == 1
    st.close()


def test_two_writers_interleave_without_corruption(tmp_path, scene):
    p = tmp_path / "h.sqlite"
    make(p, scene).close()
    script = WRITER.replace("while True:", "while i < 40:")
    procs = [subprocess.Popen([sys.executable, "-c", script, str(p)], stdout=subprocess.DEVNULL)
             for _ in range(2)]  # fmt: skip
    for proc in procs:
        assert proc.wait(timeout=60) == 0
    with Store.open(p) as st:
        events = st.events()
    assert len(events) == 80
    assert sorted(e.data["text"] for e in events) == sorted(
        f"answer {i}" for i in range(1, 41) for _ in range(2)
    )


def test_plot_map_writes_a_png(tmp_path, scene):
    from actowl.app.mapplot import owner_colors, plot_map

    with make(tmp_path / "h.sqlite", scene) as st:
        beliefs = st.learner().ownership()
    out = plot_map(scene, beliefs, tmp_path / "map.png", highlight="cup-1")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (
        owner_colors(scene)["shared"] == "#555555" and len(set(owner_colors(scene).values())) == 4
    )
