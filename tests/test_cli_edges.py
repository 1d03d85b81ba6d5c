"""Edges of the command line: a port in use, an empty answer, ``--version``, the help's
layout, and a server over a scene that declares no areas."""

from __future__ import annotations

import contextlib
import io
import json
import os
import subprocess
import sys
from importlib.metadata import version

import pytest

import actowl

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
