"""The answer corpus v2 (tests/data/answer_corpus_v2.md): floors on the tuning data (both v2
halves), the phrasings of tests/data/answer_probes_lang.yaml, and the language layers (structure,
possessives, scripts, deferral, confirmation) case by case. The held-out file (v3) is scored by
benchmarks/understanding_v2.py --corpus heldout (docs/language.md).
"""

from __future__ import annotations

from collections import defaultdict

import pytest
import yaml

from actowl.language import scripts
from actowl.language.base import CONFIRM_THRESHOLD, UNKNOWN, Interpretation
from actowl.language.rules import RulesBackend
from v2_scoring import PROBES, TEST, TUNE, score


@pytest.fixture(scope="module")
def rules():
    return RulesBackend(embeddings="off")


@pytest.fixture(scope="module")
def tune(rules):
    return score(rules, TUNE)


def _by_kind(rows):
    kinds = defaultdict(list)
    for r in rows:
        kinds[r.case["kind"]].append(r.right)
    return {k: sum(v) / len(v) for k, v in kinds.items()}


def test_tune_half_floors(tune):
    assert sum(r.right for r in tune) / len(tune) >= 0.98
    assert min(_by_kind(tune).values()) >= 0.9, _by_kind(tune)
    assert not [r for r in tune if r.definite_wrong and r.confidence >= CONFIRM_THRESHOLD]


def test_v2_test_half_floors(rules):
    rows = score(rules, TEST)
    assert sum(r.right for r in rows) / len(rows) >= 0.98
    assert min(_by_kind(rows).values()) >= 0.9, _by_kind(rows)
    assert not [r for r in rows if r.definite_wrong and r.confidence >= CONFIRM_THRESHOLD]


_PROBES = yaml.safe_load(PROBES.read_text(encoding="utf-8"))
_SCENES = {**yaml.safe_load(TUNE.read_text(encoding="utf-8"))["scenes"],
           **yaml.safe_load(TEST.read_text(encoding="utf-8"))["scenes"]}  # fmt: skip


@pytest.mark.parametrize("case", _PROBES, ids=[c["answer"][:40] for c in _PROBES])
def test_phrasings_of_every_kind_and_language(rules, case):
    scene = _SCENES[case["scene"]]
    owners = [str(o) for o in scene["owners"]]
    got = rules.understand("", case["answer"], case["responder"], owners,
                           scene.get("relations") or {}, tuple(scene.get("groups") or ()))  # fmt: skip
    owner = "+".join(got.members) if got.owner == UNKNOWN and got.members else got.owner
    assert (owner, got.suggest) == (case["expected"], case.get("suggest")), got


FAMILY = ["hiroshi", "yumi", "mei", "sota"]
RELATIONS = {"mei": {"father": "hiroshi", "brother": "sota"}, "sota": {"sister": "mei"}}


def read(rules, text, who="sota", owners=FAMILY, groups=()):
    return rules.understand("", text, who, owners, RELATIONS, groups)


@pytest.mark.parametrize(
    ("text", "who", "owner"),
    [
        ("It's Kenji's — no wait, it's Mei's.", "sota", "mei"),
        ("It used to be Hiroshi's, but he handed it down to Sota.", "mei", "sota"),
        ("Mei gave it to Hiroshi, so it's his now.", "sota", "hiroshi"),
        ("I lent it to Mei.", "sota", "sota"),
        ("I borrowed it from Yumi.", "sota", "yumi"),
        ("I bought it for Mei.", "sota", "mei"),
        ("It's Mei's, although Sota uses it more.", "yumi", "mei"),
        ("Sota uses it all the time, but it's actually Mei's.", "yumi", "mei"),
        ("Das ist meins.", "hiroshi", "hiroshi"),
        ("Es mío.", "mei", "mei"),
        ("C'est à moi.", "yumi", "yumi"),
        ("是我的。", "sota", "sota"),
        ("それはメイのです。", "sota", "mei"),
        ("ソータのだよ。", "mei", "sota"),
        ("そうだよ、それ私のだよ。", "yumi", "yumi"),
    ],
)
def test_structure_possessives_and_scripts(rules, text, who, owner):
    assert read(rules, text, who).owner == owner


def test_a_foreign_word_is_never_an_owner(rules):
    assert read(rules, "Das ist meins.", "hiroshi").owner == "hiroshi"
    assert read(rules, "meins", "yumi").owner == "yumi"
    assert (
        read(rules, "Es mía, la compré yo.", "ben", ["klaus", "anna", "mia", "ben"]).owner == "ben"
    )


def test_deferral_is_unknown_with_a_suggested_responder(rules):
    got = read(rules, "Ask Mei.", "yumi")
    assert (got.owner, got.suggest, got.confidence) == (UNKNOWN, "mei", 0.0)
    assert read(rules, "idk ask my brother", "mei").suggest == "sota"
    assert read(rules, "check with my dad, I've never seen it", "mei").owner == UNKNOWN
    both = read(rules, "Probably Mei's, but ask her to be sure.", "yumi")
    assert (both.owner, both.suggest) == ("mei", "mei")
    assert got.to_json()["suggest"] == "mei"


def test_a_group_is_declared_or_unknown_with_its_members(rules):
    assert read(rules, "Dad and I share it.", "mei", groups=("hiroshi+mei",)).owner == "hiroshi+mei"
    got = read(rules, "Dad and I share it.", "mei")
    assert (got.owner, got.members) == (UNKNOWN, ("hiroshi", "mei"))


def test_confirm_below_the_threshold():
    assert Interpretation("mei", CONFIRM_THRESHOLD - 0.01).confirm
    assert not Interpretation("mei", CONFIRM_THRESHOLD).confirm
    assert not Interpretation(UNKNOWN, 0.0).confirm
    assert Interpretation("mei", 0.6).to_json()["confirm"] is True
    assert "confirm" not in Interpretation("mei", 0.95).to_json()


def test_without_the_scripts_extra_a_name_in_kana_is_unknown_not_wrong(rules, monkeypatch):
    monkeypatch.setattr(scripts, "_romanisers", lambda: {})
    assert read(rules, "それはメイのです。", "sota").owner == UNKNOWN
    assert read(rules, "It's Mei's.", "sota").owner == "mei"


def test_romaji_keys_fold_long_vowels_and_spellings():
    assert scripts.romaji_keys("souta") & scripts.romaji_keys("sota")
    assert scripts.romaji_keys("hirosi") & scripts.romaji_keys("hiroshi")
    assert scripts.romaji_keys("jisu") & scripts.romaji_keys("jisoo")
    assert not scripts.romaji_keys("souda") & scripts.romaji_keys("sota")


def test_a_name_one_edit_off_in_its_place_is_confirmed_not_stored(rules):
    weber = ["klaus", "anna", "mia", "ben"]
    got = read(rules, "Gehört Beb.", "mia", weber)
    assert (got.owner, got.confidence, got.confirm) == ("ben", 0.5, True)
    assert read(rules, "Anas", "klaus", weber).owner == "anna"
    # another first letter, an "or", a negation or an exact owner elsewhere: not read
    for text in ("It's Ken's", "Beb's or Mia's", "Not Beb's", "Beb's, not Mia's"):
        assert read(rules, text, "klaus", weber).owner in (UNKNOWN, "mia"), text
    assert read(rules, "It's Ken's", "klaus", weber).owner == UNKNOWN


def test_the_threshold_is_the_fitted_one_and_the_map_is_monotone():
    from actowl.language import calibration

    assert calibration.table()["threshold"] == CONFIRM_THRESHOLD
    values = [calibration.calibrated(c / 20) for c in range(21)]
    assert values == sorted(values) and all(0.0 <= v <= 1.0 for v in values)
    assert calibration.calibrated(0.0) == 0.0
    assert calibration.calibrated(float("nan")) == 0.0


def test_one_letter_for_l_and_r_in_kana_only():
    lab = ["ma", "okada", "li", "ken"]
    assert scripts.canonical_names("レナさんのです", ["lena", "mio"]).startswith("lena")
    assert scripts.canonical_names("这是我生日的时候收到的。", lab) == "这是我生日的时候收到的。"


#: The one scoring of the held-out file (docs/results/language/v3_heldout.txt): 281 / 346 right,
#: the lowest kind (rambling) 9 / 16, 11 definite wrong owners at or above the threshold. These
#: are the figures reached, not the targets (95 %, every kind 85 %, none above the threshold).
HELDOUT_FLOOR, HELDOUT_KIND_FLOOR, HELDOUT_WRONG_ABOVE = 0.81, 0.56, 11


def test_heldout_v3_does_not_lose_ground(rules):
    from v2_scoring import HELDOUT

    rows = score(rules, HELDOUT)
    assert sum(r.right for r in rows) / len(rows) >= HELDOUT_FLOOR
    assert min(_by_kind(rows).values()) >= HELDOUT_KIND_FLOOR, _by_kind(rows)
    above = [r for r in rows if r.definite_wrong and r.confidence >= CONFIRM_THRESHOLD]
    assert len(above) <= HELDOUT_WRONG_ABOVE
