"""The HTTP API over a real uvicorn server on 127.0.0.1 (a thread, a free port, bounded)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import httpx
import pytest

from actowl.app.server import Readouts, create_app, running
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

TOKEN = "s3cret"


@pytest.fixture
def server(tmp_path):
    scene = load_scene(bundled_scene_path("example-small-house"))
    db = tmp_path / "home.sqlite"
    Store.create(db, scene, StoreConfig(settings=Settings(particles=40), priors={"Clock": 0.1, "Potted Plant": 0.1}),
                 seed=0).close()  # fmt: skip
    app = create_app(db, token=TOKEN)
    with running(app, timeout=10) as url:
        with httpx.Client(base_url=url, headers={"Authorization": f"Bearer {TOKEN}"},
                          timeout=10) as client:  # fmt: skip
            yield client, url, db
    app.state.store.close()


def test_token_is_required(server):
    _, url, _ = server
    r = httpx.get(url + "/api/scene", timeout=10)
    assert r.status_code == 401 and "token" in r.json()["error"]
    assert (
        httpx.get(url + "/api/scene", headers={"Authorization": "Bearer nope"}).status_code == 401
    )
    assert httpx.get(url + f"/api/scene?token={TOKEN}").status_code == 200
    page = httpx.get(url + f"/?token={TOKEN}")
    assert page.status_code == 200 and f"static/app.js?token={TOKEN}" in page.text


def test_scene_question_answer_ownership_and_log(server):
    client, _, _ = server
    scene = client.get("/api/scene").json()
    assert scene["name"] == "example-small-house" and set(scene["colors"]) == {
        "taro", "hanako", "jiro", "shared"}  # fmt: skip
    q = client.get("/api/question").json()
    assert q["done"] is False and q["object"] in [o["id"] for o in scene["objects"]]
    assert q["text"].endswith("?")
    r = client.post("/api/answer", json={"object": q["object"], "text": "it's my father's",
                                         "responder": "hanako"})  # fmt: skip
    assert r.status_code == 200
    body = r.json()
    assert (body["effect"], body["owner"], body["seq"]) == ("tell", "taro", 1)
    own = {o["id"]: o for o in client.get("/api/ownership").json()["objects"]}
    assert own[q["object"]]["owner"] == "taro" and own[q["object"]]["confidence"] > 0.9
    assert abs(sum(own[q["object"]]["probabilities"].values()) - 1) < 1e-5
    r = client.post("/api/answer", json={"object": "cup-2", "answer": "jiro"})
    assert r.json()["owner"] == "jiro"
    r = client.post("/api/answer", json={"object": "book-1", "text": "no idea",
                                         "responder": "jiro"})  # fmt: skip
    assert r.json()["effect"] == "skip"
    assert client.post("/api/undo").json()["undid"] == 3
    assert client.post("/api/skip", json={"object": "bag-1"}).status_code == 200
    log = client.get("/api/log").json()["events"]
    assert [e["kind"] for e in log] == ["answer", "answer", "answer", "undo", "skip"]
    assert log[0]["text"] == "it's my father's" and log[0]["responder"] == "hanako"


def test_errors_are_json_with_the_right_status(server):
    client, _, _ = server
    r = client.post("/api/answer", json={"object": "nope", "answer": "taro"})
    assert r.status_code == 404 and r.json() == {"error": "unknown object 'nope'"}
    r = client.post("/api/answer", json={"object": "cup-1", "answer": "bob"})
    assert r.status_code == 422 and "bob" in r.json()["error"]
    r = client.post("/api/answer", json={"object": "cup-1", "text": "mine", "responder": "bob"})
    assert r.status_code == 422 and "responder" in r.json()["error"]
    r = client.post("/api/answer", json={"object": "cup-1"})
    assert r.status_code == 422
    r = client.post("/api/answer", json={"text": "mine"})
    assert r.status_code == 422 and "object" in r.json()["error"]
    r = client.post(
        "/api/answer", content=b"not json", headers={"content-type": "application/json"}
    )
    assert r.status_code == 422 and "error" in r.json()
    assert client.post("/api/skip", json={"object": "zzz"}).status_code == 404
    assert client.post("/api/undo").status_code == 409
    r = client.post("/api/resolve", json={"text": "my cup", "speaker": "bob"})
    assert r.status_code == 422
    assert client.get("/nothing-here").status_code == 404
    assert client.get("/api/log").json() == {"events": [], "problems": []}


def test_resolve_endpoint_and_clarification(server):
    client, _, _ = server
    for oid, owner in (("cup-1", "hanako"), ("cup-2", "jiro"), ("cup-3", "taro")):
        client.post("/api/answer", json={"object": oid, "answer": owner})
    r = client.post("/api/resolve", json={"text": "bring me my cup", "speaker": "hanako"}).json()
    assert r["object"] == "cup-1" and r["probability"] > 0.9 and r["clarification"] is None
    r = client.post("/api/resolve", json={"text": "bring me the cup", "speaker": "taro"}).json()
    assert r["object"] is None and r["clarification"].startswith("Do you mean")
    r = client.post("/api/resolve", json={"text": "bring me the cup", "speaker": "taro",
                                          "answers": ["the green one"]}).json()  # fmt: skip
    assert r["object"] == "cup-2"


def test_openapi_and_offline_docs(server):
    client, _, _ = server
    schema = client.get("/openapi.json").json()
    for path in ("/api/scene", "/api/question", "/api/answer", "/api/ownership", "/api/resolve",
                 "/api/log"):  # fmt: skip
        assert path in schema["paths"]
    docs = client.get("/docs")
    assert docs.status_code == 200 and "/api/answer" in docs.text
    assert "http://" not in docs.text and "https://" not in docs.text
    page = client.get("/").text + client.get("/static/app.js").text
    assert "https://" not in page and "cdn" not in page.lower()


def test_serve_refuses_a_public_address_without_a_token(tmp_path):
    actowl = str(Path(sys.executable).parent / "actowl")
    res = subprocess.run(
        [actowl, "serve", "--db", str(tmp_path / "h.sqlite"), "--scene", "example-small-house",
         "--host", "0.0.0.0"],
        capture_output=True, text=True, timeout=60, env={"PATH": "/usr/bin:/bin"},
    )  # fmt: skip
    assert res.returncode == 2
    assert "without a token" in res.stderr and "Traceback" not in res.stderr
    assert not (tmp_path / "h.sqlite").exists()


def test_host_header_allow_list(server):
    client, url, _ = server
    auth = {"Authorization": f"Bearer {TOKEN}"}
    for host in ("attacker.example", "127.0.0.1.evil.example", "10.0.0.5:8000"):
        r = httpx.post(url + "/api/answer", json={"object": "cup-1", "answer": "taro"},
                       headers={**auth, "Host": host}, timeout=10)  # fmt: skip
        assert r.status_code == 421 and "does not answer to host" in r.json()["error"]
    for host in ("localhost:8000", "127.0.0.1", "[::1]:80"):
        assert httpx.get(url + "/api/scene", headers={**auth, "Host": host}).status_code == 200
    assert client.get("/api/log").json()["events"] == []  # the refused answer was not stored


def test_an_added_host_is_answered(tmp_path):
    scene = load_scene(bundled_scene_path("example-small-house"))
    db = tmp_path / "h.sqlite"
    Store.create(db, scene, StoreConfig(settings=Settings(particles=20))).close()
    app = create_app(db, allowed_hosts=["robot.lan"])
    with running(app, timeout=10) as url:
        assert httpx.get(url + "/api/scene", headers={"Host": "robot.lan:8000"}).status_code == 200
        assert httpx.get(url + "/api/scene", headers={"Host": "other.lan"}).status_code == 421
    app.state.store.close()


@pytest.mark.parametrize("token", ["", " ", "\t", " padded ", "two words"])
def test_blank_or_spaced_tokens_are_refused(tmp_path, token):
    scene = load_scene(bundled_scene_path("example-small-house"))
    db = tmp_path / "h.sqlite"
    Store.create(db, scene, StoreConfig(settings=Settings(particles=20))).close()
    with pytest.raises(ValueError, match="token"):
        create_app(db, token=token)
    actowl = str(Path(sys.executable).parent / "actowl")
    res = subprocess.run(
        [actowl, "serve", "--db", str(db), "--host", "0.0.0.0"],
        capture_output=True, text=True, timeout=60,
        env={"PATH": "/usr/bin:/bin", "ACTOWL_TOKEN": token},
    )  # fmt: skip
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert ("token" in res.stderr) and "serving" not in res.stderr


def test_a_plus_in_the_query_is_not_a_token(server):
    _, url, _ = server
    assert httpx.get(url + "/api/scene?token=+").status_code == 401


def test_idempotency_key_over_http(server):
    client, _, _ = server
    body = {"object": "cup-1", "text": "it's mine", "responder": "hanako"}
    first = client.post("/api/answer", json=body, headers={"Idempotency-Key": "r1"}).json()
    again = client.post("/api/answer", json=body, headers={"Idempotency-Key": "r1"}).json()
    assert (first["replayed"], again["replayed"]) == (False, True)
    assert again["seq"] == first["seq"] == 1 and again["owner"] == "hanako"
    other = client.post("/api/answer", json={**body, "text": "it's Taro's"},
                        headers={"Idempotency-Key": "r1"})  # fmt: skip
    assert other.status_code == 409 and "Idempotency-Key" in other.json()["error"]
    bad = client.post("/api/answer", json=body, headers={"Idempotency-Key": "has space"})
    assert bad.status_code == 422
    assert [e["seq"] for e in client.get("/api/log").json()["events"]] == [1]


def test_the_schema_declares_every_status_and_limit(server):
    client, _, _ = server
    schema = client.get("/openapi.json").json()
    for path, methods in schema["paths"].items():
        for method, op in methods.items():
            codes = set(op["responses"])
            assert {"400", "401", "421", "503"} <= codes, (method, path)
            for code in codes - {"200", "201"}:
                ref = op["responses"][code]["content"]["application/json"]["schema"]["$ref"]
                assert ref.endswith("/ErrorOut"), (method, path, code)
    answer = schema["paths"]["/api/answer"]["post"]
    assert {"404", "409", "422"} <= set(answer["responses"])
    (header,) = [p for p in answer["parameters"] if p["name"] == "Idempotency-Key"]
    assert header["in"] == "header"
    parts = schema["components"]["schemas"]
    assert parts["AnswerIn"]["properties"]["object"]["minLength"] == 1
    new = parts["ObjectNew"]["properties"]
    assert new["id"]["minLength"] == 1 and new["class"]["minLength"] == 1
    xmin, ymin, xmax, ymax = load_scene(bundled_scene_path("example-small-house")).bounds()
    assert (new["x"]["minimum"], new["x"]["maximum"]) == (xmin, xmax)
    assert (new["y"]["minimum"], new["y"]["maximum"]) == (ymin, ymax)
    speaker = parts["ResolveIn"]["properties"]["speaker"]["anyOf"][0]
    assert speaker["enum"] == ["taro", "hanako", "jiro"]
    words = parts["AnswerIn"]["properties"]["answer"]["anyOf"][0]["enum"]
    assert words == ["taro", "hanako", "jiro", "shared"]
    assert [a["required"] for a in parts["AnswerIn"]["anyOf"]] == [["text"], ["answer"]]
    assert parts["ResolveIn"]["properties"]["text"]["pattern"] == r"\S"


def test_an_undeclared_relation_becomes_a_question_over_http(tmp_path):
    data = load_scene(bundled_scene_path("example-small-house")).to_dict()
    data.pop("relations", None)  # nobody's relations are known, as in a generated scene
    db = tmp_path / "norel.sqlite"
    Store.create(db, load_scene(data), StoreConfig(settings=Settings(particles=30)), 0).close()
    app = create_app(db)
    with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=10) as client:
        assert client.post("/api/clarify", json={"text": "taro"}).status_code == 409
        r = client.post("/api/answer", json={"object": "cup-1", "text": "it's my dad's",
                                             "responder": "hanako"}).json()  # fmt: skip
        assert (r["effect"], r["owner"]) == ("none", "unknown")
        assert r["clarification"] == {"object": "cup-1", "candidates": ["taro", "jiro"],
                                      "question": "Who is your dad: taro or jiro?"}  # fmt: skip
        bad = client.post("/api/clarify", json={"text": "no idea"})
        assert bad.status_code == 422 and "taro, jiro" in bad.json()["error"]
        ok = client.post("/api/clarify", json={"text": "Taro"}).json()
        assert (ok["object"], ok["effect"], ok["owner"], ok["clarification"]) == (
            "cup-1", "tell", "taro", None)  # fmt: skip
        later = client.post("/api/answer", json={"object": "book-1", "text": "my dad's",
                                                 "responder": "hanako"}).json()  # fmt: skip
        assert (later["owner"], later["clarification"]) == ("taro", None)
        schema = client.get("/openapi.json").json()
        assert set(schema["paths"]["/api/clarify"]["post"]["responses"]) >= {"409", "422"}
    app.state.store.close()


def test_each_read_out_of_a_state_is_worked_out_once() -> None:
    """Callers at the same time wait for one computation and share it; a new state is
    worked out afresh; the last two states are kept."""
    import threading
    import time as _time

    class State:
        def __init__(self, seq: int):
            self.seq = seq

    readouts = Readouts()
    calls: list[int] = []

    def compute(state: State) -> str:
        calls.append(state.seq)
        _time.sleep(0.05)  # long enough for the others to arrive while it runs
        return f"text of {state.seq}"

    first = State(1)
    got: list[str] = []
    threads = [
        threading.Thread(
            target=lambda: got.append(readouts.get(first, "k", lambda: compute(first)))
        )
        for _ in range(8)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == ["text of 1"] * 8 and calls == [1]
    assert readouts.peek(first, "k") == "text of 1" and readouts.peek(first, "other") is None
    second, third = State(2), State(3)
    assert readouts.get(second, "k", lambda: compute(second)) == "text of 2"
    assert readouts.peek(first, "k") == "text of 1"  # the previous state is still kept
    readouts.get(third, "k", lambda: compute(third))
    assert readouts.peek(first, "k") is None and calls == [1, 2, 3]
