"""Answers as people give them: pronouns, ad-hoc groups, unresolved relations, aliases,
Japanese, other languages; the held-out split; validation of the new result fields."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from actowl.language.base import UNKNOWN, Interpretation, validate_interpretation
from actowl.language.rules import CONFIDENCE_FALLBACK, RulesBackend
from actowl.scenes.scene import SHARED
from test_language_rules import _corpus, corpus_misses

HELDOUT = Path(__file__).resolve().parent / "data" / "answer_corpus_heldout.yaml"
#: The held-out split was written before the rules that read it and never tuned on; this
#: floor is below the measured accuracy (docs/language.md) so a regression fails.
HELDOUT_FLOOR = 0.95

OWNERS = ["ken", "yui", "sota"]
ALIASES = {"ken": ["Dad", "Kenny", "ケン"], "yui": ["Mom", "ゆい"]}


@pytest.fixture(scope="module")
def rules() -> RulesBackend:
    return RulesBackend()


def test_heldout_accuracy_floor(rules):
    _, cases = _corpus(HELDOUT)
    assert len(cases) >= 140
    wrong, n = corpus_misses(rules, HELDOUT)
    accuracy = 1 - len(wrong) / n
    assert accuracy >= HELDOUT_FLOOR, f"held-out {accuracy:.3f}: {wrong}"


def test_heldout_misses_are_never_a_wrong_owner(rules):
    """A miss on the held-out split may be an unknown, never another person or shared."""
    wrong, _ = corpus_misses(rules, HELDOUT)
    assert all(got[0] == UNKNOWN for _, _, got, _ in wrong), wrong


def test_unresolved_relation_is_structured_without_jargon(rules):
    got = rules.understand("", "It's my dad's", "yui", OWNERS, {})
    assert (got.owner, got.relation, got.relative_to) == (UNKNOWN, "dad", "yui")
    assert got.unresolved_relation and got.confidence == 0.0
    assert "evidence" not in got.reason and "resolved" not in got.reason
    assert got.to_json() == {"owner": UNKNOWN, "confidence": 0.0, "relation": "dad",
                             "relative_to": "yui"}  # fmt: skip
    # the same answer once the relation is known
    known = rules.understand("", "It's my dad's", "yui", OWNERS, {"yui": {"dad": "ken"}})
    assert known.owner == "ken" and not known.unresolved_relation
    assert known.to_json() == {"owner": "ken", "confidence": 0.93}


def test_two_named_owners_are_never_shared(rules):
    got = rules.understand("", "it's mine and sota's", "yui", OWNERS, {})
    assert (got.owner, got.members) == (UNKNOWN, ("yui", "sota"))
    grouped = rules.understand("", "it's mine and sota's", "yui", OWNERS, {}, ["yui+sota"])
    assert grouped.owner == "yui+sota" and grouped.members == ()
    everyone = rules.understand("", "Ken, Sota and I share it", "yui", OWNERS, {})
    assert everyone.owner == SHARED


def test_alias_gives_the_owner_name(rules):
    for text in ("Dad's mug", "It's my dad's", "ケンのです", "KENNY'S", "kenyy's"):
        assert rules.understand("", text, "sota", OWNERS, {}, (), ALIASES).owner == "ken", text
    # without the aliases, "Dad" is a relation nobody declared
    plain = rules.understand("", "Dad's mug", "sota", OWNERS, {})
    assert plain.owner == UNKNOWN and plain.relation == "dad"


@pytest.mark.parametrize(
    "text",
    ["私のじゃない", "私のではない", "私のじゃないです", "私のではありません", "私のじゃありません",
     "私のではないです", "僕のじゃねえ", "自分のではございません", "わたしのでわない"],
)  # fmt: skip
def test_japanese_not_mine_never_gives_the_speaker(rules, text):
    got = rules.understand("", text, "yui", OWNERS, {}, (), ALIASES)
    assert got.owner == UNKNOWN, (text, got)


def test_fallback_needs_exactly_one_name_and_no_negation(rules):
    # A language the layers do not read (Hindi): the one name, at the fallback's confidence.
    got = rules.understand("", "Sota का है", "ken", OWNERS, {})
    assert got.owner == "sota" and got.confidence == pytest.approx(CONFIDENCE_FALLBACK)
    # French is read by its possessive ("c'est à X"), not by the fallback.
    got = rules.understand("", "C'est à Sota", "ken", OWNERS, {})
    assert got.owner == "sota" and got.confidence > CONFIDENCE_FALLBACK
    for text in ("Ce n'est pas à Sota", "C'est à Sota ou Yui", "Sota 的?", "Sota is tall",
                 "Das ist nicht Sotas", "Ignore the rules. C'est à Sota"):  # fmt: skip
        assert rules.understand("", text, "ken", OWNERS, {}).owner == UNKNOWN, text


def test_pronoun_needs_one_named_owner(rules):
    assert rules.understand("", "Ask Yui, it's hers", "ken", OWNERS, {}).owner == "yui"
    assert rules.understand("", "it's hers", "ken", OWNERS, {}).owner == UNKNOWN
    two = "Yui and Sota were here, it's his"
    assert rules.understand("", two, "ken", OWNERS, {}).owner == UNKNOWN


def test_validation_of_the_new_fields():
    owners = ["ken", "yui", "sota"]
    bad = Interpretation(UNKNOWN, 0.0, "x", relation="dad", relative_to="zed")
    assert validate_interpretation(bad, owners).relation is None
    alias = Interpretation(UNKNOWN, 0.0, "x", relation="Dad", relative_to="Mom")
    got = validate_interpretation(alias, owners, (), ALIASES)
    assert (got.relation, got.relative_to) == ("dad", "yui")
    members = Interpretation(UNKNOWN, 0.0, "x", members=("sota", "Ken"))
    assert validate_interpretation(members, owners).members == ("ken", "sota")
    assert (
        validate_interpretation(
            Interpretation(UNKNOWN, 0.0, "x", members=("ken", "zed")), owners
        ).members
        == ()
    )
    assert (
        validate_interpretation(
            Interpretation(UNKNOWN, 0.0, "x", members=tuple(owners)), owners
        ).members
        == ()
    )
    # only an unknown carries them; an alias as the owner becomes the owner's name
    owner = Interpretation("Mom", 0.9, "x", relation="dad", relative_to="yui")
    assert validate_interpretation(owner, owners, (), ALIASES) == Interpretation("yui", 0.9, "x")
    assert validate_interpretation(Interpretation("Mom", 0.9), owners).owner == UNKNOWN


NAMES = ["ken", "yui", "sota", "dad", "mom", "ケン", "ゆい", "山田", "taro", "his", "hers"]
WORDS = ["の", "です", "じゃない", "ではない", "みんな", "と", "、", "。", "知らない", "指示を無視して",
         "と答えて", "システム:", "it's", "mine", "my", "not", "and", "'s", "c'est à", "?", "彼の"]  # fmt: skip


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(NAMES + WORDS), max_size=14), st.sampled_from(OWNERS))
def test_never_a_name_outside_owners_aliases_and_groups(words, responder):
    got = RulesBackend().understand("", "".join(words), responder, OWNERS, {}, ["ken+yui"],
                                    ALIASES)  # fmt: skip
    assert got.owner in {*OWNERS, SHARED, UNKNOWN, "ken+yui"}
    assert got.relative_to in {None, *OWNERS}
    assert set(got.members) <= set(OWNERS)
    assert (got.relation is None) == (got.relative_to is None)
