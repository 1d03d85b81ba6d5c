"""A store file holds no code: whatever its snapshot row holds, no command runs any of it.

The snapshot's key and digest are hashes of public data, so anyone can write a snapshot row a
store accepts as its own. These tests do: a pickle that reaches ``subprocess.Popen`` through
the dotted name ``np.f2py.subprocess.Popen`` of a module the earlier restricted unpickler
allowed, a pickle of ``os.system``, and ``.npz`` archives that do not validate. Every command
that opens a store (and the HTTP app) must work, run nothing, rebuild the learner from the log,
and ``check`` must name the snapshot.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import pickle
import shlex
import sqlite3
import zipfile

import numpy as np
import pytest
from typer.testing import CliRunner

from actowl.app.health import check_store
from actowl.app.store import Store, StoreConfig, snapshot_key
from actowl.cli.main import app
from actowl.engine.settings import Settings

PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}


def _dotted_gadget() -> tuple[bytes, bytes, bool]:
    """A dotted name from a module the earlier unpickler allowed to a command runner: numpy 2
    (the newest) resolves ``np.f2py`` as an attribute, numpy 1.26 (the lowest supported) does
    not, and there the module ``actowl.engine.heap``'s ``os.system`` does the same."""
    import actowl.scenes.generate as generate

    try:
        generate.np.f2py.subprocess.Popen  # noqa: B018  (does the attribute path resolve?)
    except AttributeError:
        return b"actowl.engine.heap", b"os.system", False
    return b"actowl.scenes.generate", b"np.f2py.subprocess.Popen", True


def popen_pickle(argv: list[str]) -> bytes:
    """A protocol-4 pickle, written opcode by opcode, of ``subprocess.Popen(argv)`` reached as
    ``actowl.scenes.generate`` → ``np.f2py.subprocess.Popen`` (or of ``os.system`` reached
    through ``actowl.engine.heap`` where numpy has no such attribute path)."""
    module, name, popen = _dotted_gadget()
    out = b"\x80\x04"  # PROTO 4: GLOBAL names may be dotted paths through attributes
    out += b"c" + module + b"\n" + name + b"\n"  # GLOBAL
    args = [argv] if popen else [" ".join(shlex.quote(a) for a in argv)]
    out += b"("  # MARK
    for arg in args:
        if isinstance(arg, list):
            out += b"]("  # EMPTY_LIST, MARK
            for item in arg:
                enc = item.encode()
                out += b"X" + len(enc).to_bytes(4, "little") + enc  # BINUNICODE
            out += b"e"  # APPENDS
        else:
            enc = arg.encode()
            out += b"X" + len(enc).to_bytes(4, "little") + enc
    out += b"tR."  # TUPLE, REDUCE, STOP
    return out


class _System:
    def __init__(self, command: str):
        self.command = command

    def __reduce__(self):
        return (os.system, (self.command,))


@pytest.fixture
def db(tmp_path, example_scene):
    path = tmp_path / "home.sqlite"
    cfg = StoreConfig(settings=Settings(particles=20), priors=PRIORS)
    with Store.create(path, example_scene, cfg, seed=1) as st:
        st.record_answer("cup-1", text="mine", responder="hanako", owner="hanako",
                         confidence=1.0, effect="tell")  # fmt: skip
        assert st.save_snapshot()
    return path


def plant(db, data: bytes, key: str | None = None) -> None:
    """Write ``data`` as the snapshot, under the key and digest the store computes."""
    if key is None:
        with Store.open(db, readonly=True) as st:
            key = snapshot_key(st)
    raw = sqlite3.connect(db)
    with raw:
        raw.execute(
            "UPDATE snapshot SET key = ?, digest = ?, data = ?",
            (key, hashlib.sha256(data).hexdigest(), data),
        )
    raw.close()


def snapshot_data(db) -> bytes:
    with Store.open(db, readonly=True) as st:
        return st.read_snapshot()[4]


def cli(*args: str, stdin: str | None = None):
    return CliRunner().invoke(app, [str(a) for a in args], input=stdin)


def test_the_gadget_is_real(tmp_path):
    """The pickle below runs its command when unpickled as the earlier store did (as a
    protocol-4 pickle, through a dotted name): what the other tests plant is a live exploit."""
    marker = tmp_path / "ran"
    data = popen_pickle(["touch", str(marker)])
    ran = pickle.loads(data)
    if hasattr(ran, "wait"):  # a Popen (os.system has already waited)
        ran.wait()
    assert marker.exists()


GADGETS = {
    "popen via a dotted name": lambda marker: popen_pickle(["touch", str(marker)]),
    "os.system": lambda marker: pickle.dumps(_System(f"touch {marker}"), protocol=5),
}


@pytest.mark.parametrize("gadget", list(GADGETS))
def test_no_command_runs_a_pickled_snapshot(db, tmp_path, gadget):
    from fastapi.testclient import TestClient

    from actowl.app.server import create_app

    marker = tmp_path / "marker"
    data = GADGETS[gadget](marker)
    commands = {
        "check": (("check", "--db", db), None, {1}),  # 1: it names a problem
        "status": (("status", "--db", db), None, {0}),
        # 0 with an object chosen, 1 with a question back (two cups are hanako's enough)
        "resolve": (
            ("resolve", "--db", db, "--speaker", "hanako", "bring me my cup"),
            None,
            {0, 1},
        ),
        "ask": (("ask", "--db", db, "--as", "hanako"), "it's mine\nstop\n", {0}),
        "export": (("export", "--db", db, "--out", "-"), None, {0}),
    }
    for name, (args, stdin, status) in commands.items():
        plant(db, data)  # again: a command that writes replaces the snapshot
        result = cli(*args, stdin=stdin)
        assert result.exit_code in status, (name, result.output)
        assert result.exception is None or isinstance(result.exception, SystemExit), name
        assert not marker.exists(), f"{name} ran the snapshot's code"
        if name == "check":
            assert "snapshot: old format (a pickle, never read" in result.output
            assert "problem: the learner snapshot is a pickle" in result.output
        if name == "ask":  # it wrote: the pickle is replaced by data, which the next open uses
            assert snapshot_data(db).startswith(b"PK\x03\x04")
            with Store.open(db, readonly=True) as st:
                assert st.live().source == "snapshot"
                assert st.live().learner.answers["cup-1"] == "hanako"
        if name == "export":
            assert json.loads(result.stdout)["events"][0]["object"] == "cup-1"

    plant(db, data)
    application = create_app(db)
    try:
        with TestClient(application, base_url="http://127.0.0.1") as client:
            assert client.get("/api/ownership").status_code == 200
            assert client.get("/api/question").status_code == 200
    finally:
        application.state.store.close()
    assert not marker.exists(), "the HTTP app ran the snapshot's code"
    report = check_store(db)  # the app wrote a snapshot of data on closing
    assert report["healthy"] and report["snapshot"] == "current"


def test_a_pickle_of_an_earlier_version_is_a_note_and_replaced(db, tmp_path):
    """An old store's snapshot (a pickle under an earlier version's key) is never read: the
    learner is rebuilt, ``check`` says so without calling the store unhealthy, and the next
    command that writes replaces it."""
    marker = tmp_path / "marker"
    plant(db, GADGETS["os.system"](marker), key="the key of an earlier version")
    report = check_store(db)
    assert report["healthy"] and report["snapshot"].startswith("old format (a pickle")
    assert any("pickle from an earlier version" in n for n in report["notes"])
    with Store.open(db) as st:
        assert st.live().source == "rebuilt"
    assert not marker.exists()
    with Store.open(db) as st:  # written on closing the store that rebuilt
        assert st.live().source == "snapshot"


def _archive(members: dict[str, np.ndarray], *, compress: bool = False) -> bytes:
    buf = io.BytesIO()
    method = zipfile.ZIP_DEFLATED if compress else zipfile.ZIP_STORED
    with zipfile.ZipFile(buf, "w", method) as zf:
        for name, array in members.items():
            with zf.open(f"{name}.npy", "w") as f:
                np.lib.format.write_array(f, array, allow_pickle=True)
    return buf.getvalue()


def _tree(root) -> np.ndarray:
    text = json.dumps({"format": "actowl-learner", "version": 1, "root": root})
    return np.frombuffer(text.encode(), dtype=np.uint8)


def invalid_snapshots(marker, good: bytes) -> dict[str, bytes]:
    """Snapshot rows that are not pickles and do not validate (``good``: a valid one)."""
    from actowl.engine.snapshot import dumps

    return {
        # numpy's own way to a pickle: an object array in the archive
        "an object array": _archive(
            {"tree": _tree({"array": 0}), "a0": np.array([_System(f"touch {marker}")], object)}
        ),
        "a class by a dotted name": _archive(
            {"tree": _tree({"object": ["actowl.scenes.generate.np.f2py.subprocess.Popen", {}]})}
        ),
        "an unknown class": _archive({"tree": _tree({"object": ["Popen", {"args": ["id"]}]})}),
        "not a learner": dumps({"learner": [1, 2, 3]}),
        "a compressed member": _archive({"tree": _tree(None)}, compress=True),
        "cut short": good[: len(good) // 2],
        "not a snapshot at all": b"id\n",
    }


def test_a_snapshot_that_does_not_validate_is_rebuilt_and_named(db, tmp_path):
    marker = tmp_path / "marker"
    for what, data in invalid_snapshots(marker, snapshot_data(db)).items():
        plant(db, data)
        report = check_store(db)
        assert report["snapshot"].startswith("did not validate ("), (what, report["snapshot"])
        assert report["snapshot"].endswith("); rebuilt from the log"), what
        assert any(
            p.startswith("the learner snapshot did not validate") for p in report["problems"]
        )
        result = cli("check", "--db", db)
        assert result.exit_code == 1 and "snapshot: did not validate (" in result.output, what
        with Store.open(db, readonly=True) as st:
            live = st.live()
            assert live.source == "rebuilt", what
            assert live.learner.answers == {"cup-1": "hanako"}
        assert cli("status", "--db", db).exit_code == 0, what
        assert not marker.exists(), what
    # a missing snapshot is another line
    raw = sqlite3.connect(db)
    with raw:
        raw.execute("DELETE FROM snapshot")
    raw.close()
    assert check_store(db)["snapshot"] == "none"
