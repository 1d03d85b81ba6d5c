"""No loss on a failed write: every file actowl writes is whole or not there, a write the disk
cannot take is one line (CLI) or a 507 (API) and keeps what was there; read-only commands
never modify a store; imports take only what ``export`` writes; groups are groups.

A full disk is simulated with a file-size limit (``RLIMIT_FSIZE``) in a subprocess: writes past
it fail with EFBIG (Python ignores SIGXFSZ), as they would with ENOSPC on a full disk.
"""

from __future__ import annotations

import copy
import hashlib
import json
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import actowl.app.store as store_mod
from actowl.app.store import Store, StoreConfig, answer_event
from actowl.cli.main import app
from actowl.engine.settings import Settings
from actowl.scenes.scene import SceneError, load_scene

ACTOWL = str(Path(sys.executable).parent / "actowl")
PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}
#: Runs argv[2:] (a program) under a file-size limit of argv[1] bytes.
LIMITED = textwrap.dedent(
    """
    import os, resource, signal, sys
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    limit = int(sys.argv[1])
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    os.execv(sys.argv[2], sys.argv[2:])
    """
)


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def limited(limit: int, *args: str, stdin: str = "") -> subprocess.CompletedProcess[str]:
    """``actowl ARGS`` with files limited to ``limit`` bytes."""
    return subprocess.run(
        [sys.executable, "-c", LIMITED, str(limit), ACTOWL, *args],
        input=stdin, capture_output=True, text=True, timeout=180,
    )  # fmt: skip


def one_line_error(r: subprocess.CompletedProcess[str]) -> str:
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("actowl: error: "), r.stderr
    assert "Traceback" not in r.stderr
    return lines[0]


def run_ok(*args: str) -> bool:
    """``actowl ARGS`` without a limit succeeded."""
    return subprocess.run([ACTOWL, *args], capture_output=True, timeout=180).returncode == 0


def leftovers(folder: Path) -> list[str]:
    """Temporary files a write left behind."""
    return sorted(p.name for p in folder.iterdir() if ".tmp" in p.name)


def make_store(path: Path, scene, answers: int) -> None:
    config = StoreConfig(settings=Settings(particles=20), priors=PRIORS)
    ids = [o.id for o in scene.objects]
    with Store.create(path, scene, config, seed=0) as st:
        for i in range(answers):
            who = scene.owners[i % len(scene.owners)]
            st.record_answer(ids[i % len(ids)], text=who, responder=None, owner=who,
                             confidence=1.0, effect="tell")  # fmt: skip


def events_of(path: Path) -> list[dict]:
    with Store.open(path, readonly=True) as st:
        return [e.to_json() for e in st.events()]


# ------------------------------------------------------------------------------------------
# A write the disk cannot take
# ------------------------------------------------------------------------------------------
def test_import_force_that_cannot_be_written_leaves_the_old_store(tmp_path, example_scene):
    """Over a good store, an import too large for the limit: one line, exit 2, and the old
    store byte for byte as it was (it used to be deleted first, then a traceback)."""
    old = tmp_path / "home.sqlite"
    make_store(old, example_scene, 40)
    source = tmp_path / "source.sqlite"
    make_store(source, example_scene, 100)
    export = tmp_path / "source.json"
    with Store.open(source, readonly=True) as st:
        export.write_text(json.dumps(st.export()))
    before, events = digest(old), events_of(old)
    line = one_line_error(limited(36 * 1024, "import", str(export), "--db", str(old), "--force"))
    assert "disk is full" in line and "left as it was" in line, line
    assert digest(old) == before and events_of(old) == events
    assert leftovers(tmp_path) == []
    r = subprocess.run([ACTOWL, "import", str(export), "--db", str(old), "--force"],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 0 and len(events_of(old)) == 100  # without the limit it replaces


def test_a_new_store_that_cannot_be_written_leaves_no_file(tmp_path):
    """``ask`` starting a store, and ``import`` into a new file, under a limit: one line and
    no file (it used to leave a 4 KB file that later runs refused as not a store)."""
    db = tmp_path / "home.sqlite"
    line = one_line_error(limited(24 * 1024, "ask", "example-small-house", "--db", str(db),
                                  "--as", "hanako", stdin="mine\nstop\n"))  # fmt: skip
    assert "disk is full" in line and "no file was made" in line, line
    assert not db.exists() and sorted(p.name for p in tmp_path.iterdir()) == []
    r = subprocess.run([ACTOWL, "ask", "example-small-house", "--db", str(db), "--as", "hanako"],
                       input="mine\nstop\n", capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 0, r.stderr  # the next run starts the store afresh
    export = tmp_path / "home.json"
    with Store.open(db, readonly=True) as st:
        export.write_text(json.dumps(st.export()))
    copy_db = tmp_path / "copy.sqlite"
    one_line_error(limited(24 * 1024, "import", str(export), "--db", str(copy_db)))
    assert not copy_db.exists() and leftovers(tmp_path) == []


def test_export_that_cannot_be_written_leaves_the_old_export(tmp_path, example_scene):
    """An export larger than the limit: one line, the old export as it was, and no partial
    file where there was none (it used to leave truncated, invalid JSON)."""
    db = tmp_path / "home.sqlite"
    make_store(db, example_scene, 120)
    with Store.open(db, readonly=True) as st:
        assert len(json.dumps(st.export(), indent=2)) > 40 * 1024
    old = tmp_path / "old.json"
    old.write_text('{"an": "older export"}\n')
    r = limited(40 * 1024, "export", "--db", str(db), "--out", str(old))
    assert old.read_text() == '{"an": "older export"}\n'
    line = one_line_error(r)
    assert "disk is full" in line and "left as it was" in line, line
    new = tmp_path / "new.json"
    one_line_error(limited(40 * 1024, "export", "--db", str(db), "--out", str(new)))
    assert not new.exists() and leftovers(tmp_path) == []


def test_results_files_are_written_whole_or_not_at_all(tmp_path):
    """The experiments' writer under the limit: the earlier results.json stays as it was."""
    path = tmp_path / "results.json"
    path.write_text('{"earlier": true}\n')
    script = textwrap.dedent(
        """
        import resource, sys
        from pathlib import Path
        from actowl.experiments.report import write_json
        resource.setrlimit(resource.RLIMIT_FSIZE, (16384, 16384))
        try:
            write_json({"runs": ["x" * 100] * 1000}, Path(sys.argv[1]))
        except OSError as exc:
            print(type(exc).__name__, exc.errno)
        """
    )
    r = subprocess.run([sys.executable, "-c", script, str(path)], capture_output=True,
                       text=True, timeout=60)  # fmt: skip
    assert path.read_text() == '{"earlier": true}\n' and leftovers(tmp_path) == []
    assert r.stdout.split() == ["WriteError", "27"], (r.stdout, r.stderr)  # EFBIG


API_WRITER = textwrap.dedent(
    """
    import json, resource, sys
    from fastapi.testclient import TestClient
    from actowl.app.server import create_app
    app = create_app(sys.argv[1])
    client = TestClient(app, base_url="http://127.0.0.1")
    objects = [o["id"] for o in client.get("/api/scene").json()["objects"]]
    owners = ["taro", "hanako", "jiro"]
    declared = client.get("/openapi.json").json()["paths"]["/api/answer"]["post"]["responses"]
    limit = int(sys.argv[2])
    resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.RLIM_INFINITY))
    acked, refused = [], []
    for i in range(300):
        r = client.post("/api/answer",
                        json={"object": objects[i % len(objects)], "answer": owners[i % 3]})
        if r.status_code == 200:
            acked.append(r.json()["seq"])
        else:
            refused.append([r.status_code, r.json().get("error", "")])
            if len(refused) == 3:
                break
    print(json.dumps({"acked": acked, "refused": refused, "declared": sorted(declared)}))
    """
)


def test_a_write_the_disk_cannot_take_is_a_507_and_keeps_every_acknowledged_answer(
    tmp_path, example_scene
):
    """The API under the limit: 507 naming the cause (it was a 500 "cannot rollback - no
    transaction is active"), declared in the schema; the store then opens with exactly the
    answers acknowledged."""
    db = tmp_path / "home.sqlite"
    make_store(db, example_scene, 0)
    r = subprocess.run([sys.executable, "-c", API_WRITER, str(db), str(64 * 1024)],
                       capture_output=True, text=True, timeout=180)  # fmt: skip
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["acked"], out  # some answers fit
    assert [code for code, _ in out["refused"]] == [507, 507, 507], out["refused"]
    assert "507" in out["declared"]
    assert all("disk I/O error" in why and "not kept" in why for _, why in out["refused"])
    with Store.open(db) as st:
        assert [e.seq for e in st.events()] == out["acked"]
        assert st.live().seq == out["acked"][-1]


def test_a_snapshot_that_does_not_fit_does_not_refuse_the_answer(
    tmp_path, example_scene, monkeypatch
):
    """A full disk that takes the events but not the learner snapshot they carry (every
    SNAPSHOT_EVERY-th): the answers are committed without it (they were all refused)."""
    db = tmp_path / "home.sqlite"
    make_store(db, example_scene, 0)

    def full(self, live):
        raise sqlite3.OperationalError("database or disk is full")

    monkeypatch.setattr(Store, "_write_snapshot", full)
    n = store_mod.SNAPSHOT_EVERY + 5
    ids = [o.id for o in example_scene.objects]
    with Store.open(db) as st:
        for i in range(n):
            st.record_answer(ids[i % len(ids)], text="x",
                             responder=None, owner="taro", confidence=1.0, effect="tell")  # fmt: skip
    monkeypatch.undo()
    with Store.open(db) as st:
        assert st.last_seq() == n


# ------------------------------------------------------------------------------------------
# Read-only commands read
# ------------------------------------------------------------------------------------------
def test_export_and_status_do_not_modify_an_older_store(tmp_path, example_scene):
    """A schema-3 store (as an older actowl left it): export and status read it as it is,
    the file byte for byte the same and still version 3 (both used to upgrade it to 4,
    locking the older version out of the file a backup was made of)."""
    db = tmp_path / "old.sqlite"
    make_store(db, example_scene, 3)
    con = sqlite3.connect(db)
    con.execute("PRAGMA user_version = 3")
    con.commit()
    con.close()
    before = digest(db)
    out = tmp_path / "old.json"
    r = subprocess.run([ACTOWL, "export", "--db", str(db), "--out", str(out)],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert len(json.loads(out.read_text())["events"]) == 3
    r = subprocess.run([ACTOWL, "status", "--db", str(db), "--json"], capture_output=True,
                       text=True, timeout=120)  # fmt: skip
    assert r.returncode == 0 and json.loads(r.stdout)["answers_in_effect"] == 3, r.stderr
    assert digest(db) == before
    con = sqlite3.connect(f"{db.resolve().as_uri()}?mode=ro", uri=True)
    assert con.execute("PRAGMA user_version").fetchone()[0] == 3
    con.close()


# ------------------------------------------------------------------------------------------
# Imports take what export writes, nothing else
# ------------------------------------------------------------------------------------------
@pytest.fixture
def export_data(tmp_path, example_scene) -> dict:
    """An export with a lone answer, a batch of three, a batch of two and a lone answer."""
    db = tmp_path / "src.sqlite"
    make_store(db, example_scene, 1)
    with Store.open(db) as st:
        for pairs in ([("cup-2", "jiro"), ("ball-1", "jiro"), ("laptop-1", "taro")],
                      [("cup-3", "taro"), ("book-1", "hanako")]):  # fmt: skip
            time.sleep(0.01)  # two batches, two commit times
            st.append_many([answer_event(o, text="x", responder=None, owner=w, confidence=1.0,
                                         effect="tell") for o, w in pairs])  # fmt: skip
        time.sleep(0.01)
        st.record_answer("bag-1", text="x", responder=None, owner="hanako", confidence=1.0,
                         effect="tell")  # fmt: skip
        data = st.export()
    assert [e.get("batch") for e in data["events"]] == [None, 2, 2, 2, 5, 5, None]
    return data


def _set(path: str, value):
    def change(d):
        *parents, last = path.split(".")
        for key in parents:
            d = d[int(key)] if isinstance(d, list) else d[key]
        if value is DELETE:
            del d[last]
        else:
            d[last] = value

    return change


DELETE = object()
LONG = "x" * 100_000
TAMPERED = {
    # unknown fields: refused, the line names the field
    "a field the export does not have": (_set("comment", "hi"), "'comment'"),
    "a field an event does not have": (_set("events.0.mood", "fine"), "'mood'"),
    "a field the configuration does not have": (_set("config.colour", "red"), "'colour'"),
    # strings longer than MAX_EXPORT_STRING, wherever they are
    "a long scene name": (_set("scene.name", LONG), "scene.name"),
    "a long created": (_set("created", "2025-01-01T00:00:00Z" + LONG), "created"),
    "a long class name in the priors": (_set("config.priors", {LONG: 0.5}), "config.priors"),
    "a long extra field": (_set("events.0.note", LONG), "events[0].note"),
    "created that is no time": (_set("created", "yesterday"), "created"),
    # batch marks
    "a lone answer marked as a batch": (_set("events.0.batch", 1), "batch"),
    "a batch's first mark removed": (_set("events.1.batch", DELETE), "batch"),
    "a batch's last mark removed": (_set("events.3.batch", DELETE), "batch 2"),
    "two batches merged": (
        lambda d: [e.update(batch=2) for e in d["events"][4:6]], "committed apart"
    ),
    "a mark moved": (_set("events.4.batch", 6), "batch"),
}  # fmt: skip


def test_the_untampered_export_imports_with_the_same_beliefs(tmp_path, export_data):
    with Store.import_data(tmp_path / "copy.sqlite", export_data) as copy_:
        assert copy_.export() == export_data
        learner = copy_.learner()
    with Store.open(tmp_path / "src.sqlite", readonly=True) as src:
        assert np.array_equal(learner.owner_probabilities(), src.learner().owner_probabilities())


@pytest.mark.parametrize("name", sorted(TAMPERED))
def test_a_tampered_export_is_refused_in_one_line(tmp_path, export_data, name):
    change, named = TAMPERED[name]
    bad = copy.deepcopy(export_data)
    change(bad)
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(bad))
    db = tmp_path / "bad.sqlite"
    r = CliRunner().invoke(app, ["import", str(f), "--db", str(db)])
    assert r.exit_code == 2 and r.output.count("actowl: error: ") == 1, r.output
    line = r.output.strip().splitlines()[-1]
    assert named in line and len(line) < 400 and "Traceback" not in r.output, line
    assert not db.exists() and leftovers(tmp_path) == []


# ------------------------------------------------------------------------------------------
# Groups: two or more different owners, never all of them
# ------------------------------------------------------------------------------------------
BASE = {"name": "s", "environment": "household", "owners": ["taro", "hanako", "jiro"],
        "objects": [{"id": "cup-1", "class": "Cup", "x": 0.0, "y": 0.0}]}  # fmt: skip


@pytest.mark.parametrize(
    ("groups", "owner", "problem"),
    [
        ([["taro"]], None, "groups[#0]: a group needs at least two different owners"),
        ([["taro", "taro"]], None, "groups[#0]: 'taro' is listed twice"),
        ([["taro", "hanako", "taro"]], None, "groups[#0]: 'taro' is listed twice"),
        ([], ["hanako", "taro", "hanako"], "objects[cup-1].owner: 'hanako' is listed twice"),
    ],
)
def test_a_group_of_one_or_with_a_repeated_member_is_refused(groups, owner, problem):
    data = copy.deepcopy(BASE)
    data["groups"] = groups
    if owner is not None:
        data["objects"][0]["owner"] = owner
    with pytest.raises(SceneError) as info:
        load_scene(data)
    assert info.value.problems == [problem]


def test_groups_that_are_groups_still_load():
    data = {**copy.deepcopy(BASE), "groups": [["taro", "hanako"], ["hanako", "jiro"]]}
    data["objects"][0]["owner"] = ["jiro", "hanako"]
    scene = load_scene(data)
    assert scene.group_labels == ["taro+hanako", "hanako+jiro"]
    one = copy.deepcopy(BASE)
    one["objects"][0]["owner"] = ["taro"]  # an owner list of one name is that owner
    assert load_scene(one).objects[0].owner == "taro"


def test_generate_and_plot_that_cannot_be_written_leave_the_old_files(tmp_path, example_scene):
    """``generate`` and ``plot`` write beside their target and rename when whole: under a
    file-size limit the old scene and the old image stay as they were, one line says why,
    and no partial file is left (they used to write in place)."""
    scene = tmp_path / "home.yaml"
    scene.write_text("an: older scene\n")
    r = limited(4096, "generate", str(scene), "--owners", "5", "--objects", "200", "--seed", "1")
    line = one_line_error(r)
    assert "disk is full" in line and "left as it was" in line, line
    assert scene.read_text() == "an: older scene\n" and leftovers(tmp_path) == []
    db = tmp_path / "home.sqlite"
    make_store(db, example_scene, 3)
    whole = tmp_path / "whole.png"  # the image without a limit, to pick one it exceeds
    assert run_ok("plot", "--db", str(db), "--out", str(whole))
    limit = 40960  # plot opens the store read-only: its 32 KiB shared-memory file still fits
    assert whole.stat().st_size > limit
    whole.unlink()
    image = tmp_path / "map.png"
    image.write_bytes(b"an older image")
    line = one_line_error(limited(limit, "plot", "--db", str(db), "--out", str(image)))
    assert "disk is full" in line and "left as it was" in line, line
    assert image.read_bytes() == b"an older image" and leftovers(tmp_path) == []
