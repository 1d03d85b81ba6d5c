"""Stores that fail safe: foreign, damaged, read-only and poisoned files; ``actowl check``;
imports that refuse malformed exports. Nothing here may leave a file changed."""

from __future__ import annotations

import copy
import hashlib
import json
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

import actowl.app.store as store_mod
from actowl.app.health import check_store
from actowl.app.store import (
    Store,
    StoreConfig,
    StoreError,
    StoreUnavailable,
)
from actowl.cli.main import app
from actowl.engine.settings import Settings

PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}
ACTOWL = str(Path(sys.executable).parent / "actowl")


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def run(*args: str, stdin: str = "") -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [ACTOWL, *args], input=stdin, capture_output=True, text=True, timeout=120
    )  # fmt: skip


def one_line_error(r: subprocess.CompletedProcess[str]) -> str:
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("actowl: error: "), r.stderr
    assert "Traceback" not in r.stderr
    return lines[0]


def make_store(path: Path, scene, answers: int = 3) -> None:
    with Store.create(
        path, scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS), seed=0
    ) as st:
        for oid, who in [("cup-1", "hanako"), ("cup-2", "jiro"), ("book-1", "taro")][:answers]:
            st.record_answer(oid, text=who, responder=None, owner=who, confidence=1.0,
                             effect="tell")  # fmt: skip


@pytest.fixture
def foreign(tmp_path):
    p = tmp_path / "notes.sqlite"
    db = sqlite3.connect(p)
    db.execute("CREATE TABLE notes (id INTEGER PRIMARY KEY, text TEXT)")
    db.execute("INSERT INTO notes (text) VALUES ('keep me')")
    db.execute("PRAGMA user_version = 7")
    db.commit()
    db.close()
    return p


def test_a_foreign_sqlite_file_is_never_modified(tmp_path, foreign):
    before = digest(foreign)
    for args in (
        ("resolve", "bring me my cup", "--db", str(foreign)),
        ("ask", "--db", str(foreign), "--as", "hanako"),
        ("check", "--db", str(foreign)),
        ("export", "--db", str(foreign), "--out", "-"),
        ("edit", "remove", "cup-1", "--db", str(foreign)),
        ("edit", "policy", "--db", str(foreign), "--max-age-days", "3"),
        ("plot", "--db", str(foreign), "--out", str(tmp_path / "m.png")),
        ("serve", "--db", str(foreign), "--port", "0"),
    ):
        line = one_line_error(run(*args, stdin="mine\n"))
        assert "not an actowl store" in line, args
    assert digest(foreign) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.sqlite"]  # no -wal, -shm
    export = tmp_path / "e.json"
    export.write_text(json.dumps({"format": "actowl-store"}))
    line = one_line_error(run("import", str(export), "--db", str(foreign), "--force"))
    assert "missing" in line and digest(foreign) == before


def test_junk_and_empty_files_are_refused(tmp_path):
    junk = tmp_path / "junk.sqlite"
    junk.write_bytes(b"this is not sqlite at all" * 100)
    empty = tmp_path / "empty.sqlite"
    empty.write_bytes(b"")
    for p in (junk, empty):
        before = digest(p)
        assert "not an actowl store" in one_line_error(run("resolve", "my cup", "--db", str(p)))
        assert "not an actowl store" in one_line_error(run("ask", "--db", str(p)))
        assert digest(p) == before


def test_a_damaged_page_gives_one_line_and_leaves_the_file_alone(tmp_path, example_scene):
    p = tmp_path / "h.sqlite"
    make_store(p, example_scene)
    size = p.stat().st_size
    page = 4096
    assert size >= 4 * page
    data = bytearray(p.read_bytes())
    data[2 * page : 3 * page] = bytes(page)  # a zeroed b-tree page
    p.write_bytes(bytes(data))
    before = digest(p)
    for args in (("resolve", "my cup", "--db", str(p)), ("ask", "--db", str(p), "--as", "taro"),
                 ("edit", "remove", "cup-1", "--db", str(p)), ("serve", "--db", str(p))):  # fmt: skip
        line = one_line_error(run(*args))
        assert "damaged" in line, line
    r = run("check", "--db", str(p), "--json")
    assert r.returncode == 1 and "Traceback" not in r.stderr
    report = json.loads(r.stdout)
    assert report["healthy"] is False and report["integrity"] != "ok"
    assert digest(p) == before


def test_a_read_only_store_serves_reads_and_refuses_writes(tmp_path, example_scene, monkeypatch):
    """The tests run as root, for whom file permissions do not bind; the store's own
    writability check is what makes the decision, so it is the one faked here."""
    p = tmp_path / "h.sqlite"
    make_store(p, example_scene)
    Store.open(p).close()
    before = digest(p)
    monkeypatch.setattr(store_mod, "_writable", lambda path: False)
    with pytest.raises(StoreUnavailable, match="read-only"):
        Store.open(p)
    runner = CliRunner()
    r = runner.invoke(app, ["ask", "--db", str(p), "--as", "hanako"], input="mine\n")
    assert r.exit_code == 2 and "read-only" in r.output and "Traceback" not in r.output
    r = runner.invoke(app, ["resolve", "bring me my cup", "--db", str(p), "--speaker", "hanako",
                            "--json"])  # fmt: skip
    data = json.loads(r.stdout)  # exit 1 when no object is chosen (docs/interface.md)
    assert r.exit_code == (0 if data["object"] else 1) and "clarification" in data
    from fastapi.testclient import TestClient

    from actowl.app.server import create_app

    client = TestClient(create_app(p, allowed_hosts=["testserver"]))
    assert client.get("/api/ownership").status_code == 200
    r = client.post("/api/answer", json={"object": "cup-3", "answer": "taro"})
    assert r.status_code == 503 and "read-only" in r.json()["error"]
    client.app.state.store.close()
    assert digest(p) == before


def test_a_store_poisoned_by_an_older_version_opens_and_can_be_repaired(tmp_path, example_scene):
    p = tmp_path / "h.sqlite"
    make_store(p, example_scene)
    db = sqlite3.connect(p)  # what an older actowl committed: a move to x = 1e9
    db.execute(
        "INSERT INTO events (kind, object_id, data, time, seen_at) VALUES ('object_moved',"
        " 'cup-1', ?, '2025-01-01T00:00:00.000Z', '2025-01-01T00:00:00.000Z')",
        (json.dumps({"x": 1e9, "y": 0.0, "area": None}),),
    )
    db.commit()
    db.close()
    r = run("check", "--db", str(p))
    assert r.returncode == 1 and "event 4 (object_moved) is left out" in r.stdout
    assert "must be within" in r.stdout
    r = run("resolve", "bring me my cup", "--db", str(p), "--speaker", "hanako", "--json")
    data = json.loads(r.stdout)  # exit 1 when no object is chosen (docs/interface.md)
    assert r.returncode == (0 if data["object"] else 1) and "clarification" in data
    r = run("edit", "remove", "cup-1", "--db", str(p))
    assert r.returncode == 0, r.stderr
    r = run("check", "--db", str(p), "--json")
    report = json.loads(r.stdout)
    assert report["objects"] == len(example_scene.objects) - 1
    assert report["left_out"] == [
        "event 4 (object_moved) is left out: objects[cup-1].x: must be within ±10000"
    ]


def test_the_poisoning_move_is_refused_before_it_is_committed(tmp_path, example_scene):
    p = tmp_path / "h.sqlite"
    make_store(p, example_scene)
    for x in ("1e9", "500", "nan", "inf"):
        one_line_error(run("edit", "move", "cup-1", "--db", str(p), "--x", x, "--y", "0"))
    with Store.open(p) as st:
        assert st.last_seq() == 3
        with pytest.raises(store_mod.SceneError, match="must be within"):
            st.add_object({"id": "mug-9", "class": "Cup", "x": 0.0, "y": 2.2e286})
        with pytest.raises(store_mod.SceneError, match="off the map"):
            st.add_object({"id": "mug-9", "class": "Cup", "x": 0.0, "y": 80.0})
        assert st.last_seq() == 3


def test_check_reports_what_a_healthy_store_holds(tmp_path, example_scene):
    p = tmp_path / "h.sqlite"
    make_store(p, example_scene)
    report = check_store(p)
    assert report["healthy"] and report["problems"] == []
    assert report["schema_version"] == store_mod.SCHEMA_VERSION and report["integrity"] == "ok"
    assert report["events"] == {"total": 3, "answer": 3}
    assert report["answers_in_effect"] == 3 and report["objects"] == len(example_scene.objects)
    assert report["snapshot"] == "current"
    r = run("check", "--db", str(p))
    assert r.returncode == 0 and "healthy" in r.stdout and "snapshot: current" in r.stdout
    line = one_line_error(run("check", "--db", str(tmp_path / "missing.sqlite")))
    assert "no such store" in line


# ------------------------------------------------------------------------------------------
# Import
# ------------------------------------------------------------------------------------------
def _export(tmp_path, example_scene) -> dict:
    p = tmp_path / "src.sqlite"
    make_store(p, example_scene)
    with Store.open(p) as st:
        st.move_object("cup-1", 1.0, -0.5)
        st.add_object({"id": "bag-2", "class": "Backpack", "x": 0.9, "y": -2.4})
        st.record_undo()
        return st.export()


def _breakages() -> list[tuple[str, object]]:
    def event(j, **change):
        def f(d):
            d["events"][j].update(change)

        return f

    def drop(j, key):
        def f(d):
            del d["events"][j][key]

        return f

    return [
        ("missing owner", drop(0, "owner")),
        ("owner not in the scene", event(0, owner="bob")),
        ("unknown object", event(1, object="nope")),
        ("confidence as text", event(0, confidence="0.9")),
        ("seq that does not increase", event(2, seq=1)),
        ("seq as text", event(0, seq="1")),
        ("move off the map", event(3, x=1e300)),
        ("move coordinate as text", event(3, x="1.0")),
        ("added object without fields", drop(4, "fields")),
        ("undo of an event that is not an answer", event(5, undoes=4)),
        ("responder not an owner", event(0, responder="mallory")),
        ("bad seen_at", event(0, seen_at="yesterday")),
        ("events not a list", lambda d: d.update(events={"0": {}})),
        ("seed as text", lambda d: d.update(seed="0")),
        ("particles far too many", lambda d: d["config"]["settings"].update(particles=10**9)),
        ("scene owner reserved", lambda d: d["scene"].update(owners=["taro", "unknown"])),
        ("object id not text", event(1, object=["cup-2"])),
    ]


@pytest.mark.parametrize("name", [n for n, _ in _breakages()])
def test_import_refuses_a_malformed_export(tmp_path, example_scene, name):
    good = _export(tmp_path, example_scene)
    Store.import_data(tmp_path / "ok.sqlite", good).close()  # the unbroken export imports
    bad = copy.deepcopy(good)
    dict(_breakages())[name](bad)
    with pytest.raises(StoreError) as info:
        Store.import_data(tmp_path / "bad.sqlite", bad)
    assert "\n" not in str(info.value)
    assert not (tmp_path / "bad.sqlite").exists()
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    r = CliRunner().invoke(app, ["import", str(f), "--db", str(tmp_path / "bad2.sqlite")])
    assert r.exit_code == 2 and r.output.count("actowl: error: ") == 1, r.output
    assert "Traceback" not in r.output and not (tmp_path / "bad2.sqlite").exists()
