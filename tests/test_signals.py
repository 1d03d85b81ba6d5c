"""Stopping a run: SIGTERM and SIGINT end ``actowl experiment`` and ``actowl benchmark``
with the finished trials written (marked incomplete) and no worker process left behind.

Each test starts the command in a session of its own, waits (bounded) until its progress
line on stderr says trials have finished, sends one signal to the command's process only
(not to its workers, as ``kill PID`` or a supervisor does) and then reads what it wrote and
looks in /proc for any process still in that session.
"""

from __future__ import annotations

import contextlib
import json
import os
import queue
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ACTOWL = str(Path(sys.executable).parent / "actowl")
WAIT = 120.0  # seconds, for the first finished trials and for the exit

#: command, the stderr line that says trials have finished (group 1: how many)
RUNS = {
    "experiment": (
        ["experiment", "exp1", "--workers", "2"],
        re.compile(r"^actowl: (\d+)/\d+ trials"),
    ),
    "experiment-dask": (
        ["experiment", "exp1", "--workers", "2", "--backend", "dask"],
        re.compile(r"^actowl: (\d+)/\d+ trials"),
    ),
    # --quick is a couple of seconds; more particles keep it running well past the first line
    "benchmark": (
        ["benchmark", "--quick", "--workers", "2", "--particles", "2000"],
        re.compile(r"^actowl: benchmark: (\d+)/\d+ tasks"),
    ),
}
#: the documented exit status after each signal (docs/experiments.md)
STATUS = {signal.SIGINT: 130, signal.SIGTERM: 143}


def _session_processes(sid: int) -> list[str]:
    """The live (not zombie) processes of session ``sid``: ``"pid name"`` each."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:  # ended meanwhile
            continue
        name = stat[stat.index("(") + 1 : stat.rindex(")")]
        fields = stat[stat.rindex(")") + 2 :].split()
        state, session = fields[0], int(fields[3])
        if session == sid and state != "Z":
            found.append(f"{entry.name} {name}")
    return found


def _stop_midway(run: str, signum: int, out: Path) -> tuple[int, str, list[str]]:
    """Start ``RUNS[run]``, send ``signum`` once trials have finished; (status, stderr, left)."""
    args, progress = RUNS[run]
    proc = subprocess.Popen(
        [ACTOWL, *args, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    lines: queue.Queue[str | None] = queue.Queue()

    def read() -> None:
        assert proc.stderr is not None
        for line in proc.stderr:
            lines.put(line)
        lines.put(None)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    seen: list[str] = []
    try:
        deadline = time.monotonic() + WAIT
        while True:
            line = lines.get(timeout=max(deadline - time.monotonic(), 0.1))
            assert line is not None, f"ended before any trial finished: {''.join(seen)}"
            seen.append(line)
            m = progress.match(line)
            if m and int(m.group(1)) > 0:
                break
        os.kill(proc.pid, signum)
        status = proc.wait(timeout=WAIT)
    finally:
        if proc.poll() is None:  # a failed wait: do not leave it running
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    left = _session_processes(proc.pid)
    for _ in range(50):  # workers told to stop may take a moment to go
        if not left:
            break
        time.sleep(0.1)
        left = _session_processes(proc.pid)
    if left:  # clean up before failing (they also hold stderr open)
        os.killpg(proc.pid, signal.SIGKILL)
    reader.join(timeout=WAIT)
    while (line := lines.get(timeout=WAIT)) is not None:
        seen.append(line)
    return status, "".join(seen), left


@pytest.mark.parametrize(
    ("run", "signum"),
    [
        ("experiment", signal.SIGTERM),
        ("experiment", signal.SIGINT),
        ("benchmark", signal.SIGTERM),
        ("benchmark", signal.SIGINT),
        pytest.param("experiment-dask", signal.SIGTERM, marks=pytest.mark.slow),
    ],
    ids=["experiment-TERM", "experiment-INT", "benchmark-TERM", "benchmark-INT", "dask-TERM"],
)
def test_a_signal_keeps_the_finished_trials_and_leaves_no_process(tmp_path, run, signum):
    busy = socket.socket()  # the scheduler's default HTTP port taken, as by another cluster
    if run.endswith("dask"):
        pytest.importorskip("dask.distributed")
        busy.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        with contextlib.suppress(OSError):  # already taken: the same case
            busy.bind(("", 8787))
            busy.listen()
    command = run.split("-")[0]
    out = tmp_path / "out"
    try:
        status, stderr, left = _stop_midway(run, signum, out)
    finally:
        busy.close()

    assert left == [], f"processes left behind: {left}"
    assert status == STATUS[signum], stderr
    assert "Traceback" not in stderr
    assert "UserWarning" not in stderr  # joblib's advice on cancelled tasks: the stop is meant
    assert re.search(r"^actowl: interrupted: kept \d+ of \d+ finished trials", stderr, re.M)

    doc = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert doc["complete"] is False
    assert doc["execution"]["interrupted"] is True
    if command == "experiment":
        exp = doc["experiments"]["exp1"]
        finished, expected = exp["finished"], exp["expected"]
        assert len(exp["runs"]) == finished
    else:
        finished, expected = doc["finished"], doc["expected"]
        assert len(doc["runs"]) == finished
    assert 0 < finished < expected
    assert f"kept {finished} of {expected} finished trials" in stderr
    assert "incomplete run" in (out / "report.md").read_text(encoding="utf-8")


# -- the handler itself, in this process ----------------------------------------------------
def test_the_first_signal_stops_later_ones_and_settled_runs_do_not():
    from actowl.cli.experiment import Stop, stopping

    before = {s: signal.getsignal(s) for s in Stop.SIGNALS}
    stop = Stop()
    with stopping(stop):
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGTERM)
        signal.raise_signal(signal.SIGINT)  # while stopping: ignored
        signal.raise_signal(signal.SIGTERM)
    assert (stop.signum, stop.status) == (signal.SIGTERM, 143)
    assert {s: signal.getsignal(s) for s in Stop.SIGNALS} == before

    stop = Stop()
    with stopping(stop):
        stop.settle()  # every trial done: the results are written in full
        signal.raise_signal(signal.SIGINT)
        signal.raise_signal(signal.SIGTERM)
    assert (stop.signum, stop.status) == (None, 130)

    stop = Stop()
    with stopping(stop):
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGINT)
    assert stop.status == 130


def test_a_stop_outside_the_run_is_one_error_line_with_the_signal_status(capsys):
    import typer

    from actowl.cli.experiment import Stop, stopping

    with pytest.raises(typer.Exit) as exited:
        with stopping(Stop()):  # e.g. while a cluster starts: nothing finished to keep
            signal.raise_signal(signal.SIGTERM)
    assert exited.value.exit_code == 143
    assert capsys.readouterr().err == "actowl: error: interrupted\n"
