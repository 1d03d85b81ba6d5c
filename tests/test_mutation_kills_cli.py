"""The command line's documented edges that no other test pinned: Ctrl-C and an aborted
prompt exit 130 with one line, ``actowl`` alone prints its help and exits 0, a learner option
given as 0 is given, ``--preset`` on an existing store is refused, the run options are
refused before anything runs (one line, no "trials to run"), the progress bar draws nothing
off a terminal but keeps count, and ``host:port`` puts an IPv6 address in brackets.

Each test pins a behaviour that a mutant of ``benchmarks/mutants.toml`` (``cli-*``,
``options-*``, ``run-options-*``, ``no-bar-*``, ``task-progress-*``, ``serve-*``) changes.
"""

from __future__ import annotations

import io
import os
import subprocess
import sys

import pytest
import typer
from rich.console import Console
from typer.testing import CliRunner

import actowl.cli.main as cli_main
from actowl.cli.common import run_app
from actowl.cli.experiment import task_progress
from actowl.cli.options import learner_options
from actowl.cli.store import address
from actowl.engine.settings import PRESETS, Settings

SCENE = "example-small-house"


def actowl(*args: str, stdin: str = "") -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "actowl", *args], input=stdin,
                          capture_output=True, text=True, timeout=120,
                          env={**os.environ, "COLUMNS": "200"})  # fmt: skip


# -- common.py: interrupted, and no arguments ------------------------------------------------
@pytest.mark.parametrize("stop", [KeyboardInterrupt, typer.Abort], ids=["ctrl-c", "abort"])
def test_an_interrupted_command_is_one_line_and_exit_130(monkeypatch, capsys, stop):
    def interrupted(path: str):
        raise stop()

    monkeypatch.setattr(cli_main, "resolve_scene", interrupted)
    assert run_app(["simulate", SCENE, "--trials", "1"]) == 130
    captured = capsys.readouterr()
    assert (captured.out, captured.err) == ("", "actowl: error: interrupted\n")


def test_actowl_alone_prints_its_help_on_stdout_and_exits_0():
    res = actowl()
    assert (res.returncode, res.stderr) == (0, ""), res.stderr
    assert "Usage: " in res.stdout and "simulate" in res.stdout and "experiment" in res.stdout


# -- options.py: the learner options as given ------------------------------------------------
def _settings_of(args: list[str], **options) -> Settings:
    app = typer.Typer()
    seen: list[Settings] = []

    @app.command()
    @learner_options(**options)
    def show(settings: Settings = None) -> None:
        seen.append(settings)

    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    return seen[0]


def test_a_learner_option_given_as_zero_is_given():
    base = _settings_of([])
    assert base == PRESETS["paper"] and base.skip_cooldown == 3
    assert _settings_of(["--skip-cooldown", "0"]).skip_cooldown == 0
    assert _settings_of(["--reask-limit", "0", "--reliability", "learn"]).reask_limit == 0
    recommended = _settings_of([], default_preset="recommended")
    assert recommended == PRESETS["recommended"]


def test_preset_on_an_existing_store_is_refused(tmp_path):
    db = tmp_path / "home.sqlite"
    made = actowl("ask", SCENE, "--db", str(db), "--as", "hanako", "--particles", "10",
                  stdin="stop\n")  # fmt: skip
    assert made.returncode == 0, made.stderr
    res = actowl("ask", "--db", str(db), "--as", "hanako", "--preset", "paper", stdin="stop\n")
    assert res.returncode == 2, res.stderr
    assert res.stderr.startswith("actowl: error: --preset applies only to a new store: ")
    assert res.stderr.count("\n") == 1


# -- experiment.py: the run options, refused before anything runs ----------------------------
@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--workers", "0"], "--workers must be at least 1"),
        (["--scheduler", "tcp://127.0.0.1:9"], "--scheduler needs --backend dask"),
    ],
)
def test_a_run_option_is_refused_in_one_line_before_any_trial(tmp_path, capsys, args, message):
    out = tmp_path / "o"
    assert run_app(["experiment", "exp1", *args, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.err == f"actowl: error: {message}\n"  # no "actowl: 40 trials to run"
    assert not out.exists()


def test_off_a_terminal_the_progress_bar_draws_nothing_and_keeps_count():
    drawn = io.StringIO()
    console = Console(file=drawn)
    assert not console.is_terminal
    with task_progress(console) as bar:
        task = bar.add_task("trials", total=5)
        bar.update(task, advance=1, description="exp1 actowl")
        bar.update(task, advance=2)
        bar.advance(task, 1)
        assert bar.tasks[task].completed == 4 and bar.tasks[task].total == 5
        bar.update(task, completed=5)
        assert bar.tasks[task].completed == 5
    assert drawn.getvalue() == ""


# -- main.py: interpret's responder ---------------------------------------------------------
def test_interpret_refuses_a_responder_who_is_not_an_owner():
    owners = "(taro, hanako, jiro)"
    res = actowl("interpret", SCENE, "--responder", "bob", "mine", "--json")
    assert (res.returncode, res.stdout, res.stderr) == (
        2, "", f"actowl: error: --responder: 'bob' is not in owners {owners}\n"
    )  # fmt: skip
    res = actowl("interpret", SCENE, "--batch", stdin='{"text": "mine", "responder": "bob"}\n')
    assert (res.returncode, res.stdout, res.stderr) == (
        2, "", f"actowl: error: stdin line 1: responder: 'bob' is not in owners {owners}\n"
    )  # fmt: skip


# -- store.py: host:port -----------------------------------------------------------------
def test_an_ipv6_address_is_put_in_brackets():
    assert address("::1", 8000) == "[::1]:8000"
    assert address("[::1]", 80) == "[::1]:80"
    assert address("127.0.0.1", 8000) == "127.0.0.1:8000"
    assert address(" localhost ", 0) == "localhost:0"


# -- store.py: serve's token, refused before anything is served ------------------------------
def test_serve_refuses_two_tokens_and_a_token_file_others_may_read(tmp_path):
    # no --scene: a token that were taken would end at "give the scene file", not serve
    db = str(tmp_path / "never.sqlite")
    token = tmp_path / "token"
    token.write_text("abc\n")
    token.chmod(0o600)
    both = actowl("serve", "--db", db, "--port", "0", "--token", "abc", "--token-file", str(token))
    assert (both.returncode, both.stderr) == (
        2, "actowl: error: --token and --token-file: give one of them\n"
    )  # fmt: skip
    for mode in (0o604, 0o644, 0o602):
        token.chmod(mode)
        res = actowl("serve", "--db", db, "--port", "0", "--token-file", str(token))
        assert (res.returncode, res.stderr) == (
            2, f"actowl: error: --token-file: {token} can be read or written by other users; "
            f"chmod o-rwx {token}\n",
        ), oct(mode)  # fmt: skip
