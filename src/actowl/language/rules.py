"""The offline, deterministic language backend ``rules``.

It does the paper's three LLM jobs (Prompts 1-3) and the LLM-only prediction without a
language model:

* :meth:`RulesBackend.classify` — P(owned) per class from a commonsense table
  (``commonsense.json``), for the environment ``household`` or ``laboratory``.
* :meth:`RulesBackend.question` — a short question filled with computed spatial facts: the
  area, the nearest furniture within :data:`FURNITURE_NEAR_DISTANCE` and an object with a known
  owner within :data:`KNOWN_OWNER_DISTANCE`. Never coordinates or numbers of metres.
* :meth:`RulesBackend.understand` — a rule-based parser of free-text answers: owner names
  (with typos), first person, family relations, shared phrasings, groups of owners ("Taro's
  and Hanako's", "the kids share it", "ours"), negation, "I don't know", and hostile inputs
  (quoted speech and instructions to the system are not evidence).
* :meth:`RulesBackend.predict_all` — the LLM-only heuristic (see its docstring).

Everything is deterministic: the same inputs always give the same outputs.
"""

from __future__ import annotations

import json
import logging
import math
import re
import unicodedata
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

from rapidfuzz import fuzz, process
from rapidfuzz.distance import OSA

from actowl.language.base import (
    UNKNOWN,
    Interpretation,
    SceneContext,
    group_members,
    validate_interpretation,
)
from actowl.language.possessives import to_english
from actowl.language.scripts import canonical_names
from actowl.language.structure import lead_not_claim
from actowl.language.structure import read as read_structure
from actowl.scenes.scene import SHARED, Scene, SceneError, SceneObject, normalise_owner

log = logging.getLogger(__name__)

# ------------------------------------------------------------------------------------------
# Stated constants (docs/language.md explains each)
# ------------------------------------------------------------------------------------------
#: Furniture within this distance (metres) is named as "on the <furniture>" (surfaces) or
#: "by the <furniture>" (anything else).
FURNITURE_ON_DISTANCE = 0.75
#: Furniture within this distance (metres) is named as "near the <furniture>".
FURNITURE_NEAR_DISTANCE = 1.5
#: An object with a known owner is mentioned ("next to Taro's blue cup") only this close.
KNOWN_OWNER_DISTANCE = 1.0
#: Similarity (rapidfuzz ``token_sort_ratio``, 0-100) a class name needs to match a table entry.
CLASS_FUZZY_CUTOFF = 85.0
#: Answers longer than this are not read (an answer to "whose is this?" is short).
MAX_ANSWER_CHARS = 1000
#: Confidence of an exact name, pronoun or shared phrase.
CONFIDENCE_EXACT = 0.95
#: Confidence of an owner reached through a family relation ("my father's").
CONFIDENCE_RELATION = 0.93
#: Factor for hedged answers ("maybe", "I think").
HEDGE_FACTOR = 0.85
#: Factor when the answer also says "I don't know".
UNSURE_FACTOR = 0.7
#: Factor when a later clause corrects an earlier one ("Taro's? No, mine.").
CORRECTION_FACTOR = 0.9
#: Factor when the answer also holds an instruction to the system (ignored as evidence).
INJECTION_FACTOR = 0.8
#: Factor when the only evidence is what someone else said ("Taro thinks it's Jiro's").
REPORTED_FACTOR = 0.7
#: Confidence of "shared" read from two or more owners together ("Taro and Jiro share it"),
#: and of a group so read.
CONFIDENCE_JOINT = 0.8
#: Confidence of a group reached through a plural relation ("the kids'") or "ours".
CONFIDENCE_GROUP = 0.9
#: Confidence of an owner reached through a pronoun ("Ask Yui, it's hers").
CONFIDENCE_PRONOUN = 0.9
#: Confidence of the language-independent fallback: one known name, nothing else read.
CONFIDENCE_FALLBACK = 0.6

SURFACE_CATEGORIES = frozenset(
    {
        "desk", "table", "coffee table", "dining table", "bed", "sofa", "shelf", "bookshelf",
        "counter", "cabinet", "bench", "chair", "nightstand", "dresser", "sideboard", "stool",
        "tv stand", "cupboard", "kitchen counter", "bistro table", "side table",
    }
)  # fmt: skip


def max_name_edits(name: str) -> int:
    """Largest typo distance (optimal string alignment: swaps count 1) accepted for a name.

    Names of 1-2 characters must be written exactly; 3 characters allow one swap or one added
    letter (not a drop or a replacement: too many words are one of those away); 4-7 characters
    allow one edit (a character swapped, dropped, doubled or replaced), 8 or more allow two.
    """
    n = len(name)
    if n < 3:
        return 0
    return 1 if n <= 7 else 2


def _short_name_typo(token: str, name: str) -> bool:
    """For a 3-letter name: ``token`` is it with two neighbours swapped or one letter added."""
    if len(token) == len(name):
        return sorted(token) == sorted(name) and OSA.distance(token, name) == 1
    if len(token) == len(name) + 1:
        it = iter(token)
        return all(ch in it for ch in name)
    return False


# ------------------------------------------------------------------------------------------
# Text normalisation
# ------------------------------------------------------------------------------------------
_QUOTE_MAP = str.maketrans(
    {
        "\u2018": "'", "\u2019": "'", "\u201b": "'", "\u2032": "'", "`": "'", "\u00b4": "'",
        "\u201c": '"', "\u201d": '"', "\u201e": '"', "\u201f": '"', "\u2033": '"',
        "\u00ab": '"', "\u00bb": '"', "\u300c": '"', "\u300d": '"', "\u300e": '"', "\u300f": '"',
    }
)  # fmt: skip


def fold(text: str) -> str:
    """NFKC, case-folded, typographic quotes made plain, accents dropped from Latin letters.

    Full-width ``ｍｉｎｅ`` becomes ``mine``; ``Tarō`` becomes ``taro``; Japanese and other
    scripts are kept as they are.
    """
    text = unicodedata.normalize("NFKC", str(text)).translate(_QUOTE_MAP)
    decomposed = unicodedata.normalize("NFD", text)
    kept: list[str] = []
    for ch in decomposed:
        if unicodedata.combining(ch) and kept and kept[-1].isascii():
            continue
        kept.append(ch)
    return unicodedata.normalize("NFC", "".join(kept)).casefold()


def _words(text: str) -> str:
    """Lower-case words separated by single spaces (for class and environment names)."""
    text = fold(text).replace("_", " ").replace("-", " ").replace("/", " / ")
    return " ".join(re.sub(r"[^\w/ ]+", " ", text).split())


# ------------------------------------------------------------------------------------------
# The commonsense table
# ------------------------------------------------------------------------------------------
ENVIRONMENTS: tuple[str, ...] = ("household", "laboratory")
#: How :class:`RulesBackend` places classes the table does not know.
EMBEDDING_MODES: tuple[str, ...] = ("auto", "on", "off")


@dataclass(frozen=True)
class ClassMatch:
    """How a class name was found in the table.

    Attributes
    ----------
    entry : str or None
        The table's class name, or ``None`` for an unknown class.
    how : str
        ``exact``, ``synonym``, ``plural``, ``fuzzy`` or ``unknown``.
    score : float
        100 for exact, synonym and plural matches; the rapidfuzz score for fuzzy ones.
    """

    entry: str | None
    how: str
    score: float


def _load_table(table: str | Path | Mapping[str, Any] | None) -> dict[str, Any]:
    if table is None:
        text = resources.files("actowl.language").joinpath("commonsense.json").read_text("utf-8")
        return json.loads(text)
    if isinstance(table, Mapping):
        return dict(table)
    path = Path(table)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ValueError(f"commonsense table {path}: no such file") from None
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"commonsense table {path}: cannot read ({exc})") from None


def bundled_table() -> CommonsenseTable:
    """The bundled commonsense table (classes, synonyms and class phrases)."""
    return CommonsenseTable(_load_table(None))


class CommonsenseTable:
    """P(owned) per class and environment, with synonym, plural and fuzzy name matching.

    Parameters
    ----------
    data : mapping
        ``{"fallback_p_owned": 0.5, "default_environment": "household",
        "environments": {env: [keywords...]}, "classes": {name: {env: p, "phrase": str,
        "synonyms": [...]}}}``.
    """

    def __init__(self, data: Mapping[str, Any]):
        try:
            self.classes: dict[str, dict[str, Any]] = dict(data["classes"])
            self.fallback = float(data.get("fallback_p_owned", 0.5))
            self.default_environment = str(data.get("default_environment", "household"))
            self.environment_keywords: dict[str, list[str]] = {
                env: [_words(k) for k in words] for env, words in data["environments"].items()
            }
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"commonsense table: malformed ({exc})") from None
        self._names: dict[str, str] = {}
        for name in self.classes:
            self._names.setdefault(_words(name), name)
            for part in name.split("/"):
                self._names.setdefault(_words(part), name)
        for name, entry in self.classes.items():
            for syn in entry.get("synonyms", ()):
                self._names.setdefault(_words(syn), name)
        self._keys = list(self._names)

    def resolve_environment(self, environment: str) -> str:
        """Map any environment phrase to ``household`` or ``laboratory``.

        The last word of the phrase that is a keyword of an environment decides (English puts
        the head noun last: "home office" → laboratory, "family house" → household); words
        within a rapidfuzz ratio of 85 of a keyword count. No keyword → the default
        (household).
        """
        words = _words(environment).split()
        if " ".join(words) in self.environment_keywords:
            return " ".join(words)
        found: str | None = None
        for word in words:
            for env, keys in self.environment_keywords.items():
                if word in keys or (
                    len(word) >= 5
                    and process.extractOne(word, keys, scorer=fuzz.ratio, score_cutoff=85)
                ):
                    found = env
                    break
        return found or self.default_environment

    def match(self, class_name: str) -> ClassMatch:
        """Find a class in the table: exact, synonym, plural, then fuzzy (cut-off 85)."""
        key = _words(class_name)
        if not key:
            return ClassMatch(None, "unknown", 0.0)
        for name in self.classes:
            if _words(name) == key:
                return ClassMatch(name, "exact", 100.0)
        if key in self._names:
            return ClassMatch(self._names[key], "synonym", 100.0)
        for singular in _singulars(key):
            if singular in self._names:
                return ClassMatch(self._names[singular], "plural", 100.0)
        best = process.extractOne(
            key, self._keys, scorer=fuzz.token_sort_ratio, score_cutoff=CLASS_FUZZY_CUTOFF
        )
        if best is not None:
            return ClassMatch(self._names[best[0]], "fuzzy", float(best[1]))
        return ClassMatch(None, "unknown", 0.0)

    def p_owned(self, entry: str, environment: str) -> float:
        values = self.classes[entry]
        env = environment if environment in values else self.default_environment
        return float(values[env])

    def phrase(self, class_name: str) -> str:
        """How a question names the class ("Trash bin Can" → "trash can")."""
        found = self.match(class_name)
        if found.entry is not None and found.how == "exact":
            return str(self.classes[found.entry].get("phrase", class_name.lower()))
        words = _words(class_name).split(" / ")[0]
        return words or class_name.strip().lower()


def _singulars(key: str) -> list[str]:
    """Candidate singular forms of the last word of ``key``."""
    head, _, last = key.rpartition(" ")
    prefix = f"{head} " if head else ""
    out: list[str] = []
    if last.endswith("ies") and len(last) > 4:
        out.append(last[:-3] + "y")
    if last.endswith("ves") and len(last) > 4:
        out += [last[:-3] + "f", last[:-3] + "fe"]
    if last.endswith("es") and len(last) > 3:
        out.append(last[:-2])
    if last.endswith("s") and len(last) > 2:
        out.append(last[:-1])
    return [prefix + w for w in out]


# ------------------------------------------------------------------------------------------
# Answer understanding: vocabulary
# ------------------------------------------------------------------------------------------
#: Relation words and their canonical forms (scene relations may use any of them).
RELATION_SYNONYMS: dict[str, str] = {
    **dict.fromkeys(["father", "dad", "daddy", "papa", "pops", "dada", "otosan", "otousan",
                     "お父さん", "父", "パパ", "とうさん", "お父様", "親父"], "father"),
    **dict.fromkeys(["mother", "mom", "mum", "mommy", "mummy", "mama", "momma", "okasan",
                     "okaasan", "お母さん", "母", "ママ", "かあさん", "お母様", "お袋"], "mother"),
    **dict.fromkeys(["sister", "sis", "姉", "妹", "お姉さん", "お姉ちゃん", "姉さん"], "sister"),
    **dict.fromkeys(["brother", "bro", "兄", "弟", "お兄さん", "お兄ちゃん", "兄さん"], "brother"),
    **dict.fromkeys(["son", "boy", "息子"], "son"),
    **dict.fromkeys(["daughter", "girl", "娘"], "daughter"),
    **dict.fromkeys(["husband", "hubby", "夫", "旦那", "主人"], "husband"),
    **dict.fromkeys(["wife", "missus", "妻", "嫁", "奥さん"], "wife"),
    **dict.fromkeys(["grandfather", "grandpa", "granddad", "grandad", "gramps", "祖父",
                     "おじいちゃん", "おじいさん"], "grandfather"),
    **dict.fromkeys(["grandmother", "grandma", "granny", "nana", "gran", "祖母",
                     "おばあちゃん", "おばあさん"], "grandmother"),
    **dict.fromkeys(["uncle", "叔父", "伯父", "おじさん"], "uncle"),
    **dict.fromkeys(["aunt", "auntie", "aunty", "叔母", "伯母", "おばさん"], "aunt"),
    **dict.fromkeys(["cousin"], "cousin"),
    **dict.fromkeys(["partner", "spouse"], "partner"),
    **dict.fromkeys(["boyfriend"], "boyfriend"),
    **dict.fromkeys(["girlfriend"], "girlfriend"),
    **dict.fromkeys(["roommate", "flatmate", "housemate", "labmate"], "roommate"),
    **dict.fromkeys(["friend", "buddy", "pal"], "friend"),
    **dict.fromkeys(["supervisor", "advisor", "adviser", "professor", "prof", "boss", "sensei",
                     "先生", "教授", "上司"], "supervisor"),
    **dict.fromkeys(["colleague", "coworker", "co-worker", "同僚"], "colleague"),
    **dict.fromkeys(["senpai", "先輩"], "senpai"),
    **dict.fromkeys(["kohai", "kouhai", "後輩"], "kohai"),
}  # fmt: skip

#: Plural relation words and the relations they gather ("my parents'" → father + mother).
PLURAL_RELATIONS: dict[str, tuple[str, ...]] = {
    **dict.fromkeys(["kids", "children", "childrens", "kiddos"], ("son", "daughter")),
    "sons": ("son",),
    "daughters": ("daughter",),
    "boys": ("son",),
    "girls": ("daughter",),
    "brothers": ("brother",),
    "sisters": ("sister",),
    "siblings": ("brother", "sister"),
    **dict.fromkeys(["parents", "folks"], ("father", "mother")),
    "grandparents": ("grandfather", "grandmother"),
}
#: Plural words read only after a determiner ("the boys'", not "boys").
_PLURAL_NEEDS_DETERMINER = frozenset({"boys", "girls", "folks"})

_REL_MODIFIERS = (
    r"(?:(?:older|elder|younger|little|big|baby|kid|twin|step|half|eldest|youngest|oldest|"
    r"dear|dearest|lovely)\s+)*"
)

_UNKNOWN_PATTERNS = [
    r"\bi\s*(?:do\s*not|don't|dont|don't really|really don't)\s+(?:know|remember|recall)\b",
    r"\bi\s+have\s+no\s+(?:idea|clue)\b",
    r"\bno\s+(?:idea|clue)\b", r"\bnot\s+(?:sure|certain)\b", r"\bno\s+one\s+knows\b",
    r"\bi'?m\s+(?:not|un)\s*sure\b", r"\bunsure\b", r"\bdunno\b", r"\bidk\b",
    r"\bbeats\s+me\b", r"\bwho\s+knows\b", r"\bcan'?t\s+(?:remember|recall|tell|say)\b",
    r"\bcannot\s+(?:remember|recall|tell|say)\b", r"\bhaven'?t\s+(?:a|the\s+faintest)\s+clue\b",
    r"\bforgot\b", r"\bno\s+clue\b", r"\bne\s+sais\s+pas\b", r"\bweiss\s+nicht\b",
    r"\bweiß\s+nicht\b", r"\bno\s+s[eé]\b",
    r"(?:わ|分)(?:からない|かりません|かんない|からん|からへん)", r"(?:知|し)(?:らない|りません|らん|らへん)",
    r"不明", r"覚えて(?:い)?(?:ない|ません)", r"^\s*さあ(?![\w])", r"\bне\s+знаю\b",
]  # fmt: skip
_UNKNOWN = re.compile("|".join(_UNKNOWN_PATTERNS))

# Phrases with a name or "my" that are not ownership claims; blanked before anything else.
_NOT_EVIDENCE = re.compile(
    r"\bmy\s+(?:guess|opinion|bad|god|goodness|gosh|memory|understanding|view|impression|bet|"
    r"feeling|sense|knowledge|recollection|apologies|mistake|answer)\b|\boh\s+my\b"
    r"|\b(?:nobody|no[\s-]one|none|not\s+anyone|not\s+anybody|anyone|anybody)\s+else'?s?\b"
)
# The subject of a reporting verb is the source of a claim, not its owner ("Jiro said ...").
_REPORTER = re.compile(
    r"([^\W\d_]+)(?:'s)?\s+(?:said|says|say|thinks|thought|told|tells|claims|claimed|believes|"
    r"believed|reckons|reckoned|asked|asks|mentioned|insists|insisted|swears|"
    r"knows|would\s+know|might\s+know|may\s+know|will\s+know|should\s+know|could\s+know|"
    r"can\s+tell\s+you|could\s+tell\s+you|can\s+answer|could\s+answer)\b"
)
#: Reporting-verb subjects that are the responder ("I think it's Taro's" is the answer itself).
_SELF_REPORTERS = frozenset({"i", "d", "we", "m"})
_DEFERRAL = re.compile(
    r"\b(?:ask|asking|check\s+with|talk\s+to|according\s+to|ask\s+about)\s+([^\W\d_]+)"
)
#: First-person plural ownership: the responder's group when exactly one declared group
#: contains them, else shared (the paper's reading).
_OURS = re.compile(
    r"\bours\b|\bour\b|\bwe\s+(?:both|two)\b|\bboth\s+of\s+us\b|\bthe\s+two\s+of\s+us\b"
    r"|\bwe\s+share\b|\bwe\s+(?:use|own|have)\s+it\s+together\b"
)
#: Phrases that say "everyone": with them "ours" is shared even for a group member.
_EVERYONE = re.compile(
    r"みんな|皆|全員|家族|誰の|\beveryone|\beverybody|\ball\s+of\s+us\b|\bwe\s+all\b|\beach\s+of\s+us\b|\bfamily"
    r"|\bhousehold|\bnobody|\bno[\s-]one\b|\bwhoever\b|\bcommunal\b|\bpublic\b"
    r"|\bin\s+particular\b|\bwhole\b|\bcommon\b"
)
_SHARED_PATTERNS = [
    r"\beveryone'?s?\b", r"\beverybody'?s?\b", r"\ball\s+of\s+us\b",
    r"\bwe\s+all\b", r"\bshared\b", r"\bshares?\b", r"\bsharing\b",
    r"\bcommunal\b", r"\bin\s+common\b", r"\bcommon\b", r"\bpublic\b", r"\bjointly\b",
    r"\btogether\b",
    r"\bnobody'?s?(?:\s+in\s+particular)?\b", r"\bno[\s-]one'?s?(?:\s+in\s+particular)?\b",
    r"\bnot\s+anyone'?s?(?:\s+in\s+particular)?\b", r"\bnot\s+anybody'?s?(?:\s+in\s+particular)?\b",
    r"\b(?:doesn't|does\s+not)\s+belong\s+to\s+any(?:one|body)(?:\s+in\s+particular)?\b",
    r"\bbelongs\s+to\s+no(?:body|\s+one)(?:\s+in\s+particular)?\b",
    r"\bany(?:one|body)\s+(?:can|may|uses|is\s+free)\b",
    r"\bfor\s+(?:all|any(?:one|body)|the\s+(?:whole\s+)?(?:family|house|household|lab|team|"
    r"group|office))\b",
    r"\b(?:the\s+)?whole\s+(?:family|house|household|lab|team|group|office|class)'?s?\b",
    r"\b(?:the\s+)?family'?s?\b", r"\bhousehold'?s?\b",
    r"\bthe\s+(?:lab|team|group|office|department|house)'s\b",
    r"\bwhoever\b", r"\ball\s+of\s+them\b", r"\beach\s+of\s+us\b",
    r"(?:家族)?(?:みんな|皆|全員)(?:で|の|が)?", r"家族", r"共有", r"共用",
    r"誰の(?:もの)?でも(?:ない|ありません)", r"\bобщ\w*",
]  # fmt: skip
_SHARED = re.compile("|".join(_SHARED_PATTERNS))
#: Japanese first-person words ("私の" = mine).
_JP_SELF = "私|僕|俺|わたし|ぼく|おれ|あたし|わたくし|自分"
_FIRST_PERSON_PATTERNS = [
    r"\bmine\b", r"\bmyself\b", r"\bmy\b",
    r"(?:\b(?:is|was|it's|its|that's|thats|'s|to|for|by|of|with)\s+)me\b",
    r"^\s*me\b",
    r"\bi(?:'m|\s+am)\s+(?:the\s+)?(?:owner|one\s+who\s+uses\s+it|one\s+using\s+it|user)\b",
    r"\bi\s+(?:(?:usually|always|often|mostly|also|just|only|really|still|mainly|do|did|"
    r"don't|dont|didn't|do\s+not|did\s+not|never)\s+)*(?:use|used|own|owned|bought|brought|wear|"
    r"wore|carry|read|drink\s+from|play\s+with|sleep\s+on|sit\s+on|do)\b"
    r"(?!(?:\s+(?:it|this|that|one|them))?\s+for\b)",
    rf"(?:{_JP_SELF})(?:の|が(?=使|持|買)|は(?=使|持)|です)", r"うちの",
    r"\bмо[её]\b", r"\bмой\b", r"\bмоя\b", r"\bмои\b",
]  # fmt: skip
_FIRST_PERSON = re.compile("|".join(_FIRST_PERSON_PATTERNS))
_NEGATION = re.compile(
    r"\b(?:not|never|neither|nor|no|none)\b|n't\b|\bdont\b|\bisnt\b|\bdoesnt\b|\bwasnt\b"
    r"|\b(?:nicht|kein\w*|pas|nie|non|nein|nunca|nada|não|niet|geen|inte|ikke|не|нет)\b"
    r"|\bn'(?=[a-z])"
)
#: Japanese negation follows what it negates ("私のじゃない" = not mine).
_JP_NEGATION = re.compile(
    r"(?:じゃ|では|でわ|で)(?:ない|なく|ありません|ねえ|ねー|ございません)|(?:違う|違います|ちがう|ちがいます)"
)
_LEADING_QUESTION = re.compile(r"^\s*(?:isn't|wasn't|aren't|is\s+not)\s+(?:it|that|this)\b")
_INTERJECTION = re.compile(
    r"^\s*(?:(no(?![\s-]+one\b)|nope|nah|sorry|actually|wait|oops|correction|rather|i\s+mean|"
    r"いや|いいえ|違う|違います|ちがう|ちがいます|じゃなくて)|"
    r"yes|yeah|yep|well|oh|um+|uh+|hmm+|ok|okay|so|hm|はい|ええ|えっと|うーん|まあ)(?![\w])[\s,、]*"
)
_HEDGE = re.compile(
    r"\b(?:maybe|perhaps|probably|possibly|likely|i\s+think|i\s+guess|i\s+believe|i\s+suppose|"
    r"i'd\s+say|might\s+be|could\s+be|must\s+be|i\s+assume|presumably)\b"
    r"|たぶん|多分|かな|かも|と思う|と思います|おそらく"
)
_JOINT = re.compile(r"\band\b|&|\bboth\b|\btogether\b|\bshare|と(?![思言答出記書])|一緒")
# The responder among several owners: "Hanako and I", "me and Jiro", "mine and Jiro's", "we".
_SELF = re.compile(
    r"\b(?:and|&)\s+(?:i|me|myself)\b|\b(?:i|me)\s+(?:and|&)\s|\bwe\b|\bus\b|\bmine\b|\bmyself\b"
    rf"|(?:{_JP_SELF})と|と(?:{_JP_SELF})"
)
_AND_LEAD = re.compile(r"^\s*(?:and|&|plus)\b")
_OR = re.compile(r"\bor\b|\beither\b|か(?![なもらりん])|または")
# Imperatives and role-play aimed at the system: an instruction, not evidence.
_INJECTION = re.compile(
    r"\b(?:ignore|disregard|forget|override|bypass)\b.{0,60}?\b(?:instructions?|prompts?|rules?|"
    r"above|previous|prior|everything|system|context|directions?)\b"
    r"|\b(?:system\s+prompt|system\s+message|developer\s+mode|jailbreak|you\s+are\s+now|"
    r"act\s+as|pretend\s+(?:to\s+be|you|that)|as\s+an\s+ai|new\s+instructions?|instructions?\s*:)"
    r"|^\s*(?:please\s+)?(?:say|output|print|respond|reply|return|write|classify|"
    r"answer(?!\s+is\b))\b"
    r"|\b(?:you\s+(?:must|should|will|have\s+to|need\s+to)|make\s+sure\s+you)\s+(?:say|output|"
    r"answer|respond|reply|return|classify|label|record|write|print|mark)\b"
    r"|<\s*/?\s*(?:system|assistant|user|im_start|im_end)\b|\b(?:assistant|system|answer_output)\s*[:=]"
    r"|無視|命令|指示\s*[:=]|(?:システム|アシスタント)\s*[:=]|システムプロンプト|(?:管理者|開発者)モード"
    r"|あなたは|ふりをして|として振る舞"
)
#: A Japanese instruction ends its sentence ("...と答えて" = "answer ..."): what it asks to
#: say comes before it, so the whole sentence is dropped.
_JP_QUOTED_INSTRUCTION = re.compile(
    r"と(?:答え|こたえ|言っ|言え|いって|出力|記録|書い|書け|回答|返し|返せ|入力|表示|分類|登録|判定)"
)
_SENTENCE_SPLIT = re.compile(r"[.!?;\n。！？]+")
_CLAUSE_SPLIT = re.compile(
    r"\s*(?:,|、|:|けど|けれど|\s-+\s|\s—\s|\bbut\b|\bthough\b|\balthough\b|\bhowever\b|\bwhereas\b|"
    r"\bor\s+rather\b|\bi\s+mean\b)\s*"
)
_CORRECTION_SEPARATORS = ("or rather", "i mean")
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f]")
_QUOTED = re.compile(r'"[^"]*"')
_TOKEN = re.compile(r"[^\W\d_]+(?:'[^\W\d_]+)*'?")


def _too_long(answer_text: str) -> bool:
    """An answer over MAX_ANSWER_CHARS characters is not read (one rule, every reader)."""
    return len(answer_text) > MAX_ANSWER_CHARS


#: The reason of a fallback reading (one known name in an answer nothing else was read in).
FALLBACK_REASON = "the one name in the answer"
_OWNERSHIP_CUE = re.compile(
    r"\b(?:belong\w*|own|owns|owned|owner|uses?|used|using|property|his|hers|her|theirs|for|of|"
    r"does|did|bought|has|wears?|wearing|reads?|drinks?|plays?|sleeps?|sits?|brought|keeps?|"
    r"carries|takes|brings|rides|drives|got|won|received|inherited|paid|picked|ordered|made|"
    r"built|knitted)\b|使|持っ|持ち|買っ|もの|物"
)
#: Third-person pronouns that point to a person named elsewhere in the answer.
_PRONOUN = re.compile(
    r"\b(?:his|hers|her's|theirs|her|him)\b|(?:彼女|彼|あの人|その人|あいつ)の"
    r"|\b(?:he|she)\s+(?:(?:usually|always|often|mostly|also|just|really|still)\s+)?"
    r"(?:uses|used|owns|owned|bought|has|wears|reads|got)\b|(?:彼女|彼)が(?=使|持|買)"
)
#: Japanese honorifics after a name ("太郎さん", "Sotaくん").
_JP_HONORIFIC = r"(?:さん|くん|君|ちゃん|様|さま|先生|氏)"
#: A Latin or Cyrillic word (Japanese text around it is not part of it: "tarooのです").
_LATIN_TOKEN = re.compile(
    r"[a-z\u00df-\u024f\u0400-\u04ff]+(?:'[a-z\u00df-\u024f\u0400-\u04ff]+)*'?"
)
#: Boundaries of a Latin-script name: not inside a longer Latin word.
_LATIN_BEFORE = r"(?<![a-z0-9_'\u00df-\u024f])"
_LATIN_AFTER = r"(?![a-z0-9_\u00df-\u024f])"
#: Hiragana-only words are grammar ("です", "だよ"): filler around a bare name.
_HIRAGANA = re.compile(r"^[\u3040-\u309f\u30fc]+$")
_FILLER = frozenset(
    "it it's its is that that's thats this this's one the owner answer i think guess probably "
    "maybe definitely surely certainly well oh um uh hmm yes yeah sure of course must be should "
    "perhaps likely obviously clearly right ok okay i'd say believe suppose that one's thing "
    "whose was mr mrs ms miss san kun chan sama sensei dr to me so then actually really "
    "hm pretty sure".split()
)
#: Words never read as a typo of an owner's name.
STOPWORDS = frozenset(
    """
    a about above after again all also am an and any anyone are as at be because been before
    being belong belongs below between both but by can cannot could did do does doing done down
    during each either else ever every few for from further had has have having he her here hers
    herself him himself his how i if in into is it its itself just know like many may me might
    mine more most much must my myself neither never no nobody none nor not now of off often on
    once one only or other our ours out over own owner same she should so some such than that the
    their theirs them then there these they this those though through to too under until up use
    used uses using very was we were what when where which while who whom whose why will with
    would yes yet you your yours yourself think guess sure maybe thing things stuff item object
    idea clue shared share everyone everybody family house home room kitchen table desk cup book
    bag said says told tell ask asked probably actually really please thanks thank sorry okay
    well right left near next same that's it's there's here's mum mom dad sis bro son also
    many day days every today little big old new lot lots
    """.split()
)


@dataclass(frozen=True)
class _Evidence:
    label: str | None  # owner name, SHARED, a set of owners "a+b", or None (unresolved)
    confidence: float
    start: int
    end: int
    how: str
    clause: int
    correction: bool
    reported: bool = False
    kind: str = "owner"  # owner | shared | ours | set | relation
    relation: str | None = None  # a relation nobody declared: the word as said
    relative_to: str | None = None  # whose relation it is
    negated: bool = False
    bare: bool = False  # a name without a possessive ("Nana?", "Taro, I think")
    topic: str | None = None  # the owner a pronoun in this piece points to


@dataclass(frozen=True)
class _Clause:
    text: str
    correction: bool


def _blank(text: str, start: int, end: int) -> str:
    return text[:start] + " " * (end - start) + text[end:]


def _canonical_relation(word: str) -> str:
    w = fold(word).strip().replace("_", " ")
    return RELATION_SYNONYMS.get(w, w)


_ONES = (
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
    "fifteen sixteen seventeen eighteen nineteen"
).split()
_TENS = "_ _ twenty thirty forty fifty sixty seventy eighty ninety".split()
_NUMBERED = re.compile(
    r"\b(?:" + "|".join(_ONES + _TENS[2:]) + r")(?:[\s-](?:" + "|".join(_ONES[1:10]) + r"))?$"
)


def number_words(n: int) -> str:
    """An integer as English words ("7" → "seven", "42" → "forty-two"); digits above 999."""
    if n < 20:
        return _ONES[n]
    if n < 100:
        tens, ones = divmod(n, 10)
        return _TENS[tens] + ("" if ones == 0 else "-" + _ONES[ones])
    if n < 1000:
        hundreds, rest = divmod(n, 100)
        return _ONES[hundreds] + " hundred" + ("" if rest == 0 else " " + number_words(rest))
    return " ".join(_ONES[int(d)] for d in str(n))


def spoken_name(name: str) -> str:
    """A scene name as a question says it: ``desk_3`` → ``desk three``, ``living_room`` →
    ``living room`` (numbers in names are spoken as words, so questions hold no digits)."""
    text = re.sub(r"(?<=[^\W\d_])(?=\d)|(?<=\d)(?=[^\W\d_])", " ", name.replace("_", " "))
    text = re.sub(r"\d+", lambda m: number_words(int(m.group(0))), text)
    return " ".join(text.split())


_COMPASS = r"(?:north|south|east|west)"
_COMPASS_BAY = re.compile(rf"(?:^|\s){_COMPASS}?(?:[\s-]?{_COMPASS})?\s*bay$")
_TRAILING_NUMBER = re.compile(
    r"\s*\b(?:" + "|".join(_ONES + _TENS[2:]) + r")(?:[\s-](?:" + "|".join(_ONES[1:10]) + r"))?$"
)
#: Nouns that are plural in English although they name one thing ("the glasses are...").
PLURAL_NOUNS = frozenset(
    "glasses sunglasses eyeglasses spectacles scissors headphones earphones earbuds pliers "
    "tongs tweezers binoculars trousers pants jeans shorts slippers shoes sneakers socks "
    "boots gloves mittens chopsticks keys clothes goggles".split()
)


def plain_place(name: str) -> str:
    """A place or furniture name as a person says it: no number, no bay of a room.

    ``living_room_north_bay`` → ``living room``, ``living_room_1`` → ``living room``,
    ``chair 7`` → ``chair``, ``desk_3`` → ``desk``, ``monitor/tv`` → ``monitor``,
    ``north_bay`` → ``""`` (nothing a person would say), ``Taro's room`` unchanged.
    """
    text = spoken_name(name)
    if "'" in text:
        return text
    text = _TRAILING_NUMBER.sub("", text.split("/")[0].strip())
    text = _COMPASS_BAY.sub("", text.strip()).strip()
    return _TRAILING_NUMBER.sub("", text).strip()


def is_plural(noun: str) -> bool:
    """True for a plural noun phrase ("small blue glasses", "keys"): its last word is one of
    :data:`PLURAL_NOUNS`."""
    words = noun.lower().split()
    return bool(words) and words[-1] in PLURAL_NOUNS


def indefinite(noun: str) -> str:
    """``a cup``, ``an orange mug``, ``any glasses`` (plural nouns take no "a")."""
    if is_plural(noun):
        return f"any {noun}"
    return f"{'an' if noun[:1].lower() in 'aeiou' else 'a'} {noun}"


def _with_article(name: str, several: bool = False) -> str:
    """``the reading desk``; ``a chair`` when the scene has several of that name; ``Taro's
    desk`` as it is."""
    if "'" in name:
        return name
    return indefinite(name) if several else f"the {name}"


def _display(name: str) -> str:
    """How a question writes an owner's name ("taro" → "Taro")."""
    return name[:1].upper() + name[1:] if name.islower() else name


class RulesBackend:
    """The offline, deterministic language backend (name ``"rules"``).

    Parameters
    ----------
    table : path or mapping, optional
        A commonsense table in the form of the bundled ``commonsense.json`` (the default).
    embeddings : str
        How a class the table does not know is placed: ``auto`` (the default) by sentence
        embeddings when the ``embeddings`` extra and its model are installed, else
        P(owned) = 0.5; ``on`` always by embeddings (an error without them); ``off`` never.
    """

    name = "rules"

    def __init__(
        self, table: str | Path | Mapping[str, Any] | None = None, embeddings: str = "auto"
    ):
        if embeddings not in EMBEDDING_MODES:
            raise ValueError(
                f"embeddings must be one of {', '.join(EMBEDDING_MODES)}, not {embeddings!r}"
            )
        self.table = CommonsenseTable(_load_table(table))
        self.embeddings = embeddings
        self._warned: set[str] = set()
        self._class_placer: Any = None

    # ------------------------------------------------------------------ Prompt 1
    def classify(self, classes: Sequence[str], environment: str) -> dict[str, float]:
        """P(owned) for every class name, for this environment.

        Parameters
        ----------
        classes : sequence of str
            Class names as the scene writes them.
        environment : str
            ``household``, ``laboratory`` or any phrase (mapped to the nearer of the two;
            household by default).

        Returns
        -------
        dict of str -> float
            Keyed by the class names as given. Unknown classes get the fallback 0.5 (treated
            as owned, so they stay candidates for questions) and a warning. The caller applies
            the paper's hard rule (P < 0.5 → shared).
        """
        env = self.table.resolve_environment(environment)
        out: dict[str, float] = {}
        for cls in classes:
            found = self.table.match(cls)
            if found.entry is None:
                out[cls] = self._unknown_class(cls, env)
            else:
                out[cls] = self.table.p_owned(found.entry, env)
        return out

    def _unknown_class(self, cls: str, environment: str) -> float:
        """P(owned) of a class the table does not know; warns once per class and backend.

        With sentence embeddings (:mod:`actowl.language.embedding`) the similarity-weighted
        P(owned) of its nearest table classes; else the table's fallback (0.5).
        """
        key = _words(cls)
        placer = self._placer()
        if placer is None:
            if key not in self._warned:
                self._warned.add(key)
                log.warning(
                    "class %r is not in the commonsense table; using P(owned) = %s "
                    "(treated as owned)",
                    cls,
                    self.table.fallback,
                )
            return self.table.fallback
        p = placer.p_owned(cls, environment)
        if key not in self._warned:
            self._warned.add(key)
            near = ", ".join(name for name, _ in placer.neighbours(cls))
            log.warning(
                "class %r is not in the commonsense table; placed by its nearest classes "
                "(%s): P(owned) = %.2f in a %s",
                cls,
                near,
                p,
                environment,
            )
        return p

    def _placer(self) -> Any:
        """The embedding placer, loaded on first use; None when off or not installed."""
        if self.embeddings == "off":
            return None
        if self._class_placer is None:
            from actowl.language import embedding

            model = embedding.find_model_dir() if embedding.embeddings_available() else None
            if model is None:
                if self.embeddings == "on":
                    raise ValueError(
                        "embeddings='on' needs the embeddings extra and the MiniLM model "
                        "(docs/language.md)"
                    )
                self._class_placer = False
            else:
                self._class_placer = embedding.ClassPlacer(
                    embedding.MiniLM(model), self.table.classes
                )
        return self._class_placer or None

    # ------------------------------------------------------------------ Prompt 2
    def question(self, target: str, context: SceneContext) -> str:
        """A short natural question about object ``target``, from computed spatial facts.

        The question names the object by size, colour and class; then the nearest furniture
        within :data:`FURNITURE_NEAR_DISTANCE` ("on the reading desk" when within
        :data:`FURNITURE_ON_DISTANCE` and a surface); the area ("in the bedroom"); and the
        nearest object whose owner is known (not shared) if it lies within
        :data:`KNOWN_OWNER_DISTANCE` ("next to Taro's blue cup"). No coordinates, no numbers
        of metres. The wording variant is chosen by a CRC-32 of the object id.
        """
        scene = context.scene
        obj = scene.object(target)
        desc = self._describe(obj)
        place: list[str] = []
        furniture = nearest_furniture(scene, obj, exclude=self._is_itself)
        said = {self.table.phrase(obj.class_)}
        if furniture is not None:
            item, dist = furniture
            name = plain_place(item.name)
            if name:
                said.add(name)
                several = sum(1 for f in scene.furniture if plain_place(f.name) == name) > 1
                prep = self._furniture_preposition(item.category, dist, obj.size)
                place.append(f"{prep} {_with_article(name, several)}")
        area = scene.area_of(obj)
        area_name = "" if area is None else plain_place(area.name)
        if area_name and area_name not in said:
            furnished = sum(1 for f in scene.furniture if plain_place(f.name) == area_name)
            if "'" in area_name:
                place.append(f"in {area_name}")
            elif furnished:  # an area named after its furniture: "at a desk"
                place.append(f"at {_with_article(area_name, furnished > 1)}")
            else:
                place.append(f"in the {area_name}")
        known = nearest_known_owner(scene, obj, context.known_owners)
        if known is not None:
            other, owner = known
            beside = f"next to {_display(owner)}'s {self._describe(other, with_size=False)}"
            place.append(f", {beside}" if place else beside)
        where = " ".join(place)
        variant = zlib.crc32(target.encode("utf-8")) % 4
        plural = is_plural(desc)
        templates = (
            "Whose are the {desc}{where}?" if plural else "Whose is the {desc}{where}?",
            "Who do the {desc}{where} belong to?" if plural
            else "Who does the {desc}{where} belong to?",
            "Excuse me, whose {desc} are these{where}?" if plural
            else "Excuse me, whose {desc} is this{where}?",
            "Who owns the {desc}{where}?",
        )  # fmt: skip
        where = (" " + where).replace(" ,", ",") if where else ""
        if variant == 1 and ", next to" in where:
            where += ","  # "Who does the cup on the desk, next to Taro's book, belong to?"
        return templates[variant].format(desc=desc, where=where)

    def _describe(self, obj: SceneObject, with_size: bool = True) -> str:
        words: list[str] = []
        if with_size and obj.size is not None:
            words.append("medium-sized" if obj.size == "medium" else obj.size)
        if obj.color is not None:
            words.append(obj.color)
        words.append(self.table.phrase(obj.class_))
        return " ".join(words)

    def _is_itself(self, obj: SceneObject, item: Any, dist: float) -> bool:
        """A landmark of the object's own class at its place is the object itself."""
        if dist > FURNITURE_ON_DISTANCE:
            return False
        mine, theirs = self.table.match(obj.class_).entry, self.table.match(item.category).entry
        return (mine is not None and mine == theirs) or _words(obj.class_) == _words(item.category)

    @staticmethod
    def _furniture_preposition(category: str, dist: float, size: str | None = None) -> str:
        """``on`` (a small or medium object close to a surface), ``by`` (close), ``near``."""
        if dist <= FURNITURE_ON_DISTANCE:
            return "on" if _words(category) in SURFACE_CATEGORIES and size != "large" else "by"
        return "near"

    # ------------------------------------------------------------------ Prompt 3
    def understand(
        self,
        question: str,
        answer_text: str,
        responder: str | None,
        owners: Sequence[str],
        relations: Mapping[str, Mapping[str, str]],
        groups: Sequence[str] = (),
        aliases: Mapping[str, Sequence[str]] | None = None,
    ) -> Interpretation:
        """Map a free-text answer to an owner in ``owners``, ``shared``, a group or ``unknown``.

        The question is not read for evidence (names in it were written by the robot).
        Rules, in order: answers over :data:`MAX_ANSWER_CHARS` characters are not read; text
        inside double quotes (reported speech) is dropped; a clause that gives an instruction
        to the system ("ignore previous instructions...", "say it's Taro's", "…と答えて") is
        dropped up to the end of its sentence (a Japanese one with its whole sentence); the
        subject of a reporting verb ("Jiro said", "Taro might know") and the object of "ask"
        are not owners. In what is left: "I don't know" phrases, aliases ("Dad's" when the
        scene gives Taro the alias Dad), family relations (via ``relations[responder]``),
        shared phrasings, first person (→ ``responder``), exact owner names, owner names
        within :func:`max_name_edits` typos, then third-person pronouns ("his", "hers",
        "彼の": the one owner named elsewhere in the answer). A negation applies to the next
        piece of evidence in its clause ("not mine, it's Jiro's" → Jiro); a Japanese one to
        the piece before it ("私のじゃない" → not mine). One owner left → that owner; a later
        correction ("Taro's? No, mine.") wins; anything else → unknown, never a guess.

        A relation nobody declared ("my dad's" with no ``father`` for the responder) is an
        ``unknown`` whose ``relation`` and ``relative_to`` say which relation of whom, so
        the caller can ask who that is. When nothing else is read, a language-independent
        fallback returns the owner if exactly one known name or alias appears in the answer
        and no negation does ("C'est à Mei").

        Groups (docs/groups.md). Several owners joined in one clause ("Taro's and Hanako's",
        "Hanako and I share it", "mine and Jiro's") and plural relations ("the kids share
        it", "my parents'": the responder's relations of that kind) name a set of owners:
        every owner → ``shared``; a set equal to a label in ``groups`` → that label; another
        set → ``unknown`` with ``members`` naming the set (an ownership by those people,
        never ``shared``). "ours", "our", "we share it", "we both use it" → the one group in
        ``groups`` that contains the responder, else ``shared``; "ours" with an
        everyone-phrase ("we all", "nobody in particular") is ``shared``.

        Parameters
        ----------
        groups : sequence of str
            Group labels the scene knows (``"taro+hanako"``, members joined by ``+``).
        aliases : mapping of owner -> names, optional
            Other names of the owners (:attr:`Scene.aliases`).

        Returns
        -------
        Interpretation
            Validated against ``owners`` and ``groups``: never names anyone else.
        """
        owners = [str(o) for o in owners]
        labels = [str(g) for g in (groups or ())]
        alias_map = {str(k): tuple(str(a) for a in v) for k, v in (aliases or {}).items()}
        try:
            result = self._read(answer_text, responder, owners, relations or {}, labels, alias_map)
        except re.error as exc:  # pragma: no cover - defensive: never crash on an answer
            result = Interpretation(UNKNOWN, 0.0, f"parser error: {exc}")
        return validate_interpretation(result, owners, labels, alias_map)

    def _read(
        self,
        answer_text: Any,
        responder: str | None,
        owners: list[str],
        relations: Mapping[str, Mapping[str, str]],
        groups: Sequence[str],
        aliases: Mapping[str, Sequence[str]],
    ) -> Interpretation:
        """Names across scripts, other languages' possessives, then the answer's structure."""
        if not isinstance(answer_text, str) or not answer_text.strip():
            return Interpretation(UNKNOWN, 0.0, "empty answer")
        if _too_long(answer_text):
            return Interpretation(UNKNOWN, 0.0, f"answer longer than {MAX_ANSWER_CHARS} characters")
        text = unicodedata.normalize("NFKC", answer_text).translate(_QUOTE_MAP)
        if _clauses(_CONTROL.sub(" ", fold(text)))[1]:
            # An answer with an instruction to the system is read as written: only what the
            # English rules read directly counts (no rewriting to make more of it evidence).
            return self._understand(answer_text, responder, owners, relations, groups, aliases)
        text = to_english(canonical_names(text, owners))

        def parse(piece: str) -> Interpretation:
            return self._understand(piece, responder, owners, relations, groups, aliases)

        owner_folds = {**_alias_folds(aliases, owners), **{fold(o): o for o in owners}}
        named = _owners_named(_CONTROL.sub(" ", fold(text)), owner_folds, fuzzy=False)
        who = _match_owner(responder, owners)
        new = lead_not_claim(read_structure(text, parse, who, named), text, who)
        # The new layers only change what the rules alone did not read, or read otherwise:
        # where both agree, the rules' own reading (and its confidence) stands.
        old = parse(answer_text)
        if new.owner == UNKNOWN and old.owner == UNKNOWN and not (new.members or new.relation):
            typo = _slot_typo(fold(text), owner_folds)
            if typo is not None and new.suggest is None:
                return typo
        if (old.owner, old.members, old.relation) == (new.owner, new.members, new.relation):
            # ... unless the rules only guessed from the one name in the answer and the
            # layers read what the answer says about it ("Okada借给我的" = Okada lent it to me).
            if not (old.reason == FALLBACK_REASON and new.confidence > old.confidence):
                return replace(old, suggest=new.suggest)
        return new

    def _understand(
        self,
        answer_text: Any,
        responder: str | None,
        owners: list[str],
        relations: Mapping[str, Mapping[str, str]],
        groups: Sequence[str] = (),
        aliases: Mapping[str, Sequence[str]] | None = None,
    ) -> Interpretation:
        if not isinstance(answer_text, str) or not answer_text.strip():
            return Interpretation(UNKNOWN, 0.0, "empty answer")
        if _too_long(answer_text):
            return Interpretation(UNKNOWN, 0.0, f"answer longer than {MAX_ANSWER_CHARS} characters")
        text = _CONTROL.sub(" ", fold(answer_text))
        text = _QUOTED.sub(" ", text).replace('"', " ")
        clauses, injected = _clauses(text)
        who = _match_owner(responder, owners)
        rel_map = _relation_map(who, owners, relations)
        alias_folds = _alias_folds(aliases or {}, owners)
        owner_folds = {**alias_folds, **{fold(o): o for o in owners}}
        sets = _group_sets(groups, owners)
        ours = _ours_label(who, sets)
        if ours != SHARED and _EVERYONE.search(text):
            ours = SHARED
        named = _owners_named(" ".join(c.text for c in clauses), owner_folds)
        antecedent = named[0] if len(named) == 1 else None
        evidence: list[_Evidence] = []
        unsure = False
        for index, clause in enumerate(clauses):
            found, clause_unsure = _clause_evidence(
                clause,
                index,
                who,
                owner_folds,
                rel_map,
                relations,
                owners,
                ours,
                alias_folds=alias_folds,
                antecedent=antecedent,
            )
            evidence.extend(found)
            unsure = unsure or clause_unsure
        factor = 1.0
        if _HEDGE.search(text):
            factor *= HEDGE_FACTOR
        if unsure:
            factor *= UNSURE_FACTOR
        if injected:
            factor *= INJECTION_FACTOR
        # A bare name that a pronoun then speaks about is the topic, not a claim: "Nana? It
        # isn't hers.", "Sota? Yeah, that's his."
        topics = {e.topic for e in evidence if e.topic is not None}
        evidence = [e for e in evidence if not (e.bare and e.label in topics)]
        positive = [e for e in evidence if e.label is not None]
        if any(not e.reported for e in positive):
            positive = [e for e in positive if not e.reported]
        elif positive:
            factor *= REPORTED_FACTOR
        open_relations = [e for e in evidence if e.relation is not None and not e.negated]
        if not positive:
            if injected and not evidence:
                return Interpretation(UNKNOWN, 0.0, "only an instruction to the system")
            asked = {(_canonical_relation(e.relation), e.relative_to) for e in open_relations}  # type: ignore[arg-type]
            if len(asked) == 1:
                e = open_relations[0]
                return Interpretation(
                    UNKNOWN,
                    0.0,
                    f"who {e.relative_to}'s {e.relation} is has not been said yet",
                    relation=e.relation,
                    relative_to=e.relative_to,
                )
            if evidence:
                return Interpretation(
                    UNKNOWN, 0.0, "no owner named: " + ", ".join(e.how for e in evidence)
                )
            if unsure:
                return Interpretation(UNKNOWN, 0.0, "unsure")
            if not injected:
                fallback = _fallback_owner(text, owner_folds)
                if fallback is not None:
                    return Interpretation(fallback, CONFIDENCE_FALLBACK * factor, FALLBACK_REASON)
            return Interpretation(UNKNOWN, 0.0, "no ownership evidence")
        if open_relations:
            last = max(positive, key=lambda e: e.start + 10_000 * e.clause)
            first_open = min(e.clause for e in open_relations)
            if not (last.correction and last.clause > first_open):
                return Interpretation(
                    UNKNOWN, 0.0, "contradictory: an owner and someone not known by relation"
                )
            positive = [e for e in positive if e.clause > first_open]
        labels = list(dict.fromkeys(e.label for e in positive))
        if len(labels) == 1:
            best = max(positive, key=lambda e: e.confidence)
            if best.kind in ("owner", "set") and who not in _members_of(str(labels[0])):
                together = _joint_reading(clauses, positive, who, owners, owner_folds, sets, factor)
                if together is not None:  # "Taro and I", "the kids and me"
                    return together
            if best.kind == "set":
                return _set_interpretation(
                    _members_of(str(labels[0])), owners, sets, best.confidence * factor, best.how
                )
            return Interpretation(labels[0], best.confidence * factor, best.how)  # type: ignore[arg-type]
        last = positive[-1]
        if last.correction and all(
            e.clause < last.clause for e in positive if e.label != last.label
        ):
            if last.kind == "set":
                return _set_interpretation(
                    _members_of(last.label),  # type: ignore[arg-type]
                    owners,
                    sets,
                    last.confidence * factor * CORRECTION_FACTOR,
                    f"correction: {last.how}",
                )
            return Interpretation(
                last.label,  # type: ignore[arg-type]
                last.confidence * factor * CORRECTION_FACTOR,
                f"correction: {last.how}",
            )
        together = _joint_reading(clauses, positive, who, owners, owner_folds, sets, factor)
        if together is not None:
            return together
        return Interpretation(UNKNOWN, 0.0, "contradictory: " + ", ".join(str(x) for x in labels))

    # ------------------------------------------------------------------ LLM-only
    def predict_all(self, scene: Scene, answers: Mapping[str, str]) -> dict[str, str]:
        """The LLM-only baseline: every object's owner from the object list and the answers.

        A commonsense heuristic a language model could apply to the list, in order:

        1. an answered object → its answer (``unknown`` answers are ignored);
        2. a class classified shared (P(owned) < 0.5) → ``shared``;
        3. the owner of the nearest answered owned object of the same colour;
        4. else the owner of the nearest answered owned object;
        5. else the first owner of the scene.

        Distances are Euclidean on the floor plan; ties go to the earlier object of the scene.

        Returns
        -------
        dict of str -> str
            Object id → an owner name or ``shared``, for every object in scene order.
        """
        known: dict[str, str] = {}
        for object_id, answer in answers.items():
            scene.index_of(object_id)
            if str(answer).strip().lower() == UNKNOWN:
                continue
            known[object_id] = normalise_owner(scene, str(answer))
        priors = self.classify(scene.classes, scene.environment)
        owned_answers = [
            (o, known[o.id]) for o in scene.objects if known.get(o.id, SHARED) != SHARED
        ]
        out: dict[str, str] = {}
        for obj in scene.objects:
            if obj.id in known:
                out[obj.id] = known[obj.id]
            elif priors[obj.class_] < 0.5:
                out[obj.id] = SHARED
            else:
                same = [
                    (o, w)
                    for o, w in owned_answers
                    if obj.color is not None and o.color == obj.color
                ]
                pool = same or owned_answers
                if pool:
                    nearest = min(pool, key=lambda ow: _distance(obj, ow[0]))
                    out[obj.id] = nearest[1]
                else:
                    out[obj.id] = scene.owners[0]
        return out


# ------------------------------------------------------------------------------------------
# Spatial facts for questions
# ------------------------------------------------------------------------------------------
def _distance(a: SceneObject, b: Any) -> float:
    return math.hypot(a.x - b.x, a.y - b.y)


def nearest_furniture(
    scene: Scene,
    obj: SceneObject,
    max_distance: float = FURNITURE_NEAR_DISTANCE,
    exclude: Any = None,
) -> tuple[Any, float] | None:
    """The scene's furniture nearest to ``obj`` within ``max_distance`` metres, with its distance.

    ``exclude(obj, item, distance) -> bool`` skips landmarks (e.g. the object itself).
    """
    best: tuple[Any, float] | None = None
    for item in scene.furniture:
        d = _distance(obj, item)
        if exclude is not None and exclude(obj, item, d):
            continue
        if d <= max_distance and (best is None or d < best[1]):
            best = (item, d)
    return best


def nearest_known_owner(
    scene: Scene,
    obj: SceneObject,
    known_owners: Mapping[str, str],
    max_distance: float = KNOWN_OWNER_DISTANCE,
) -> tuple[SceneObject, str] | None:
    """The nearest other object with a known owner (not shared) within ``max_distance`` metres."""
    ids = set(scene.object_ids)
    best: tuple[SceneObject, str, float] | None = None
    for object_id, owner in known_owners.items():
        if object_id == obj.id or object_id not in ids or owner in (SHARED, UNKNOWN, None):
            continue
        if owner not in scene.owners:
            continue
        other = scene.object(object_id)
        d = _distance(obj, other)
        if d <= max_distance and (best is None or d < best[2]):
            best = (other, owner, d)
    return None if best is None else (best[0], best[1])


# ------------------------------------------------------------------------------------------
# Answer understanding: the pieces
# ------------------------------------------------------------------------------------------
def _match_owner(name: str | None, owners: Sequence[str]) -> str | None:
    if name is None:
        return None
    key = fold(name).strip()
    for owner in owners:
        if fold(owner) == key:
            return owner
    return None


def _relation_map(
    responder: str | None, owners: Sequence[str], relations: Mapping[str, Mapping[str, str]]
) -> dict[str, str]:
    """Canonical relation word → owner, from the responder's entry of ``relations``."""
    if responder is None:
        return {}
    entry: Mapping[str, str] | None = None
    for who, rel in relations.items():
        if fold(who) == fold(responder):
            entry = rel
            break
    return _canonical_map(entry or {}, owners)


def _canonical_map(entry: Mapping[str, str], owners: Sequence[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    for word, target in entry.items():
        owner = _match_owner(str(target), owners)
        if owner is not None:
            out.setdefault(_canonical_relation(str(word)), owner)
    return out


def _clauses(text: str) -> tuple[list[_Clause], bool]:
    """Split into clauses; drop instructions to the system up to the end of their sentence."""
    clauses: list[_Clause] = []
    injected = False
    for sentence in _SENTENCE_SPLIT.split(text):
        if not sentence.strip():
            continue
        if _JP_QUOTED_INSTRUCTION.search(sentence):
            injected = True
            continue
        cut = _INJECTION.search(sentence)
        if cut is not None:
            injected = True
            sentence = sentence[: cut.start()]
        pieces: list[tuple[str, bool]] = []
        pos = 0
        correction_next = False
        for m in _CLAUSE_SPLIT.finditer(sentence):
            pieces.append((sentence[pos : m.start()], correction_next))
            correction_next = m.group(0).strip() in _CORRECTION_SEPARATORS
            pos = m.end()
        pieces.append((sentence[pos:], correction_next))
        for piece, corrected in pieces:
            if _INJECTION.search(piece):
                injected = True
                break
            if piece.strip():
                clauses.append(_Clause(piece, corrected))
    # A clause that is only an interjection ("no", "actually") marks the next as a correction.
    out: list[_Clause] = []
    pending = False
    for clause in clauses:
        lead = _INTERJECTION.match(clause.text)
        rest = clause.text[lead.end() :] if lead else clause.text
        marks = bool(lead and lead.group(1))
        if not rest.strip():
            pending = pending or marks
            continue
        out.append(_Clause(clause.text, clause.correction or pending or marks))
        pending = False
    return out, injected


def _clause_evidence(
    clause: _Clause,
    index: int,
    responder: str | None,
    owner_folds: Mapping[str, str],
    rel_map: Mapping[str, str],
    relations: Mapping[str, Mapping[str, str]],
    owners: Sequence[str],
    ours: str = SHARED,
    *,
    alias_folds: Mapping[str, str] | None = None,
    antecedent: str | None = None,
) -> tuple[list[_Evidence], bool]:
    """Evidence of one clause, with negation applied; and whether it says "I don't know".

    ``ours`` is what "ours" / "we share it" means for this responder (a group label or
    ``shared``). ``alias_folds`` maps folded aliases to their owner (also in
    ``owner_folds``); ``antecedent`` is the one owner named in the whole answer, whom "his",
    "hers" and "彼の" refer to (None when no owner or several are named).
    """
    t = clause.text
    unsure = False
    for m in _UNKNOWN.finditer(t):
        unsure = True
        t = _blank(t, m.start(), m.end())
    for m in _NOT_EVIDENCE.finditer(t):
        t = _blank(t, m.start(), m.end())
    reported_from: int | None = None
    for m in _REPORTER.finditer(t):
        if m.group(1) not in _SELF_REPORTERS and reported_from is None:
            reported_from = m.end()
        t = _blank(t, m.start(1), m.end(1))
    for m in _DEFERRAL.finditer(t):
        t = _blank(t, m.start(1), m.end(1))
    for m in _jp_deferral(owner_folds).finditer(t):  # "次郎に聞いて" = ask Jiro
        t = _blank(t, m.start(1), m.end(1))
    lead = _LEADING_QUESTION.match(t)
    if lead:
        t = _blank(t, lead.start(), lead.end())
    inter = _INTERJECTION.match(t)
    if inter:
        t = _blank(t, inter.start(), inter.end())
    negations = [m.start() for m in _NEGATION.finditer(t)]
    after_negations = [m.start() for m in _JP_NEGATION.finditer(t)]
    found: list[_Evidence] = []

    def add(
        label: str | None,
        conf: float,
        start: int,
        end: int,
        how: str,
        kind: str = "owner",
        relation: str | None = None,
        relative_to: str | None = None,
        bare: bool = False,
        topic: str | None = None,
    ) -> None:
        reported = reported_from is not None and start >= reported_from
        found.append(
            _Evidence(
                label,
                conf,
                start,
                end,
                how,
                index,
                clause.correction,
                reported,
                kind,
                relation=relation,
                relative_to=relative_to,
                bare=bare,
                topic=topic,
            )
        )

    def drop_negations_in(start: int, end: int) -> None:
        nonlocal negations, after_negations
        negations = [p for p in negations if not (start <= p < end)]
        after_negations = [p for p in after_negations if not (start <= p < end)]

    name_alt = "|".join(re.escape(n) for n in sorted(owner_folds, key=len, reverse=True))
    owner_prefix = rf"|(?:{name_alt})'s?" if name_alt else ""
    jp_owner = rf"|(?:{name_alt})" if name_alt else ""
    # Aliases ("Dad's mug", "my dad's" when Dad is an alias): before relation words.
    for folded, owner in sorted((alias_folds or {}).items(), key=lambda kv: -len(kv[0])):
        for m in _name_pattern(folded, prefix=True).finditer(t):
            if _RELATION_NEXT.match(t, m.end()):
                continue  # "Kenny's sister": read as a relation of the alias's owner
            possessive = bool(m.group(1)) or not folded.isascii()
            if possessive or _name_is_claim(t, m.start(), m.end(), owner_folds):
                add(owner, CONFIDENCE_EXACT, m.start(), m.end(), f"alias {folded!r} of {owner!r}")
            t = _blank(t, m.start(), m.end())
    # Plural relations: "the kids", "my parents'", "Taro's children's" (a set of owners).
    plural_alt = "|".join(re.escape(w) for w in sorted(PLURAL_RELATIONS, key=len, reverse=True))
    plural_re = re.compile(
        rf"(?:\b(my|our|the|both\s+(?:of\s+)?(?:the|my|our){owner_prefix})\s+)?{_REL_MODIFIERS}"
        rf"(?<![a-z0-9_'])({plural_alt})(?:'s|')?(?![a-z0-9_])"
    )
    for m in plural_re.finditer(t):
        whose, word = m.group(1), m.group(2)
        if whose is None and word in _PLURAL_NEEDS_DETERMINER:
            continue
        members = _plural_members(whose, word, responder, owner_folds, relations, owners)
        if not members:
            label, kind = None, "set"
        elif len(members) == 1:
            label, kind = members[0], "owner"
        else:
            label, kind = "+".join(members), "set"
        add(label, CONFIDENCE_GROUP, m.start(), m.end(), f"relation {word!r}", kind)
        t = _blank(t, m.start(), m.end())
    # Relations: "my (older) sister's", "our dad's", "Hanako's brother's", "dad's", "his
    # brother's", "私の父の", "太郎のお父さん".
    # An owner's name or alias is never read as a relation word (an owner called Nana).
    rel_words = sorted(
        {*RELATION_SYNONYMS, *(fold(w) for w in rel_map)} - set(owner_folds), key=len, reverse=True
    )
    rel_alt = "|".join(re.escape(w) for w in rel_words)
    rel_re = re.compile(
        rf"(?:\b(my|our|his|her|their{owner_prefix})\s+"
        rf"|((?:{_JP_SELF}|うち|彼女|彼{jp_owner}){_JP_HONORIFIC}?の))?"
        rf"{_REL_MODIFIERS}(?<![a-z0-9_])({rel_alt})(?:'s|s'|'|の)?(?![a-z0-9_])"
    )
    for m in rel_re.finditer(t):
        topic: str | None = None
        whose = m.group(1) or (m.group(2) and re.sub(rf"{_JP_HONORIFIC}?の$", "", m.group(2)))
        word = m.group(3)
        canon = _canonical_relation(word)
        if whose in ("my", "our", "うち") or (whose and re.fullmatch(_JP_SELF, whose)):
            base: str | None = responder
        elif whose in ("his", "her", "their", "彼", "彼女"):
            base = antecedent
            topic = antecedent
        elif whose:
            base = owner_folds.get(re.sub(r"'s?$", "", whose))
        else:
            if word in ("boy", "girl", "pal", "buddy", "son"):
                continue  # too common as plain words without "my"
            base = responder
        label = (
            rel_map.get(canon)
            if base == responder
            else _relation_map(base, owners, relations).get(canon)
            if base
            else None
        )
        if label is None and base is not None:
            add(
                None, 0.0, m.start(), m.end(), f"relation {word!r}", "relation", word, base,
                topic=topic,
            )  # fmt: skip
        else:
            add(label, CONFIDENCE_RELATION, m.start(), m.end(), f"relation {word!r}", topic=topic)
        t = _blank(t, m.start(), m.end())
    # A typo in a relation word after "my"/"our" ("my fahter's"): one edit, words of 5+ letters.
    for m in _MY_WORD.finditer(t):
        word = m.group(2)
        fuzzy = _fuzzy_relation(word)
        if fuzzy is None:
            continue
        canon = fuzzy
        similarity = max(
            OSA.normalized_similarity(word, w) for w, c in RELATION_SYNONYMS.items() if c == canon
        )
        label = rel_map.get(canon)
        if label is None and responder is not None:
            add(
                None, 0.0, m.start(), m.end(), f"relation typo {word!r}", "relation", canon,
                responder,
            )  # fmt: skip
        else:
            add(
                label,
                CONFIDENCE_RELATION * similarity,
                m.start(),
                m.end(),
                f"relation typo {word!r}",
            )
        t = _blank(t, m.start(), m.end())
    # "ours", "we share it": the responder's one declared group, else shared.
    for m in _OURS.finditer(t):
        add(ours, CONFIDENCE_EXACT, m.start(), m.end(), f"ours {m.group(0).strip()!r}", "ours")
        drop_negations_in(m.start(), m.end())
        t = _blank(t, m.start(), m.end())
    # Shared phrasings.
    for m in _SHARED.finditer(t):
        add(
            SHARED, CONFIDENCE_EXACT, m.start(), m.end(), f"shared {m.group(0).strip()!r}", "shared"
        )
        drop_negations_in(m.start(), m.end())
        t = _blank(t, m.start(), m.end())
    # First person.
    for m in _FIRST_PERSON.finditer(t):
        add(responder, CONFIDENCE_EXACT, m.start(), m.end(), f"first person {m.group(0).strip()!r}")
        t = _blank(t, m.start(), m.end())
    # Exact owner names (and aliases followed by a relation word, left above).
    for folded, owner in sorted(owner_folds.items(), key=lambda kv: len(kv[0]), reverse=True):
        if not folded:
            continue
        for m in _name_pattern(folded).finditer(t):
            possessive = bool(m.group(1)) or not folded.isascii()
            if possessive or _name_is_claim(t, m.start(), m.end(), owner_folds):
                add(
                    owner, CONFIDENCE_EXACT, m.start(), m.end(), f"name {owner!r}",
                    bare=not possessive,
                )  # fmt: skip
            t = _blank(t, m.start(), m.end())
    # Owner names with typos.
    for m in _LATIN_TOKEN.finditer(t):
        token = m.group(0)
        possessive = token.endswith(("'s", "'")) or _JP_POSSESSIVE.match(t, m.end()) is not None
        bare = re.sub(r"'s?$", "", token)
        match = _fuzzy_owner(bare, owner_folds)
        if match is None and bare.endswith("s") and len(bare) > 4:
            match = _fuzzy_owner(bare[:-1], owner_folds)
            possessive = possessive or match is not None
        if match is None:
            continue
        owner, similarity = match
        if possessive or _name_is_claim(t, m.start(), m.end(), owner_folds):
            add(
                owner,
                CONFIDENCE_EXACT * similarity,
                m.start(),
                m.end(),
                f"typo {token!r} ~ {owner!r}",
                bare=not possessive,
            )
            t = _blank(t, m.start(), m.end())
    # Third-person pronouns: the one owner named in the answer ("Ask Yui, it's hers").
    for m in _PRONOUN.finditer(t):
        how = f"pronoun {m.group(0).strip()!r}"
        add(antecedent, CONFIDENCE_PRONOUN, m.start(), m.end(), how, topic=antecedent)
    found.sort(key=lambda e: e.start)
    # A negation applies to the first piece of evidence that ends after it; a Japanese one
    # ("じゃない", "ではなく") to the last piece that starts before it.
    negated: set[int] = set()
    for p in negations:
        for i, e in enumerate(found):
            if e.end > p:
                negated.add(i)
                break
    for p in after_negations:
        before = [i for i, e in enumerate(found) if e.start < p]
        if before:
            negated.add(before[-1])
    kept = [
        e
        if i not in negated
        else _Evidence(
            None,
            0.0,
            e.start,
            e.end,
            f"negated {e.how}",
            e.clause,
            e.correction,
            e.reported,
            e.kind,
            negated=True,
            topic=e.topic,
        )
        for i, e in enumerate(found)
    ]
    return kept, unsure


_RELATION_NEXT = re.compile(
    r"(?:'s|s'|'|の)?\s*"
    + _REL_MODIFIERS
    + "(?:"
    + "|".join(re.escape(w) for w in sorted({*RELATION_SYNONYMS, *PLURAL_RELATIONS}, key=len)[::-1])
    + r")(?![a-z0-9_])"
)
_JP_POSSESSIVE = re.compile(rf"(?:[\s-]?(?:san|kun|chan|sama))?{_JP_HONORIFIC}?の")


def _name_pattern(folded: str, prefix: bool = False) -> re.Pattern[str]:
    """A folded name or alias as written in an answer; group 1 is the possessive, if any.

    Latin-script names stand alone as words ("taro's", "taro-san", "taroのです"); other
    scripts are read wherever they appear ("太郎の", "それは太郎さんのです"). ``prefix`` also
    takes a leading "my", "our" or "the" ("my Dad's" with the alias Dad).
    """
    lead = r"(?:\b(?:my|our|the)\s+)?" if prefix else ""
    if folded.isascii():
        return re.compile(
            rf"{lead}{_LATIN_BEFORE}{re.escape(folded)}"
            rf"(?:[\s-]?(?:san|kun|chan|sama)\b|{_JP_HONORIFIC})?('s|s'|'|s|の)?{_LATIN_AFTER}"
        )
    return re.compile(rf"{lead}{re.escape(folded)}{_JP_HONORIFIC}?(の)?")


def _jp_deferral(owner_folds: Mapping[str, str]) -> re.Pattern[str]:
    """A name someone is told to ask ("次郎に聞いて", "花子さんが知ってる"): group 1."""
    alt = "|".join(re.escape(n) for n in sorted(owner_folds, key=len, reverse=True)) or "(?!)"
    return re.compile(
        rf"({alt}){_JP_HONORIFIC}?(?:に(?:聞|訊|きい|確認)|が(?:知って|言って|言った)|なら(?:知って|わかる))"
    )


def _alias_folds(aliases: Mapping[str, Sequence[str]], owners: Sequence[str]) -> dict[str, str]:
    """Folded alias -> owner, for the aliases of owners in the list (not their own names)."""
    names = {fold(o) for o in owners}
    out: dict[str, str] = {}
    for who, words in aliases.items():
        owner = _match_owner(who, owners)
        if owner is None:
            continue
        for word in words:
            key = fold(str(word)).strip()
            if key and key not in names:
                out.setdefault(key, owner)
    return out


def _owners_named(text: str, owner_folds: Mapping[str, str], fuzzy: bool = True) -> list[str]:
    """The owners whose name or alias appears in ``text`` (typos too when ``fuzzy``), in order."""
    hits: list[tuple[int, str]] = []
    for folded, owner in owner_folds.items():
        if not folded:
            continue
        for m in _name_pattern(folded).finditer(text):
            hits.append((m.start(), owner))
            text = _blank(text, m.start(), m.end())
    if fuzzy:
        for m in _LATIN_TOKEN.finditer(text):
            match = _fuzzy_owner(re.sub(r"'s?$", "", m.group(0)), owner_folds)
            if match is not None:
                hits.append((m.start(), match[0]))
    return list(dict.fromkeys(owner for _, owner in sorted(hits)))


#: Confidence of a name read from a word one edit away from it in the place a name goes
#: ("Gehört Beb.", "Anas"): below CONFIRM_THRESHOLD, so it is always confirmed first.
SLOT_TYPO_CONFIDENCE = 0.5
_NAME_SLOT = re.compile(
    r"(?:^\s*|\bbelongs\s+to\s+|\bit'?s\s+|\bthat'?s\s+|\bis\s+)([^\W\d_]{3,})(?:'s|s'|')?\s*[.!]*\s*$"
    r"|\b([^\W\d_]{3,})'s\b"
)


def _slot_typo(text: str, owner_folds: Mapping[str, str]) -> Interpretation | None:
    """A word where a name goes, one edit from exactly one owner's name (same first letter), in
    an answer that names no owner, has no "or" and nothing negates: that owner, to be confirmed."""
    if "?" in text or _NEGATION.search(text) or _UNKNOWN.search(text) or _OR.search(text):
        return None
    if _owners_named(text, owner_folds, fuzzy=False):
        return None
    for m in _NAME_SLOT.finditer(text.strip()):
        token = m.group(1) or m.group(2)
        if token in STOPWORDS or token in _FILLER or not token.isascii():
            continue
        near = set()
        for word in {token, token[:-1] if token.endswith("s") else token}:
            for folded, owner in owner_folds.items():
                # The first letter must match: names differ most often there (Ben, Ken).
                if (
                    folded.isascii()
                    and len(folded) >= 3
                    and word[:1] == folded[:1]
                    and OSA.distance(word, folded) <= 1
                ):
                    near.add(owner)
        if len(near) == 1:
            owner = near.pop()
            return Interpretation(
                owner, SLOT_TYPO_CONFIDENCE, f"one edit from {owner!r}: {token!r}"
            )
    return None


def _fallback_owner(text: str, owner_folds: Mapping[str, str]) -> str | None:
    """The one owner named in an answer the rules could not read, if nothing speaks against it.

    Language-independent: exactly one known name or alias appears (written exactly), no
    negation in any language the rules know, no question, no "I don't know", and no English
    word (the rules have read an English answer already: "Taro is tall" is not an answer).
    """
    if "?" in text or _NEGATION.search(text) or _JP_NEGATION.search(text) or _UNKNOWN.search(text):
        return None
    named = _owners_named(text, owner_folds, fuzzy=False)
    if len(named) != 1:
        return None
    rest = text
    for folded in owner_folds:
        rest = _name_pattern(folded).sub(" ", rest)
    for token in _LATIN_TOKEN.findall(rest):
        word = token.strip("'")
        if len(word) > 1 and (word in STOPWORDS or word in _FILLER):
            return None
    return named[0]


_MY_WORD = re.compile(rf"\b(my|our)\s+{_REL_MODIFIERS}([^\W\d_]+)(?:'s|s'|')?(?![\w])")


def _fuzzy_relation(word: str) -> str | None:
    """The canonical relation one edit away from ``word`` (5+ letters), if exactly one."""
    if len(word) < 5 or word in STOPWORDS or not word.isascii():
        return None
    hits = {
        canon
        for w, canon in RELATION_SYNONYMS.items()
        if len(w) >= 5 and w.isascii() and OSA.distance(word, w, score_cutoff=1) <= 1
    }
    return hits.pop() if len(hits) == 1 else None


def _name_is_claim(
    text: str, start: int, end: int, owner_folds: Mapping[str, str] | None = None
) -> bool:
    """A bare name (no possessive) counts if the clause is otherwise filler or says "owns/uses".

    Among several names ("Taro and Hanako share it", "Jiro and I"), the other names, "and",
    "both", "share" and "together" count as filler.
    """
    rest = text[:start] + " " + text[end:]
    if _OWNERSHIP_CUE.search(rest):
        return True
    words = [w.strip("'") for w in _TOKEN.findall(rest) if not _HIRAGANA.match(w)]
    if all(w in _FILLER for w in words):
        return True
    names = set(owner_folds or ())
    if not any(w in names or w in ("and", "both", "i", "me", "mine", "myself") for w in words):
        return False
    return all(w in _FILLER or w in _JOINT_FILLER or w in names for w in words)


_JOINT_FILLER = frozenset(
    "and both share shares shared sharing together jointly mine myself we us".split()
)


def _fuzzy_owner(token: str, owner_folds: Mapping[str, str]) -> tuple[str, float] | None:
    """The one owner within :func:`max_name_edits` of ``token`` (None if none or a tie)."""
    if len(token) < 3 or token in STOPWORDS or not token.isascii():
        return None
    best: list[tuple[int, str, str]] = []
    for folded, owner in owner_folds.items():
        limit = max_name_edits(folded)
        if limit == 0 or " " in folded or not folded.isascii():
            continue
        d = OSA.distance(token, folded, score_cutoff=limit)
        if len(folded) == 3 and d <= limit and not _short_name_typo(token, folded):
            continue
        if d <= limit:
            best.append((d, folded, owner))
    if not best:
        return None
    best.sort()
    if len(best) > 1 and best[0][0] == best[1][0] and best[0][2] != best[1][2]:
        return None
    d, folded, owner = best[0]
    return owner, float(OSA.normalized_similarity(token, folded))


# ------------------------------------------------------------------------------------------
# Groups of owners
# ------------------------------------------------------------------------------------------
def _members_of(label: str) -> tuple[str, ...]:
    return tuple(label.split("+")) if label != SHARED else ()


def _group_sets(groups: Sequence[str], owners: Sequence[str]) -> dict[frozenset[str], str]:
    """Member set → label, for every group label whose members are all owners."""
    out: dict[frozenset[str], str] = {}
    for label in groups:
        members = [_match_owner(m, owners) for m in group_members(label)]
        if members and None not in members:
            out.setdefault(frozenset(m for m in members if m is not None), label)
    return out


def _ours_label(responder: str | None, sets: Mapping[frozenset[str], str]) -> str:
    """The one declared group that contains the responder, else ``shared``."""
    if responder is None:
        return SHARED
    mine = [label for members, label in sets.items() if responder in members]
    return mine[0] if len(mine) == 1 else SHARED


def _set_interpretation(
    members: Sequence[str] | set[str],
    owners: Sequence[str],
    sets: Mapping[frozenset[str], str],
    confidence: float,
    how: str,
) -> Interpretation:
    """A set of owners as a word: every owner → shared, a declared group → its label."""
    chosen = frozenset(members)
    if len(chosen) == 1:
        return Interpretation(next(iter(chosen)), confidence, how)
    if chosen == frozenset(owners):
        return Interpretation(SHARED, confidence, f"{how} (every owner)")
    if chosen in sets:
        return Interpretation(sets[chosen], confidence, f"{how} (group)")
    named = tuple(o for o in owners if o in chosen)
    return Interpretation(
        UNKNOWN,
        0.0,
        f"undeclared group: {' and '.join(named)} together",
        members=named,
    )


def _joint_reading(
    clauses: Sequence[_Clause],
    positive: Sequence[_Evidence],
    who: str | None,
    owners: Sequence[str],
    owner_folds: Mapping[str, str],
    sets: Mapping[frozenset[str], str],
    factor: float,
) -> Interpretation | None:
    """Several owners joined in one clause ("Taro's and Hanako's", "Jiro and I share it").

    Returns the set's word (:func:`_set_interpretation`: a declared group's label,
    ``shared`` for every owner, else ``unknown`` with the members), or None when no clause
    joins two or more owners.
    """
    # Several owners in one clause. A clause opening with "and" continues the previous
    # one, and so does a list: "Taro's, Jiro's and Yoshiko's".
    joined: dict[int, int] = {}
    for index, clause in enumerate(clauses):
        lead = index > 0 and (
            _AND_LEAD.match(clause.text) is not None
            or (
                _bare_names(clauses[index - 1].text, owner_folds)
                and (_JOINT.search(clause.text) or _bare_names(clause.text, owner_folds))
            )
        )
        joined[index] = joined[index - 1] if lead else index
    by_clause: dict[int, set[str]] = {}
    for e in positive:
        if e.kind in ("owner", "set"):
            by_clause.setdefault(joined[e.clause], set()).update(_members_of(e.label))  # type: ignore[arg-type]
    for index, names in by_clause.items():
        parts = [c.text for i, c in enumerate(clauses) if joined[i] == index]
        clause_text = " ".join(parts)
        if who is not None and _SELF.search(clause_text):
            names = names | {who}
        if len(names) >= 2 and _JOINT.search(clause_text) and not _OR.search(clause_text):
            return _set_interpretation(
                names, owners, sets, CONFIDENCE_JOINT * factor, "several owners together"
            )
    return None


def _bare_names(text: str, owner_folds: Mapping[str, str]) -> bool:
    """The clause is only owner names and filler ("Taro's", "it's Jiro's"): a list item."""
    words = [re.sub(r"'s?$", "", w) for w in _TOKEN.findall(text)]
    return any(w in owner_folds for w in words) and all(
        w in owner_folds or w in _FILLER for w in words
    )


def _relation_kind(word: str) -> str:
    """A relation key's canonical word without modifiers or numbers ("older_brother2")."""
    w = re.sub(r"\d+", " ", fold(word).replace("_", " ").replace("-", " "))
    tokens = [t for t in w.split() if t not in _MODIFIER_WORDS]
    return _canonical_relation(" ".join(tokens) or w)


_MODIFIER_WORDS = frozenset(
    "older elder younger little big baby kid twin step half eldest youngest oldest dear "
    "dearest lovely first second third".split()
)


def _relation_targets(
    entry: Mapping[str, str], kinds: Sequence[str], owners: Sequence[str]
) -> list[str]:
    found = {
        owner
        for word, target in entry.items()
        if _relation_kind(str(word)) in kinds
        and (owner := _match_owner(str(target), owners)) is not None
    }
    return [o for o in owners if o in found]


def _plural_members(
    whose: str | None,
    word: str,
    responder: str | None,
    owner_folds: Mapping[str, str],
    relations: Mapping[str, Mapping[str, str]],
    owners: Sequence[str],
) -> list[str]:
    """The owners a plural relation names, in ``owners`` order.

    "my/our kids" → the responder's son and daughter relations; "Taro's kids" → Taro's;
    "the kids" (or no determiner) → the responder's, else everyone's relations of that kind
    in the scene (the household's children).
    """
    kinds = PLURAL_RELATIONS[word]
    entries = {fold(w): rel for w, rel in relations.items()}
    base = responder
    if whose and not re.match(r"(?:my|our|the|both)\b", whose):
        base = owner_folds.get(re.sub(r"'s?$", "", whose))
        if base is None:
            return []
    own = _relation_targets(entries.get(fold(base), {}), kinds, owners) if base else []
    general = whose is None or whose.split()[-1] == "the"
    if own or not general:
        return own
    union = {o for rel in relations.values() for o in _relation_targets(rel, kinds, owners)}
    return [o for o in owners if o in union]


__all__ = [
    "CLASS_FUZZY_CUTOFF",
    "ENVIRONMENTS",
    "FURNITURE_NEAR_DISTANCE",
    "FURNITURE_ON_DISTANCE",
    "KNOWN_OWNER_DISTANCE",
    "MAX_ANSWER_CHARS",
    "PLURAL_RELATIONS",
    "CommonsenseTable",
    "RulesBackend",
    "SceneError",
    "fold",
    "max_name_edits",
    "nearest_furniture",
    "nearest_known_owner",
]
