"""Ownership that changes over time: a scripted week of scene edits and owner changes.

Day 1 the household answers; day 2 a cup moves from Hanako's room to the kitchen (and a book
moves a little within its room); day 3 Taro says "this book is now Jiro's"; day 4 a new bag
appears; day 5 a box is thrown away; day 6 an age limit makes day-1 answers stale; day 7 the
week is exported and imported. The store is closed and reopened between days.
"""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
from datetime import UTC, datetime
from pathlib import Path

import pytest

from actowl.app.resolve import resolve_instruction
from actowl.app.session import Session
from actowl.app.store import (
    AGED,
    IN_EFFECT,
    MOVED,
    REMOVED,
    SCHEMA_VERSION,
    SUPERSEDED,
    UNDONE,
    Store,
    StoreConfig,
    StoreError,
    answer_states,
    effective_answers,
)
from actowl.engine.settings import Settings
from actowl.language.registry import get_backend
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SceneError, load_scene

SCENE = bundled_scene_path("example-small-house")
PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}
OWNED = ["cup-1", "book-1", "bag-1", "cup-2", "book-2", "ball-1", "cup-3", "laptop-1",
         "glasses-1", "bottle-1"]  # fmt: skip
BOX = {"id": "box-1", "class": "Box", "x": -0.2, "y": 4.6, "color": "blue", "size": "large",
       "shape": "square", "area": "north_bay"}  # fmt: skip
BAG = {"id": "bag-2", "class": "Backpack", "x": 0.9, "y": -2.4, "color": "green",
       "size": "large", "shape": "square", "area": "living_room"}  # fmt: skip


def day(n: int) -> datetime:
    return datetime(2025, 3, 2 + n, 18, 0, tzinfo=UTC)  # day 1 is Monday 3 March 2025


def open_session(path: Path, n: int) -> Session:
    return Session(Store.open(path), get_backend("rules"), clock=lambda: day(n))


def table(session: Session) -> dict[str, str]:
    return {o: b.owner for o, b in session.ownership().items()}


def status_of(session: Session, object_id: str) -> list[str]:
    return [s.status for s in session.answer_states if s.object_id == object_id]


@pytest.fixture(scope="module")
def week(tmp_path_factory):
    """Run the week once; each day's checks read what was recorded here."""
    path = tmp_path_factory.mktemp("week") / "home.sqlite"
    scene = load_scene(SCENE)
    truth = scene.ground_truth() | {"box-1": "shared"}
    Store.create(
        path, scene, StoreConfig(settings=Settings(particles=30), priors=PRIORS), seed=3
    ).close()
    seen: dict[int, dict] = {}
    log: list = []

    def snapshot(n: int, s: Session) -> None:
        seen[n] = {
            "table": table(s),
            "candidates": s.learner.candidates(),
            "answers": dict(s.learner.answers),
            "stale": dict(s.stale()),
            "states": {a.seq: a for a in s.answer_states},
            "objects": list(s.scene.object_ids),
            "beliefs": s.ownership(),
            "scene": s.scene,
        }
        log[:] = s.store.events()
        s.store.close()

    def reopened(n: int) -> Session:
        s = open_session(path, n)
        assert s.store.events() == log, "a committed event was lost"
        return s

    # day 1: a box is put on the balcony (the language calls boxes shared: not asked); the
    # household answers every question
    s = open_session(path, 1)
    s.add_object(BOX, day(1))
    by = {"hanako": "hanako", "jiro": "jiro", "taro": "taro", "shared": "taro"}
    while (q := s.question()) is not None:
        s.answer_structured(q.object_id, truth[q.object_id], by[truth[q.object_id]], day(1))
    snapshot(1, s)

    # day 2: Hanako's cup is taken to the kitchen; Jiro's book is nudged 0.5 m on the sofa
    s = reopened(2)
    s.move_object("cup-1", 6.0, 0.0, "kitchen", day(2))
    s.move_object("book-2", 0.9, -1.7, "living_room", day(2))
    seen["question2"] = s.question()
    snapshot(2, s)
    s = reopened(2)
    q = s.question()
    assert q is not None and q.object_id == "cup-1"
    s.answer(q.object_id, "it's shared now", "hanako", day(2))
    truth["cup-1"] = "shared"
    snapshot(21, s)

    # day 3: "this book is now Jiro's" (Taro, about Hanako's book)
    s = reopened(3)
    s.change_owner("book-1", "jiro", "taro", "this book is now Jiro's", day(3))
    truth["book-1"] = "jiro"
    snapshot(3, s)

    # day 4: a new bag appears in the living room
    s = reopened(4)
    s.add_object(BAG, day(4))
    seen["question4"] = s.question()
    snapshot(4, s)
    s = reopened(4)
    s.answer_structured("bag-2", "jiro", "jiro", day(4))
    truth["bag-2"] = "jiro"
    snapshot(41, s)

    # day 5: the box is thrown away
    s = reopened(5)
    s.remove_object("box-1", day(5))
    del truth["box-1"]
    snapshot(5, s)

    # day 6: answers older than 4 days are no longer trusted
    s = reopened(6)
    s.store.set_policy(max_age_days=4)
    s.sync()
    s.store.close()
    s = reopened(6)
    snapshot(6, s)
    return {"path": path, "seen": seen, "truth": truth, "log": log, "scene": scene}


def test_day1_every_answer_is_in_the_table(week):
    d1 = week["seen"][1]
    assert d1["candidates"] == []
    truth = week["scene"].ground_truth()
    assert d1["answers"] == {o: truth[o] for o in OWNED}
    assert d1["table"] == truth | {"box-1": "shared"}
    assert all(a.status == IN_EFFECT for a in d1["states"].values())


def test_day2_a_moved_cup_is_a_candidate_again_and_its_old_answer_is_not_trusted(week):
    d2 = week["seen"][2]
    assert d2["candidates"] == ["cup-1"]
    assert "cup-1" not in d2["answers"]
    (old,) = [a for a in d2["states"].values() if a.object_id == "cup-1"]
    assert (old.status, old.why, old.word, old.responder) == (MOVED, "the kitchen", "hanako",
                                                               "hanako")  # fmt: skip
    assert d2["beliefs"]["cup-1"].probabilities["hanako"] < 0.5
    # a nudge of 0.5 m inside the same room keeps the answer
    assert d2["answers"]["book-2"] == "jiro" and d2["table"]["book-2"] == "jiro"
    assert list(d2["stale"]) == ["cup-1"]
    q = week["seen"]["question2"]
    assert q.object_id == "cup-1"
    assert q.text == (
        "The red cup moved to the kitchen since Hanako said it was Hanako's. Whose is it now?"
    )
    d21 = week["seen"][21]
    assert d21["table"]["cup-1"] == "shared" and d21["candidates"] == []
    assert d21["answers"]["cup-1"] == "shared"


def test_stale_answers_are_trusted_forever_when_the_rule_is_off(week):
    events = [e for e in week["log"] if e.seq <= max(week["seen"][2]["states"]) + 2]
    keep = StoreConfig(settings=Settings(particles=30), priors=PRIORS, forget_moved=False)
    assert ("cup-1", "hanako") in effective_answers(events, week["scene"], keep)
    assert ("cup-1", "hanako") not in effective_answers(events, week["scene"], StoreConfig())


def test_day3_an_owner_change_supersedes_every_earlier_answer(week):
    d3 = week["seen"][3]
    assert d3["table"]["book-1"] == "jiro" and d3["answers"]["book-1"] == "jiro"
    book = [a for a in d3["states"].values() if a.object_id == "book-1"]
    assert [(a.status, a.word, a.replace_old) for a in book] == [
        (SUPERSEDED, "hanako", False), (IN_EFFECT, "jiro", True)]  # fmt: skip
    assert d3["candidates"] == []
    assert d3["beliefs"]["book-1"].confidence > 0.9


def test_day4_a_new_bag_is_a_candidate(week):
    d4 = week["seen"][4]
    assert "bag-2" in d4["objects"] and d4["candidates"] == ["bag-2"]
    assert week["seen"]["question4"].object_id == "bag-2"
    d41 = week["seen"][41]
    assert d41["table"]["bag-2"] == "jiro" and d41["candidates"] == []


def test_day5_a_thrown_away_box_leaves_questions_table_and_resolve(week):
    d5 = week["seen"][5]
    assert "box-1" not in d5["objects"] and "box-1" not in d5["table"]
    assert "box-1" not in d5["candidates"]
    assert "box-1" in week["seen"][4]["table"]
    r = resolve_instruction(d5["scene"], d5["beliefs"], "taro", "bring me the box")
    assert r.object is None and "box-1" not in [c.object_id for c in r.alternatives]
    # the table after day 5 is the truth for every object (the knowledge kept up)
    assert d5["table"] == {o: week["truth"][o] for o in d5["objects"]}


def test_day6_answers_older_than_the_age_limit_are_asked_again(week):
    d6 = week["seen"][6]
    # answered on day 1 (5 days ago) and not since: stale; day 2-4 answers stay
    aged = sorted(o for o, a in d6["stale"].items() if a.status == AGED)
    assert aged == sorted(o for o in [*OWNED] if o not in ("cup-1", "book-1"))
    assert sorted(d6["candidates"]) == aged
    assert d6["answers"] == {"cup-1": "shared", "book-1": "jiro", "bag-2": "jiro"}
    assert d6["stale"]["ball-1"].why == "5 days"


def test_the_week_survives_reopening_and_round_trips_export_import(week, tmp_path):
    path = week["path"]
    with Store.open(path) as st:
        assert st.schema_version == SCHEMA_VERSION
        assert st.events() == week["log"]
        data = st.export()
        states = st.answer_states(now=day(6))
        learner = st.learner(now=day(6))
    assert [e["seen_at"][:10] for e in data["events"]][:2] == ["2025-03-03", "2025-03-03"]
    json.dumps(data)
    with Store.import_data(tmp_path / "copy.sqlite", data) as copy:
        assert copy.export() == data
        assert copy.answer_states(now=day(6)) == states
        again = copy.learner(now=day(6))
    assert again.answers == learner.answers
    assert again.candidates() == learner.candidates()
    assert {o: b.owner for o, b in again.ownership().items()} == week["seen"][6]["table"]


def test_rebuild_is_deterministic(week):
    with Store.open(week["path"]) as a, Store.open(week["path"]) as b:
        pa = a.learner(now=day(6)).owner_probabilities()
        pb = b.learner(now=day(6)).owner_probabilities()
    assert (pa == pb).all()


# -- the rule in isolation ----------------------------------------------------------------
@pytest.fixture
def store(tmp_path):
    scene = load_scene(SCENE)
    st = Store.create(
        tmp_path / "h.sqlite", scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS)
    )
    yield st
    st.close()


def tell(st: Store, oid: str, owner: str, when: datetime | None = None):
    return st.record_answer(oid, text=owner, responder=owner if owner != "shared" else None,
                            owner=owner, confidence=1.0, effect="tell", seen_at=when)  # fmt: skip


def test_small_moves_add_up_against_the_position_at_the_answer(store):
    tell(store, "cup-2", "jiro")
    for x in (1.9, 2.4, 2.9):  # three 0.5 m steps inside the living room: 1.5 m, not more
        store.move_object("cup-2", x, -1.6, "living_room")
        assert [s.status for s in store.answer_states()] == [IN_EFFECT]
    store.move_object("cup-2", 3.1, -1.6, "living_room")  # 1.7 m from where it was answered
    (s,) = store.answer_states()
    assert (s.status, s.why) == (MOVED, "1.7 m")
    tell(store, "cup-2", "jiro")
    store.move_object("cup-2", 3.3, -1.6, "living_room")
    assert [s.status for s in store.answer_states()] == [MOVED, IN_EFFECT]


def test_undo_of_an_owner_change_brings_the_old_answer_back(store):
    tell(store, "book-1", "hanako")
    store.change_owner("book-1", "jiro", "taro")
    assert effective_answers(store.events(), store.base_scene) == [("book-1", "jiro")]
    store.record_undo()
    assert [s.status for s in store.answer_states()] == [IN_EFFECT, UNDONE]
    assert store.learner().answers == {"book-1": "hanako"}


def test_an_id_used_again_after_removal_starts_afresh(store):
    tell(store, "cup-3", "taro")
    store.remove_object("cup-3")
    store.add_object({"id": "cup-3", "class": "Cup", "x": 6.0, "y": 0.5, "area": "kitchen"})
    learner = store.learner()
    assert [s.status for s in store.answer_states()] == [REMOVED]
    assert "cup-3" not in learner.answers and "cup-3" in learner.candidates()


def test_refuses_bad_edits(store):
    with pytest.raises(SceneError, match="not an owner"):
        store.change_owner("cup-1", "bob")
    with pytest.raises(SceneError, match="responder"):
        store.change_owner("cup-1", "taro", "bob")
    with pytest.raises(SceneError, match="unknown object"):
        store.change_owner("mug-9", "taro")
    with pytest.raises(StoreError, match="ISO 8601"):
        store.move_object("cup-1", 0.0, 0.0, seen_at="last tuesday")
    with pytest.raises(StoreError, match="max age"):
        store.set_policy(max_age_days=-1)
    assert store.events() == []


def test_a_new_class_is_classified_when_added(store):
    s = Session(store, get_backend("rules"))
    s.add_object({"id": "clock-2", "class": "Wall Clock", "x": 7.0, "y": 2.0,
                  "area": "kitchen"})  # fmt: skip
    (e,) = store.events()
    assert 0.0 <= e.data["p_owned"] <= 1.0
    s.add_object({"id": "clock-3", "class": "Clock", "x": 7.5, "y": 2.5, "area": "kitchen"})
    assert "p_owned" not in store.events()[1].data  # Clock is in the stored priors
    assert "clock-3" in s.learner.pseudo_shared


def test_opens_a_version_1_file_and_gives_old_events_their_commit_time(tmp_path):
    """A v1 file (fixed SQL, not today's code) migrates to v2: seen_at = time."""
    scene = load_scene(SCENE)
    p = tmp_path / "v1.sqlite"
    db = sqlite3.connect(p)
    db.executescript("""
        CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
        CREATE TABLE events (seq INTEGER PRIMARY KEY, kind TEXT NOT NULL, object_id TEXT,
                             data TEXT NOT NULL, time TEXT NOT NULL);
        CREATE TABLE posterior_cache (seq INTEGER PRIMARY KEY, data TEXT NOT NULL);
        PRAGMA user_version = 1;
    """)
    db.executemany("INSERT INTO meta VALUES (?, ?)", [
        ("scene", json.dumps(scene.to_dict())),
        ("config", json.dumps({"particles": 20, "selector": "paper-ig", "preclassify": True,
                               "priors": PRIORS, "backend": "rules"})),
        ("seed", "5")])  # fmt: skip
    rows = [(1, "answer", "cup-1", {"text": "mine", "responder": "hanako", "owner": "hanako",
                                    "confidence": 0.95, "effect": "tell"}),
            (2, "object_moved", "cup-1", {"x": 6.0, "y": 0.0, "area": "kitchen"})]  # fmt: skip
    for seq, kind, oid, data in rows:
        db.execute("INSERT INTO events VALUES (?, ?, ?, ?, ?)",
                   (seq, kind, oid, json.dumps(data), f"2025-01-01T00:00:0{seq}Z"))  # fmt: skip
    db.commit()
    db.close()
    with Store.open(p) as st:
        assert st.schema_version == SCHEMA_VERSION
        assert [e.seen_at for e in st.events()] == ["2025-01-01T00:00:01Z", "2025-01-01T00:00:02Z"]
        assert st.config.forget_moved and st.config.max_age_days is None
        assert st.learner().answers == {}  # the v1 move now makes the answer stale
        (s,) = answer_states(st.base_scene, st.events(), st.config)
        assert s.status == MOVED


# -- the command line and the API --------------------------------------------------------
ACTOWL = str(Path(sys.executable).parent / "actowl")


def run(*args: str) -> subprocess.CompletedProcess:
    """The command in this process (fast)."""
    from typer.testing import CliRunner

    from actowl.cli.main import app

    result = CliRunner().invoke(app, list(args), env={"COLUMNS": "200"})
    return subprocess.CompletedProcess(args, result.exit_code, result.stdout, result.stderr)


def test_edit_commands_and_ask_asks_again_about_a_moved_object(tmp_path):
    db = str(tmp_path / "h.sqlite")
    Store.create(
        db, load_scene(SCENE), StoreConfig(settings=Settings(particles=20), priors=PRIORS)
    ).close()
    with Store.open(db) as st:
        tell(st, "cup-1", "hanako")
    r = run("edit", "move", "cup-1", "--db", db, "--x", "6", "--y", "0", "--area", "kitchen",
            "--at", "2025-03-04T09:00Z")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "stale (moved: the kitchen)" in r.stdout
    r = run("edit", "owner", "book-1", "Jiro's", "--db", db, "--by", "taro", "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["owner"] == "jiro"
    r = run("edit", "add", "bag-2", "--db", db, "--class", "Backpack", "--x", "1", "--y", "-2",
            "--area", "living_room")  # fmt: skip
    assert r.returncode == 0 and "added bag-2" in r.stdout
    assert run("edit", "remove", "clock-1", "--db", db).returncode == 0
    for args, message in [
        (("edit", "move", "cup-1", "--db", db, "--x", "0", "--y", "0", "--area", "attic"),
         "'attic' is not a declared area"),
        (("edit", "owner", "cup-1", "bob", "--db", db), "'bob' is not an owner"),
        (("edit", "remove", "clock-1", "--db", db), "unknown object 'clock-1'"),
        (("edit", "move", "cup-1", "--db", db, "--x", "0", "--y", "0", "--at", "soon"),
         "not an ISO 8601 time"),
        (("edit", "remove", "cup-1", "--db", str(tmp_path / "none.sqlite")), "no such store"),
    ]:  # fmt: skip
        r = run(*args)
        assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr
        assert len(r.stderr.strip().splitlines()) == 1
    r = subprocess.run([ACTOWL, "ask", "--db", db, "--as", "taro"], input="it's Taro's\n" * 14,
                       capture_output=True, text=True, timeout=60)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "The red cup moved to the kitchen since Hanako said it was Hanako's." in r.stdout
    with Store.open(db) as st:
        kinds = [e.kind for e in st.events()]
        now = st.scene()
    assert kinds[:5] == ["answer", "object_moved", "owner_changed", "object_added",
                         "object_removed"]  # fmt: skip
    assert set(kinds[5:]) == {"answer"}
    assert "clock-1" not in now.object_ids and "bag-2" in now.object_ids
    r = run("edit", "policy", "--db", db, "--max-age-days", "30")
    assert r.returncode == 0 and "max age: 30 days" in r.stdout


def test_api_edits(tmp_path):
    from fastapi.testclient import TestClient

    from actowl.app.server import create_app

    db = tmp_path / "h.sqlite"
    with Store.create(
        db, load_scene(SCENE), StoreConfig(settings=Settings(particles=20), priors=PRIORS)
    ) as st:
        tell(st, "cup-1", "hanako")
    client = TestClient(create_app(db, allowed_hosts=["testserver"]))
    r = client.patch("/api/objects/cup-1", json={"x": 6.0, "y": 0.0, "area": "kitchen",
                                                  "seen_at": "2025-03-04T09:00:00Z"})  # fmt: skip
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["stale"] == {"status": "moved", "why": "the kitchen"}
    assert body["event"]["seen_at"] == "2025-03-04T09:00:00.000Z"
    r = client.post("/api/objects", json=BAG)
    assert r.status_code == 201 and r.json()["event"]["object"] == "bag-2"
    assert client.post("/api/objects", json=BAG).status_code == 409
    r = client.post("/api/objects/book-1/owner", json={"owner": "jiro", "responder": "taro"})
    assert r.status_code == 200
    assert {o["id"]: o["owner"] for o in r.json()["ownership"]}["book-1"] == "jiro"
    assert client.delete("/api/objects/clock-1").status_code == 200
    ids = [o["id"] for o in client.get("/api/ownership").json()["objects"]]
    assert "clock-1" not in ids and "bag-2" in ids
    answers = client.get("/api/answers").json()
    assert answers["stale"] == ["cup-1"]
    assert [a["status"] for a in answers["answers"]] == ["moved", "in-effect"]
    for method, url, payload, status, message in [
        ("delete", "/api/objects/clock-1", None, 404, "unknown object"),
        ("patch", "/api/objects/cup-1", {"x": 0, "y": 0, "area": "attic"}, 422, "attic"),
        ("patch", "/api/objects/cup-1", {"x": "here", "y": 0}, 422, "x"),
        ("post", "/api/objects/cup-1/owner", {"owner": "bob"}, 422, "'bob' is not one of"),
        ("post", "/api/objects/cup-1/owner", {"owner": "taro", "responder": "bob"}, 422,
         "responder"),
        ("post", "/api/objects", {**BAG, "id": "bag-3", "color": "pink"}, 422, "color"),
    ]:  # fmt: skip
        kwargs = {} if payload is None else {"json": payload}
        r = getattr(client, method)(url, **kwargs)
        assert r.status_code == status, (url, r.text)
        assert message in r.json()["error"]
    assert "cup-1" in client.app.state.session.learner.candidates()
