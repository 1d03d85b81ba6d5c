"""Owners' names across scripts: a name written in kana, hangul, hanzi or romaji without an alias.

An owner called ``mei`` is recognised as メイ, an owner called 健太 as "Kenta" or けんた, ``jisoo``
as 지수 and ``ma`` as 马 before a title ("马老师"). :func:`canonical_names` rewrites every such
spelling in an answer into the owner's name as the scene gives it, so the rest of the parser only
ever sees owners' own names.

Readings come from well-kept romanisers, imported lazily on the first answer that needs them:
``pykakasi`` (kana and kanji to Hepburn romaji), ``pypinyin`` (hanzi to pinyin) and
``korean-romanizer`` (hangul to Revised Romanisation); they are the ``scripts`` extra. Without
them the text is returned unchanged: a name in another script is then not read (``unknown``,
never a wrong owner).

Two spellings match when their :func:`romaji_keys` meet: long vowels collapsed ("souta", "soota",
"sota"), Hepburn and Kunrei-shiki folded together ("hiroshi", "hirosi"), and Korean "oo" as "u"
("jisoo", "jisu"). A match across scripts is exact on these keys: no typo distance, so a word of
another language that merely resembles a name (そうだ "souda" against sota) is never read as it.
"""

from __future__ import annotations

import functools
import logging
import re
from collections.abc import Callable, Sequence

log = logging.getLogger(__name__)

#: Hiragana words that romanise like an owner's name but are ordinary words ("あんな" = such).
JA_COMMON_WORDS = frozenset("あんな こんな そんな どんな そうだ そう まあ ほら".split())
#: What may follow a name in kana or hangul ("メイの", "ケンジくん", "지수 씨").
_JA_AFTER = r"(?:の|さん|くん|君|ちゃん|様|さま|先生|に|が|は|と|も|や|$)"
#: Chinese titles after a surname ("马老师" = Professor Ma).
_ZH_TITLES = r"(?:老师|老師|先生|同学|同學|教授|小姐|女士|师兄|师姐|的)"
#: Honorifics after a romaji name ("Nakamura-san", "Sasaki sensei").
_ROMAJI_HONORIFIC = r"(?:[\s-](?:san|kun|chan|sama|sensei|senpai|shi))?"
_KATAKANA = re.compile(r"[\u30a1-\u30fa\u30fc]+")
_HIRAGANA = re.compile(r"[\u3041-\u3096\u30fc]+")
_HANGUL = re.compile(r"[\uac00-\ud7a3]+")
_HAN = re.compile(r"[\u4e00-\u9fff]")
_LATIN_WORD = re.compile(r"(?<![A-Za-z])([A-Za-z]{2,})(?![A-Za-z])")
_JA_PARTICLE_BEFORE = set("はがもをとのにで、。 ")


def romaji_keys(text: str) -> frozenset[str]:
    """Comparison keys of a romanised name: long vowels collapsed, Hepburn/Kunrei folded."""
    s = re.sub(r"[^a-z]", "", text.casefold())
    if not s:
        return frozenset()
    for a, b in (("shi", "si"), ("chi", "ti"), ("tsu", "tu"), ("ji", "zi"), ("fu", "hu")):
        s = s.replace(a, b)
    base = re.sub(r"(ou|uu|aa|ii|ee)", lambda m: m.group(0)[0], s)
    return frozenset({base.replace("oo", "o"), base.replace("oo", "u")})


@functools.lru_cache(maxsize=1)
def _romanisers() -> dict[str, Callable[[str], str]]:
    """The available romanisers by script (an empty mapping without the ``scripts`` extra)."""
    out: dict[str, Callable[[str], str]] = {}
    try:
        import pykakasi

        kks = pykakasi.kakasi()
        out["ja"] = lambda s: "".join(item["hepburn"] for item in kks.convert(s))
    except ImportError:
        log.debug("pykakasi not installed: names in kana or kanji are not read")
    try:
        from pypinyin import lazy_pinyin

        out["zh"] = lambda s: "".join(lazy_pinyin(s))
    except ImportError:
        log.debug("pypinyin not installed: names in hanzi are not read")
    try:
        from korean_romanizer.romanizer import Romanizer

        out["ko"] = lambda s: Romanizer(s).romanize()
    except ImportError:
        log.debug("korean-romanizer not installed: names in hangul are not read")
    return out


def available() -> bool:
    """Whether any romaniser is installed (the ``scripts`` extra)."""
    return bool(_romanisers())


@functools.lru_cache(maxsize=256)
def _owner_keys(owners: tuple[str, ...]) -> tuple[tuple[str, frozenset[str], bool], ...]:
    """(owner, keys of its reading, whether its name is Latin) for every owner."""
    ja = _romanisers().get("ja")
    out = []
    for owner in owners:
        latin = bool(re.fullmatch(r"[A-Za-z][A-Za-z' -]*", owner))
        if latin:
            keys = romaji_keys(owner)
        elif ja is not None and re.search(r"[\u3040-\u30ff\u4e00-\u9fff]", owner):
            keys = romaji_keys(ja(owner))
        else:
            keys = frozenset()
        if keys:
            out.append((owner, keys, latin))
    return tuple(out)


def _lr(keys: frozenset[str]) -> frozenset[str]:
    """Keys with "l" as "r" and "v" as "b": kana and hangul have one letter for each pair
    (Lena is レナ "rena", 레나 "rena"; Vera is ベラ "bera"); pinyin has both, so not for hanzi."""
    return frozenset(k.replace("l", "r").replace("v", "b") for k in keys)


def _match(
    romaji: str,
    table: Sequence[tuple[str, frozenset[str], bool]],
    latin: bool,
    *,
    one_liquid: bool = False,
) -> str | None:
    keys = romaji_keys(romaji)
    if one_liquid:
        keys = _lr(keys)
    hits = {
        owner
        for owner, k, is_latin in table
        if is_latin == latin and keys & (_lr(k) if one_liquid else k)
    }
    return hits.pop() if len(hits) == 1 else None


def _typo_reach(word: str, name: str) -> bool:
    """Whether the name matcher's own typo rule already reads ``word`` as ``name``."""
    from rapidfuzz.distance import OSA

    limit = 0 if len(name) < 3 else 1 if len(name) <= 7 else 2
    return OSA.distance(word, name) <= limit


def canonical_names(text: str, owners: Sequence[str]) -> str:
    """``text`` with owners' names in other scripts written as the owners' names.

    Latin owners are found in katakana and hiragana (followed by a particle or honorific, or
    alone), in hangul and in a hanzi surname before a title; owners named in kanji or kana are
    found in romaji (with "-san", "-sensei", ... dropped). Only exact key matches count.
    """
    romanise = _romanisers()
    if not romanise or not owners:
        return text
    table = _owner_keys(tuple(str(o) for o in owners))
    if not table:
        return text
    ja, zh, ko = romanise.get("ja"), romanise.get("zh"), romanise.get("ko")
    if ja is not None:
        text = _replace_runs(text, _KATAKANA, ja, table, hiragana=False)
        text = _replace_runs(text, _HIRAGANA, ja, table, hiragana=True)
    if ko is not None:
        text = _replace_runs(text, _HANGUL, ko, table, hiragana=False)
    if zh is not None and any(latin for _, _, latin in table):
        text = _replace_han(text, zh, table)
    text = _replace_romaji(text, table)
    return text


def _replace_runs(
    text: str,
    pattern: re.Pattern[str],
    romanise: Callable[[str], str],
    table: Sequence[tuple[str, frozenset[str], bool]],
    *,
    hiragana: bool,
) -> str:
    out: list[str] = []
    pos = 0
    for m in pattern.finditer(text):
        run = m.group(0)
        found: tuple[int, int, str] | None = None
        starts = range(len(run)) if hiragana else range(1)
        for start in starts:
            if start and run[start - 1] not in _JA_PARTICLE_BEFORE:
                continue
            if start == 0 and m.start() > 0 and hiragana and text[m.start() - 1].isalnum():
                continue
            for end in range(len(run), start + 1, -1):
                piece = run[start:end]
                if hiragana and piece in JA_COMMON_WORDS:
                    continue
                if hiragana and not re.match(_JA_AFTER, run[end:]):
                    continue
                for latin in (True, False):
                    owner = _match(romanise(piece), table, latin, one_liquid=True)
                    if owner is not None:
                        found = (start, end, owner)
                        break
                if found:
                    break
            if found:
                break
        if found is None:
            continue
        start, end, owner = found
        out.append(text[pos : m.start() + start])
        out.append(owner)
        pos = m.start() + end
    out.append(text[pos:])
    return "".join(out)


def _replace_han(
    text: str, romanise: Callable[[str], str], table: Sequence[tuple[str, frozenset[str], bool]]
) -> str:
    def one(m: re.Match[str]) -> str:
        owner = _match(romanise(m.group(1)), table, True)
        if owner is None or len(owner) < 2:
            return m.group(0)
        return owner + ("的" if m.group(2) == "的" else "")

    return re.sub(rf"({_HAN.pattern})({_ZH_TITLES})", one, text)


def _replace_romaji(text: str, table: Sequence[tuple[str, frozenset[str], bool]]) -> str:
    latin_owners = {owner.casefold() for owner, _, latin in table if latin}

    def one(m: re.Match[str]) -> str:
        word = m.group(1)
        owner = _match(word, table, False)
        if owner is None and len(word) >= 4 and word.casefold() not in latin_owners:
            # A Latin name spelt another romanised way ("Jisu" for jisoo): the same reading,
            # beyond the typo distance the name matcher allows on its own.
            owner = _match(word, table, True)
            if owner is not None and _typo_reach(word.casefold(), owner.casefold()):
                owner = None
            if owner is not None:
                return owner + m.group(0)[len(word) :]
        return m.group(0) if owner is None else owner

    return re.sub(
        rf"(?<![A-Za-z])([A-Za-z]{{3,}}){_ROMAJI_HONORIFIC}(?![A-Za-z])", one, text,
        flags=re.IGNORECASE,
    )  # fmt: skip
