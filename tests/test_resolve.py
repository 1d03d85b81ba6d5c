"""Resolving instructions against known ownership (tests/data/resolve_cases.yaml)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from actowl.app.resolve import clarify, parse_instruction, resolve_instruction
from actowl.engine.learner import Learner, LearnerConfig
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

CASES = yaml.safe_load((Path(__file__).parent / "data" / "resolve_cases.yaml").read_text())


@pytest.fixture(scope="module")
def scene():
    return load_scene(bundled_scene_path("example-small-house"))


@pytest.fixture(scope="module")
def beliefs(scene):
    learner = Learner(scene, LearnerConfig(particles=50), seed=0)
    for oid, owner in scene.ground_truth().items():
        learner.tell(oid, owner)
    return learner.ownership()


def test_there_are_at_least_40_cases():
    assert len(CASES) >= 40


@pytest.mark.parametrize("case", CASES, ids=[f"{c['speaker']}: {c['text']}" for c in CASES])
def test_case(scene, beliefs, case):
    r = resolve_instruction(scene, beliefs, case["speaker"], case["text"])
    assert r.object == case["object"], r
    if case["object"] is not None:
        assert r.probability >= 0.9 and r.clarification is None
        assert all(c.probability < r.probability for c in r.alternatives)
    else:
        assert r.clarification
    if "options" in case:
        assert sorted(r.options) == sorted(case["options"])


def test_exact_clarification_and_its_answers(scene, beliefs):
    r = resolve_instruction(scene, beliefs, "taro", "bring me the cup")
    assert r.clarification == (
        "Do you mean the red cup in the bedroom, the green cup in the living room or the blue "
        "cup by the balcony table?"
    )
    assert r.to_json()["object"] is None
    assert [c.object_id for c in r.alternatives] == ["cup-1", "cup-2", "cup-3"]
    assert clarify(scene, beliefs, "taro", r, "the red one").object == "cup-1"
    assert clarify(scene, beliefs, "taro", r, "the one in the living room").object == "cup-2"
    assert clarify(scene, beliefs, "taro", r, "the third one").object == "cup-3"
    assert clarify(scene, beliefs, "taro", r, "the last").object == "cup-3"
    assert clarify(scene, beliefs, "taro", r, "my own").object == "cup-3"


def test_scores_follow_the_ownership_probabilities(scene):
    """P ∝ P(owner) × class × colour, normalised: a fixed probability table gives exact values."""
    table = {o: {"taro": 0.2, "hanako": 0.6, "jiro": 0.1, "shared": 0.1} for o in scene.object_ids}
    table["cup-1"] = {"taro": 0.1, "hanako": 0.3, "jiro": 0.5, "shared": 0.1}
    table["cup-2"] = {"taro": 0.3, "hanako": 0.1, "jiro": 0.5, "shared": 0.1}
    r = resolve_instruction(scene, table, "hanako", "bring me my cup", threshold=0.5)
    assert r.object == "cup-3"  # hanako: cup-1 0.3, cup-2 0.1, cup-3 0.6
    assert r.probability == pytest.approx(0.6)
    assert [(c.object_id, round(c.probability, 6)) for c in r.alternatives] == [
        ("cup-1", 0.3), ("cup-2", 0.1)]  # fmt: skip
    assert r.clarification is None
    r = resolve_instruction(scene, table, "hanako", "bring me my cup", threshold=0.9)
    assert r.object is None and r.probability == pytest.approx(0.6)
    red = resolve_instruction(scene, table, "hanako", "my red cup", threshold=0.5)
    assert red.object == "cup-1"
    assert red.probability == pytest.approx(0.3 / (0.3 + 0.02 * 0.1 + 0.02 * 0.6))


def test_parse_reads_whose_what_and_which(scene):
    ref = parse_instruction(scene, "jiro", "bring me my sister's red bags by the bed")
    assert ref.owner == "hanako" and ref.classes == ("Backpack",) and ref.colors == ("red",)
    assert ref.places == ("furniture:bed",)
    assert parse_instruction(scene, "jiro", "the shared clock").owner == "shared"
    assert parse_instruction(scene, None, "my cup").owner_unresolved is not None


def test_cli_resolve_json(tmp_path, scene):
    from actowl.app.store import Store, StoreConfig
    from actowl.engine.settings import Settings

    db = tmp_path / "home.sqlite"
    st = Store.create(db, scene, StoreConfig(settings=Settings(particles=50)), seed=0)
    for oid, owner in scene.ground_truth().items():
        st.record_answer(oid, text=owner, responder=None, owner=owner, confidence=1.0,
                         effect="tell")  # fmt: skip
    st.close()
    run = [str(Path(sys.executable).parent / "actowl"), "resolve", "--db", str(db), "--json"]
    res = subprocess.run([*run, "--speaker", "hanako", "bring me my cup"], capture_output=True,
                         text=True, timeout=60)  # fmt: skip
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    assert list(data) == ["object", "probability", "alternatives", "clarification",
                          "owner_probability", "owner_unresolved", "pose", "conformal_level",
                          "conformal_set"]  # fmt: skip
    assert data["object"] == "cup-1" and data["probability"] > 0.9
    assert set(data["pose"]) == {"frame", "x", "y", "area"} and data["pose"]["frame"] == "map"
    # no answer was scored (no calibration, no stop level): the set holds every label
    assert data["conformal_level"] == 0.9 and data["conformal_set"][0] == "hanako"
    assert sorted(data["conformal_set"]) == sorted([*scene.owners, "shared"])
    assert data["alternatives"][0]["object"] in ("cup-2", "cup-3")
    assert data["clarification"] is None
    res = subprocess.run([*run, "--speaker", "taro", "the cup", "--answer", "the blue one"],
                         capture_output=True, text=True, timeout=60)  # fmt: skip
    assert json.loads(res.stdout)["object"] == "cup-3"
    res = subprocess.run([*run, "--speaker", "bob", "my cup"], capture_output=True, text=True,
                         timeout=60)  # fmt: skip
    assert res.returncode == 2 and "bob" in res.stderr and "Traceback" not in res.stderr


def test_aliases_name_their_owner(scene, beliefs):
    data = scene.to_dict()
    data["aliases"] = {"taro": ["Dad", "太郎"], "hanako": ["Hana"]}
    aliased = load_scene(data)
    for text in ("bring Dad's mug", "bring me my dad's cup", "the cup of 太郎の", "Hana's book"):
        ref = parse_instruction(aliased, "jiro", text)
        assert ref.owner == ("hanako" if "Hana" in text else "taro"), text
        assert ref.unknown_words == ()
    # without aliases, "Hana" is nobody
    assert parse_instruction(scene, "jiro", "Hana's book").owner is None
    r = resolve_instruction(aliased, beliefs, "jiro", "bring me Dad's laptop")
    assert r.object == resolve_instruction(scene, beliefs, "jiro", "bring me Taro's laptop").object
