"""Simulated users: phrasings the rules backend understands, and seeded noise."""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from actowl.experiments.user import OWN_PHRASES, SimulatedUser, Utterance, typo
from actowl.language.base import UNKNOWN
from actowl.language.rules import RulesBackend
from actowl.scenes.scene import SHARED, SceneError, load_scene

EXAMPLE = Path(__file__).resolve().parents[1] / "src/actowl/data/scenes/example-small-house.yaml"


@pytest.fixture(scope="module")
def scene():
    return load_scene(EXAMPLE)


@pytest.fixture(scope="module")
def rules():
    return RulesBackend()


def _understood(rules, scene, utterance: Utterance) -> str:
    return rules.understand(
        "Whose is this?", utterance.text, utterance.responder, scene.owners, scene.relations
    ).owner


def test_noise_free_answers_are_understood_exactly(scene, rules):
    """Every object, 100 seeded utterances each (1200 in all): understood as the truth."""
    wrong = []
    for seed in range(100):
        user = SimulatedUser(scene, np.random.default_rng(seed))
        for obj in scene.objects:
            u = user.answer(obj.id)
            assert u.truth == u.said == obj.owner
            if _understood(rules, scene, u) != u.truth:
                wrong.append((u.text, u.responder, u.truth))
    assert wrong == []


def test_all_phrasings_occur(scene):
    user = SimulatedUser(scene, np.random.default_rng(0))
    texts = {user.answer(o).text for _ in range(300) for o in scene.object_ids}
    assert any("my father" in t for t in texts)
    assert any("my brother" in t or "my sister" in t for t in texts)
    assert any("Taro" in t for t in texts) and any("Hanako" in t for t in texts)
    assert {"We all use it.", "It's shared.", "Mine.", "I use it."} <= texts


def test_owner_answers_in_first_person(scene):
    user = SimulatedUser(scene, np.random.default_rng(3))
    own = {p.format(cls=c) for p in OWN_PHRASES for c in ("cup", "book", "backpack", "ball",
                                                          "laptop", "glasses")}  # fmt: skip
    seen = 0
    for _ in range(200):
        u = user.answer("cup-1")
        if u.responder == "hanako":
            assert u.text in own
            seen += 1
        else:
            assert u.text not in own
    assert seen > 30


def test_typos_in_names_are_still_understood(scene, rules):
    user = SimulatedUser(scene, np.random.default_rng(7), typo_rate=1.0)
    changed = 0
    for _ in range(100):
        for obj in scene.objects:
            u = user.answer(obj.id)
            assert _understood(rules, scene, u) == u.truth, u
            changed += any(n in u.text.lower() for n in ("tar", "jir", "hana")) and not any(
                n in u.text for n in ("Taro", "Jiro", "Hanako")
            )
    assert changed > 50


def test_lab_typos_are_understood_or_unknown_never_wrong(rules):
    """Seven owners; a typo in a 3-letter name ("Ito") may drop to 2 letters: unknown."""
    lab = load_scene(EXAMPLE.parent / "exp3-laboratory.yaml")
    user = SimulatedUser(lab, np.random.default_rng(0), typo_rate=1.0)
    outcomes = Counter()
    for _ in range(30):
        for obj in lab.objects:
            u = user.answer(obj.id)
            got = _understood(rules, lab, u)
            outcomes["right" if got == u.said else got] += 1
    assert set(outcomes) <= {"right", UNKNOWN}
    assert outcomes["right"] / sum(outcomes.values()) > 0.9


def test_typo_operations():
    assert typo("Taro", 0, 1) == "Trao"  # swap with the next character
    assert typo("Taro", 1, 3) == "Tar"  # drop
    assert typo("Taro", 2, 0) == "TTaro"  # double
    assert typo("Taro", 0, 3) == "aTro"  # positions wrap
    assert typo("X", 0, 0) == "X"


def test_wrong_answers_name_another_word(scene, rules):
    user = SimulatedUser(scene, np.random.default_rng(1), wrong_answer_rate=1.0)
    said = Counter()
    for _ in range(200):
        u = user.answer("cup-1")
        assert u.truth == "hanako" and u.said != "hanako"
        assert u.said in scene.answer_words
        assert _understood(rules, scene, u) == u.said
        said[u.said] += 1
    assert set(said) == {"taro", "jiro", SHARED}


def test_unknown_answers(scene, rules):
    user = SimulatedUser(scene, np.random.default_rng(2), unknown_rate=1.0)
    for obj in scene.objects:
        u = user.answer(obj.id)
        assert u.said == UNKNOWN and _understood(rules, scene, u) == UNKNOWN
        assert user.structured(obj.id) == UNKNOWN


def test_noise_rates_are_rates(scene):
    user = SimulatedUser(scene, np.random.default_rng(5), wrong_answer_rate=0.3)
    wrong = sum(user.structured("book-2") != "jiro" for _ in range(4000))
    assert abs(wrong / 4000 - 0.3) < 0.03


def test_responder_is_uniform(scene):
    user = SimulatedUser(scene, np.random.default_rng(11))
    counts = Counter(user.answer("clock-1").responder for _ in range(3000))
    assert set(counts) == set(scene.owners)
    assert all(abs(c / 3000 - 1 / 3) < 0.04 for c in counts.values())


def test_structured_takes_the_same_draws_as_answer(scene):
    kwargs = {"typo_rate": 0.3, "wrong_answer_rate": 0.3, "unknown_rate": 0.2}
    a = SimulatedUser(scene, np.random.default_rng(42), **kwargs)
    b = SimulatedUser(scene, np.random.default_rng(42), **kwargs)
    for _ in range(20):
        for obj in scene.object_ids:
            assert a.structured(obj) == b.answer(obj).said


def test_same_seed_same_utterances(scene):
    def run(seed):
        user = SimulatedUser(scene, np.random.default_rng(seed), typo_rate=0.5)
        return [user.answer(o) for o in scene.object_ids * 5]

    assert run(9) == run(9)
    assert run(9) != run(10)


def test_no_ground_truth_is_a_scene_error():
    scene = load_scene(
        {"name": "t", "environment": "home", "owners": ["a"],
         "objects": [{"id": "x", "class": "Cup", "x": 0, "y": 0}]}
    )  # fmt: skip
    user = SimulatedUser(scene, np.random.default_rng(0))
    with pytest.raises(SceneError, match="no ground truth"):
        user.answer("x")
    with pytest.raises(SceneError, match="no ground truth"):
        user.structured("x")
    with pytest.raises(SceneError, match="unknown object"):
        user.answer("nope")


@pytest.mark.parametrize(
    "bad", [{"typo_rate": -0.1}, {"wrong_answer_rate": 1.5}, {"unknown_rate": 2}]
)
def test_rates_are_checked(scene, bad):
    with pytest.raises(ValueError, match="between 0 and 1"):
        SimulatedUser(scene, np.random.default_rng(0), **bad)


def test_utterance_is_frozen():
    u = Utterance("Mine.", "taro", "taro")
    assert u.said == ""
    with pytest.raises(AttributeError):
        u.text = "x"  # type: ignore[misc]


# ------------------------------------------------------------------ speech styles
ALIASES = {"taro": ["Dad", "太郎"], "hanako": ["Hana", "ハナコ"], "jiro": ["Jiji"]}


@pytest.fixture(scope="module")
def aliased(scene):
    return load_scene({**scene.to_dict(), "aliases": ALIASES})


def _said(user, scene, rounds=40):
    return [user.answer(o.id) for _ in range(rounds) for o in scene.objects]


def test_rate_zero_is_the_old_user_exactly(aliased):
    plain = SimulatedUser(aliased, np.random.default_rng(5))
    zero = SimulatedUser(
        aliased, np.random.default_rng(5), pronoun_rate=0, alias_rate=0, japanese_rate=0
    )
    assert _said(plain, aliased) == _said(zero, aliased)
    assert plain.rng.random() == zero.rng.random()  # the same stream, the same place


def test_styles_keep_responders_and_meaning(aliased):
    plain = _said(SimulatedUser(aliased, np.random.default_rng(5), wrong_answer_rate=0.2), aliased)
    styled = _said(
        SimulatedUser(
            aliased,
            np.random.default_rng(5),
            wrong_answer_rate=0.2,
            pronoun_rate=0.5,
            alias_rate=0.5,
            japanese_rate=0.5,
        ),
        aliased,
    )
    assert [(u.responder, u.said, u.truth) for u in plain] == [
        (u.responder, u.said, u.truth) for u in styled
    ]
    assert sum(a.text != b.text for a, b in zip(plain, styled)) > len(plain) // 3


@pytest.mark.parametrize(
    ("rates", "pattern"),
    [
        ({"pronoun_rate": 1.0}, r"theirs|その人"),
        ({"alias_rate": 1.0}, r"Dad|太郎|Hana|ハナコ|Jiji"),
        ({"japanese_rate": 1.0}, r"[\u3040-\u30ff\u4e00-\u9fff]"),
    ],
)
def test_each_style_is_spoken_and_understood(aliased, rules, rates, pattern):
    said = _said(SimulatedUser(aliased, np.random.default_rng(1), **rates), aliased)
    if "japanese_rate" in rates:  # every answer in Japanese
        assert all(re.search(pattern, u.text) for u in said)
    else:  # answers naming another owner use the style
        named_other = [u for u in said if u.said not in (u.responder, SHARED, UNKNOWN)]
        styled = [u for u in named_other if re.search(pattern, u.text)]
        assert len(styled) > len(named_other) // 3
    for u in said:
        got = rules.understand("", u.text, u.responder, aliased.owners, aliased.relations, (),
                               aliased.aliases)  # fmt: skip
        assert got.owner == u.said, (u.text, got)


def test_style_rates_are_checked(scene):
    for name in ("pronoun_rate", "alias_rate", "japanese_rate"):
        with pytest.raises(ValueError, match=name):
            SimulatedUser(scene, np.random.default_rng(0), **{name: 1.5})


# ------------------------------------------------------------------ the language layers' styles
TOLD = {"story_rate": 0.5, "foreign_rate": 0.3, "defer_rate": 0.3}


def test_told_styles_at_zero_are_the_old_user_and_keep_the_first_styles(aliased):
    old = {"pronoun_rate": 0.5, "alias_rate": 0.5, "japanese_rate": 0.2}
    plain = SimulatedUser(aliased, np.random.default_rng(5), **old)
    zero = SimulatedUser(aliased, np.random.default_rng(5), **old, story_rate=0, defer_rate=0)
    assert _said(plain, aliased) == _said(zero, aliased)
    told = _said(SimulatedUser(aliased, np.random.default_rng(5), **TOLD), aliased)
    base = _said(SimulatedUser(aliased, np.random.default_rng(5)), aliased)
    assert [(u.responder, u.truth) for u in told] == [(u.responder, u.truth) for u in base]


@pytest.mark.parametrize(
    ("rates", "pattern"),
    [
        ({"story_rate": 1.0}, r"no wait|but|gave it|bought it|although|used to"),
        ({"foreign_rate": 1.0}, r"gehört|C'est|Es |是|거예요|meins|mío|Keine|Ni idea|不知道"),
        ({"defer_rate": 1.0}, r"[Aa]sk|Frag|Demande|Pregúntale|问一下|に聞いて|would know"),
    ],
)
def test_each_told_style_is_spoken_and_understood(aliased, rules, rates, pattern):
    said = _said(SimulatedUser(aliased, np.random.default_rng(2), **rates), aliased)
    assert sum(bool(re.search(pattern, u.text)) for u in said) > len(said) // 4
    for u in said:
        got = rules.understand("", u.text, u.responder, aliased.owners, aliased.relations, (),
                               aliased.aliases)  # fmt: skip
        assert (got.owner, got.suggest) == (u.said, u.suggest), (u.text, got)
    if "defer_rate" in rates:
        deferred = [u for u in said if u.suggest is not None]
        assert deferred and all(u.said == UNKNOWN and u.suggest == u.truth for u in deferred)
        assert all(u.suggest != u.responder for u in deferred)


def test_told_rates_are_checked(scene):
    for name in ("story_rate", "foreign_rate", "defer_rate"):
        with pytest.raises(ValueError, match=name):
            SimulatedUser(scene, np.random.default_rng(0), **{name: -0.1})
