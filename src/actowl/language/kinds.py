"""Phrasing the questions of other kinds than "whose is this?", and understanding their replies.

The kinds are :mod:`actowl.policies.kinds`'s (docs/kinds.md): ``confirm-owner`` ("Is the red
cup Mei's?" — yes / no), ``same-owner`` ("Is the red cup the same person's as the blue
book?" — same / different) and ``which-mine`` ("Mei, which of these are yours: 1. the red
cup, 2. the blue book?" — the subset). :func:`phrase` says a question; :func:`understand`
reads a free-text reply into the structured reply of its kind, or None when it cannot tell
(nothing is learned from it and the question is asked again: never a guess).

Understanding, by rules and without a model:

* yes / no in English, Japanese, Chinese, Korean, German, French, Spanish, Portuguese,
  Italian and Russian (:data:`YES`, :data:`NO`); a reply with both (and no correction) is not
  understood; "I don't know" in those languages is ``unknown``;
* same / different: their own words (:data:`SAME`, :data:`DIFFERENT`), and yes / no;
* which-mine: "all", "none", "both" (of two), "these two" (when two were asked about), the
  objects by number ("1 and 3", "the first and the third"), by id, by class or colour and
  class ("the cup and the book"), each possibly negated ("all but the cup", "not the
  book"): the reply is the list of the objects named as theirs.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Sequence
from dataclasses import dataclass

#: Replies that mean yes, per language (lower case; whole words, or substrings for CJK).
YES = (
    "yes", "yeah", "yep", "yup", "yes it is", "sure", "correct", "right", "that's right",
    "it is", "indeed", "of course", "uh-huh", "affirmative",
    "はい", "うん", "ええ", "そう", "そうです", "そうだよ", "是", "是的", "对", "對", "嗯",
    "네", "예", "맞아", "ja", "jawohl", "genau", "oui", "ouais", "sí", "si", "claro", "sim",
    "certo", "да", "ага",
)  # fmt: skip
NO = (
    "no", "nope", "nah", "not", "isn't", "is not", "it's not", "it is not", "wrong",
    "incorrect", "never", "no way", "いいえ", "いや", "ちがう", "違う", "違います",
    "じゃない", "ではない", "不是", "不对", "不對", "没有", "아니", "아니요", "아뇨", "nein",
    "nicht", "non", "pas", "não", "nao", "нет", "не",
)  # fmt: skip
SAME = (
    "same", "the same", "same person", "same owner", "same one", "both", "too", "also",
    "同じ", "おなじ", "一緒", "いっしょ", "一样", "一樣", "同一", "같아", "같은", "gleich",
    "derselbe", "dieselbe", "même", "meme", "mismo", "misma", "igual", "mesmo", "mesma",
    "тот же", "одинаковый",
)  # fmt: skip
DIFFERENT = (
    "different", "another", "someone else", "somebody else", "other person", "not the same",
    "違う人", "別", "べつ", "ちがう人", "别人", "別人", "不一样", "不一樣", "달라", "다른",
    "anders", "verschieden", "différent", "different person", "autre", "distinto",
    "distinta", "diferente", "otro", "otra", "другой", "разные",
)  # fmt: skip
DONT_KNOW = (
    "i don't know", "i dont know", "don't know", "dunno", "no idea", "not sure", "no clue",
    "わからない", "分からない", "知らない", "わかりません", "不知道", "모르겠", "모름",
    "weiß nicht", "keine ahnung", "je ne sais pas", "sais pas", "no sé", "no se", "não sei",
    "nao sei", "не знаю",
)  # fmt: skip
ALL = ("all", "all of them", "every one", "everything", "all mine", "全部", "ぜんぶ", "全て",
       "すべて", "都是", "전부", "다", "alle", "tous", "toutes", "todos", "todas", "все")  # fmt: skip
NONE = ("none", "none of them", "nothing", "neither", "not any", "no one", "どれも", "一つも",
        "都不是", "하나도", "keins", "keine", "aucun", "aucune", "ninguno", "ninguna",
        "nenhum", "nenhuma", "ни один")  # fmt: skip
EXCEPT = ("but", "except", "apart from", "other than", "besides", "以外", "除了", "빼고",
          "außer", "sauf", "excepto", "menos", "exceto", "кроме")  # fmt: skip
ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth")
#: Confidence of a reply read by the rules: one clear word, or a reading of several.
SURE, LIKELY = 1.0, 0.8


@dataclass(frozen=True)
class Understood:
    """A reply read from text: the structured reply (``yes``/``no``, ``same``/``different``,
    a list of object ids, or ``unknown``), how sure the rules are, and why."""

    reply: str | list[str]
    confidence: float
    reason: str


def _norm(text: str) -> str:
    text = unicodedata.normalize("NFKC", text).lower().replace("’", "'")
    return " ".join(text.split())


def _cjk(word: str) -> bool:
    return any(ord(c) > 0x2E7F for c in word)


def _has(text: str, words: Sequence[str]) -> bool:
    """Whether ``text`` (normalised) holds one of ``words`` (whole words; CJK: anywhere)."""
    for w in words:
        if _cjk(w):
            if w in text:
                return True
        elif re.search(r"(?<![\w'])" + re.escape(w) + r"(?![\w'])", text):
            return True
    return False


def _strip(text: str, words: Sequence[str]) -> str:
    for w in sorted(words, key=len, reverse=True):
        if _cjk(w):
            text = text.replace(w, " ")
        else:
            text = re.sub(r"(?<![\w'])" + re.escape(w) + r"(?![\w'])", " ", text)
    return text


def _yes_no(text: str) -> str | None:
    """``yes``, ``no`` or None (neither, or both without a correction)."""
    if _has(text, DONT_KNOW):
        return "unknown"
    no = _has(text, NO)
    yes = _has(_strip(text, NO), YES)
    if no and not yes:
        return "no"
    if yes and not no:
        return "yes"
    return None  # neither, or both ("yes... no"): not understood


def understand(kind: str, text: str, objects: Sequence[tuple[str, str]] = ()) -> Understood | None:
    """The structured reply a free-text ``text`` gives to a question of ``kind``.

    Parameters
    ----------
    kind : {"confirm-owner", "same-owner", "which-mine"}
    text : str
        The reply as said.
    objects : sequence of (id, description)
        Which-mine: the objects asked about, in the order they were listed
        ("the red cup"; :func:`actowl.app.session.describe`).

    Returns
    -------
    Understood or None
        None when the rules cannot tell what the reply says.
    """
    t = _norm(text)
    if not t:
        return None
    if kind == "confirm-owner":
        yn = _yes_no(t)
        return None if yn is None else Understood(yn, SURE, "yes/no")
    if kind == "same-owner":
        if _has(t, DONT_KNOW):
            return Understood("unknown", SURE, "don't know")
        diff = _has(t, DIFFERENT)
        same = _has(_strip(t, [*DIFFERENT, "not the same", "not"]), SAME)
        if diff and not same:
            return Understood("different", SURE, "different")
        if same and not diff and not _has(t, ("not", "isn't", "nicht", "pas", "不")):
            return Understood("same", SURE, "same")
        if same or diff:
            return None
        yn = _yes_no(t)
        if yn is None:
            return None
        reply = {"yes": "same", "no": "different", "unknown": "unknown"}[yn]
        return Understood(reply, LIKELY, "yes/no")
    if kind == "which-mine":
        return _subset(t, list(objects))
    raise ValueError(f"unknown question kind {kind!r}")


def _subset(t: str, objects: list[tuple[str, str]]) -> Understood | None:
    ids = [o for o, _ in objects]
    if _has(t, DONT_KNOW):
        return Understood("unknown", SURE, "don't know")
    negated = _has(t, EXCEPT)
    named = _mentioned(_strip(t, EXCEPT) if negated else t, objects)
    if negated and (_has(t, ALL) or named):
        return Understood([o for o in ids if o not in named], LIKELY, "all but")
    if _has(t, NONE) or (t in ("no", "nope", "いいえ", "nein", "non", "нет") and not named):
        return Understood([], SURE, "none")
    if _has(t, ALL) and not named:
        return Understood(ids, SURE, "all")
    if len(ids) == 2 and not named and _has(t, ("both", "these two", "the two", "both of them",
                                                "両方", "二つとも", "两个都")):  # fmt: skip
        return Understood(ids, SURE, "both")
    if named:
        if _has(t, ("not", "isn't", "aren't")) and len(named) < len(ids):
            # "the cup, not the book": only what is not negated is theirs
            kept = _mentioned(re.split(r"\bnot\b", t)[0], objects)
            if not kept:
                return None
            named = kept
        return Understood([o for o in ids if o in named], LIKELY, "named")
    yn = _yes_no(t)
    if yn == "unknown":
        return Understood("unknown", SURE, "don't know")
    return None


def _mentioned(t: str, objects: list[tuple[str, str]]) -> set[str]:
    """The objects ``t`` names: by id, by number or ordinal, by colour and class, or by class
    when no other object of the question has that class."""
    out: set[str] = set()
    for i, (oid, desc) in enumerate(objects):
        ordinal = (ORDINALS[i],) if i < len(ORDINALS) else ()
        if _has(t, (oid.lower(), *ordinal)):
            out.add(oid)
            continue
        if re.search(rf"(?<![\w.-]){i + 1}(?![\w.-])", t):
            out.add(oid)
            continue
        words = [w for w in desc.lower().split() if w != "the"]
        if words and _has(t, (" ".join(words),)):
            out.add(oid)
            continue
        cls = words[-1] if words else ""
        same_class = [d for _, d in objects if d.lower().split()[-1:] == [cls]]
        if cls and len(same_class) == 1 and _has(t, (cls, cls + "s")):
            out.add(oid)
    return out


def phrase(
    kind: str,
    descriptions: Sequence[str],
    *,
    owner: str,
    responder: str | None = None,
    reference: str | None = None,
) -> str:
    """The question in English.

    Parameters
    ----------
    kind : {"confirm-owner", "same-owner", "which-mine"}
    descriptions : the objects asked about ("the red cup"), in order
    owner : the owner asked about (which-mine: the person asked), or ``shared``
    responder : whom the question is asked of (None: whoever answers)
    reference : same-owner's answered object ("the blue book")

    Examples
    --------
    >>> phrase("confirm-owner", ["the red cup"], owner="mei", responder="taro")
    "Taro, is the red cup Mei's?"
    >>> phrase("which-mine", ["the red cup", "the book"], owner="mei", responder="mei")
    'Mei, which of these are yours: 1. the red cup, 2. the book?'
    """
    to = f"{responder.capitalize()}, " if responder else ""
    first = descriptions[0]
    if kind == "confirm-owner":
        if owner == "shared":
            return f"{to}is {first} shared?" if to else f"Is {first} shared?"
        whose = "yours" if responder == owner else f"{owner.capitalize()}'s"
        return f"{to}is {first} {whose}?" if to else f"Is {first} {whose}?"
    if kind == "same-owner":
        body = f"does {first} belong to the same person as {reference}?"
        return to + body if to else body[0].upper() + body[1:]
    if kind == "which-mine":
        listed = ", ".join(f"{i + 1}. {d}" for i, d in enumerate(descriptions))
        return f"{owner.capitalize()}, which of these are yours: {listed}?"
    raise ValueError(f"unknown question kind {kind!r}")
