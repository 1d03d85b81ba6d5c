"""Questions of several kinds in a store, the page's API and the language: reply events that are
validated, replayed (live = rebuilt from the log = a snapshot), undone as a whole; the replies
read from words; the conformal sets and the chosen person in the read-outs."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import httpx
import numpy as np
import pytest

from actowl.app.events import REPLY, Event, reply_event
from actowl.app.live import LiveState
from actowl.app.server import create_app, running
from actowl.app.session import Session
from actowl.app.store import Store, StoreConfig
from actowl.app.validation import LogCheck
from actowl.engine.learner import Learner
from actowl.engine.settings import Settings
from actowl.engine.snapshot import dump_learner, load_learner
from actowl.language import get_backend
from actowl.language.kinds import phrase, understand
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

KINDS = Settings(particles=40, selector="epig", calibration="deviation", stop_level=0.9,
                 kinds="whose,confirm-owner,same-owner,which-mine")  # fmt: skip


@pytest.fixture
def scene():
    return load_scene(bundled_scene_path("example-small-house"))


@pytest.fixture
def store(tmp_path, scene):
    db = tmp_path / "home.sqlite"
    Store.create(db, scene, StoreConfig(settings=KINDS), seed=0).close()
    st = Store.open(db)
    yield st
    st.close()


def beliefs(learner):
    return {o: (b.owner, round(b.confidence, 12)) for o, b in learner.ownership().items()}


def event(seq, data, object_id=None):
    now = "2026-01-01T00:00:00.000Z"
    return Event(seq, REPLY, object_id or data["objects"][0], dict(data), now)


def test_reply_events_replay_as_the_learner_told_them_and_undo_as_a_whole(store, scene):
    truth = scene.ground_truth()
    session = Session(store, get_backend("rules"))
    before = beliefs(session.live.learner)
    # a which-mine reply: jiro's objects named, the others denied, one model update
    objs = ["cup-2", "book-2", "cup-1"]
    mine = [o for o in objs if truth[o] == "jiro"]
    out = session.reply("which-mine", objs, owner="jiro", responder="jiro", reply=mine)
    assert out.effect == "tell" and out.named == mine and out.denied == ["cup-1"]
    rec = session.live.learner.record
    cup1 = scene.index_of("cup-1")
    assert dict(rec.denials) == {cup1: ((scene.owners.index("jiro"), "jiro"),)}
    assert all(rec.answers[scene.index_of(o)] == scene.owners.index("jiro") for o in mine)
    # a confirm-owner "no" in words, then a same-owner "same"
    out = session.reply("confirm-owner", ["bag-1"], owner="hanako", responder="taro",
                        text="No, it isn't hers")  # fmt: skip
    assert (out.effect, out.reply, out.denied) == ("tell", "no", ["bag-1"])
    out = session.reply("same-owner", ["book-2"], owner="jiro", responder=None,
                        reference="cup-2", reply="same")  # fmt: skip
    assert out.named == ["book-2"]
    # live state = rebuilt from the log = from a snapshot of it
    built = LiveState.build(store, store.events(), None)
    assert beliefs(session.live.learner) == beliefs(built.learner)
    again = load_learner(dump_learner(session.live.learner))
    assert beliefs(again) == beliefs(session.live.learner)
    assert dict(again.record.denials) == dict(session.live.learner.record.denials)
    # undo takes back the last reply, then the which-mine reply as a whole
    session.undo()
    session.undo()
    session.undo()
    assert beliefs(session.live.learner) == before
    assert not session.live.learner.record.denials


def test_a_reply_not_understood_changes_nothing_and_i_dont_know_skips(store):
    session = Session(store, get_backend("rules"))
    before = beliefs(session.live.learner)
    out = session.reply("confirm-owner", ["cup-1"], owner="taro", responder="hanako",
                        text="hmm, the weather is nice")  # fmt: skip
    assert (out.effect, out.reply) == ("none", None)
    assert beliefs(session.live.learner) == before
    out = session.reply("which-mine", ["cup-1", "cup-2"], owner="taro", responder="taro",
                        text="I don't know")  # fmt: skip
    assert out.effect == "skip"
    skipped = {session.scene.objects[n].id for n in session.live.learner.record.skipped}
    assert {"cup-1", "cup-2"} <= skipped


@pytest.mark.parametrize(
    "change, problem",
    [
        ({"question_kind": "whose"}, "unknown question kind"),
        ({"objects": ["cup-1", "cup-1"], "question_kind": "which-mine", "responder": "taro",
          "owner": "taro"}, "distinct objects"),
        ({"objects": ["cup-1", "cup-2"]}, "distinct objects"),
        ({"owner": "nobody"}, "not an owner"),
        ({"responder": "nobody"}, "not in owners"),
        ({"named": ["cup-1"], "denied": []}, "what the reply says"),
        ({"reply": "same"}, "takes 'yes' or 'no'"),
        ({"effect": "skip"}, "does not fit"),
        ({"reference": "cup-2"}, "takes no 'reference'"),
        ({"confidence": 2.0}, "confidence"),
        ({"text": "x" * 2001}, "at most 2000"),
    ],
)  # fmt: skip
def test_every_malformed_reply_event_is_refused_with_its_reason(scene, change, problem):
    good = reply_event("confirm-owner", ["cup-1"], owner="taro", responder="hanako",
                       reply="no").data  # fmt: skip
    check = LogCheck(scene)
    assert check.problem(event(1, good)) is None
    bad = {**good, **change}
    why = check.problem(event(1, bad, "cup-1"))
    assert why is not None and problem in why, why


def test_which_mine_and_same_owner_rules(scene):
    check = LogCheck(scene)
    other = reply_event("which-mine", ["cup-1", "cup-2"], owner="taro", responder="hanako",
                        reply=["cup-1"]).data  # fmt: skip
    assert "answered by the person" in check.problem(event(1, other))
    ok = reply_event("which-mine", ["cup-1", "cup-2"], owner="taro", responder="taro",
                     reply=["cup-2"]).data  # fmt: skip
    assert check.problem(event(1, ok)) is None and ok["denied"] == ["cup-1"]
    no_ref = reply_event("same-owner", ["cup-1"], owner="taro", responder=None,
                         reply="different").data  # fmt: skip
    assert "needs a 'reference'" in check.problem(event(1, no_ref))
    with pytest.raises(ValueError, match="was not asked"):
        reply_event("which-mine", ["cup-1"], owner="taro", responder="taro", reply=["cup-9"])


def test_learner_deny_is_the_denial_of_tell_reply(scene):
    from actowl.engine.learner import KindQuestion

    plain = replace(KINDS, calibration="none")  # the model's read-out, not a calibrated one
    a, b = Learner(scene, plain, 3), Learner(scene, plain, 3)
    q = KindQuestion("confirm-owner", ("cup-1",), "taro", None, "hanako", 0.0, 3.0, 0.0, 1)
    a.tell_reply(q, "no")
    b.deny("cup-1", "taro", "hanako")
    assert dict(a.record.denials) == dict(b.record.denials)
    assert np.array_equal(a.state.log_w, b.state.log_w)
    assert a.ownership()["cup-1"].probabilities["taro"] < 1e-12  # a trusted "no"


@pytest.mark.parametrize(
    "kind, text, reply",
    [
        ("confirm-owner", "yes", "yes"), ("confirm-owner", "Yeah, it is", "yes"),
        ("confirm-owner", "no, it's not his", "no"), ("confirm-owner", "はい", "yes"),
        ("confirm-owner", "いいえ、違います", "no"), ("confirm-owner", "不是", "no"),
        ("confirm-owner", "nein", "no"), ("confirm-owner", "oui", "yes"),
        ("confirm-owner", "нет", "no"), ("confirm-owner", "I don't know", "unknown"),
        ("confirm-owner", "yes... no", None), ("confirm-owner", "the weather", None),
        ("same-owner", "same", "same"), ("same-owner", "not the same", "different"),
        ("same-owner", "a different person", "different"), ("same-owner", "同じ", "same"),
        ("same-owner", "yes", "same"), ("same-owner", "no", "different"),
        ("which-mine", "all of them", ["cup-1", "book-2", "pen-1"]),
        ("which-mine", "none", []), ("which-mine", "1 and 3", ["cup-1", "pen-1"]),
        ("which-mine", "the cup and the book", ["cup-1", "book-2"]),
        ("which-mine", "all but the pen", ["cup-1", "book-2"]),
        ("which-mine", "the first and the third", ["cup-1", "pen-1"]),
        ("which-mine", "the cup, not the book", ["cup-1"]),
        ("which-mine", "hmm", None),
    ],
)  # fmt: skip
def test_replies_in_words(kind, text, reply):
    objs = [("cup-1", "the red cup"), ("book-2", "the blue book"), ("pen-1", "the pen")]
    got = understand(kind, text, objs)
    assert (None if got is None else got.reply) == reply


def test_these_two_of_two_and_the_phrasing():
    two = [("cup-1", "the red cup"), ("book-2", "the blue book")]
    assert understand("which-mine", "these two", two).reply == ["cup-1", "book-2"]
    assert understand("which-mine", "these two", [*two, ("pen-1", "the pen")]) is None
    assert phrase("confirm-owner", ["the red cup"], owner="mei", responder="mei") == (
        "Mei, is the red cup yours?")  # fmt: skip
    assert phrase("confirm-owner", ["the cup"], owner="shared") == "Is the cup shared?"
    assert phrase("same-owner", ["the cup"], owner="mei", reference="the book") == (
        "Does the cup belong to the same person as the book?")  # fmt: skip


@pytest.fixture
def server(store):
    app = create_app(store.path)
    with running(app, timeout=10) as url:
        with httpx.Client(base_url=url, timeout=20) as client:
            yield client
    app.state.store.close()


def test_api_question_reply_conformal_and_the_chosen_person(server, scene):
    c = server
    q = c.get("/api/question").json()
    assert q["kind"] in ("whose", "confirm-owner", "same-owner", "which-mine")
    assert q["objects"][0] == q["object"] and q["responder"] in scene.owners
    only = c.get("/api/question", params={"present": "taro"}).json()
    assert only["responder"] == "taro"
    assert c.get("/api/question", params={"present": "bob"}).status_code == 422
    body = {"kind": "which-mine", "objects": ["cup-1", "cup-2"], "owner": "taro",
            "responder": "taro", "reply": ["cup-2"]}  # fmt: skip
    r = c.post("/api/reply", json=body)
    assert r.status_code == 200, r.text
    got = r.json()
    assert (got["effect"], got["named"], got["denied"]) == ("tell", ["cup-2"], ["cup-1"])
    own = {o["id"]: o for o in got["ownership"]}
    assert own["cup-2"]["owner"] == "taro" and own["cup-1"]["owner"] != "taro"
    assert own["cup-2"]["conformal_set"][0] == "taro"
    text = c.post("/api/reply", json={"kind": "confirm-owner", "objects": ["bag-1"],
                                      "owner": "jiro", "responder": "hanako",
                                      "text": "yes it is"}).json()  # fmt: skip
    assert (text["effect"], text["named"]) == ("tell", ["bag-1"])
    for bad, status in [
        ({**body, "objects": ["cup-9"]}, 404),
        ({**body, "responder": "hanako"}, 409),  # does not fit a which-mine question
        ({**body, "reply": ["cup-7"]}, 422),
        ({**body, "kind": "whose"}, 422),
        ({**body, "text": "all"}, 422),
        ({"kind": "same-owner", "objects": ["cup-1"], "owner": "taro", "reply": "same"}, 409),
        ({"kind": "confirm-owner", "objects": ["cup-1", "cup-2"], "owner": "taro",
          "reply": "yes"}, 409),
        ({**body, "objects": ["cup-1", "cup-1"]}, 422),
    ]:  # fmt: skip
        assert c.post("/api/reply", json=bad).status_code == status, bad
    log = c.get("/api/log").json()["events"]
    assert [e["kind"] for e in log] == ["reply", "reply"]
    assert c.post("/api/undo", json={}).json()["undid"] == log[-1]["seq"]
    own = c.get("/api/ownership").json()
    assert own["conformal"]["level"] == 0.9 and own["conformal"]["scores"] >= 1
    res = c.post("/api/resolve", json={"text": "bring me taro's cup"}).json()
    assert res["conformal_level"] == 0.9
    assert res["object"] is None or isinstance(res["conformal_set"], list)


def test_status_reports_the_conformal_sets(store, tmp_path):
    import json
    import subprocess
    import sys

    session = Session(store, get_backend("rules"))
    session.reply("which-mine", ["cup-1", "cup-2"], owner="taro", responder="taro",
                  reply=["cup-2"])  # fmt: skip
    want = session.live.learner.conformal_sets(0.9)
    store.close()
    exe = str(Path(sys.executable).parent / "actowl")
    res = subprocess.run([exe, "status", "--db", str(store.path), "--json"],
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["conformal"]["level"] == 0.9
    assert {o["id"]: o["conformal_set"] for o in data["objects"]} == want
    answered = {o["id"]: o["answered"] for o in data["objects"]}
    assert answered["cup-2"] and not answered["cup-1"]  # a denial leaves the owner unknown


@pytest.mark.browser
@pytest.mark.skipif(not Path("/usr/bin/chromium").exists(), reason="no chromium")
def test_the_page_offers_the_kinds_and_sends_the_reply(store):
    from playwright.sync_api import sync_playwright

    app = create_app(store.path)
    with running(app, timeout=10) as url, sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium",
                                    args=["--no-sandbox", "--disable-gpu"])  # fmt: skip
        try:
            page = browser.new_page()
            page.set_default_timeout(10_000)
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(url + "/")
            page.wait_for_selector("#status:text('ready')")
            q = page.evaluate("state.question")
            assert q["kind"] != "whose"  # this store's first question (seed 0): which-mine
            assert page.is_visible("#reply-choices")
            if q["kind"] == "which-mine":
                page.locator("#reply-choices input.mine").first.check()
                page.click("text=These are mine")
                want = f"→ {q['owner']}'s: {q['objects'][0]};"
            else:
                page.click("#reply-choices button.reply >> nth=1")  # No / Different
                want = f"→ {q['owner']}'s: –;"
            page.wait_for_selector("#log li")
            assert want in page.inner_text("#log")
            assert not errors, errors
        finally:
            browser.close()
    app.state.store.close()


def test_ask_asks_the_kinds_of_the_person_at_the_terminal(tmp_path):
    import subprocess
    import sys

    exe = str(Path(sys.executable).parent / "actowl")
    db = tmp_path / "k.sqlite"
    args = [exe, "ask", "example-small-house", "--db", str(db), "--as", "taro", "--selector",
            "epig", "--kinds", "whose,confirm-owner,same-owner,which-mine", "--stop-level", "0.9"]  # fmt: skip
    res = subprocess.run(args, input="no\nwhat?\n1\nundo\nstop\n", capture_output=True,
                         text=True, timeout=300)  # fmt: skip
    assert res.returncode == 0, res.stderr
    said = res.stdout
    assert "Taro, which of these are yours: 1." in said
    assert "are not taro's (yours)." in said  # "no" to which-mine: none of them
    assert "Sorry, I did not understand that. Please name the ones that are yours" in said
    assert "is taro's (yours)" in said and "Undid the reply about" in said
    store = Store.open(db, readonly=True)
    try:
        kinds = [e.kind for e in store.events()]
    finally:
        store.close()
    assert kinds == ["reply", "reply", "reply", "undo"]  # the one not understood is logged too


def test_the_read_outs_give_the_sets_at_the_settings_stop_level(scene):
    from actowl.app.replay import conformal_json, ownership_json

    learner = Learner(scene, replace(KINDS, stop_level=0.75), 0)
    for oid in ("cup-1", "cup-2", "book-1", "bag-1", "laptop-1"):
        learner.tell(oid, scene.ground_truth()[oid])
    got = conformal_json(learner)
    assert got["level"] == 0.75 and got["scores"] == 5
    assert got["sets"] == learner.conformal_sets(0.75)
    assert got["threshold"] == round(learner.conformal_threshold(0.75), 6)
    own = ownership_json(learner)
    assert own["conformal"] == {k: v for k, v in got.items() if k != "sets"}
    assert {o["id"]: o["conformal_set"] for o in own["objects"]} == got["sets"]
