"""An answer through a relation nobody declared becomes a question, and the reply is kept."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from actowl.app.session import Session
from actowl.app.store import RELATION_SET, Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.language.rules import RulesBackend
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SceneError, load_scene

ACTOWL = str(Path(sys.executable).parent / "actowl")
PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}


@pytest.fixture
def scene():
    data = load_scene(bundled_scene_path("example-small-house")).to_dict()
    data.pop("relations", None)  # like a generated scene: nobody's relations are known
    data["aliases"] = {"taro": ["Papa-san"]}
    return load_scene(data)


def make(tmp_path: Path, scene) -> Store:
    config = StoreConfig(settings=Settings(particles=30), priors=PRIORS)
    return Store.create(tmp_path / "h.sqlite", scene, config, 3)


def test_relation_question_reply_and_every_later_answer(tmp_path, scene):
    store = make(tmp_path, scene)
    session = Session(store, RulesBackend())
    first = session.answer("cup-1", "It's my dad's", "hanako")
    assert first.effect == "none" and first.owner == "unknown"
    c = first.clarification
    assert c is not None and session.clarification == c
    assert c.text == "Who is your dad: taro or jiro?"
    assert (c.relation, c.relative_to, c.candidates) == ("dad", "hanako", ("taro", "jiro"))
    assert "evidence" not in first.reason
    # a reply naming nobody (or the person themself) leaves it open, logging nothing
    seq = store.last_seq()
    assert session.clarify("no idea") is None and session.clarify("hanako") is None
    assert store.last_seq() == seq and session.clarification == c
    done = session.clarify("it's Papa-san")  # an alias names its owner
    assert done is not None and (done.effect, done.owner) == ("tell", "taro")
    assert session.clarification is None
    assert session.learner.answers["cup-1"] == "taro"
    kinds = [e.kind for e in store.events()]
    assert kinds == ["answer", RELATION_SET, "answer"]
    assert session.relations == {"hanako": {"dad": "taro"}}
    # every later answer of hanako: any word of the same relation, no question
    later = session.answer("book-1", "my father's", "hanako")
    assert (later.owner, later.clarification) == ("taro", None)
    # another person's "my dad" is their own relation: asked again
    assert session.answer("book-2", "my dad's", "jiro").clarification is not None
    # a new session over the same store knows it too
    again = Session(store, RulesBackend())
    assert again.answer("bag-1", "Dad's.", "hanako").owner == "taro"


def test_clarify_without_a_question_and_relation_checks(tmp_path, scene):
    store = make(tmp_path, scene)
    session = Session(store, RulesBackend())
    with pytest.raises(ValueError, match="no clarification is open"):
        session.clarify("taro")
    session.answer("cup-1", "my sister's", "jiro")
    session.skip("cup-1")
    assert session.clarification is None
    for who, word, owner in (("zed", "dad", "taro"), ("hanako", "", "taro"),
                             ("hanako", "dad", "hanako"), ("hanako", "x" * 41, "taro")):  # fmt: skip
        with pytest.raises(SceneError):
            store.record_relation(who, word, owner)


def test_ask_pipe_asks_who_the_relation_is(tmp_path, scene):
    path = tmp_path / "scene.yaml"
    import yaml

    path.write_text(yaml.safe_dump(scene.to_dict(), allow_unicode=True), encoding="utf-8")
    db = tmp_path / "a.sqlite"
    res = subprocess.run(
        [ACTOWL, "ask", str(path), "--db", str(db), "--as", "hanako"],
        input="it's my dad's\nnobody\ntaro\nstop\n",
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 0, res.stderr
    assert res.stdout.count("Who is your dad: taro or jiro?") == 2
    assert re.search(r"Understood: \S+ is taro's\.", res.stdout)
    with Store.open(db) as st:
        assert [e.kind for e in st.events()] == ["answer", RELATION_SET, "answer"]


def test_resolve_reads_a_relation_told_in_a_clarification(tmp_path, scene):
    store = make(tmp_path, scene)
    session = Session(store, RulesBackend())
    assert session.answer("cup-1", "It's my dad's", "hanako").clarification is not None
    assert session.clarify("taro") is not None
    db = store.path
    store.close()
    r = subprocess.run([ACTOWL, "resolve", "--db", str(db), "--speaker", "hanako",
                        "bring me my dad's cup", "--json"],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 1, r.stderr  # no object chosen (a clarification): exit 1
    out = json.loads(r.stdout)
    # without the told relation resolve cannot say whose "my dad's" is (it has no candidates);
    # with it, the cups are weighed by how likely each is taro's
    best = out["alternatives"][0]
    assert best["object"] == "cup-1" and best["owner_probability"] > 0.9, out
    assert "my dad's" not in (out["clarification"] or ""), out
