"""The store, the session and the HTTP API as docs/robot.md states them: idempotency (also
for a retry that races the first request), the one validation of every event at its
limits, the staleness rule at its edges, undo, import, and the status codes of the API
(409 for the last object, 503 for a busy or read-only store, 400 without a Host).

Each test pins a behaviour that a mutant of ``benchmarks/mutants.toml`` (``store-*``,
``server-*``, ``session-*``) changes.
"""

from __future__ import annotations

import socket
import sqlite3
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import timedelta
from pathlib import Path
from typing import Any

import httpx
import pytest

import actowl.app.store as store_mod
from actowl.app.server import create_app, running
from actowl.app.session import Session
from actowl.app.store import (
    IN_EFFECT,
    MOVED,
    OBJECT_ADDED,
    REMOVED,
    SUPERSEDED,
    UNDO,
    IdempotencyConflict,
    Store,
    StoreConfig,
    StoreError,
    answer_event,
    parse_time,
)
from actowl.engine.settings import Settings
from actowl.language.registry import get_backend
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SceneError, load_scene

PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}
#: Two rooms side by side, three cups: cup-1 in the room, 0.1 m from the hall.
ROOMS = {
    "name": "rooms",
    "environment": "household",
    "owners": ["taro", "hanako", "jiro"],
    "areas": [
        {"name": "room", "box": [0.0, 0.0, 4.0, 2.0]},
        {"name": "hall", "box": [4.0, 0.0, 8.0, 2.0]},
    ],
    "objects": [
        {"id": "cup-1", "class": "Cup", "x": 1.0, "y": 1.0},
        {"id": "cup-2", "class": "Cup", "x": 3.9, "y": 1.0},
        {"id": "cup-3", "class": "Cup", "x": 6.0, "y": 1.0},
    ],
}


def new_store(path: Path, scene: Any = None, **config: Any) -> Store:
    scene = load_scene(bundled_scene_path("example-small-house")) if scene is None else scene
    cfg = StoreConfig(settings=Settings(particles=10), **{"priors": PRIORS, **config})
    return Store.create(path, scene, cfg, seed=1)


@pytest.fixture
def store(tmp_path) -> Iterator[Store]:
    st = new_store(tmp_path / "home.sqlite")
    yield st
    st.close()


@pytest.fixture
def rooms(tmp_path) -> Iterator[Store]:
    st = new_store(tmp_path / "rooms.sqlite", load_scene(ROOMS))
    yield st
    st.close()


def answer(store: Store, oid: str = "cup-1", **fields: Any):
    data = {"text": "x", "responder": None, "owner": "hanako", "confidence": 1.0,
            "effect": "tell", **fields}  # fmt: skip
    return store.record_answer(oid, **data)


def reply(event) -> dict[str, Any]:
    return {"owner": event.data["owner"]}


# ------------------------------------------------------------------ idempotency in the store
def test_a_key_stored_already_replays_its_event_and_appends_nothing(store):
    first = answer(store, idempotency=("k1", "req", reply))
    again = answer(store, idempotency=("k1", "req", reply))
    assert again.seq == first.seq == 1 and again.data["__replayed__"] is True
    assert "__replayed__" not in first.data
    assert store.last_seq() == 1
    assert store.replay_of("k1") == {"seq": 1, "request": "req", "reply": {"owner": "hanako"}}


def test_a_key_used_for_another_request_is_refused(store):
    answer(store, idempotency=("k1", "req", reply))
    with pytest.raises(IdempotencyConflict, match="'k1' was used for another request"):
        answer(store, owner="jiro", idempotency=("k1", "other", reply))
    assert store.last_seq() == 1 and store.events()[0].data["owner"] == "hanako"


def test_the_same_key_twice_in_one_batch_is_one_event(store):
    items = [answer_event("cup-1", text="x", responder=None, owner="hanako", confidence=1.0,
                          effect="tell", idempotency=("k", "req", reply)) for _ in range(2)]  # fmt: skip
    items.append(answer_event("cup-2", text="x", responder=None, owner="jiro", confidence=1.0,
                              effect="tell", idempotency=("k", "other", reply)))  # fmt: skip
    first, second, third = store.append_many(items)
    assert first.seq == second.seq == 1 and second.data["__replayed__"] is True
    assert isinstance(third, IdempotencyConflict)
    assert [(e.seq, e.object_id) for e in store.events()] == [(1, "cup-1")]


def test_answers_committed_together_carry_their_batch(store):
    items = [answer_event(oid, text="x", responder=None, owner="jiro", confidence=1.0,
                          effect="tell") for oid in ("cup-1", "cup-2", "ball-1")]  # fmt: skip
    answer(store, "book-1")
    store.append_many(items)
    assert [e.data.get("batch") for e in store.events()] == [None, 2, 2, 2]


# ------------------------------------------------------------------ idempotency under a race
class RacingRetry:
    """The rules backend, except that the first two answers read wait for each other: the
    first until the second request has looked its key up (and is reading it too), the second
    until the first has been answered. So the retry's look-up missed the first answer, which
    is committed before the retry's own write starts."""

    def __init__(self) -> None:
        self.rules = get_backend("rules", embeddings="off")
        self.name = self.rules.name
        self.readings = 0
        self.lock = threading.Lock()
        self.second_reading = threading.Event()
        self.first_answered = threading.Event()

    def __getattr__(self, name: str) -> Any:
        return getattr(self.rules, name)

    def understand(self, *args: Any, **kwargs: Any) -> Any:
        with self.lock:
            self.readings += 1
            n = self.readings
        if n == 1:
            assert self.second_reading.wait(20), "the retry never came"
        elif n == 2:
            self.second_reading.set()
            assert self.first_answered.wait(20), "the first answer was never answered"
        return self.rules.understand(*args, **kwargs)


@contextmanager
def serving(db: Path, **options: Any) -> Iterator[httpx.Client]:
    app = create_app(db, **options)
    try:
        with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=30) as client:
            yield client
    finally:
        app.state.store.close()


def test_a_retry_racing_the_first_request_replays_the_first_answer(tmp_path):
    db = tmp_path / "race.sqlite"
    new_store(db).close()
    backend = RacingRetry()
    body = {"object": "cup-1", "text": "it's mine", "responder": "hanako"}
    replies: list[httpx.Response] = []
    with serving(db, backend=backend) as client:

        def post() -> None:
            r = client.post("/api/answer", json=body, headers={"Idempotency-Key": "retry-1"})
            replies.append(r)
            backend.first_answered.set()

        threads = [threading.Thread(target=post) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(60)
        assert [r.status_code for r in replies] == [200, 200], [r.text for r in replies]
        got = [r.json() for r in replies]
        assert [g["replayed"] for g in got] == [False, True]
        assert got[0]["seq"] == got[1]["seq"] == 1
        assert got[0]["owner"] == got[1]["owner"] == "hanako"
        log = client.get("/api/log").json()["events"]
        assert [(e["seq"], e["kind"], e["object"]) for e in log] == [(1, "answer", "cup-1")]


# ------------------------------------------------------------------ one validation of every event
def test_answer_texts_may_be_up_to_two_thousand_characters(store):
    for key in ("text", "question", "reason"):
        answer(store, **{key: "a" * 2000})
        with pytest.raises(SceneError, match=f"answer: '{key}' must be text of at most 2000"):
            answer(store, **{key: "a" * 2001})
    store.record_skip("cup-2", "q" * 2000)
    with pytest.raises(SceneError, match="skip: 'question' must be text of at most 2000"):
        store.record_skip("cup-2", "q" * 2001)
    assert store.last_seq() == 4


@pytest.mark.parametrize(
    ("fields", "why"),
    [
        ({"confidence": -0.1}, "answer: confidence must be in [0, 1]"),
        ({"confidence": 1.5}, "must be within ±1"),
        ({"responder": "bob"}, "responder: 'bob' is not in owners"),
        ({"owner": "bob"}, "answer: 'bob' is not an owner of this scene (nor 'shared')"),
        ({"owner": "taro+jiro"}, "answer: 'taro+jiro' is not an owner of this scene"),
    ],
)
def test_an_answer_the_rules_refuse_is_not_committed(store, fields, why):
    with pytest.raises(SceneError) as info:
        answer(store, **fields)
    assert info.value.problems == [why] or why in info.value.problems[0]
    assert store.last_seq() == 0


def test_answers_at_the_edges_of_the_rules_are_committed(store):
    answer(store, confidence=0.0)
    answer(store, confidence=1.0, responder="taro")
    answer(store, owner="shared")
    answer(store, owner="unknown", effect="none", confidence=0.0)
    assert [e.data["owner"] for e in store.events()] == ["hanako", "hanako", "shared", "unknown"]


def test_the_last_object_cannot_be_removed(rooms):
    rooms.remove_object("cup-1")
    rooms.remove_object("cup-2")
    with pytest.raises(SceneError, match="objects: must list at least one object"):
        rooms.remove_object("cup-3")
    assert [o.id for o in rooms.scene().objects] == ["cup-3"]
    assert rooms.last_seq() == 2


def test_an_import_removing_the_last_object_is_refused_at_that_event(rooms, tmp_path):
    rooms.remove_object("cup-1")
    rooms.remove_object("cup-2")
    data = rooms.export()
    data["events"].append({**data["events"][-1], "seq": 3, "object": "cup-3"})
    with pytest.raises(StoreError) as info:
        Store.import_data(tmp_path / "imported.sqlite", data)
    assert str(info.value) == "store export: events[2]: objects: must list at least one object"


def test_a_move_must_be_numbers_on_the_map(rooms):
    with pytest.raises(SceneError, match=r"objects\[cup-1\]\.x: must be a number, not str"):
        rooms.move_object("cup-1", "2", 1.0)  # type: ignore[arg-type]
    with pytest.raises(SceneError, match=r"objects\[cup-1\]\.y: must be a finite number"):
        rooms.move_object("cup-1", 2.0, float("nan"))
    _, ymin, xmax, _ = rooms.base_scene.bounds()
    with pytest.raises(SceneError, match=r"objects\[cup-1\]\.x, y: .* is off the map"):
        rooms.move_object("cup-1", xmax + 0.5, 1.0)
    rooms.move_object("cup-1", xmax, ymin)
    assert rooms.scene().object("cup-1").position == (xmax, ymin)
    assert rooms.last_seq() == 1


def test_an_added_object_p_owned_is_a_probability(rooms):
    bag = {"id": "bag-1", "class": "Backpack", "x": 1.0, "y": 1.5}
    with pytest.raises(SceneError, match=r"p_owned must be in \[0, 1\]"):
        rooms.add_object(bag, p_owned=-0.2)
    rooms.add_object(bag, p_owned=0.0)
    assert rooms.events()[0].data["p_owned"] == 0.0


@pytest.mark.parametrize(
    ("prior", "why"), [(-0.1, r"must be in \[0, 1\]"), (1.5, "must be within ±1")]
)
def test_a_class_prior_is_a_probability(tmp_path, prior, why):
    with pytest.raises(StoreError, match=rf"priors\[Cup\]: {why}"):
        new_store(tmp_path / "p.sqlite", load_scene(ROOMS), priors={"Cup": prior})
    assert not (tmp_path / "p.sqlite").exists()


def test_an_import_moving_an_object_to_an_undeclared_area_is_refused_at_that_event(rooms, tmp_path):
    rooms.move_object("cup-1", 2.0, 1.0, "hall")
    data = rooms.export()
    data["events"][0]["area"] = "attic"
    with pytest.raises(StoreError) as info:
        Store.import_data(tmp_path / "imported.sqlite", data)
    assert (
        str(info.value)
        == "store export: events[0]: objects[cup-1].area: 'attic' is not a declared area"
    )
    with pytest.raises(SceneError, match="'attic' is not a declared area"):
        rooms.move_object("cup-1", 2.0, 1.0, "attic")


# ------------------------------------------------------------------ undo
def test_an_undo_undoes_an_answer_skip_or_owner_change_once(rooms):
    rooms.add_object({"id": "bag-1", "class": "Backpack", "x": 1.0, "y": 1.5})
    first = answer(rooms)
    with pytest.raises(SceneError, match="undo: event 1 is not an answer, skip or owner change"):
        rooms.append(UNDO, "bag-1", {"undoes": 1})
    with pytest.raises(SceneError, match="undo: event 9 is not an answer"):
        rooms.append(UNDO, "cup-1", {"undoes": 9})
    rooms.append(UNDO, "cup-1", {"undoes": first.seq})
    with pytest.raises(SceneError, match=f"undo: event {first.seq} is not an answer"):
        rooms.append(UNDO, "cup-1", {"undoes": first.seq})
    assert rooms.record_undo() is None
    assert [e.kind for e in rooms.events()] == [OBJECT_ADDED, "answer", UNDO]


# ------------------------------------------------------------------ import
def test_an_import_whose_seqs_go_back_is_refused(store, tmp_path):
    answer(store, "cup-1")
    answer(store, "cup-2")
    data = store.export()
    data["events"][0]["seq"], data["events"][1]["seq"] = 2, 1
    with pytest.raises(
        StoreError, match=r"events\[1\]: 'seq' must be a whole number that increases"
    ):
        Store.import_data(tmp_path / "imported.sqlite", data)
    assert not (tmp_path / "imported.sqlite").exists()
    data["events"][0]["seq"], data["events"][1]["seq"] = 3, 7
    with Store.import_data(tmp_path / "ok.sqlite", data) as imported:
        assert [e.seq for e in imported.events()] == [3, 7]


# ------------------------------------------------------------------ which answers are in effect
def states(store: Store, now: Any = None) -> dict[int, tuple[str, str]]:
    return {s.seq: (s.status, s.why) for s in store.answer_states(now=now)}


def test_an_answer_stays_after_a_move_of_exactly_the_move_distance(rooms):
    a = answer(rooms, "cup-1")
    rooms.move_object("cup-1", 2.5, 1.0)  # 1.5 m from where it was answered
    assert states(rooms) == {a.seq: (IN_EFFECT, "")}
    rooms.move_object("cup-1", 2.6, 1.0)  # 1.6 m from there: small moves add up
    assert states(rooms) == {a.seq: (MOVED, "1.6 m")}


def test_a_move_to_another_area_makes_the_answers_stale_however_short(rooms):
    a = answer(rooms, "cup-2")
    rooms.move_object("cup-2", 4.1, 1.0)  # 0.2 m, into the hall
    assert states(rooms) == {a.seq: (MOVED, "the hall")}


def test_with_forget_moved_off_answers_survive_every_move(tmp_path):
    with new_store(tmp_path / "keep.sqlite", load_scene(ROOMS), forget_moved=False) as st:
        a = answer(st, "cup-2")
        st.move_object("cup-2", 7.5, 1.5)  # another area, 3.6 m away
        assert states(st) == {a.seq: (IN_EFFECT, "")}


def test_an_answer_exactly_as_old_as_the_age_limit_is_in_effect(tmp_path):
    with new_store(tmp_path / "age.sqlite", load_scene(ROOMS), max_age_days=1.0) as st:
        a = answer(st, "cup-1", seen_at="2025-03-01T09:00:00Z")
        seen = parse_time("2025-03-01T09:00:00Z")
        assert states(st, seen + timedelta(days=1)) == {a.seq: (IN_EFFECT, "")}
        later = seen + timedelta(days=1, milliseconds=1)
        assert states(st, later) == {a.seq: ("aged", "1 days")}


def test_an_owner_change_supersedes_and_a_removal_closes_the_answers(rooms):
    a = answer(rooms, "cup-1")
    b = answer(rooms, "cup-2")
    change = rooms.change_owner("cup-1", "jiro", "taro")
    assert states(rooms) == {a.seq: (SUPERSEDED, ""), b.seq: (IN_EFFECT, ""),
                             change.seq: (IN_EFFECT, "")}  # fmt: skip
    rooms.remove_object("cup-2")
    assert states(rooms)[b.seq] == (REMOVED, "")
    rooms.add_object({"id": "cup-2", "class": "Cup", "x": 3.0, "y": 1.0})
    assert "cup-2" in rooms.live().learner.candidates()  # added again: no answer of its own
    assert "cup-2" not in rooms.live().learner.answers


# ------------------------------------------------------------------ the API's status codes
def rooms_db(tmp_path: Path) -> Path:
    db = tmp_path / "api.sqlite"
    new_store(db, load_scene(ROOMS)).close()
    return db


def test_deleting_the_last_object_is_409(tmp_path):
    with serving(rooms_db(tmp_path)) as client:
        assert client.delete("/api/objects/cup-1").status_code == 200
        assert client.delete("/api/objects/cup-2").status_code == 200
        last = client.delete("/api/objects/cup-3")
        assert last.status_code == 409
        assert last.json() == {"error": "the last object cannot be removed (a scene needs one)"}
        assert client.delete("/api/objects/cup-1").status_code == 404
        assert [o["id"] for o in client.get("/api/scene").json()["objects"]] == ["cup-3"]


def test_adding_an_id_in_use_is_409(tmp_path):
    with serving(rooms_db(tmp_path)) as client:
        r = client.post("/api/objects", json={"id": "cup-1", "class": "Cup", "x": 1.0, "y": 1.5})
        assert r.status_code == 409 and r.json() == {"error": "an object 'cup-1' exists already"}


def test_a_busy_store_is_503_for_every_write_and_reads_go_on(tmp_path, monkeypatch):
    monkeypatch.setattr(store_mod, "BUSY_TIMEOUT_MS", 100)  # the wait before "in use"
    db = rooms_db(tmp_path)
    with serving(db) as client:
        other = sqlite3.connect(db, isolation_level=None)
        other.execute("BEGIN IMMEDIATE")  # another process holds the write lock
        try:
            moved = client.patch("/api/objects/cup-1", json={"x": 2.0, "y": 1.0})
            added = client.post("/api/objects", json={"id": "bag-1", "class": "Backpack",
                                                      "x": 1.0, "y": 1.5})  # fmt: skip
            said = client.post("/api/answer", json={"object": "cup-1", "answer": "taro"})
            assert [r.status_code for r in (moved, added, said)] == [503, 503, 503]
            assert "in use by another process" in moved.json()["error"]
            assert client.get("/api/ownership").status_code == 200
        finally:
            other.execute("ROLLBACK")
            other.close()
        assert client.patch("/api/objects/cup-1", json={"x": 2.0, "y": 1.0}).status_code == 200


def test_a_read_only_store_is_503_for_every_write(tmp_path, monkeypatch):
    db = rooms_db(tmp_path)
    monkeypatch.setattr(store_mod, "_writable", lambda path: False)
    with serving(db) as client:
        moved = client.patch("/api/objects/cup-1", json={"x": 2.0, "y": 1.0})
        removed = client.delete("/api/objects/cup-1")
        said = client.post("/api/answer", json={"object": "cup-1", "answer": "taro"})
        assert [r.status_code for r in (moved, removed, said)] == [503, 503, 503]
        assert "read-only" in moved.json()["error"]
        assert client.get("/api/scene").status_code == 200


def test_a_request_without_a_host_header_is_400(tmp_path):
    app = create_app(rooms_db(tmp_path))
    try:
        with running(app, timeout=10) as url:
            host, port = url.removeprefix("http://").split(":")
            with socket.create_connection((host, int(port)), timeout=10) as conn:
                conn.sendall(b"GET /api/scene HTTP/1.0\r\n\r\n")
                data = b""
                while chunk := conn.recv(65536):
                    data += chunk
    finally:
        app.state.store.close()
    head, _, body = data.partition(b"\r\n\r\n")
    assert head.split(b"\r\n")[0].split(b" ")[1] == b"400"
    assert body == b'{"error":"a Host header is required"}'


def test_a_session_answers_through_the_store_alone(rooms):
    """A session over a store and the rules backend: the structured answer is the store's."""
    session = Session(rooms, get_backend("rules", embeddings="off"))
    outcome = session.answer_structured("cup-1", "Taro")
    assert (outcome.effect, outcome.owner, outcome.event.seq) == ("tell", "taro", 1)


# ------------------------------------------------------------------ the session: one write at a time
class OneWriteAtATime:
    """Wraps a store's ``append_many`` (every write goes through it) and counts the writes
    under way at once. The first write waits, up to a while, for a second one to start: the
    session's write lock must keep it out, so the count never passes one."""

    def __init__(self, store: Store, wait: float = 1.5):
        self.real = store.append_many
        self.wait = wait
        self.lock = threading.Lock()
        self.active = self.peak = self.calls = 0
        self.inside = threading.Event()
        self.second = threading.Event()
        store.append_many = self  # type: ignore[method-assign]

    def __call__(self, items: Any) -> Any:
        with self.lock:
            self.active += 1
            self.calls += 1
            first = self.calls == 1
            self.peak = max(self.peak, self.active)
        try:
            if first:
                self.inside.set()
                self.second.wait(self.wait)
            else:
                self.second.set()
            return self.real(items)
        finally:
            with self.lock:
                self.active -= 1


def two_writers(session: Session, first: Any, second: Any, gate: OneWriteAtATime) -> list[Any]:
    """Run ``first`` in a thread, then ``second`` once ``first`` is inside its write."""
    done: list[Any] = [None, None]

    def run(j: int, write: Any) -> None:
        try:
            done[j] = write()
        except Exception as exc:  # handed to the test, which names it
            done[j] = exc

    a = threading.Thread(target=run, args=(0, first))
    a.start()
    assert gate.inside.wait(20)
    b = threading.Thread(target=run, args=(1, second))
    b.start()
    a.join(30)
    b.join(30)
    return done


def test_session_edits_are_written_one_at_a_time(rooms):
    session = Session(rooms, get_backend("rules", embeddings="off"))
    gate = OneWriteAtATime(rooms)
    done = two_writers(session, lambda: session.skip("cup-1"),
                       lambda: session.move_object("cup-2", 3.0, 1.0), gate)  # fmt: skip
    assert [type(d).__name__ for d in done] == ["Event", "Event"], done
    assert gate.peak == 1 and gate.calls == 2
    assert sorted(e.kind for e in rooms.events()) == ["object_moved", "skip"]


def test_session_answers_are_written_one_at_a_time(rooms):
    session = Session(rooms, get_backend("rules", embeddings="off"))
    gate = OneWriteAtATime(rooms)
    done = two_writers(session, lambda: session.answer_structured("cup-1", "taro"),
                       lambda: session.answer_structured("cup-2", "jiro"), gate)  # fmt: skip
    assert [type(d).__name__ for d in done] == ["Outcome", "Outcome"], done
    assert gate.peak == 1 and gate.calls == 2
    assert sorted((e.object_id, e.data["owner"]) for e in rooms.events()) == [
        ("cup-1", "taro"), ("cup-2", "jiro")]  # fmt: skip


def test_a_retried_answer_is_neither_stored_nor_read_again(rooms):
    class Counting:
        def __init__(self) -> None:
            self.rules = get_backend("rules", embeddings="off")
            self.name, self.readings = "counting", 0

        def __getattr__(self, name: str) -> Any:
            return getattr(self.rules, name)

        def understand(self, *args: Any, **kwargs: Any) -> Any:
            self.readings += 1
            return self.rules.understand(*args, **kwargs)

    backend = Counting()
    session = Session(rooms, backend)
    first = session.answer("cup-1", "it's mine", "hanako", idempotency_key="k")
    again = session.answer("cup-1", "it's mine", "hanako", idempotency_key="k")
    assert (first.replayed, again.replayed) == (False, True)
    assert again.event.seq == first.event.seq == 1 and again.owner == "hanako"
    assert backend.readings == 1 and rooms.last_seq() == 1
