"""Several people at once: one person's clarification and undo are theirs.

Two clients (two phones, two tabs of the page) over one server. Each sends its own id in the
``X-Actowl-Client`` header, as the page does; a client that sends none is told apart by the
``responder`` it names. Before, one session served every phone: client B's reply carried
client A's open question, B's answer closed it (A then got 409), B could answer it (logging a
relation for A), and A's undo took back B's answer.
"""

from __future__ import annotations

from pathlib import Path

import httpx
import pytest

from actowl.app.server import Readouts, create_app, running
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]  # fmt: skip
PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}
DAD = "Who is your dad: taro or jiro?"


def _store(tmp_path: Path) -> Path:
    data = load_scene(bundled_scene_path("example-small-house")).to_dict()
    data.pop("relations", None)  # nobody's relations are known: "my dad's" raises a question
    db = tmp_path / "home.sqlite"
    Store.create(db, load_scene(data), StoreConfig(settings=Settings(particles=30),
                                                   priors=PRIORS), seed=0).close()  # fmt: skip
    return db


@pytest.fixture
def two(tmp_path):
    """A server without a token and two clients, A and B, each with its own id; ``anon``
    sends no id (an older client)."""
    app = create_app(_store(tmp_path))
    with running(app, timeout=10) as url:
        with (
            httpx.Client(base_url=url, timeout=10, headers={"X-Actowl-Client": "phone-a"}) as a,
            httpx.Client(base_url=url, timeout=10, headers={"X-Actowl-Client": "phone-b"}) as b,
            httpx.Client(base_url=url, timeout=10) as anon,
        ):
            yield a, b, anon
    app.state.store.close()


def _dads(client: httpx.Client, object_id: str = "cup-1", who: str = "hanako") -> dict:
    r = client.post("/api/answer", json={"object": object_id, "text": "it's my dad's",
                                         "responder": who})  # fmt: skip
    assert r.status_code == 200, r.text
    body = r.json()
    others = " or ".join(o for o in ("taro", "hanako", "jiro") if o != who)
    assert body["effect"] == "none" and body["clarification"]["question"] == (
        f"Who is your dad: {others}?"
    )
    return body


def _kinds(client: httpx.Client) -> list[str]:
    return [e["kind"] for e in client.get("/api/log").json()["events"]]


def test_a_reply_never_carries_another_persons_question(two):
    a, b, _ = two
    _dads(a)
    # B's answers, structured and in words, and B's clarify: none carries A's question
    r = b.post("/api/answer", json={"object": "book-1", "answer": "jiro", "responder": "jiro"})
    assert r.status_code == 200 and r.json()["clarification"] is None
    r = b.post("/api/answer", json={"object": "book-2", "text": "it's mine", "responder": "jiro"})
    assert r.status_code == 200 and r.json()["clarification"] is None
    # ... while A still has it
    assert a.post("/api/clarify", json={"text": "taro"}).json()["owner"] == "taro"


def test_another_persons_answer_leaves_the_question_open(two):
    a, b, _ = two
    _dads(a)
    r = b.post("/api/answer", json={"object": "book-1", "text": "it's taro's",
                                    "responder": "jiro"})  # fmt: skip
    assert r.json()["effect"] == "tell"
    ok = a.post("/api/clarify", json={"text": "Taro"})
    assert ok.status_code == 200, ok.text
    assert (ok.json()["object"], ok.json()["effect"], ok.json()["owner"]) == (
        "cup-1",
        "tell",
        "taro",
    )
    # A's own next answer in words closes A's question, as one person moving on always did
    _dads(a, "bag-1", "jiro")
    r = a.post("/api/answer", json={"object": "book-2", "text": "it's mine", "responder": "jiro"})
    assert r.json()["clarification"] is None
    assert a.post("/api/clarify", json={"text": "taro"}).status_code == 409


def test_only_the_person_asked_can_answer_the_question(two):
    a, b, _ = two
    _dads(a)
    before = _kinds(a)
    r = b.post("/api/clarify", json={"text": "taro"})
    assert r.status_code == 409 and "no clarification" in r.json()["error"]
    r = b.post("/api/clarify", json={"text": "taro", "responder": "jiro"})
    assert r.status_code == 409
    assert _kinds(a) == before  # no relation was logged for hanako by B
    # A names the responder asked: the question is A's and hanako's
    assert a.post("/api/clarify", json={"text": "taro", "responder": "jiro"}).status_code == 409
    ok = a.post("/api/clarify", json={"text": "taro", "responder": "hanako"})
    assert ok.status_code == 200 and ok.json()["owner"] == "taro"
    assert _kinds(a) == [*before, "relation_set", "answer"]


def test_without_a_client_id_the_responder_says_whose_question_it_is(two):
    _, _, anon = two
    _dads(anon, "cup-1", "hanako")
    r = anon.post("/api/answer", json={"object": "book-1", "answer": "taro", "responder": "jiro"})
    assert r.json()["clarification"] is None  # jiro's reply does not carry hanako's question
    assert anon.post("/api/clarify", json={"text": "taro", "responder": "jiro"}).status_code == 409
    ok = anon.post("/api/clarify", json={"text": "taro", "responder": "hanako"})
    assert ok.status_code == 200 and ok.json()["owner"] == "taro"
    # and a client that names nobody answers the last question asked without a client id
    _dads(anon, "bag-1", "jiro")
    r = anon.post("/api/clarify", json={"text": "taro"})
    assert r.status_code == 200 and (r.json()["object"], r.json()["owner"]) == ("bag-1", "taro")


def test_undo_undoes_the_callers_own_last_answer(two):
    a, b, _ = two
    mine = a.post("/api/answer", json={"object": "cup-1", "answer": "taro"}).json()["seq"]
    theirs = b.post("/api/answer", json={"object": "book-1", "answer": "jiro"}).json()["seq"]
    r = a.post("/api/undo", json={})
    assert r.status_code == 200 and (r.json()["undid"], r.json()["object"]) == (mine, "cup-1")
    states = {s["seq"]: s["status"] for s in a.get("/api/answers").json()["answers"]}
    assert states == {mine: "undone", theirs: "in-effect"}
    r = a.post("/api/undo", json={})
    assert r.status_code == 409 and "nothing to undo" in r.json()["error"]
    assert b.post("/api/undo", json={}).json()["undid"] == theirs
    # a skip is the client's too
    skipped = a.post("/api/skip", json={"object": "bag-1"}).json()["seq"]
    b.post("/api/answer", json={"object": "book-2", "answer": "hanako"})
    assert a.post("/api/undo", json={}).json()["undid"] == skipped


def test_undo_by_responder_and_without_either(two):
    _, _, anon = two
    hanakos = anon.post("/api/answer", json={"object": "cup-1", "text": "it's mine",
                                             "responder": "hanako"}).json()["seq"]  # fmt: skip
    jiros = anon.post("/api/answer", json={"object": "book-1", "text": "it's mine",
                                           "responder": "jiro"}).json()["seq"]  # fmt: skip
    changed = anon.post("/api/objects/bag-1/owner", json={"owner": "taro", "responder": "jiro"})
    assert changed.status_code == 200
    r = anon.post("/api/undo", json={"responder": "hanako"})
    assert r.status_code == 200 and r.json()["undid"] == hanakos
    assert anon.post("/api/undo", json={"responder": "hanako"}).status_code == 409
    assert anon.post("/api/undo", json={"responder": "taro"}).status_code == 409
    # without a responder or a client: the last answer, skip or owner change of anyone
    assert anon.post("/api/undo", json={}).json()["undid"] == changed.json()["seq"]
    assert anon.post("/api/undo", json={}).json()["undid"] == jiros
    assert anon.post("/api/undo", json={}).status_code == 409


def test_the_client_header_is_declared_and_checked(two):
    _, _, anon = two
    schema = anon.get("/openapi.json").json()
    for path in ("/api/answer", "/api/clarify", "/api/skip", "/api/undo"):
        names = [p["name"] for p in schema["paths"][path]["post"].get("parameters", [])]
        assert "X-Actowl-Client" in names, path
    bad = anon.post("/api/undo", json={}, headers={"X-Actowl-Client": "two words"})
    assert bad.status_code == 422
    assert anon.post("/api/undo", json={"responder": "nobody"}).status_code == 422


def test_a_reply_is_of_one_state(tmp_path, monkeypatch):
    """The question in A's reply is the question of the state A's answer made (the state
    its ownership table is of), even when B's answer lands between the two read-outs."""
    app = create_app(_store(tmp_path))
    session = app.state.session
    original = Readouts.get
    asked: list[str] = []

    def get(self, state, kind, compute):
        if kind == "question" and not asked:
            asked.append(state.learner.ask().object_id)  # what this state asks
            # B's answer about that very object is committed now, between the read-outs
            session.answer_structured(asked[0], "jiro")
        return original(self, state, kind, compute)

    monkeypatch.setattr(Readouts, "get", get)
    with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=10) as a:
        r = a.post(
            "/api/answer",
            json={"object": "cup-1", "answer": "taro"},
            headers={"X-Actowl-Client": "phone-a"},
        )
        assert r.status_code == 200, r.text
        assert r.json()["question"]["object"] == asked[0]
        assert a.get("/api/question").json()["object"] != asked[0]  # the state now: B's
    app.state.store.close()


@pytest.mark.browser
@pytest.mark.skipif(not CHROMIUM.exists(), reason="Debian's chromium is not installed")
def test_two_tabs_of_the_page_keep_their_own_question_and_undo(tmp_path):
    """Each tab makes its own client id (sessionStorage) and sends it with every write."""
    from playwright.sync_api import sync_playwright

    app = create_app(_store(tmp_path))
    with running(app, timeout=10) as url, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            tabs = []
            errors: list[str] = []
            for _ in range(2):  # two contexts: two phones, each with its own sessionStorage
                tab = browser.new_context().new_page()
                tab.set_default_timeout(10_000)
                tab.on("pageerror", lambda e: errors.append(str(e)))
                tab.goto(url + "/")
                tab.wait_for_selector("#status:text('ready')")
                tabs.append(tab)
            ta, tb = tabs
            target = ta.get_attribute("#question-text", "data-object")
            ta.select_option("#responder", "hanako")
            ta.fill("#answer-text", "it's my dad's")
            ta.click("#answer-button")
            ta.wait_for_selector(f"#understood:text('{DAD}')")
            tb.select_option("#responder", "jiro")
            tb.fill("#answer-text", "it's mine")
            tb.click("#answer-button")
            tb.wait_for_selector("#status:text('answer saved')")
            assert DAD not in tb.inner_text("#understood")
            ta.fill("#answer-text", "taro")
            ta.click("#answer-button")
            ta.wait_for_selector("#status:text('answer saved')")
            assert "understood: taro" in ta.inner_text("#understood")
            ta.click("#undo-button")
            ta.wait_for_selector(f"#status:text('undid the answer about {target}')")
            ids = [t.evaluate("sessionStorage.getItem('actowl-client')") for t in tabs]
            assert all(ids) and ids[0] != ids[1]
            assert not errors, errors
        finally:
            browser.close()
        with httpx.Client(base_url=url, timeout=10) as client:
            rows = client.get("/api/answers").json()["answers"]
    app.state.store.close()
    by_responder = {(r["responder"], r["owner"]): r["status"] for r in rows}
    assert by_responder[("hanako", "taro")] == "undone"  # A's answer, read with the relation
    assert by_responder[("jiro", "jiro")] == "in-effect"  # B's answer stays
