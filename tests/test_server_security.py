"""The edges of ``actowl serve``: writes from other sites, the body (type, size, fields), the
token file, and slow or idle clients. Every server here listens on 127.0.0.1 only, and every
wait is bounded."""

from __future__ import annotations

import json
import os
import re
import resource
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
import pytest

from actowl.app.server import FD_RESERVE, create_app, running, same_origin
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

TOKEN = "s3cret"
ACTOWL = str(Path(sys.executable).parent / "actowl")
JSON = {"content-type": "application/json"}


def make_store(db: Path) -> Path:
    scene = load_scene(bundled_scene_path("example-small-house"))
    config = StoreConfig(settings=Settings(particles=30), priors={"Clock": 0.1})
    Store.create(db, scene, config, seed=0).close()
    return db


@contextmanager
def serving(db: Path, **options) -> Iterator[tuple[httpx.Client, str]]:
    limits = {k: options.pop(k) for k in ("max_connections", "read_timeout") if k in options}
    if "read_timeout" in limits:  # the body's deadline (the app) and the headers' (the server)
        options["read_timeout"] = limits["read_timeout"]
    app = create_app(db, **options)
    try:
        with (
            running(app, timeout=10, **limits) as url,
            httpx.Client(base_url=url, timeout=10) as client,
        ):
            yield client, url
    finally:
        app.state.store.close()


@pytest.fixture
def open_server(tmp_path) -> Iterator[tuple[httpx.Client, str]]:
    """A server without a token, as ``actowl serve`` runs on loopback by default."""
    with serving(make_store(tmp_path / "h.sqlite")) as pair:
        yield pair


def kinds(client: httpx.Client) -> list[str]:
    return [e["kind"] for e in client.get("/api/log").json()["events"]]


def answer_three(client: httpx.Client) -> None:
    for oid, owner in (("cup-1", "hanako"), ("cup-2", "jiro"), ("book-1", "taro")):
        r = client.post("/api/answer", json={"object": oid, "answer": owner})
        assert r.status_code == 200, r.text


# ------------------------------------------------------------------ writes from other sites
def test_a_cross_site_undo_is_refused_and_undoes_nothing(open_server):
    """What a page of another site can send without a preflight: a POST with no body, or a
    'simple' content type, or one its browser marks with its Origin and Sec-Fetch-Site."""
    client, url = open_server
    answer_three(client)
    simple = [
        ({}, None),  # bodyless, no Content-Type (fetch with mode: "no-cors")
        ({"content-type": "text/plain;charset=UTF-8"}, b"{}"),
        ({"content-type": "application/x-www-form-urlencoded"}, b"a=1"),
        ({"content-type": "multipart/form-data; boundary=x"}, b"--x--\r\n"),
    ]
    for headers, body in simple * 3:  # a page that posts a dozen times
        r = client.post("/api/undo", headers=headers, content=body)
        assert r.status_code == 415, r.text
        assert "application/json" in r.json()["error"]
    marked = [
        {"origin": "http://evil.example"},
        {"origin": "null"},
        {"origin": url.replace("127.0.0.1", "localhost")},  # another origin, same machine
        {"origin": "http://127.0.0.1:1"},  # another port
        {"sec-fetch-site": "cross-site"},
        {"sec-fetch-site": "same-site"},
    ]
    for headers in marked:
        r = client.post("/api/undo", headers={**JSON, **headers}, content=b"{}")
        assert r.status_code == 403, (headers, r.text)
        assert "another site" in r.json()["error"]
    assert kinds(client) == ["answer"] * 3  # nothing undone


def test_writes_without_the_json_type_are_refused_and_store_nothing(open_server):
    client, _ = open_server
    writes = [
        ("POST", "/api/answer", {"object": "cup-1", "answer": "taro"}),
        ("POST", "/api/answer", {"object": "cup-1", "text": "mine", "responder": "jiro"}),
        ("POST", "/api/skip", {"object": "cup-1"}),
        ("POST", "/api/objects", {"id": "mug-9", "class": "Cup", "x": 1.0, "y": 0.0}),
        ("PATCH", "/api/objects/cup-1", {"x": 6.0, "y": 0.0}),
        ("POST", "/api/objects/cup-1/owner", {"owner": "jiro"}),
        ("POST", "/api/resolve", {"text": "bring me my cup", "speaker": "hanako"}),
        ("POST", "/api/clarify", {"text": "taro"}),
    ]
    for method, path, body in writes:
        for kind in (None, "text/plain", "application/x-www-form-urlencoded"):
            headers = {} if kind is None else {"content-type": kind}
            r = client.request(method, path, content=json.dumps(body), headers=headers)
            assert r.status_code == 415, (method, path, kind, r.text)
            assert set(r.json()) == {"error"}
    assert kinds(client) == []
    assert "mug-9" not in [o["id"] for o in client.get("/api/scene").json()["objects"]]
    # a method or path no route takes is the router's 405 or 404, whatever the body's type
    assert client.post("/api/log").status_code == 405
    assert client.put("/api/scene", content=b"x").status_code == 405
    assert client.post("/nothing-here").status_code == 404
    # the JSON type with parameters, or a +json type, is JSON
    r = client.post("/api/skip", content=b'{"object": "cup-1"}',
                    headers={"content-type": "Application/JSON; charset=utf-8"})  # fmt: skip
    assert r.status_code == 200, r.text
    r = client.post("/api/skip", content=b'{"object": "cup-2"}',
                    headers={"content-type": "application/merge-patch+json"})  # fmt: skip
    assert r.status_code == 200, r.text


def test_the_servers_own_page_and_plain_clients_may_write(open_server):
    client, url = open_server
    port = url.rsplit(":", 1)[1]
    own = [
        {},  # a client that is no browser sends neither header
        {"origin": url, "sec-fetch-site": "same-origin"},
        {"origin": url},
        {"sec-fetch-site": "none"},
    ]
    for i, headers in enumerate(own):
        r = client.post("/api/answer", json={"object": "cup-1", "answer": "taro"}, headers=headers)
        assert r.status_code == 200, (headers, r.text)
        assert r.json()["seq"] == i + 1
    # the same origin named as localhost, where the Host header is localhost too
    r = client.post("/api/undo", json={},
                    headers={"host": f"localhost:{port}", "origin": f"http://localhost:{port}"})  # fmt: skip
    assert r.status_code == 200, r.text
    # DELETE needs no body, but is a write: another site's is refused
    r = client.delete("/api/objects/clock-1", headers={"origin": "http://evil.example"})
    assert r.status_code == 403
    assert "clock-1" in [o["id"] for o in client.get("/api/scene").json()["objects"]]
    assert client.delete("/api/objects/clock-1", headers={"origin": url}).status_code == 200
    # reads are not writes: a GET carrying another Origin is answered as before
    assert (
        client.get("/api/ownership", headers={"origin": "http://evil.example"}).status_code == 200
    )


@pytest.mark.parametrize(
    ("origin", "host", "same"),
    [
        ("http://127.0.0.1:8000", "127.0.0.1:8000", True),
        ("http://LOCALHOST:8000", "localhost:8000", True),
        ("http://[::1]:8000", "[::1]:8000", True),
        ("https://robot.lan", "robot.lan", True),  # a proxy ends TLS, Host without a port
        ("https://robot.lan:443", "robot.lan", True),
        ("http://robot.lan", "robot.lan:80", True),
        ("http://127.0.0.1:8001", "127.0.0.1:8000", False),
        ("http://127.0.0.1", "127.0.0.1:8000", False),
        ("http://localhost:8000", "127.0.0.1:8000", False),
        ("http://robot.lan:8000", "robot.lan", False),
        ("http://127.0.0.1.evil.example:8000", "127.0.0.1:8000", False),
        ("null", "127.0.0.1:8000", False),
        ("file://", "127.0.0.1:8000", False),
        ("http://127.0.0.1:x", "127.0.0.1:8000", False),
        ("http://127.0.0.1:8000", "127.0.0.1:x", False),
    ],
)
def test_same_origin(origin, host, same):
    assert same_origin(origin, host) is same


def test_with_a_token_a_post_without_a_body_still_undoes(tmp_path):
    """As before: the token keeps other sites out, and ``curl -X POST .../api/undo`` works."""
    with serving(make_store(tmp_path / "h.sqlite"), token=TOKEN) as (client, _):
        auth = {"Authorization": f"Bearer {TOKEN}"}
        assert client.post("/api/answer", json={"object": "cup-1", "answer": "taro"},
                           headers=auth).status_code == 200  # fmt: skip
        r = client.post("/api/undo", headers=auth)
        assert r.status_code == 200 and r.json()["undid"] == 1
        # a body still needs its type, and another site is still refused
        r = client.post("/api/skip", content=b'{"object": "cup-1"}', headers=auth)
        assert r.status_code == 415
        r = client.post("/api/undo", headers={**auth, "origin": "http://evil.example"})
        assert r.status_code == 403
        schema = client.get("/openapi.json", headers=auth).json()
        assert schema["paths"]["/api/undo"]["post"]["requestBody"].get("required") is not True


# ------------------------------------------------------------------ bodies: fields, size, pace
def test_unknown_fields_are_refused(open_server):
    client, _ = open_server
    many = [{"object": "cup-2", "answer": "jiro"}] * 10_000
    bad = [
        ("POST", "/api/answer", {"object": "cup-1", "answer": "taro", "answers": many}),
        (
            "POST",
            "/api/answer",
            {"object": "cup-1", "text": "mine", "responder": "jiro", "owner": "taro"},
        ),
        ("POST", "/api/skip", {"object": "cup-1", "objects": ["cup-2"]}),
        ("POST", "/api/undo", {"seq": 1}),
        (
            "POST",
            "/api/objects",
            {"id": "mug-9", "class": "Cup", "x": 1.0, "y": 0.0, "owner": "taro"},
        ),
        ("PATCH", "/api/objects/cup-1", {"x": 6.0, "y": 0.0, "z": 1.0}),
        ("POST", "/api/objects/cup-1/owner", {"owner": "jiro", "why": "given"}),
        ("POST", "/api/resolve", {"text": "bring me my cup", "speaker": "hanako", "as": "x"}),
        ("POST", "/api/clarify", {"text": "taro", "object": "cup-1"}),
    ]
    for method, path, body in bad:
        r = client.request(method, path, json=body)
        assert r.status_code == 422, (path, r.text)
        assert "not a field of this body" in r.json()["error"], r.text
    assert kinds(client) == []
    schema = client.get("/openapi.json").json()["components"]["schemas"]
    for name in ("AnswerIn", "ObjectIn", "UndoIn", "ObjectNew", "ObjectMove", "OwnerChange",
                 "ResolveIn", "ClarifyIn"):  # fmt: skip
        assert schema[name]["additionalProperties"] is False, name


def raw(url: str, request: bytes, *, wait: float = 10.0) -> bytes:
    """Send ``request`` as it is and read until the server closes (at most ``wait`` s)."""
    host, port = url.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=wait) as conn:
        conn.sendall(request)
        data = b""
        while chunk := conn.recv(65536):
            data += chunk
    return data


def status_and_body(reply: bytes) -> tuple[int, dict]:
    head, _, body = reply.partition(b"\r\n\r\n")
    return int(head.split(b" ")[1]), json.loads(body)


def test_a_body_over_the_limit_is_refused_before_it_is_read(open_server):
    client, url = open_server
    head = (b"POST /api/answer HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
            b"Content-Length: 50000000\r\n\r\n")  # fmt: skip
    reply = raw(url, head)  # the 50 MB never follow: the reply comes, and the connection ends
    status, body = status_and_body(reply)
    assert status == 413 and "50000000 bytes" in body["error"]
    assert b"connection: close" in reply.lower()
    assert kinds(client) == []


def test_a_chunked_body_is_counted_as_it_comes(tmp_path):
    with serving(make_store(tmp_path / "h.sqlite"), max_body=1000) as (client, url):
        answer = json.dumps({"object": "cup-1", "answer": "taro"}).encode()
        head = (b"POST /api/answer HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json"
                b"\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n")  # fmt: skip

        def chunked(*parts: bytes) -> bytes:
            return b"".join(b"%x\r\n%s\r\n" % (len(p), p) for p in parts) + b"0\r\n\r\n"

        status, body = status_and_body(raw(url, head + chunked(answer[:10], answer[10:])))
        assert status == 200 and body["owner"] == "taro"  # a body in pieces is whole
        padded = answer[:-1] + b', "pad": "' + b"x" * 600 + b'"}'
        status, body = status_and_body(raw(url, head + chunked(padded, padded)))
        assert status == 413 and "over 1000 bytes" in body["error"]
        assert kinds(client) == ["answer"]


def test_a_body_that_trickles_is_cut_off(tmp_path):
    with serving(make_store(tmp_path / "h.sqlite"), read_timeout=1.0) as (client, url):
        head = (b"POST /api/answer HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json"
                b"\r\nContent-Length: 100\r\n\r\n{\"object\":")  # fmt: skip
        status, body = status_and_body(raw(url, head))
        assert status == 408 and "did not arrive" in body["error"]
        assert kinds(client) == []


@pytest.mark.parametrize("path", ["/static/x%00.css", "/static/app.js%00", "/static/%00",
                                  "/static/x%ff.js", "/static/..%2fserver.py",
                                  "/static/index.py", "/static/nothing.js"])  # fmt: skip
def test_static_names_that_are_no_file_of_the_page_are_404(open_server, path):
    client, url = open_server
    reply = raw(
        url, f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n".encode()
    )
    status, body = status_and_body(reply)
    assert status == 404 and set(body) == {"error"}, reply
    assert client.get("/static/style.css").status_code == 200


def test_the_schema_declares_the_new_statuses(open_server):
    client, _ = open_server
    paths = client.get("/openapi.json").json()["paths"]
    for path, methods in paths.items():
        for method, op in methods.items():
            codes = set(op["responses"])
            if method in ("post", "patch"):
                assert {"403", "408", "413", "415", "422"} <= codes, (method, path)
            elif method == "delete":
                assert {"403", "409"} <= codes, (method, path)
            else:
                assert not {"403", "413", "415"} & codes, (method, path)
    undo = paths["/api/undo"]["post"]["requestBody"]
    assert undo["required"] is True  # without a token, the body {} is required
    refs = [a.get("$ref", "") for a in undo["content"]["application/json"]["schema"]["anyOf"]]
    assert any(r.endswith("/UndoIn") for r in refs)


# ------------------------------------------------------------------ slow and idle clients
def test_connections_over_the_cap_get_503_and_idle_ones_are_closed(tmp_path):
    with serving(make_store(tmp_path / "h.sqlite"), max_connections=5, read_timeout=1.0) as (
        client, url,
    ):  # fmt: skip
        client.close()  # its keep-alive connection would count
        host, port = url.removeprefix("http://").split(":")
        idle = [socket.create_connection((host, int(port)), timeout=10) for _ in range(5)]
        try:
            # the sixth is answered at once, with JSON, and closed
            status, body = status_and_body(raw(url, b"", wait=10))
            assert status == 503 and "too many open connections" in body["error"]
            # an idle connection is closed by the server (no reply: it asked for nothing)
            for conn in idle:
                assert conn.recv(100) == b""
            # a request that stops halfway through its headers gets 408 and is closed
            status, body = status_and_body(raw(url, b"GET /api/scene HTTP/1.1\r\nHost: 127."))
            assert status == 408 and "did not arrive" in body["error"]
            # and the room they held is free again
            reply = raw(
                url, b"GET /api/scene HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
            )
            assert status_and_body(reply)[0] == 200
        finally:
            for conn in idle:
                conn.close()


FILES = 400  # the open-file limit of the server below


def _lowered_file_limit() -> None:  # in the child, before exec
    resource.setrlimit(resource.RLIMIT_NOFILE, (FILES, FILES))


def serve_process(args: list[str], **popen) -> tuple[subprocess.Popen, str, Path]:
    """``actowl serve`` on a free loopback port; its stderr goes to a file. Returns the
    process, its base URL (read from its 'serving' line within 60 s) and the file."""
    err = Path(args[args.index("--db") + 1]).with_suffix(".stderr")
    with err.open("wb") as f:
        proc = subprocess.Popen([ACTOWL, "serve", "--port", "0", *args], stdout=subprocess.DEVNULL,
                                stderr=f, **popen)  # fmt: skip
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        m = re.search(r"on (http://127\.0\.0\.1:\d+)/", err.read_text())
        if m:
            return proc, m.group(1), err
        if proc.poll() is not None:
            break
        time.sleep(0.1)
    proc.kill()
    proc.wait(10)
    raise AssertionError(f"actowl serve did not start: {err.read_text()}")


def stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(20)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(10)


def test_idle_clients_beyond_the_file_limit_neither_starve_others_nor_flood_stderr(tmp_path):
    """At 400 open files, 400 idle connections: before, the server stopped answering and
    wrote a traceback per refused accept (at 128 files and 200 connections, 940 000 lines
    in 8 s)."""
    db = make_store(tmp_path / "h.sqlite")
    proc, url, err = serve_process(["--db", str(db), "--read-timeout", "1"],
                                   preexec_fn=_lowered_file_limit)  # fmt: skip
    host, port = url.removeprefix("http://").split(":")
    idle: list[socket.socket] = []
    try:
        for _ in range(FILES):
            try:
                idle.append(socket.create_connection((host, int(port)), timeout=10))
            except ConnectionRefusedError:  # the kernel's queue of them was full
                pass
        assert len(idle) > FILES - FD_RESERVE  # more than the server holds open
        # every one is answered or closed by the server, none is left hanging
        for conn in idle:
            data = b""
            while chunk := conn.recv(65536):
                data += chunk
            assert data == b"" or data.startswith(b"HTTP/1.1 503 "), data[:80]
        reply = raw(url, b"GET /api/scene HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n")
        assert status_and_body(reply)[0] == 200
    finally:
        for conn in idle:
            conn.close()
        stop(proc)
    lines = err.read_text().splitlines()
    assert f"warning: at most {FILES - FD_RESERVE} open connections, not 256" in lines[0]
    assert len(lines) < 20 and "Traceback" not in err.read_text(), lines[:20]


# ------------------------------------------------------------------ the token file
def run_serve(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([ACTOWL, "serve", *args], capture_output=True, text=True, timeout=60,
                          env={**os.environ, **(env or {})})  # fmt: skip


def one_error_line(res: subprocess.CompletedProcess) -> str:
    assert res.returncode == 2, res.stderr
    (line,) = res.stderr.strip().splitlines()
    assert line.startswith("actowl: error: ") and "Traceback" not in res.stderr
    return line


def test_a_token_file_that_cannot_hold_a_token_is_one_error_line(tmp_path):
    db = str(tmp_path / "h.sqlite")
    new = ["--db", db, "--scene", "example-small-house"]
    token = tmp_path / "token"
    token.write_text("abc\n")
    token.chmod(0o600)
    line = one_error_line(run_serve(*new, "--token", "abc", "--token-file", str(token)))
    assert "--token and --token-file" in line
    line = one_error_line(run_serve(*new, "--token-file", str(tmp_path / "missing")))
    assert "--token-file" in line and "no such file" in line
    empty = tmp_path / "empty"
    empty.write_text(" \n")
    empty.chmod(0o600)
    assert "is empty" in one_error_line(run_serve(*new, "--token-file", str(empty)))
    spaced = tmp_path / "spaced"
    spaced.write_text("two words\n")
    spaced.chmod(0o600)
    assert "spaces" in one_error_line(run_serve(*new, "--token-file", str(spaced)))
    token.chmod(0o644)
    line = one_error_line(run_serve(*new, "--token-file", str(token)))
    assert "other users" in line and "chmod o-rwx" in line
    assert "not a file" in one_error_line(run_serve(*new, "--token-file", str(tmp_path)))
    assert not Path(db).exists()  # refused before a store is made


def test_the_token_from_a_file_is_required_and_the_command_line_one_warns(tmp_path):
    db = make_store(tmp_path / "h.sqlite")
    token = tmp_path / "token"
    token.write_text("from-the-file\n")
    token.chmod(0o640)  # the owner's group may read it
    proc, url, err = serve_process(["--db", str(db), "--token-file", str(token)],
                                   env={**os.environ, "ACTOWL_TOKEN": "from-the-env"})  # fmt: skip
    try:
        assert httpx.get(url + "/api/scene", timeout=10).status_code == 401
        for given in ("from-the-env", "from-the-filex"):
            r = httpx.get(url + "/api/scene", headers={"Authorization": f"Bearer {given}"})
            assert r.status_code == 401
        r = httpx.get(url + "/api/scene", headers={"Authorization": "Bearer from-the-file"})
        assert r.status_code == 200
    finally:
        stop(proc)
    assert "warning" not in err.read_text()
    db2 = make_store(tmp_path / "h2.sqlite")
    proc, url, err = serve_process(["--db", str(db2), "--token", "on-the-line"])
    try:
        r = httpx.get(url + "/api/scene", headers={"Authorization": "Bearer on-the-line"})
        assert r.status_code == 200
    finally:
        stop(proc)
    first = err.read_text().splitlines()[0]
    assert first.startswith("actowl: warning: --token is visible") and "--token-file" in first
