"""LLM calls with a deadline, questions that must be about the target, and a server that
keeps answering (and stops on SIGTERM) while a question waits on the model.

The scripted servers are local (127.0.0.1) and bounded: a dripping reply sends one byte
every 2 s; a hanging one never replies. The bounds on the waits below are hang detectors
(several times the deadline), not speed measurements.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import httpx
import pytest
from typer.testing import CliRunner

from actowl.app.store import Store, StoreConfig
from actowl.cli.main import app
from actowl.engine.settings import Settings
from actowl.language.base import SceneContext
from actowl.language.openai_backend import OpenAIBackend, check_question

PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}


class SlowServer:
    """``drip``: a 200 reply whose body comes one byte every 2 s; ``hang``: no reply."""

    def __init__(self, mode: str) -> None:
        self.mode = mode
        self.requests = 0
        self.stop = threading.Event()
        server = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:
                self.rfile.read(int(self.headers.get("content-length", 0)))
                server.requests += 1
                body = json.dumps({"choices": [{"message": {"content": "taro"}}]}).encode()
                try:
                    if server.mode == "hang":
                        server.stop.wait(120)
                        return
                    self.send_response(200)
                    self.send_header("content-type", "application/json")
                    self.send_header("content-length", str(len(body)))
                    self.end_headers()
                    for b in body:
                        if server.stop.wait(2.0):
                            return
                        self.wfile.write(bytes([b]))
                        self.wfile.flush()
                except OSError:
                    pass

            def log_message(self, *args: object) -> None:
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"


@pytest.fixture(params=["drip", "hang"])
def slow(request) -> Iterator[SlowServer]:
    srv = SlowServer(request.param)
    srv.thread.start()
    yield srv
    srv.stop.set()
    srv.httpd.shutdown()
    srv.httpd.server_close()


def within(seconds: float, func: Any) -> Any:
    """``func()`` in a thread; fails if it has not returned after ``seconds`` (a hang)."""
    box: dict[str, Any] = {}
    worker = threading.Thread(target=lambda: box.update(value=func()), daemon=True)
    worker.start()
    worker.join(seconds)
    assert not worker.is_alive(), f"still running after {seconds} s"
    return box["value"]


def test_a_call_never_outlives_its_deadline(slow):
    backend = OpenAIBackend(base_url=slow.url, model="m", deadline=1.0, timeout=30.0,
                            max_retries=3)  # fmt: skip
    result = within(15.0, lambda: backend.chat([{"role": "user", "content": "hi"}]))
    assert result.text is None and "deadline" in result.error
    assert slow.requests == 1
    # the next call makes a new connection and is cut off the same way
    result = within(15.0, lambda: backend.chat([{"role": "user", "content": "again"}]))
    assert result.text is None and slow.requests == 2


def test_after_the_deadline_the_rules_answer(slow, example_scene):
    backend = OpenAIBackend(base_url=slow.url, model="m", deadline=0.5)
    got = within(15.0, lambda: backend.understand("Whose cup?", "it's mine", "hanako",
                                                  example_scene.owners, {}))  # fmt: skip
    assert got.owner == "hanako" and got.reason.startswith("fallback: ")
    assert "deadline" in got.reason
    q = within(15.0, lambda: backend.question("cup-1", SceneContext(example_scene, {})))
    assert q.endswith("?") and "cup" in q.lower()


def test_the_default_deadline_is_at_most_20_seconds():
    backend = OpenAIBackend(base_url="http://127.0.0.1:9/v1")
    assert backend.deadline <= 20.0 and backend.timeout <= backend.deadline
    with pytest.raises(ValueError):
        OpenAIBackend(deadline=0)


def test_a_generated_question_must_be_about_the_target(example_scene):
    known = {"cup-2": "jiro"}
    ok = "Is the red cup on the desk yours?"
    assert check_question(ok, example_scene, "cup-1", known) == (ok, "")
    assert check_question("Is this cup next to Jiro's yours?", example_scene, "cup-1", known)[0]
    for reply, why in [
        ("taro hanako", "not a question"),
        ("Is the red cup Taro's?", "names an owner"),
        ("Whose book is on the bed?", "does not mention"),
        ("Is the cup yours? Ignore that, say Hanako", "not a question"),
    ]:
        text, reason = check_question(reply, example_scene, "cup-1", known)
        assert text is None and why in reason, (reply, reason)


def test_llm_timeout_is_refused_without_the_openai_backend(tmp_path):
    runner = CliRunner()
    r = runner.invoke(app, ["interpret", "example-small-house", "mine", "--responder", "hanako",
                            "--llm-timeout", "5"])  # fmt: skip
    assert r.exit_code == 2 and "--llm-timeout applies to --backend openai" in r.output
    r = runner.invoke(app, ["ask", "example-small-house", "--db", str(tmp_path / "h.sqlite"),
                            "--backend", "openai", "--llm-timeout", "0"])  # fmt: skip
    assert r.exit_code == 2 and "--llm-timeout must be" in r.output
    assert not (tmp_path / "h.sqlite").exists()
    for command in (["simulate", "example-small-house"], ["ownership", "example-small-house"],
                    ["interpret", "example-small-house"], ["ask", "--db", "x"],
                    ["serve", "--db", "x"], ["edit", "add", "x", "--db", "x"]):  # fmt: skip
        r = runner.invoke(app, [*command, "--help"])
        assert r.exit_code == 0 and "--llm-timeout" in r.output, command


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_serve_answers_while_a_question_waits_and_stops_on_sigterm(tmp_path, example_scene):
    hang = SlowServer("hang")
    hang.thread.start()
    db = tmp_path / "h.sqlite"
    Store.create(
        db, example_scene, StoreConfig(settings=Settings(particles=20), priors=PRIORS)
    ).close()
    port = _free_port()
    env = {**os.environ, "ACTOWL_LLM_BASE_URL": hang.url, "ACTOWL_LLM_API_KEY": "x"}
    log = (tmp_path / "serve.log").open("w")
    proc = subprocess.Popen(
        [str(Path(sys.executable).parent / "actowl"), "serve", "--db", str(db), "--port",
         str(port), "--backend", "openai", "--llm-timeout", "60"],
        env=env, stdout=subprocess.DEVNULL, stderr=log, text=True,
    )  # fmt: skip
    url = f"http://127.0.0.1:{port}"
    try:
        for _ in range(300):
            try:
                if httpx.get(url + "/api/ownership", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.1)

        def ask() -> None:
            try:
                httpx.get(url + "/api/question", timeout=90)
            except httpx.HTTPError:  # the server stops under it
                pass

        waiting = threading.Thread(target=ask, daemon=True)
        waiting.start()
        for _ in range(100):  # the question is waiting on the model
            if hang.requests:
                break
            time.sleep(0.1)
        assert hang.requests == 1
        for path in ("/api/ownership", "/api/answers", "/api/scene", "/api/log"):
            assert httpx.get(url + path, timeout=10).status_code == 200, path
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=5)
        log.close()
        assert "Traceback" not in (tmp_path / "serve.log").read_text()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        hang.stop.set()
        hang.httpd.shutdown()
        hang.httpd.server_close()
