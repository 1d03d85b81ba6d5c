"""`actowl ask` driven as a subprocess: a terminal (pexpect), a pipe, and a kill mid-session."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pexpect
import pytest

from actowl.app.store import Store

ACTOWL = str(Path(sys.executable).parent / "actowl")
SCENE = "example-small-house"


def answers(db: Path) -> list[tuple[str, str, str]]:
    with Store.open(db) as st:
        return [(e.object_id, e.data["text"], e.data["effect"]) for e in st.events()
                if e.kind == "answer"]  # fmt: skip


def spawn(*args: str) -> pexpect.spawn:
    env = {**os.environ, "COLUMNS": "120", "TERM": "dumb"}
    return pexpect.spawn(
        ACTOWL, list(args), env=env, encoding="utf-8", timeout=30, dimensions=(50, 200)
    )


def test_terminal_session_with_skip_undo_and_stop(tmp_path):
    db = tmp_path / "h.sqlite"
    child = spawn("ask", SCENE, "--db", str(db), "--seed", "0")
    child.expect(r"Who is answering\? \(taro, hanako, jiro\): ")
    child.sendline("hanako")
    child.expect(r"(\S+): (Who|Whose|Excuse)[^\n]*\?")
    first = child.match.group(1)
    child.expect("> ")
    child.sendline("it's mine")
    child.expect(f"Understood: {first} is hanako's \\(yours\\)")
    child.expect("Changed: ")
    child.expect(r"(\S+): (Who|Whose|Excuse)")
    second = child.match.group(1)
    child.expect("> ")
    child.sendline("I don't know")
    child.expect("you don't know")
    child.expect("> ")
    child.sendline("blah blah")
    child.expect("did not understand")
    child.expect("> ")
    child.sendline("skip")
    child.expect(r"Skipped (\S+) \(asked again after 3 more questions\)\. (\d+) objects? left")
    skipped, left = child.match.group(1), child.match.group(2)
    child.expect("> ")
    child.sendline("undo")
    child.expect(f"Undid the skip of {skipped}\\.")  # it says what it undid
    child.expect(r"(\d+) objects? left to ask about")
    assert child.match.group(1) == left  # a skip and its undo leave the count as it was
    child.expect("> ")
    child.sendline("stop")
    child.expect("Stopped")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0
    logged = answers(db)
    assert logged[0] == (first, "it's mine", "tell")
    assert logged[1] == (second, "I don't know", "skip")
    assert logged[2][1:] == ("blah blah", "none")
    with Store.open(db) as st:
        kinds = [e.kind for e in st.events()]
    assert kinds == ["answer", "answer", "answer", "skip", "undo"]


def test_pipe_reads_one_answer_per_line_and_stops_at_eof(tmp_path):
    db = tmp_path / "h.sqlite"
    res = subprocess.run(
        [ACTOWL, "ask", SCENE, "--db", str(db), "--as", "hanako"],
        input="mine\nit's Taro's\n",
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 0, res.stderr
    assert "End of input" in res.stdout
    logged = answers(db)
    assert [t for _, t, _ in logged] == ["mine", "it's Taro's"]
    with Store.open(db) as st:
        learned = st.learner().answers
    assert list(learned.values()) == ["hanako", "taro"]
    # resuming: the scene may be omitted, and the answers so far are kept
    res = subprocess.run([ACTOWL, "ask", "--db", str(db), "--as", "jiro"], input="stop\n",
                         capture_output=True, text=True, timeout=60)  # fmt: skip
    assert res.returncode == 0 and "Resuming" in res.stdout and "2 answers in effect" in res.stdout


@pytest.mark.slow
def test_runs_until_confident_and_says_so(tmp_path):
    """The ground-truth owner for every question: the session stops by itself."""
    from actowl.scenes.bundled import bundled_scene_path
    from actowl.scenes.scene import load_scene

    truth = load_scene(bundled_scene_path(SCENE)).ground_truth()
    db = tmp_path / "h.sqlite"
    child = spawn("ask", SCENE, "--db", str(db), "--as", "taro")
    for _ in range(len(truth)):
        i = child.expect([r"(\S+): (?:Who|Whose|Excuse)[^\n]*\?", "Done"])
        if i == 1:
            break
        oid = child.match.group(1)
        child.expect("> ")
        child.sendline("shared" if truth[oid] == "shared" else f"it's {truth[oid]}'s")
    else:
        child.expect("Done")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0
    with Store.open(db) as st:
        learner = st.learner()
    own = learner.ownership()
    assert all(own[o].owner == w for o, w in truth.items())


@pytest.mark.slow
def test_mismatching_scene_or_missing_scene_is_refused(tmp_path):
    db = tmp_path / "h.sqlite"
    res = subprocess.run([ACTOWL, "ask", "--db", str(db)], input="", capture_output=True,
                         text=True, timeout=60)  # fmt: skip
    assert res.returncode == 2 and "give the scene file" in res.stderr
    subprocess.run([ACTOWL, "ask", SCENE, "--db", str(db), "--as", "taro"], input="",
                   capture_output=True, text=True, timeout=60, check=True)  # fmt: skip
    res = subprocess.run([ACTOWL, "ask", "exp1-small-house", "--db", str(db)], input="",
                         capture_output=True, text=True, timeout=60)  # fmt: skip
    assert res.returncode == 2 and "differs" in res.stderr and "Traceback" not in res.stderr
    res = subprocess.run([ACTOWL, "ask", "--db", str(db), "--as", "bob"], input="",
                         capture_output=True, text=True, timeout=60)  # fmt: skip
    assert res.returncode == 2 and "bob" in res.stderr


@pytest.mark.slow
@pytest.mark.parametrize("kill_after", [1, 2, 3])
def test_sigkill_mid_answer_then_resume_loses_nothing(tmp_path, kill_after):
    db = tmp_path / "h.sqlite"
    child = spawn("ask", SCENE, "--db", str(db), "--as", "hanako")
    said = []
    for i in range(kill_after):
        child.expect(r"(\S+): (?:Who|Whose|Excuse)")
        said.append(child.match.group(1))
        child.expect("> ")
        child.sendline(f"it's jiro's {i}")
        child.expect("Understood")  # printed after the answer is committed
    child.expect(r"(\S+): (?:Who|Whose|Excuse)")
    pending = child.match.group(1)
    child.expect("> ")
    child.send("it's taro's")  # mid-answer: no newline yet
    os.kill(child.pid, signal.SIGKILL)
    child.expect(pexpect.EOF)
    child.close()
    assert [o for o, _, _ in answers(db)] == said
    # resume: the same question comes back, and the answers so far are all there
    child = spawn("ask", "--db", str(db), "--as", "hanako")
    child.expect(f"Resuming .*: {kill_after} answer")
    child.expect(r"(\S+): (?:Who|Whose|Excuse)")
    assert child.match.group(1) == pending
    child.expect("> ")
    child.sendline("mine")
    child.expect("Understood")
    child.expect("> ")
    child.sendline("stop")
    child.expect(pexpect.EOF)
    child.close()
    assert [o for o, _, _ in answers(db)] == [*said, pending]
