"""`resolve` and `ask` as a new user meets them: relations said without "my", who is speaking
(any case, aliases), the exit status and `probability` of resolve, what "left to ask" counts
through answers, skips and undos, and the read-out of `table` (one P(owned), 90 % sets)."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from rich.console import Console

from actowl.app.resolve import parse_instruction, resolve_instruction
from actowl.app.session import Session
from actowl.app.status import owner_set
from actowl.app.store import Store, StoreConfig
from actowl.engine.learner import Learner, LearnerConfig
from actowl.engine.settings import PRESETS, Settings
from actowl.language.rules import RulesBackend
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SceneError, load_scene, owner_named

ACTOWL = str(Path(sys.executable).parent / "actowl")
PRIORS = {"Clock": 0.1, "Potted Plant": 0.1, "Bottle": 0.1}


@pytest.fixture(scope="module")
def scene():
    """example-small-house: hanako {father: taro, brother: jiro}, jiro {father: taro, sister:
    hanako}, taro {daughter: hanako, son: jiro}; Hana an alias of hanako."""
    data = load_scene(bundled_scene_path("example-small-house")).to_dict()
    data["aliases"] = {"hanako": ["Hana"]}
    return load_scene(data)


@pytest.fixture(scope="module")
def beliefs(scene):
    learner = Learner(scene, LearnerConfig(particles=50), seed=0)
    for oid, owner in scene.ground_truth().items():
        learner.tell(oid, owner)
    return learner.ownership()


# -- whose: a relation word with a possessive, with or without "my" ------------------------
@pytest.mark.parametrize(
    ("speaker", "text", "owner"),
    [
        ("hanako", "where is dad's book", "taro"),
        ("hanako", "where's dad's book", "taro"),
        ("hanako", "bring me father's cup", "taro"),
        ("jiro", "the sister's backpack", "hanako"),
        ("jiro", "bring me my older sister's book", "hanako"),  # was jiro: "my" alone
        ("taro", "my son's ball", "jiro"),
        ("jiro", "Hanako's brother's ball", "jiro"),  # was hanako: the name alone
        ("hanako", "父の本", "taro"),
        ("hanako", "お父さんの cup", "taro"),
        ("hanako", "私の父の cup", "taro"),
        ("hanako", "私の cup", "hanako"),
        ("Hanako", "bring me dad's cup", "taro"),  # the speaker in any case
        ("hana", "bring me dad's cup", "taro"),  # or by an alias
    ],
)
def test_a_relation_possessive_is_resolved_through_the_speakers_relations(
    scene, speaker, text, owner
):
    ref = parse_instruction(scene, speaker, text)
    assert (ref.owner, ref.owner_unresolved) == (owner, None), ref


def test_dads_book_resolves_as_my_dads_book(scene, beliefs):
    said = resolve_instruction(scene, beliefs, "hanako", "where is dad's book")
    mine = resolve_instruction(scene, beliefs, "hanako", "where is my dad's book")
    assert said.to_json() == mine.to_json()
    assert said.reference.owner == "taro"
    # taro owns no book: the robot says so instead of offering any book at 1/2 each
    assert said.object is None and "taro's" in said.clarification
    assert all(c.owner_probability is not None for c in said.alternatives)


@pytest.mark.parametrize(
    ("speaker", "text", "phrase", "why"),
    [
        (None, "where is dad's book", "dad's", "I don't know who is speaking."),
        (None, "bring me my cup", "my", "I don't know who is speaking."),
        ("hanako", "where is mom's book", "mom's", "I don't know who your mom is."),
        ("hanako", "bring me my uncle's cup", "my uncle's", "I don't know who your uncle is."),
        ("jiro", "Taro's father's cup", "taro's father's", "I don't know who Taro's father is."),
    ],
)
def test_an_owner_that_cannot_be_resolved_is_said_never_dropped(
    scene, beliefs, speaker, text, phrase, why
):
    r = resolve_instruction(scene, beliefs, speaker, text)
    data = r.to_json()
    assert data["object"] is None and data["alternatives"] == [] and data["probability"] == 0.0
    assert data["owner_unresolved"] == phrase
    assert data["clarification"] == f'{why} Whose do you mean by "{phrase}"?'


def test_owner_unresolved_is_null_when_the_owner_is_known_or_not_named(scene, beliefs):
    assert (
        resolve_instruction(scene, beliefs, "hanako", "my cup").to_json()["owner_unresolved"]
        is None
    )
    assert (
        resolve_instruction(scene, beliefs, None, "the cup").to_json()["owner_unresolved"] is None
    )


# -- who is speaking: one rule for every command -------------------------------------------
def test_owner_named_is_case_insensitive_and_reads_aliases(scene):
    assert owner_named(scene, "hanako") == "hanako"
    assert owner_named(scene, " HANAKO ") == "hanako"
    assert owner_named(scene, "hana") == owner_named(scene, "Hana") == "hanako"
    assert owner_named(scene, "bob") is None
    assert owner_named(scene, "shared") is None  # a label, not a person


def test_the_library_reads_the_speaker_as_the_commands_do(scene, beliefs):
    canonical = resolve_instruction(scene, beliefs, "hanako", "bring me my cup").to_json()
    for who in ("Hanako", "HANAKO", "Hana"):
        assert resolve_instruction(scene, beliefs, who, "bring me my cup").to_json() == canonical


# -- probability: the best share among the candidates, in every case -----------------------
def test_probability_is_the_best_share_whether_or_not_an_object_is_chosen(scene, beliefs):
    # the named owner has no such object: no object, the best share (was 0.0)
    r = resolve_instruction(scene, beliefs, "hanako", "bring me Jiro's laptop")
    assert r.object is None and r.alternatives
    assert r.probability == r.alternatives[0].probability == pytest.approx(1.0)
    # below the threshold: no object, the best share
    r = resolve_instruction(scene, beliefs, "taro", "bring me the cup")
    assert r.object is None and r.probability == r.alternatives[0].probability
    assert r.probability == pytest.approx(1 / 3, abs=1e-6)
    # chosen: its share
    r = resolve_instruction(scene, beliefs, "hanako", "bring me my cup")
    assert r.object == "cup-1" and r.probability >= 0.9
    # no candidate at all: 0.0, and no alternatives
    r = resolve_instruction(scene, beliefs, "hanako", "bring me the umbrella")
    assert (r.object, r.probability, r.alternatives) == (None, 0.0, ())


# -- the command line ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def db(tmp_path_factory, scene):
    path = tmp_path_factory.mktemp("store") / "home.sqlite"
    store = Store.create(path, scene, StoreConfig(settings=Settings(particles=50)), seed=0)
    for oid, owner in scene.ground_truth().items():
        store.record_answer(oid, text=owner, responder=None, owner=owner, confidence=1.0,
                            effect="tell")  # fmt: skip
    store.close()
    return path


def actowl(*args: str, stdin: str = "") -> subprocess.CompletedProcess[str]:
    return subprocess.run([ACTOWL, *args], input=stdin, capture_output=True, text=True,
                          timeout=120)  # fmt: skip


def test_resolve_exits_1_when_it_chooses_no_object_and_still_prints_the_json(db):
    res = actowl("resolve", "--db", str(db), "--speaker", "hanako", "bring me my cup", "--json")
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["object"] == "cup-1"
    for text in ("bring me the cup", "where is mom's book", "the yellow umbrella"):
        res = actowl("resolve", "--db", str(db), "--speaker", "hanako", text, "--json")
        assert res.returncode == 1, (text, res.stderr)
        data = json.loads(res.stdout)
        assert data["object"] is None and data["clarification"], text
        assert res.stderr == ""
    res = actowl("resolve", "--db", str(db), "where is dad's book")  # no speaker, as text
    assert res.returncode == 1
    assert "owner not resolved: dad's" in res.stdout and "who is speaking" in res.stdout
    # answered: chosen after all
    res = actowl("resolve", "--db", str(db), "--speaker", "taro", "the cup", "--answer",
                 "the blue one", "--json")  # fmt: skip
    assert res.returncode == 0 and json.loads(res.stdout)["object"] == "cup-3"
    # a mistake stays 2, with one line
    res = actowl("resolve", "--db", str(db), "--speaker", "bob", "my cup", "--json")
    assert res.returncode == 2 and res.stdout == ""
    assert (
        res.stderr.startswith("actowl: error: --speaker: 'bob'") and "Traceback" not in res.stderr
    )


def test_resolve_and_ask_take_a_persons_name_the_same_way(db):
    canonical = actowl("resolve", "--db", str(db), "--speaker", "hanako", "my cup", "--json")
    for who in ("Hanako", "HANAKO", "Hana"):
        res = actowl("resolve", "--db", str(db), "--speaker", who, "my cup", "--json")
        assert res.returncode == 0, res.stderr
        assert res.stdout == canonical.stdout
    res = actowl("ask", "--db", str(db), "--as", "Hana", stdin="stop\n")
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("Resuming") and "Answering as hanako." in res.stdout


# -- ask: one definition of "left" --------------------------------------------------------
@pytest.fixture
def session(tmp_path, scene):
    config = StoreConfig(settings=Settings(particles=30), priors=PRIORS)
    store = Store.create(tmp_path / "h.sqlite", scene, config, 0)
    yield Session(store, RulesBackend())
    store.close()


def stop_rule_left(session: Session) -> list[str]:
    """What the learner's stop rule looks at: candidates below the confidence."""
    own = session.ownership()
    return [o for o in session.learner.candidates() if own[o].confidence < session.confidence]


def test_left_to_ask_through_answers_skips_and_undos(session):
    start = session.left_to_ask()
    assert start and set(stop_rule_left(session)) <= set(start)
    q = session.question()
    assert q.object_id in start
    # a skip postpones the object; it is still left to ask (it comes back after the cool-down)
    session.skip(q.object_id)
    assert session.left_to_ask() == start
    assert q.object_id not in session.learner.candidates()
    assert q.object_id in session.skipped_once()
    # undoing the skip changes nothing either
    undo = session.undo()
    assert session.undone(undo).kind == "skip"
    assert session.left_to_ask() == start
    # an answer takes its object out
    session.answer(q.object_id, "it's mine", "hanako")
    after = session.left_to_ask()
    assert q.object_id not in after
    assert set(stop_rule_left(session)) <= set(after)
    # undoing the answer puts it back
    undo = session.undo()
    assert session.undone(undo).kind == "answer"
    assert session.left_to_ask() == start
    # a second skip of the same object takes it out: it is never asked again
    session.skip(q.object_id)
    session.skip(q.object_id)
    assert q.object_id not in session.left_to_ask()
    assert q.object_id not in session.skipped_once()


def test_a_skipped_object_is_back_after_the_cool_down_as_counted(session):
    first = session.question().object_id
    session.skip(first)
    for _ in range(session.learner.config.skip_cooldown):
        q = session.question()
        assert q.object_id != first
        session.answer(q.object_id, "it's taro's", "hanako")
    assert first in session.learner.candidates()  # the learner asks it again, as counted


def test_left_is_empty_exactly_when_the_session_is_finished(session, scene):
    truth = scene.ground_truth()
    while not session.status().done:
        assert session.left_to_ask()
        q = session.question()
        session.answer_structured(q.object_id, truth[q.object_id])
    assert session.left_to_ask() == []
    assert "left to ask about" in session.status().message


def left_counts(out: str) -> list[int]:
    return [
        int(n) for n in re.findall(r"(\d+)(?: of \d+)? objects? (?:are )?left to ask about", out)
    ]


def test_ask_shows_one_count_after_answers_skips_and_undos(tmp_path):
    db = tmp_path / "h.sqlite"
    res = actowl("ask", "example-small-house", "--db", str(db), "--as", "hanako",
                 "--preset", "paper", stdin="mine\nskip\nundo\nundo\nstop\n")  # fmt: skip
    assert res.returncode == 0, res.stderr
    out = res.stdout
    banner, answered, skipped, undid_skip, undid_answer = left_counts(out)[:5]
    assert skipped == answered  # a skip postpones, it does not answer
    assert undid_skip == answered
    assert undid_answer == banner  # the answered object is back
    assert re.search(r"Skipped \S+ \(asked again after 3 more questions\)\.", out)
    assert re.search(r"Undid the skip of \S+\.", out)
    assert re.search(r'Undid the answer about \S+ \("mine"\)\.', out)
    undone = re.search(r"Undid the answer about (\S+) ", out).group(1)
    assert f"less sure now: {undone}" not in out  # the undone object is not news
    assert "Undid the last answer" not in out


# -- table: one P(owned) column, honest 90 % sets -------------------------------------------
def test_owner_set_takes_tied_labels_together():
    tied = 0.036
    probs = {"shared": 1 - 3 * tied, "taro": math.nextafter(tied, 1.0), "hanako": tied,
             "jiro": tied}  # fmt: skip
    assert owner_set(probs) == ["shared", "taro", "hanako", "jiro"]  # was ["shared", "taro"]
    # labels the model does tell apart are not tied
    probs = {"shared": 0.87, "jiro": 0.054, "taro": 0.038, "hanako": 0.038}
    assert owner_set(probs) == ["shared", "jiro"]
    assert owner_set({"shared": 0.95, "taro": 0.05 / 3, "hanako": 0.05 / 3, "jiro": 0.05 / 3}) == [
        "shared"
    ]


def test_the_sets_of_pre_classified_shared_objects_name_no_owner_by_chance(tmp_path, scene):
    # the settings a new store of ask gets: P(shared) of these objects is about 0.89 < 0.9
    settings = replace(PRESETS["recommended"], particles=30)
    config = StoreConfig(settings=settings, priors=PRIORS)
    with Store.create(tmp_path / "r.sqlite", scene, config, 0) as store:
        session = Session(store, RulesBackend())
        shared = session.learner.pseudo_shared
        beliefs = session.ownership()
    owners = set(scene.owners)
    assert shared
    for oid in shared:
        assert beliefs[oid].probabilities["shared"] < 0.9  # the set needs more than shared
        members = owner_set(beliefs[oid].probabilities)
        assert members[0] == "shared" and set(members[1:]) in (set(), owners), (oid, members)


def test_the_table_has_one_p_owned_column():
    from actowl.cli.store import ownership_table

    scene = load_scene(bundled_scene_path("example-small-house"))
    beliefs = {o: {"taro": 0.95, "hanako": 0.02, "jiro": 0.02, "shared": 0.01}
               for o in scene.object_ids}  # fmt: skip
    beliefs["cup-1"] = {"taro": 0.3, "hanako": 0.3, "jiro": 0.1, "shared": 0.3}
    console = Console(record=True, width=200)
    console.print(ownership_table(scene, beliefs, "Ownership"))
    text = console.export_text()
    row = next(line for line in text.splitlines() if " cup-1 " in line)
    cells = [c.strip() for c in re.split(r"[│┃]", row)[1:-1]]
    assert cells[3:5] == ["not sure yet", "0.70"]  # was "not sure yet: owned by someone 0.70"
    assert "owned by someone" not in text
    row = next(line for line in text.splitlines() if " cup-2 " in line)
    assert [c.strip() for c in re.split(r"[│┃]", row)[1:-1]][3:6] == ["taro (0.95)", "0.99", "taro"]


def test_an_unknown_responder_is_refused_by_the_one_rule(session):
    with pytest.raises(SceneError, match="bob"):
        session.answer("cup-1", "mine", "bob")
    out = session.answer("cup-1", "mine", "Hana")  # an alias answers as hanako
    assert out.event.data["responder"] == "hanako" and out.owner == "hanako"
