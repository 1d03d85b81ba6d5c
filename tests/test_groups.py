"""Groups of owners outside the engine: language, simulated user, resolve, metrics, generate."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from actowl.app.resolve import parse_instruction, resolve_instruction
from actowl.experiments.metrics import (
    jaccard,
    mean_jaccard,
    member_set,
    owner_accuracy,
    set_accuracy,
)
from actowl.experiments.simulation import UserModel, run_trial
from actowl.experiments.user import SimulatedUser
from actowl.language.base import UNKNOWN, Interpretation, validate_interpretation
from actowl.language.openai_backend import NeutralBackend, parse_owner_reply
from actowl.language.prompts import understanding_messages
from actowl.language.rules import RulesBackend
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.generate import generate_scene, pair_groups, write_scene
from actowl.scenes.scene import SHARED, SceneError, load_scene

CORPUS = Path(__file__).resolve().parent / "data" / "answer_corpus.yaml"
OWNERS = ["taro", "hanako", "jiro"]
RELATIONS = {
    "hanako": {"father": "taro", "brother": "jiro"},
    "jiro": {"father": "taro", "sister": "hanako"},
    "taro": {"daughter": "hanako", "son": "jiro"},
}


@pytest.fixture(scope="module")
def rules() -> RulesBackend:
    return RulesBackend()


def group_house():
    """The example house with a group taro+hanako and two of its objects group-owned."""
    data = yaml.safe_load(bundled_scene_path("example-small-house").read_text(encoding="utf-8"))
    data["groups"] = [["taro", "hanako"]]
    for obj in data["objects"]:
        if obj["id"] in ("book-1", "laptop-1"):
            obj["owner"] = ["hanako", "taro"]
    return load_scene(data)


# ------------------------------------------------------------------ protocol and validation
def test_validate_accepts_declared_groups_in_any_order():
    groups = ["taro+hanako"]
    ok = validate_interpretation(Interpretation("hanako+Taro", 0.9, "x"), OWNERS, groups)
    assert ok.owner == "taro+hanako" and ok.confidence == 0.9
    assert validate_interpretation(Interpretation("taro+hanako", 0.9), OWNERS, groups).owner == (
        "taro+hanako"
    )
    bad = validate_interpretation(Interpretation("taro+jiro", 0.9), OWNERS, groups)
    assert bad.owner == UNKNOWN and bad.confidence == 0.0
    # without groups a group label is never valid
    assert validate_interpretation(Interpretation("taro+hanako", 0.9), OWNERS).owner == UNKNOWN
    assert validate_interpretation(Interpretation("TARO", 0.9), OWNERS, groups).owner == "taro"


def test_backends_work_without_and_with_groups(rules):
    assert rules.understand("", "mine", "hanako", OWNERS, RELATIONS).owner == "hanako"
    got = rules.understand("", "mine", "hanako", OWNERS, RELATIONS, groups=["taro+hanako"])
    assert got.owner == "hanako"
    assert NeutralBackend().understand("", "x", None, OWNERS, {}, groups=("a+b",)).owner == UNKNOWN


def test_openai_reply_and_prompt_with_groups():
    groups = ("taro+hanako",)
    assert parse_owner_reply('answer_output = "taro+hanako"', OWNERS, groups) == "taro+hanako"
    assert parse_owner_reply("taro+hanako", OWNERS, groups) == "taro+hanako"
    assert parse_owner_reply('answer_output = "taro"', OWNERS, groups) == "taro"
    assert parse_owner_reply('answer_output = "taro+hanako"', OWNERS) is None
    plain = understanding_messages("q", "a", "taro", OWNERS, {})
    assert understanding_messages("q", "a", "taro", OWNERS, {}, "household", ()) == plain
    with_groups = understanding_messages("q", "a", "taro", OWNERS, {}, "household", groups)
    assert '"taro+hanako"' in with_groups[-1]["content"]
    assert '"taro+hanako"' not in plain[-1]["content"]


# ------------------------------------------------------------------ the rules parser
def _group_cases():
    data = yaml.safe_load(CORPUS.read_text(encoding="utf-8"))
    scenes = data["scenes"]
    out = []
    for case in data["cases"]:
        scene = scenes[case["scene"]] if "scene" in case else case
        groups = case.get("groups", scene.get("groups", ()))
        if groups:
            out.append((case, scene, tuple(groups)))
    return out


def test_corpus_has_at_least_30_group_cases():
    cases = _group_cases()
    assert len(cases) >= 30
    expected = Counter(c["expected"] for c, _, _ in cases)
    assert sum(v for k, v in expected.items() if "+" in k) >= 20
    assert expected[UNKNOWN] >= 5 and expected[SHARED] >= 5


def test_corpus_group_cases_all_right(rules):
    wrong = []
    for case, scene, groups in _group_cases():
        got = rules.understand(
            "Whose is this?",
            case["answer"],
            case["responder"],
            scene["owners"],
            scene.get("relations") or {},
            groups,
        )
        if got.owner != case["expected"]:
            wrong.append((case["answer"], case["responder"], got.owner, case["expected"]))
    assert wrong == []


@pytest.mark.parametrize(
    "answer, responder, groups, owner, reason",
    [
        ("It's Taro's and Jiro's.", "hanako", ["taro+hanako"], UNKNOWN, "undeclared group"),
        ("Taro's and Hanako's", "jiro", ["taro+hanako"], "taro+hanako", "group"),
        ("Taro's, Hanako's and Jiro's", "jiro", ["taro+hanako"], SHARED, "every owner"),
        # no group declared: two owners together are still not everyone (never shared)
        ("Taro's and Hanako's", "jiro", [], UNKNOWN, "undeclared group"),
        ("ours", "hanako", ["taro+hanako"], "taro+hanako", "ours"),
        ("ours", "jiro", ["taro+hanako"], SHARED, "ours"),
        ("We all use it.", "hanako", ["taro+hanako"], SHARED, "shared"),
        ("The kids share it.", "taro", ["hanako+jiro"], "hanako+jiro", "group"),
        ("The kids share it.", "taro", ["taro+hanako"], UNKNOWN, "undeclared group"),
    ],
)
def test_group_readings_and_reasons(rules, answer, responder, groups, owner, reason):
    got = rules.understand("", answer, responder, OWNERS, RELATIONS, groups)
    assert got.owner == owner
    assert reason in got.reason
    assert (got.confidence == 0.0) == (owner == UNKNOWN)


def test_plural_relations_gather_every_relation_of_the_kind(rules):
    owners = ["ann", "bob", "cy", "dee"]
    relations = {"ann": {"older brother": "bob", "younger_brother": "cy", "sister": "dee"}}
    groups = ["bob+cy", "bob+cy+dee"]
    assert rules.understand("", "my brothers'", "ann", owners, relations, groups).owner == "bob+cy"
    siblings = rules.understand("", "my siblings'", "ann", owners, relations, groups)
    assert siblings.owner == "bob+cy+dee"
    sisters = rules.understand("", "my sisters'", "ann", owners, relations, groups)
    assert sisters.owner == "dee"  # a plural of one is that owner


def test_the_kids_said_by_a_kid_means_the_households_children(rules):
    got = rules.understand("", "It's the kids'.", "hanako", OWNERS, RELATIONS, ["hanako+jiro"])
    assert got.owner == "hanako+jiro"


# ------------------------------------------------------------------ the simulated user
def test_simulated_group_answers_are_understood_exactly(rules):
    """Noise 0: every answer about every object of a scene with groups is understood."""
    scene = group_house()
    wrong, texts = [], set()
    for seed in range(60):
        user = SimulatedUser(scene, np.random.default_rng(seed))
        for obj in scene.objects:
            u = user.answer(obj.id)
            texts.add(u.text)
            got = rules.understand(
                "", u.text, u.responder, scene.owners, scene.relations, scene.group_labels
            )
            if got.owner != u.truth:
                wrong.append((u.text, u.responder, u.truth, got.owner))
    assert wrong == []
    assert {"It's ours.", "Hanako and I share it.", "Taro and I share it."} <= texts
    assert {"It's Taro's and Hanako's.", "It's mine and Hanako's."} <= texts
    assert "That's ours." in texts  # jiro is in no group: "ours" is shared for him


def test_simulated_user_over_a_generated_household(rules):
    data = generate_scene("household", owners=5, objects=40, seed=3, group_fraction=0.4)
    scene = load_scene(data)
    assert scene.group_labels
    wrong = []
    for seed in range(20):
        user = SimulatedUser(scene, np.random.default_rng(seed))
        for obj in scene.objects:
            u = user.answer(obj.id)
            got = rules.understand("", u.text, u.responder, scene.owners, {}, scene.group_labels)
            if got.owner != u.truth:
                wrong.append((u.text, u.responder, u.truth, got.owner))
    assert wrong == []


def test_ours_only_when_unambiguous():
    data = yaml.safe_load(bundled_scene_path("example-small-house").read_text(encoding="utf-8"))
    data["groups"] = [["taro", "hanako"], ["hanako", "jiro"]]
    data["objects"][0]["owner"] = ["taro", "hanako"]  # cup-1
    scene = load_scene(data)
    for seed in range(80):
        u = SimulatedUser(scene, np.random.default_rng(seed)).answer("cup-1")
        if u.responder == "hanako":  # in two groups: never "ours"
            assert "ours" not in u.text
        if u.responder == "taro" and "ours" in u.text:
            break
    else:
        pytest.fail("taro (in one group) never said 'ours'")


# ------------------------------------------------------------------ resolve
def _table(scene):
    """Ownership probabilities: every group-owned object is sure, the rest owner-sure."""
    words = scene.answer_words
    out = {}
    for oid, truth in scene.ground_truth().items():
        probs = dict.fromkeys(words, 0.0)
        probs[truth] = 1.0
        out[oid] = probs
    return out


RESOLVE_CASES = [
    # book-1 is hanako+taro's, book-2 jiro's; laptop-1 hanako+taro's
    ("hanako", "bring me my book", "book-1"),
    ("taro", "bring me my book", "book-1"),
    ("jiro", "bring me my book", "book-2"),
    ("taro", "bring me my laptop", "laptop-1"),
    ("hanako", "bring me my laptop", "laptop-1"),
    ("jiro", "bring me Taro's laptop", "laptop-1"),
    ("jiro", "bring me Hanako's book", "book-1"),
    ("hanako", "bring me our book", "book-1"),
    ("taro", "bring me our laptop", "laptop-1"),
    ("jiro", "bring me Taro and Hanako's book", "book-1"),
    ("jiro", "bring me Hanako's and Taro's laptop", "laptop-1"),
    ("jiro", "bring me my sister's book", "book-1"),
    ("hanako", "bring me my father's laptop", "laptop-1"),
    ("jiro", "bring me our clock", "clock-1"),  # jiro is in no group: our = shared
    ("hanako", "bring me mine and Taro's book", "book-1"),
    ("jiro", "bring me Jiro and Hanako's book", None),  # no such group
    ("jiro", "bring me my laptop", None),  # nobody jiro is with owns a laptop
]


@pytest.mark.parametrize("speaker, text, expected", RESOLVE_CASES)
def test_resolve_with_groups(speaker, text, expected):
    scene = group_house()
    got = resolve_instruction(scene, _table(scene), speaker, text)
    assert got.object == expected, got
    if expected is not None:
        assert got.probability >= 0.9
    else:
        assert got.clarification


def test_resolve_sums_the_words_that_include_the_speaker():
    scene = group_house()
    table = _table(scene)
    table["book-1"] = {"taro": 0.1, "hanako": 0.2, "jiro": 0.1, "shared": 0.0, "taro+hanako": 0.6}
    table["book-2"] = {"taro": 0.0, "hanako": 0.2, "jiro": 0.8, "shared": 0.0, "taro+hanako": 0.0}
    ref = parse_instruction(scene, "hanako", "my book")
    assert ref.owner == "hanako" and ref.owner_words == ("hanako", "taro+hanako")
    got = resolve_instruction(scene, table, "hanako", "bring me my book", threshold=0.5)
    assert got.object == "book-1"
    assert got.probability == pytest.approx(0.8 / (0.8 + 0.2))
    ours = parse_instruction(scene, "taro", "our book")
    assert ours.owner == "taro+hanako" and ours.owner_words == ("taro+hanako",)
    assert parse_instruction(scene, "jiro", "our book").owner == SHARED


# ------------------------------------------------------------------ metrics
def test_set_accuracy_and_jaccard_by_hand():
    scene = group_house()
    truth = {"book-1": "taro+hanako", "cup-1": "hanako", "clock-1": SHARED, "cup-2": "jiro"}
    predicted = {"book-1": "hanako", "cup-1": "hanako", "clock-1": SHARED, "cup-2": "taro+hanako"}
    assert set_accuracy(truth, predicted, scene) == pytest.approx(2 / 4)
    # book-1: {h} vs {t,h} = 1/2; cup-1 1; clock-1 1; cup-2 {t,h} vs {j} = 0
    assert mean_jaccard(truth, predicted, scene) == pytest.approx((0.5 + 1 + 1 + 0) / 4)
    assert owner_accuracy(truth, predicted) == pytest.approx(2 / 4)
    assert member_set("hanako+taro", scene) == frozenset()  # not the scene's label
    assert member_set("taro+hanako", scene) == frozenset({"taro", "hanako"})
    assert jaccard(None, None) == 1.0 and jaccard(None, frozenset({"taro"})) == 0.0
    assert mean_jaccard({"cup-1": SHARED}, {"cup-1": UNKNOWN}, scene) == 0.0
    assert math.isnan(set_accuracy(truth, {}, scene)) and math.isnan(mean_jaccard({}, {}, scene))


def test_step_records_carry_set_accuracy_and_jaccard():
    # each step's scores are those of what the learner predicted at that step
    scene = group_house()
    truth = scene.ground_truth()
    result = run_trial(scene, "actowl", seed=0, max_questions=9, record_beliefs=True)
    assert len(result.steps) == 11
    partial = 0
    for step in result.steps:
        predicted = {o: owner for o, owner, _, _ in step.beliefs}
        assert set(predicted) == set(truth)
        assert step.set_accuracy == set_accuracy(truth, predicted, scene)
        assert step.jaccard == mean_jaccard(truth, predicted, scene)
        # the group here has two members: a group object guessed as one of them, or one
        # member's object guessed as the group, scores 1/2 in Jaccard and 0 in sets
        sets = {o: (set(truth[o].split("+")), set(predicted[o].split("+"))) for o in truth}
        halves = sum(a < b or b < a for a, b in sets.values())
        partial += halves > 0
        assert step.jaccard - step.set_accuracy == pytest.approx(0.5 * halves / len(truth))
    assert partial > 0  # the trial has such steps
    plain = run_trial(load_scene(bundled_scene_path("exp1-small-house")), "actowl", 0)
    for step in plain.steps:  # without groups the set accuracy is the owner accuracy
        assert step.set_accuracy == pytest.approx(step.accuracy)


def test_free_text_simulation_understands_groups():
    scene = group_house()
    result = run_trial(scene, "actowl", seed=1, user=UserModel(free_text=True))
    answered = {s.object_id: s.answer for s in result.steps if s.object_id}
    truth = scene.ground_truth()
    assert answered and all(answered[o] == truth[o] for o in answered)


# ------------------------------------------------------------------ generate
def test_group_fraction_zero_is_byte_identical(tmp_path):
    for kind, owners, objects, seed in [("household", 3, 20, 0), ("laboratory", 5, 33, 4)]:
        base = generate_scene(kind, owners=owners, objects=objects, seed=seed)
        zero = generate_scene(kind, owners=owners, objects=objects, seed=seed, group_fraction=0.0)
        a = write_scene(base, tmp_path / "a.yaml").read_bytes()
        b = write_scene(zero, tmp_path / "b.yaml").read_bytes()
        assert a == b
        assert json.dumps(base) == json.dumps(zero)


def test_group_fraction_makes_groups_deterministically():
    data = generate_scene("household", owners=4, objects=40, seed=0, group_fraction=0.2)
    again = generate_scene("household", owners=4, objects=40, seed=0, group_fraction=0.2)
    assert json.dumps(data) == json.dumps(again)
    scene = load_scene(data)
    base = load_scene(generate_scene("household", owners=4, objects=40, seed=0))
    assert scene.groups == (("taro", "hanako"), ("jiro", "yoshiko"))
    assert pair_groups(["a", "b", "c"]) == [["a", "b"]]
    truth, before = scene.ground_truth(), base.ground_truth()
    grouped = [o for o, w in truth.items() if "+" in w]
    n_owned = sum(w != SHARED for w in before.values())
    assert len(grouped) == round(0.2 * n_owned)
    for oid in grouped:  # the object's first owner is a member of its group
        assert before[oid] in scene.members(truth[oid])
    assert all(truth[o] == before[o] for o in truth if o not in grouped)
    assert scene.model.concepts == 4 + 1 + 2
    assert [o.x for o in scene.objects] == [o.x for o in base.objects]


def test_group_fraction_errors():
    with pytest.raises(SceneError, match="at least 3 owners"):
        generate_scene("household", owners=2, objects=10, seed=0, group_fraction=0.5)
    with pytest.raises(SceneError, match="group_fraction"):
        generate_scene("household", owners=3, objects=10, seed=0, group_fraction=1.5)


# ------------------------------------------------------------------ the interpret command
def test_interpret_command_passes_the_groups(tmp_path):
    scene = group_house()
    path = tmp_path / "groups.json"
    path.write_text(json.dumps(scene.to_dict()), encoding="utf-8")
    exe = str(Path(sys.executable).parent / "actowl")
    res = subprocess.run(
        [exe, "interpret", str(path), "Hanako and I share it.", "--responder", "taro", "--json"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["owner"] == "taro+hanako"


@settings(max_examples=150, deadline=None)
@given(
    st.lists(
        st.sampled_from(
            "taro hanako jiro taro's hanako's jiro's and I mine ours we share it's the kids "
            "parents' my dad's not or both , . everyone".split()
        ),
        max_size=12,
    ),
    st.sampled_from(OWNERS),
)
def test_group_readings_stay_in_the_vocabulary(words, responder):
    groups = ["taro+hanako"]
    got = RulesBackend().understand("", " ".join(words), responder, OWNERS, RELATIONS, groups)
    assert got.owner in {*OWNERS, SHARED, UNKNOWN, *groups}
