"""Edges of the command line: a port in use, an empty answer, ``--version``, the help's
layout, and a server over a scene that declares no areas."""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import select
import signal
import socket
import subprocess
import sys
from importlib.metadata import version

import httpx
import pytest

import actowl
from actowl.app.server import create_app, running
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.scene import load_scene

EMPTY = "actowl: error: {where}the answer text is empty: give what was answered\n"


def actowl_cmd(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "200", "TERM": "dumb"}
    return subprocess.run(
        [sys.executable, "-m", "actowl", *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )


def run_in_process(args: list[str], monkeypatch: pytest.MonkeyPatch) -> tuple[int, str]:
    """``actowl ARGS`` in this interpreter, on a 200-column terminal: (status, stdout)."""
    from actowl.cli.common import run_app
    from actowl.cli.main import app  # noqa: F401  (registers every command)

    monkeypatch.setenv("COLUMNS", "200")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = run_app(args)
    return code, buf.getvalue()


# -- serve: the address ---------------------------------------------------------------------
def test_serve_on_a_port_in_use_is_one_error_line_and_makes_no_store(tmp_path):
    db = tmp_path / "home.sqlite"
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        res = actowl_cmd("serve", "--db", str(db), "--scene", "example-small-house",
                         "--port", str(port), "--particles", "10")  # fmt: skip
    assert res.returncode == 2, res.stderr
    lines = res.stderr.splitlines()
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith(f"actowl: error: cannot listen on 127.0.0.1:{port}: ")
    assert "in use" in lines[0] and "--port" in lines[0]
    assert "serving" not in res.stderr and res.stdout == ""
    assert not db.exists()  # the address is checked before the store is made


def test_serve_on_an_unknown_host_is_one_error_line():
    res = actowl_cmd("serve", "--db", "never.sqlite", "--host", "no-such-host.invalid",
                     "--token", "a-long-enough-token-0123456789")  # fmt: skip
    assert res.returncode == 2, res.stderr
    lines = res.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        "actowl: error: cannot listen on no-such-host.invalid:8000: "
    ), res.stderr


def test_serve_on_port_0_announces_the_port_it_took_and_answers_there(tmp_path):
    db = tmp_path / "home.sqlite"
    args = ["serve", "--db", str(db), "--scene", "example-small-house", "--port", "0",
            "--particles", "10"]  # fmt: skip
    proc = subprocess.Popen(
        [sys.executable, "-m", "actowl", *args],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
    )
    try:
        ready, _, _ = select.select([proc.stderr], [], [], 120)
        assert ready, "no line from actowl serve"
        assert proc.stderr is not None
        line = proc.stderr.readline()
        served = rf"actowl: serving {re.escape(str(db))} on http://127\.0\.0\.1:(\d+)/\n"
        found = re.fullmatch(served, line)
        assert found, line
        port = int(found.group(1))
        assert port != 0
        r = httpx.get(f"http://127.0.0.1:{port}/api/question", timeout=30)
        assert r.status_code == 200 and r.json()["object"]
    finally:
        proc.send_signal(signal.SIGTERM)
        _, rest = proc.communicate(timeout=60)
    assert "Traceback" not in rest and "error" not in rest, rest


# -- interpret: an empty answer -------------------------------------------------------------
@pytest.mark.parametrize("text", ["", "   ", "\t \n"])
def test_interpret_refuses_an_empty_answer(text):
    res = actowl_cmd("interpret", "example-small-house", "--responder", "hanako", text)
    assert (res.returncode, res.stdout, res.stderr) == (2, "", EMPTY.format(where=""))
    res = actowl_cmd("interpret", "example-small-house", text, "--json")
    assert (res.returncode, res.stdout, res.stderr) == (2, "", EMPTY.format(where=""))


def test_interpret_batch_refuses_an_empty_answer_on_its_line():
    lines = [{"text": "it's mine", "responder": "taro"}, {"text": "  ", "responder": "taro"},
             {"text": "shared"}]  # fmt: skip
    res = actowl_cmd("interpret", "example-small-house", "--batch",
                     stdin="".join(json.dumps(item) + "\n" for item in lines))  # fmt: skip
    assert res.returncode == 2
    assert res.stderr == EMPTY.format(where="stdin line 2: ")
    assert [json.loads(x)["owner"] for x in res.stdout.splitlines()] == ["taro"]


# -- --version ------------------------------------------------------------------------------
def test_version_prints_the_installed_version():
    res = actowl_cmd("--version")
    assert (res.returncode, res.stdout, res.stderr) == (0, f"actowl {version('actowl')}\n", "")
    assert version("actowl") == actowl.__version__  # one version, in the metadata and the code


def test_version_is_in_the_top_level_help(monkeypatch):
    code, text = run_in_process(["--help"], monkeypatch)
    assert code == 0 and "--version" in text and "Print the version" in text


# -- --help: the research options apart, no type tags ---------------------------------------
def test_ask_help_lists_everyday_options_first_and_research_options_under_their_heading(
    monkeypatch,
):
    code, text = run_in_process(["ask", "--help"], monkeypatch)
    assert code == 0
    heading = text.index("Research options")
    for everyday in ("--db", "--as", "--confidence", "--backend", "--preset"):
        assert text.index(everyday) < heading, everyday
    for research in ("--particles", "--selector", "--weights", "--calibration"):
        assert text.index(research) > heading, research
    assert not re.search(r"<(str|bool|int|float|path)\b", text), text
    assert re.search(r"--db +TEXT ", text) and re.search(r"--particles +INTEGER ", text)


@pytest.mark.parametrize("command", ["simulate", "ownership", "serve", "experiment", "benchmark"])
def test_every_command_with_learner_options_puts_them_under_the_heading(command, monkeypatch):
    code, text = run_in_process([command, "--help"], monkeypatch)
    assert code == 0
    assert text.count("Research options") == 1
    row = re.search(r"--particles +INTEGER ", text)  # the option's row, not a mention
    assert row is not None and row.start() > text.index("Research options")
    assert text.index("--help ") < text.index("Research options")


def test_no_help_shows_python_type_tags(monkeypatch):
    """Every command's and ``edit`` subcommand's ``--help``: click's value names, no ``<str>``,
    and a flag shows no value at all."""
    import typer

    from actowl.cli.common import app

    group = typer.main.get_command(app)
    paths = []
    for name, cmd in group.commands.items():  # type: ignore[attr-defined]
        subs = getattr(cmd, "commands", None)
        paths += [[name, sub] for sub in subs] if subs else [[name]]
    assert len(paths) > 15 and ["edit", "add"] in paths
    for path in [[], *paths]:
        code, text = run_in_process([*path, "--help"], monkeypatch)
        assert code == 0, path
        assert not re.search(r"<[a-z][a-z \[\]]*>", text), (path, text)
        assert re.search(r"--help +Show this message", text), path


# -- the server over a scene without areas --------------------------------------------------
NO_AREAS = """\
name: no-areas
environment: household
owners: [taro, hanako]
objects:
  - {id: cup-1, class: Cup, x: 0.5, y: 1.0, color: red, owner: taro}
  - {id: cup-2, class: Cup, x: 3.0, y: 2.0, color: blue, owner: hanako}
  - {id: clock-1, class: Clock, x: 1.5, y: 0.0, owner: shared}
"""


def test_the_server_serves_a_scene_that_declares_no_areas(tmp_path):
    path = tmp_path / "no-areas.yaml"
    path.write_text(NO_AREAS)
    scene = load_scene(path)
    assert not scene.areas
    db = tmp_path / "home.sqlite"
    config = StoreConfig(settings=Settings(particles=20), priors={"Clock": 0.1})
    Store.create(db, scene, config, seed=0).close()
    app = create_app(db)
    try:
        with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=10) as client:
            assert client.get("/").status_code == 200
            q = client.get("/api/question")
            assert q.status_code == 200 and q.json()["object"] in ("cup-1", "cup-2", "clock-1")
            # no areas to name: a move without one is taken, one naming an area is refused
            assert client.patch("/api/objects/cup-1", json={"x": 1.0, "y": 1.5}).status_code == 200
            r = client.patch("/api/objects/cup-2", json={"x": 1.0, "y": 1.5, "area": "kitchen"})
            assert r.status_code == 422
    finally:
        app.state.store.close()
