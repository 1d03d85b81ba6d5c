"""A question back instead of a guess: "So it's Jiro's?" before a doubtful owner is stored, and
a deferral ("ask Jiro") that makes the next question for that person this object's."""

from __future__ import annotations

from pathlib import Path

import pytest

from actowl.app.confirm import confirmation_text, yes_no
from actowl.app.session import Session
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.language.rules import RulesBackend
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}
#: Read by the one-name fallback (0.6 < the threshold): to be confirmed.
DOUBTFUL = "Jiro का है"


@pytest.fixture
def session(tmp_path: Path) -> Session:
    scene = load_scene(bundled_scene_path("example-small-house"))
    config = StoreConfig(settings=Settings(particles=30), priors=PRIORS)
    store = Store.create(tmp_path / "h.sqlite", scene, config, 3)
    return Session(store, RulesBackend(embeddings="off"))


def test_yes_no_in_the_languages_read():
    for text in (
        "yes",
        "Yes!",
        "yeah",
        "ok",
        "Ja",
        "oui",
        "sí",
        "はい",
        "是的",
        "네",
        "that's right",
    ):
        assert yes_no(text) is True, text
    for text in ("no", "Nope.", "nein", "non", "いいえ", "不是", "아니요", "wrong"):
        assert yes_no(text) is False, text
    for text in ("it's Taro's", "no, it's Taro's", "maybe", ""):
        assert yes_no(text) is None, text


def test_the_question_names_the_owner():
    assert confirmation_text("jiro", "hanako") == "So it's Jiro's?"
    assert confirmation_text("hanako", "hanako") == "So it's yours?"
    assert confirmation_text("taro+hanako", None) == "So it's Taro and Hanako's together?"
    assert confirmation_text("shared", None) == "So it's shared by everyone?"


def test_nothing_is_stored_before_yes(session):
    first = session.answer("cup-1", DOUBTFUL, "hanako")
    assert (first.effect, first.owner) == ("none", "unknown")
    c = first.confirmation
    assert c is not None and c.text == "So it's Jiro's?" and c.owner == "jiro"
    assert "cup-1" not in session.learner.answers
    assert session.confirmation_of(responder="hanako") == c
    done = session.confirm("yes", responder="hanako")
    assert done is not None and (done.effect, done.owner) == ("tell", "jiro")
    assert session.learner.answers["cup-1"] == "jiro"
    assert session.confirmation_of(responder="hanako") is None
    with pytest.raises(ValueError, match="no confirmation is open"):
        session.confirm("yes", responder="hanako")


def test_no_stores_nothing_and_another_answer_is_read(session):
    session.answer("cup-1", DOUBTFUL, "hanako")
    seq = session.store.last_seq()
    assert session.confirm("no", responder="hanako") is None
    assert session.store.last_seq() == seq and "cup-1" not in session.learner.answers
    session.answer("cup-1", DOUBTFUL, "hanako")
    other = session.confirm("No, it's Taro's.", responder="hanako")
    assert other is not None and (other.effect, other.owner) == ("tell", "taro")


def test_a_confirmation_is_its_party_own(session):
    session.answer("cup-1", DOUBTFUL, "hanako", client="tab-a")
    assert session.confirmation_of(client="tab-b") is None
    with pytest.raises(ValueError):
        session.confirm("yes", client="tab-b")
    assert session.confirm("yes", client="tab-a").owner == "jiro"


def test_a_plain_answer_is_stored_at_once(session):
    got = session.answer("cup-1", "It's Jiro's.", "hanako")
    assert (got.effect, got.owner, got.confirmation) == ("tell", "jiro", None)


def test_deferral_suggests_and_the_next_question_for_that_person_is_the_object(session):
    got = session.answer("cup-1", "Ask Jiro.", "hanako")
    assert (got.owner, got.suggest) == ("unknown", "jiro")
    assert session.question(responder="jiro").object_id == "cup-1"
    other = session.question(responder="taro")
    assert other is not None
    session.answer("cup-1", "It's mine.", "jiro")
    assert session.suggested_for("jiro") is None


def test_confirm_over_http_per_client(tmp_path):
    import httpx

    from actowl.app.server import create_app, running

    scene = load_scene(bundled_scene_path("example-small-house"))
    db = tmp_path / "c.sqlite"
    Store.create(db, scene, StoreConfig(settings=Settings(particles=30)), 0).close()
    app = create_app(db)
    a, b = {"X-Actowl-Client": "tab-a"}, {"X-Actowl-Client": "tab-b"}
    with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=10) as client:
        assert client.post("/api/confirm", json={"text": "yes"}, headers=a).status_code == 409
        r = client.post("/api/answer", json={"object": "cup-1", "text": DOUBTFUL,
                                             "responder": "hanako"}, headers=a).json()  # fmt: skip
        assert (r["effect"], r["owner"]) == ("none", "unknown")
        assert r["confirm"]["question"] == "So it's Jiro's?" and r["confirm"]["owner"] == "jiro"
        assert client.post("/api/confirm", json={"text": "yes"}, headers=b).status_code == 409
        ok = client.post("/api/confirm", json={"text": "yes"}, headers=a).json()
        assert (ok["effect"], ok["owner"], ok["confirmed"], ok["confirm"]) == (
            "tell",
            "jiro",
            True,
            None,
        )
        client.post("/api/answer", json={"object": "book-1", "text": DOUBTFUL,
                                         "responder": "hanako"}, headers=a)  # fmt: skip
        no = client.post("/api/confirm", json={"text": "no"}, headers=a).json()
        assert (no["effect"], no["confirmed"]) == ("none", False)
        d = client.post("/api/answer", json={"object": "bag-1", "text": "Ask Taro.",
                                             "responder": "hanako"}, headers=b).json()  # fmt: skip
        assert d["suggest"] == "taro"
        q = client.get("/api/question", params={"responder": "taro"}).json()
        assert (q["object"], q["suggested"]) == ("bag-1", True)
        assert client.get("/api/question", params={"responder": "nobody"}).status_code == 422
        schema = client.get("/openapi.json").json()
        assert "409" in schema["paths"]["/api/confirm"]["post"]["responses"]
    app.state.store.close()


def test_ask_confirms_before_storing_and_shows_a_suggestion(tmp_path):
    import os
    import subprocess
    import sys

    actowl = str(Path(sys.executable).parent / "actowl")
    db = tmp_path / "h.sqlite"
    env = {**os.environ, "COLUMNS": "200"}
    res = subprocess.run(
        [actowl, "ask", "example-small-house", "--db", str(db), "--as", "hanako"],
        input=f"{DOUBTFUL}\nno\n{DOUBTFUL}\nyes\nAsk Taro.\n",
        capture_output=True, text=True, timeout=60, env=env,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert res.stdout.count("So it's Jiro's?") == 2
    assert "Not stored; I will ask about it again." in res.stdout
    assert "taro may know" in res.stdout
    with Store.open(db) as st:
        told = [(e.data["owner"], e.data["effect"]) for e in st.events() if e.kind == "answer"]
        learned = st.learner().answers
    assert told[:3] == [("unknown", "none"), ("unknown", "none"), ("jiro", "tell")]
    assert list(learned.values()) == ["jiro"]


def test_the_simulation_asks_the_person_deferred_to_next_and_confirms():
    from actowl.experiments.simulation import UserModel, _make_answerer

    scene = load_scene(bundled_scene_path("example-small-house"))
    rules = RulesBackend(embeddings="off")
    truth = scene.ground_truth()
    answer = _make_answerer(scene, 3, UserModel(free_text=True, defer_rate=1.0), rules)
    owned = [o for o, who in truth.items() if who in scene.owners]
    deferred = 0
    for obj in owned:
        word, who = answer(obj, ())
        if word is None:  # someone else deferred: the next question goes to the owner
            deferred += 1
            assert who != truth[obj]
            word, who = answer(obj, ())
            assert (word, who) == (truth[obj], truth[obj])
        else:
            assert who == truth[obj] and word == truth[obj]
    assert deferred > 0
    # with --confirm, a doubtful reading of a wrong word is not used
    confirm = _make_answerer(
        scene, 3, UserModel(free_text=True, typo_rate=1.0, confirm=True), rules
    )
    for obj in owned:
        word, _ = confirm(obj, ())
        assert word in (None, truth[obj])
