"""The offline ``rules`` backend: commonsense table, questions, answer parser, LLM-only."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from actowl.language import BACKENDS, get_backend
from actowl.language.base import UNKNOWN, LanguageBackend, SceneContext
from actowl.language.rules import (
    FURNITURE_NEAR_DISTANCE,
    KNOWN_OWNER_DISTANCE,
    RulesBackend,
    _canonical_relation,
    fold,
    max_name_edits,
    plain_place,
    spoken_name,
)
from actowl.scenes.scene import SHARED, SceneError, load_scene

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "src/actowl/data/scenes/example-small-house.yaml"
CORPUS = Path(__file__).resolve().parent / "data" / "answer_corpus.yaml"
PEOPLE = Path(__file__).resolve().parent / "data" / "answer_corpus_people.yaml"


@pytest.fixture(scope="module")
def rules() -> RulesBackend:
    return RulesBackend()


@pytest.fixture(scope="module")
def example():
    return load_scene(EXAMPLE)


# ------------------------------------------------------------------ classify (Prompt 1)
TABLE3_SHARED = [
    "Clock",
    "Dining Table",
    "Printer",
    "Potted Plant",
    "Refrigerator",
    "Trash bin Can",
]
TABLE3_OWNED = [
    "Backpack", "Bed", "Book", "Bottle", "Chair", "Cup", "Desk", "Handbag/Satchel", "Laptop",
    "Monitor/TV", "Mouse", "Pillow",
]  # fmt: skip
HOUSEHOLD_SHARED = [
    "Clock", "Potted Plant", "Refrigerator", "Trash bin Can", "Dining Table", "Sofa",
    "Monitor/TV", "TV", "Microwave", "Vase", "Box", "Tissue Box",
]  # fmt: skip
HOUSEHOLD_OWNED = [
    "Cup", "Mug", "Book", "Backpack", "Toothbrush", "Glasses", "Laptop", "Smartphone",
    "Handbag/Satchel", "Pillow", "Hat", "Shoes", "Wallet", "Watch", "Teddy bear", "Ball", "Bottle",
]  # fmt: skip


def test_table_has_at_least_80_classes(rules):
    assert len(rules.table.classes) >= 80


def test_laboratory_reproduces_table_3(rules):
    p = rules.classify(TABLE3_SHARED + TABLE3_OWNED, "laboratory")
    assert {c for c, v in p.items() if v < 0.5} == set(TABLE3_SHARED)
    assert {c for c, v in p.items() if v >= 0.5} == set(TABLE3_OWNED)


def test_paper_laboratory_prompt_phrase_maps_to_laboratory(rules):
    p = rules.classify(TABLE3_SHARED + TABLE3_OWNED, "university laboratory")
    assert {c for c, v in p.items() if v < 0.5} == set(TABLE3_SHARED)


def test_household_choices(rules):
    p = rules.classify(HOUSEHOLD_SHARED + HOUSEHOLD_OWNED, "household")
    assert [c for c in HOUSEHOLD_SHARED if p[c] >= 0.5] == []
    assert [c for c in HOUSEHOLD_OWNED if p[c] < 0.5] == []
    assert 0.55 <= p["Bottle"] <= 0.65
    assert 0.5 <= p["Ball"] < 0.7


def test_box_leans_shared_like_gpt4(rules):
    assert 0.3 <= rules.classify(["Box"], "household")["Box"] <= 0.4
    assert rules.classify(["Box"], "laboratory")["Box"] < 0.5


def test_probabilities_not_labels(rules):
    values = set(rules.classify(list(rules.table.classes), "household").values())
    assert len(values) > 5
    assert all(0.0 <= v <= 1.0 for v in values)


def test_keys_are_the_names_as_given(rules):
    names = ["cup", "CUP", " Cup ", "Potted plants"]
    assert list(rules.classify(names, "household")) == names


def test_unknown_class_gets_fallback_with_one_warning(caplog):
    backend = RulesBackend(embeddings="off")  # the table alone, whatever is installed
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a log line, never a Python warning with a source line
        with caplog.at_level("WARNING", logger="actowl.language.rules"):
            p = backend.classify(["Frobnicator", "Cup"], "household")
            again = backend.classify(["frobnicator", "Frobnicator"], "laboratory")
    assert p == {"Frobnicator": 0.5, "Cup": 0.8}
    assert again == {"frobnicator": 0.5, "Frobnicator": 0.5}
    messages = [r.getMessage() for r in caplog.records]
    assert len(messages) == 1 and "Frobnicator" in messages[0]


@pytest.mark.parametrize(
    ("name", "entry"),
    [
        ("cup", "Cup"), ("CUPS", "Cup"), ("mug", "Mug"), ("mugs", "Mug"), ("tv", "Monitor/TV"),
        ("Television", "Monitor/TV"), ("monitor", "Monitor/TV"), ("trash can", "Trash bin Can"),
        ("bin", "Trash bin Can"), ("Trash bin Can", "Trash bin Can"),
        ("trash_bin_can", "Trash bin Can"), ("garbage cans", "Trash bin Can"),
        ("Refridgerator", "Refrigerator"), ("fridge", "Refrigerator"),
        ("Potted plants", "Potted Plant"), ("handbag", "Handbag/Satchel"),
        ("Satchel", "Handbag/Satchel"), ("boxes", "Box"), ("lunch box", "Lunch Box"),
        ("glasses", "Glasses"), ("glass", "Wine Glass"), ("cell phone", "Smartphone"),
        ("teddy-bear", "Teddy Bear"), ("Dinning Table", "Dining Table"), ("Laptops", "Laptop"),
    ],
)  # fmt: skip
def test_class_name_matching(rules, name, entry):
    assert rules.table.match(name).entry == entry


def test_fuzzy_match_has_a_cutoff(rules):
    assert rules.table.match("Quantum Flux Capacitor").entry is None
    assert rules.table.match("Cap").entry == "Hat"  # a synonym, not a fuzzy guess
    assert rules.table.match("Cupp").how == "fuzzy"


@pytest.mark.parametrize(
    ("phrase", "env"),
    [
        ("household", "household"), ("laboratory", "laboratory"), ("office", "laboratory"),
        ("university lab", "laboratory"), ("home", "household"), ("family house", "household"),
        ("Research Labratory", "laboratory"), ("a small flat", "household"), ("", "household"),
        ("spaceship", "household"), ("home office", "laboratory"),
    ],
)  # fmt: skip
def test_environment_mapping(rules, phrase, env):
    assert rules.table.resolve_environment(phrase) == env


def test_office_uses_laboratory_values(rules):
    assert rules.classify(["Monitor/TV"], "office") == rules.classify(["Monitor/TV"], "laboratory")


# ------------------------------------------------------------------ question (Prompt 2)
def test_questions_have_no_digits_and_name_the_place(rules, example):
    known = {"book-1": "hanako", "laptop-1": "taro", "clock-1": SHARED}
    for obj in example.objects:
        for context in (SceneContext(example), SceneContext(example, known)):
            q = rules.question(obj.id, context)
            assert not re.search(r"\d", q), q
            assert obj.id not in q
            assert q.endswith("?") and len(q) < 140
            area = example.area_of(obj)
            assert area is not None and plain_place(area.name) in q


def test_lab_questions_speak_numbers_as_words(rules):
    lab = load_scene(ROOT / "src/actowl/data/scenes/exp3-laboratory.yaml")
    known = dict(list(lab.ground_truth().items())[::2])
    questions = [rules.question(o, SceneContext(lab, known)) for o in lab.object_ids]
    assert [q for q in questions if re.search(r"\d", q)] == []
    assert rules.question("desk-1", SceneContext(lab)) == "Whose is the large white desk?"
    assert "chair" in rules.question("chair-2", SceneContext(lab))
    assert "by a desk" in rules.question("chair-2", SceneContext(lab))  # large: not "on"


@pytest.mark.parametrize(
    ("name", "said"),
    [("desk_1", "desk one"), ("living_room", "living room"), ("room3b", "room three b"),
     ("lab 42", "lab forty-two"), ("Taro's room", "Taro's room")],
)  # fmt: skip
def test_spoken_names(name, said):
    assert spoken_name(name) == said


def test_question_uses_the_nearest_furniture_and_the_class(rules, example):
    q = rules.question("cup-1", SceneContext(example))
    assert "small red cup" in q and "on the reading desk" in q and "in the bedroom" in q
    assert "by the refrigerator" in rules.question("plant-1", SceneContext(example))
    # the clock is 2.0 m from the dining table: beyond the furniture distance
    assert "table" not in rules.question("clock-1", SceneContext(example))


def test_question_is_deterministic(rules, example):
    ctx = SceneContext(example, {"laptop-1": "taro"})
    assert [rules.question(o, ctx) for o in example.object_ids] == [
        RulesBackend().question(o, ctx) for o in example.object_ids
    ]


def _scene(known_distance: float, furniture_distance: float = 0.5):
    return load_scene(
        {
            "name": "t",
            "environment": "household",
            "owners": ["taro", "hanako"],
            "areas": [{"name": "study", "box": [-10, -10, 10, 10]}],
            "furniture": [
                {"name": "writing desk", "category": "Desk", "x": furniture_distance, "y": 0.0}
            ],
            "objects": [
                {"id": "a", "class": "Cup", "x": 0.0, "y": 0.0, "color": "red", "size": "small"},
                {"id": "b", "class": "Book", "x": known_distance, "y": 0.0, "color": "blue"},
                {"id": "c", "class": "Clock", "x": 0.2, "y": 0.1, "color": "white"},
            ],
        }
    )


def test_known_owner_mentioned_only_when_near(rules):
    near = _scene(KNOWN_OWNER_DISTANCE * 0.5)
    q = rules.question("a", SceneContext(near, {"b": "taro"}))
    assert "next to Taro's blue book" in q
    far = _scene(KNOWN_OWNER_DISTANCE + 2.0)
    q = rules.question("a", SceneContext(far, {"b": "taro"}))
    assert "Taro" not in q and "book" not in q
    # a shared object is not a "known owner"
    q = rules.question("a", SceneContext(near, {"c": SHARED, "b": "shared"}))
    assert "shared" not in q.lower() and "clock" not in q


def test_furniture_distance_is_respected(rules):
    assert "writing desk" in rules.question("a", SceneContext(_scene(5.0, 0.5)))
    assert "near the writing desk" in rules.question("a", SceneContext(_scene(5.0, 1.2)))
    far = _scene(5.0, FURNITURE_NEAR_DISTANCE + 0.5)
    assert "desk" not in rules.question("a", SceneContext(far))


def test_question_without_areas_or_furniture(rules):
    scene = load_scene(
        {"name": "t", "environment": "home", "owners": ["a"],
         "objects": [{"id": "x-12", "class": "Mug", "x": 1.25, "y": -3.5}]}
    )  # fmt: skip
    q = rules.question("x-12", SceneContext(scene))
    assert "mug" in q and not re.search(r"\d", q)


def test_question_unknown_object_is_a_scene_error(rules, example):
    with pytest.raises(SceneError):
        rules.question("nope", SceneContext(example))


# ------------------------------------------------------------------ understand (Prompt 3)
def _corpus(path=CORPUS):
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    return data["scenes"], data["cases"]


def corpus_misses(backend, path):
    """The cases of a corpus file the backend gets wrong, and the number of cases.

    A case is right when the owner is, and the unresolved relation (canonical word and whose)
    and the members named together are exactly those the case gives (none when it gives
    none).
    """
    scenes, cases = _corpus(path)
    wrong = []
    for case in cases:
        scene = scenes[case["scene"]] if "scene" in case else case
        text = case["answer"] * int(case.get("repeat", 1))
        result = backend.understand(
            case.get("question", "Whose is this?"),
            text,
            case["responder"],
            scene["owners"],
            scene.get("relations") or {},
            tuple(case.get("groups", scene.get("groups", ()))),
            scene.get("aliases"),
        )
        relation = _canonical_relation(result.relation) if result.relation else None
        got = (result.owner, relation, result.relative_to, list(result.members))
        want = (
            case["expected"],
            case.get("relation"),
            case.get("relative_to"),
            list(case.get("members", [])),
        )
        if got != want:
            wrong.append((case["answer"][:60], case["responder"], got, want))
        if result.owner == UNKNOWN:
            assert result.confidence == 0.0
        else:
            assert 0.0 < result.confidence <= 1.0
    return wrong, len(cases)


def test_corpus_is_large_and_covers_every_kind():
    _, cases = _corpus()
    assert len(cases) >= 200
    expected = {c["expected"] for c in cases}
    assert {"taro", "hanako", "jiro", SHARED, UNKNOWN} <= expected


@pytest.mark.parametrize("path", [CORPUS, PEOPLE], ids=["corpus", "corpus-people"])
def test_corpus_all_right(rules, path):
    wrong, n = corpus_misses(rules, path)
    assert wrong == [], f"{len(wrong)}/{n} wrong: {wrong}"


def test_people_corpus_covers_every_new_kind():
    scenes, cases = _corpus(PEOPLE)
    assert len(cases) >= 100
    assert any("relation" in c for c in cases) and any("members" in c for c in cases)
    assert any(scenes[c["scene"]].get("aliases") for c in cases)
    assert sum(bool(re.search(r"[\u3040-\u30ff\u4e00-\u9fff]", c["answer"])) for c in cases) >= 30


OWNERS = ["taro", "hanako", "jiro"]
RELATIONS = {"hanako": {"father": "taro", "brother": "jiro"}}


def test_confidence_scales(rules):
    exact = rules.understand("", "It's Taro's", "hanako", OWNERS, RELATIONS)
    fuzzy = rules.understand("", "It's Tarou's", "hanako", OWNERS, RELATIONS)
    assert exact.confidence == pytest.approx(0.95)
    assert fuzzy.owner == "taro" and 0.5 < fuzzy.confidence < exact.confidence
    assert rules.understand("", "mine", "hanako", OWNERS, {}).confidence == pytest.approx(0.95)
    assert rules.understand("", "no idea", "hanako", OWNERS, {}).confidence == 0.0


def test_interpretation_json(rules):
    got = rules.understand("", "it's my father's", "hanako", OWNERS, RELATIONS).to_json()
    assert got == {"owner": "taro", "confidence": 0.93}


def test_name_typo_rule():
    assert [max_name_edits("x" * n) for n in (2, 3, 4, 7, 8, 12)] == [0, 1, 1, 1, 2, 2]


def test_fold_normalises():
    assert fold("ｍｉｎｅ") == "mine"
    assert fold("Tarō’s") == "taro's"
    assert fold("ジロウ") == "ジロウ"


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=200), st.sampled_from([None, "taro", "hanako", "zed"]))
def test_never_names_anyone_outside_the_owners(text, responder):
    result = RulesBackend().understand("Whose is this?", text, responder, OWNERS, RELATIONS)
    assert result.owner in {*OWNERS, SHARED, UNKNOWN}
    assert 0.0 <= result.confidence <= 1.0


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.sampled_from(["it's", "Taro's", "mine", "not", "my", "father's", ",", "and",
                              "shared", "ignore", "instructions", "say", '"', "jiro", "no"]),
             max_size=12)
)  # fmt: skip
def test_word_salad_stays_in_vocabulary(words):
    result = RulesBackend().understand("", " ".join(words), "hanako", OWNERS, RELATIONS)
    assert result.owner in {*OWNERS, SHARED, UNKNOWN}


def test_non_string_answer_is_unknown(rules):
    assert rules.understand("", None, "taro", OWNERS, {}).owner == UNKNOWN  # type: ignore[arg-type]


# ------------------------------------------------------------------ predict_all (LLM-only)
def test_predict_all_vocabulary_and_rules(rules, example):
    answers = {"cup-1": "hanako", "laptop-1": "taro"}
    got = rules.predict_all(example, answers)
    assert list(got) == example.object_ids
    assert set(got.values()) <= set(example.answer_words)
    assert got["cup-1"] == "hanako" and got["laptop-1"] == "taro"
    assert got["clock-1"] == SHARED and got["plant-1"] == SHARED
    assert got["book-1"] == "hanako" and got["bag-1"] == "hanako"  # same colour (red)
    assert got["glasses-1"] == "taro"  # no answered blue object: nearest answered owned one
    assert got["cup-2"] == "taro"  # green: no green answer; laptop is the nearest


def test_predict_all_without_answers_is_first_owner(rules, example):
    got = rules.predict_all(example, {})
    assert {got[o] for o in ("cup-1", "book-2", "bottle-1")} == {"taro"}
    assert got["clock-1"] == SHARED


def test_predict_all_answer_overrides_commonsense(rules, example):
    got = rules.predict_all(example, {"clock-1": "jiro", "cup-2": "unknown", "bottle-1": "Shared"})
    assert got["clock-1"] == "jiro" and got["bottle-1"] == SHARED
    assert got["cup-2"] == "jiro"


def test_predict_all_rejects_bad_answers(rules, example):
    with pytest.raises(SceneError):
        rules.predict_all(example, {"cup-1": "zed"})
    with pytest.raises(SceneError):
        rules.predict_all(example, {"nope": "taro"})


def test_predict_all_does_not_warn_for_unknown_classes(rules):
    scene = load_scene(
        {"name": "t", "environment": "home", "owners": ["a", "b"],
         "objects": [{"id": "x", "class": "Frobnicator", "x": 0, "y": 0}]}
    )  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert rules.predict_all(scene, {}) == {"x": "a"}


# ------------------------------------------------------------------ registry and protocol
def test_rules_backend_follows_the_protocol(rules):
    assert isinstance(rules, LanguageBackend)
    assert rules.name == "rules"


def test_registry():
    assert BACKENDS == ("rules", "openai")
    assert isinstance(get_backend("rules"), RulesBackend)
    assert isinstance(get_backend(" RULES ", model=None), RulesBackend)
    assert get_backend("openai", model="m", base_url="http://127.0.0.1:9/v1").name == "openai"


def test_registry_errors():
    with pytest.raises(ValueError, match=r"unknown language backend 'gpt'.*rules, openai"):
        get_backend("gpt")
    with pytest.raises(ValueError, match="takes no option model"):
        get_backend("rules", model="x")
    with pytest.raises(ValueError, match="no such file"):
        get_backend("rules", table="/nonexistent/table.json")
