"""The main install as a user installs it: the user-facing commands on an unusual scene.

Run:  python tests/main_install_probe.py [--skip-experiment]

CI runs this file as a plain script in a venv made by the README's first command alone
(``pip install -e ".[server]"``, no dev extras, no pytest), and ``tests/test_main_install.py``
runs it in the test suite's venv. Every command runs in this one interpreter, through the same
entry point as the ``actowl`` script, on ``tests/data/main_install_scene.yaml``: classes the
commonsense table does not know, a group, no areas and a non-ASCII owner. ``serve`` also runs
as its own process on a loopback port. Afterwards no package that only the dev extras install
may have been imported (``sys.modules``): such an import is a crash on the main install.

Prints one line per command and ends with ``main-install probe: N commands, no dev-only
import``; exits 1 with the reason on the first failure.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCENE = HERE / "data" / "main_install_scene.yaml"
#: Installed only by the dev (and embeddings, dask) extras: the main install lacks them.
DEV_ONLY = (
    "scipy",
    "sklearn",
    "pytest",
    "hypothesis",
    "schemathesis",
    "pexpect",
    "playwright",
    "safetensors",
    "tokenizers",
    "threadpoolctl",
    "dask",
    "distributed",
    "mypy",
    "ruff",
)


class ProbeFailure(Exception):
    pass


#: Exit statuses other than 0 that a command documents for an outcome that is no failure.
OK_STATUS = {"resolve": (0, 1)}  # resolve: 1 when it chooses no object (a clarification)


def run(args: list[str], stdin: str = "") -> str:
    """``actowl ARGS`` in this interpreter; its stdout. Fails unless it exits 0 (or with a
    status of :data:`OK_STATUS`)."""
    import actowl.cli.main  # noqa: F401  (registers the commands, as the console script does)
    from actowl.cli.common import run_app

    out, err = io.StringIO(), io.StringIO()
    old_stdin = sys.stdin
    sys.stdin = io.StringIO(stdin)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = run_app(args)
    finally:
        sys.stdin = old_stdin
    if status not in OK_STATUS.get(args[0], (0,)):
        raise ProbeFailure(f"actowl {' '.join(args)}: exit {status}: {err.getvalue().strip()}")
    print(f"ok: actowl {' '.join(args)}", flush=True)
    return out.getvalue()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def serve_process(db: Path) -> None:
    """``actowl serve`` as its own process: the page and the question answer, then it stops."""
    port = free_port()
    script = Path(sys.executable).parent / "actowl"
    command = [str(script)] if script.exists() else [sys.executable, "-m", "actowl.cli.main"]
    proc = subprocess.Popen(
        [*command, "serve", "--db", str(db), "--host", "127.0.0.1", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 60
        while True:
            if proc.poll() is not None:
                raise ProbeFailure(f"actowl serve exited {proc.returncode}: {proc.stderr.read()}")
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=5) as page:
                    body = page.read().decode("utf-8")
                with urllib.request.urlopen(
                    f"http://127.0.0.1:{port}/api/question", timeout=5
                ) as q:
                    question = json.loads(q.read())
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise ProbeFailure("actowl serve did not answer within 60 s") from None
                time.sleep(0.3)
        if 'id="question-text"' not in body or not question.get("object"):
            raise ProbeFailure(f"actowl serve: no question on the page or the API: {question}")
        print(f"ok: actowl serve (process on port {port}, asks about {question['object']})")
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def serve_in_process(db: Path) -> None:
    """The API in this interpreter (so its imports are counted): question, answer, ownership."""
    from fastapi.testclient import TestClient

    from actowl.app.server import create_app

    app = create_app(db)
    with TestClient(app, base_url="http://127.0.0.1") as client:
        question = client.get("/api/question").json()
        reply = client.post("/api/answer", json={"object": question["object"], "text": "zoë's"})
        if reply.status_code != 200:
            raise ProbeFailure(f"POST /api/answer: {reply.status_code} {reply.text}")
        owners = client.get("/api/ownership").json()
        if not owners:
            raise ProbeFailure("GET /api/ownership: empty")
    app.state.store.close()
    print("ok: the HTTP API in process (question, answer, ownership)")


def probe(skip_experiment: bool = False) -> int:
    scene = str(SCENE)
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        db = work / "probe.sqlite"
        simulated = json.loads(run(["simulate", scene, "--trials", "2", "--json"]))
        if simulated["scene"] != "main-install-probe":
            raise ProbeFailure(f"simulate: wrong scene {simulated['scene']!r}")
        answers = work / "answers.yaml"
        answers.write_text(
            "- {object: cup-2, answer: 美咲}\n"
            '- {object: mat-1, text: "it\'s mine", responder: zoë}\n'
            '- {object: sofa-1, text: "my father and I share it", responder: zoë}\n',
            encoding="utf-8",
        )
        owned = json.loads(run(["ownership", scene, "--answers", str(answers), "--json"]))
        by_id = {o["id"]: o for o in owned["objects"]}
        if by_id["cup-2"]["owner"] != "美咲" or by_id["mat-1"]["owner"] != "zoë":
            raise ProbeFailure(
                f"ownership: answers not applied: {by_id['cup-2']}, {by_id['mat-1']}"
            )
        run(["ask", scene, "--db", str(db), "--as", "zoë"], stdin="it's mine\nstop\n")
        status = json.loads(run(["status", "--db", str(db), "--json"]))
        if not status.get("objects"):
            raise ProbeFailure("status: no objects")
        run(["edit", "add", "drum-1", "--db", str(db), "--class", "Djembe", "--x", "2",
             "--y", "2", "--color", "red", "--json"])  # fmt: skip
        resolved = run(
            ["resolve", "--db", str(db), "--speaker", "Zoë", "bring me my cup", "--json"]
        )
        if json.loads(resolved).get("speaker") not in (None, "zoë"):
            raise ProbeFailure(f"resolve: the speaker is not the scene's zoë: {resolved}")
        serve_in_process(db)
        serve_process(db)
        if not skip_experiment:
            out = work / "exp1"
            run(["experiment", "exp1", "--trials", "2", "--out", str(out), "--no-timing"])
            if not (out / "report.md").is_file():
                raise ProbeFailure("experiment exp1: no report.md")
        commands = 9 if skip_experiment else 10
    loaded = sorted({m.split(".")[0] for m in sys.modules} & set(DEV_ONLY))
    if loaded:
        raise ProbeFailure(f"dev-only packages imported on the main install's paths: {loaded}")
    print(f"main-install probe: {commands} commands, no dev-only import")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-experiment", action="store_true", help="leave out experiment exp1")
    args = parser.parse_args()
    os.environ.setdefault("COLUMNS", "120")
    try:
        return probe(args.skip_experiment)
    except ProbeFailure as exc:
        print(f"main-install probe: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
