"""Resolving an instruction ("bring me my red cup") to an object, with what the robot believes.

:func:`resolve_instruction` reads three things from the instruction:

* **whose** — "my X" is the speaker's, "Taro's X" Taro's (typos within the name tolerance of
  the rules backend), a relation word with a possessive — "my father's X", "dad's X", "the
  mom's X", "私の父の", "お父さんの" — whoever ``relations[speaker]["father"]`` names (any
  relation word of the rules backend, with or without "my"), "Hanako's brother's X" whoever
  ``relations["hanako"]["brother"]`` names, "the shared X" / "our X" / "the family's X"
  shared; nothing said → any owner. A possessive that names nobody (no speaker, no such
  relation, two owners who are no group) is never dropped: :attr:`Reference.owner_unresolved`
  says it and the robot asks whose is meant;
* **what** — a class of the scene by its name, plural ("cups"), the commonsense table's
  synonyms ("rucksack" → Backpack) or a few general words (:data:`CLASS_WORDS`: "mug" → Cup
  when the scene has no Mug class, "bag" → Backpack or Handbag);
* **which** — colour words ("my red cup"), and an area or furniture name ("the cup in the
  bedroom", "the book by the sofa").

Each object n gets a score P(owner matches) × class match × colour match × place match, where
P(owner matches) is the learner's ownership probability of the named owner (1 when nobody is
named) — with groups of owners (docs/groups.md), the sum of the probabilities of every answer
word that includes the owner: "my book" may be a book the speaker owns with someone else,
"Taro's X" likewise counts the groups Taro is in, "our X" counts the groups that contain the
speaker (shared when there are none), "Taro and Hanako's X" counts that group only —, class
and place match are 1 or 0 (or 1 for every object when the instruction names
no class / no place), and colour match is 1 for the named colour, :data:`COLOR_MISMATCH` for
another colour and :data:`COLOR_UNKNOWN` for an object of unknown colour. The scores are
normalised over the objects. When the best probability is below the threshold (default
:data:`DEFAULT_THRESHOLD`) no object is chosen and a clarification question naming the
leading candidates is returned instead; :func:`clarify` reads the answer to it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from actowl.language.rules import _JP_HONORIFIC, _JP_SELF, indefinite, is_plural, plain_place
from actowl.scenes.scene import COLORS, SHARED, Scene, SceneObject, owner_named

#: Best probability below which the robot asks which object is meant.
DEFAULT_THRESHOLD = 0.9
#: Colour factor for an object of another colour than the one named.
COLOR_MISMATCH = 0.02
#: Colour factor for an object whose colour is not known.
COLOR_UNKNOWN = 0.3
#: Candidates below this probability are not listed as alternatives.
MIN_ALTERNATIVE = 1e-4
#: At most this many alternatives are listed, and this many objects named in a clarification.
MAX_ALTERNATIVES = 4
MAX_CLARIFY_OPTIONS = 3
#: Furniture within this distance (metres) can name an object's place ("by the sofa").
FURNITURE_DISTANCE = 1.5

#: General words for classes, used when the scene has no class of that name. Each word maps
#: to class names; a scene class matches when its name (or its commonsense entry) is one.
CLASS_WORDS: dict[str, tuple[str, ...]] = {
    "mug": ("cup",),
    "teacup": ("cup",),
    "glass": ("cup", "bottle"),
    "bag": ("backpack", "handbag", "bag", "suitcase", "tote bag", "shoulder bag"),
    "purse": ("handbag",),
    "rucksack": ("backpack",),
    "computer": ("laptop",),
    "notebook": ("laptop", "book"),
    "specs": ("glasses",),
    "spectacles": ("glasses",),
    "phone": ("cell phone", "mobile phone", "smartphone", "phone"),
    "mobile": ("cell phone", "mobile phone", "smartphone"),
    "toy": ("ball", "teddy bear", "toy"),
    "flask": ("bottle",),
    "tablet": ("tablet", "ipad"),
}
_SHARED_WORDS = re.compile(
    r"\b(?:shared|common|communal|our|ours|everyone's|everybody's|family's|household's|"
    r"the\s+family|public)\b"
)
#: Words of instructions that name no object.
_COMMAND_WORDS = frozenset(
    "bring fetch get give take put find show hand pass carry move grab pick need want where "
    "wheres water clean tidy locate look search return keep leave place let bringing please "
    "could would can will you the one ones stuff".split()
)
#: An owner named in an instruction must own the best candidate with at least this
#: probability; otherwise the robot says it knows no such object ("Jiro's laptop").
MIN_OWNER_MATCH = 0.5
_ORDINALS = {
    "first": 0, "former": 0, "1st": 0,
    "second": 1, "latter": 1, "2nd": 1,
    "third": 2, "3rd": 2,
}  # fmt: skip


@dataclass(frozen=True)
class Candidate:
    """An object and the probability that it is the one meant.

    ``probability`` is the object's share among the candidates (the scores normalised over
    them); ``owner_probability`` the learner's probability that the object belongs to the
    owner the instruction names (None when it names nobody).
    """

    object_id: str
    probability: float
    owner_probability: float | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "object": self.object_id,
            "probability": round(self.probability, 6),
            "owner_probability": _round(self.owner_probability),
        }


def _round(p: float | None) -> float | None:
    return None if p is None else round(p, 6)


@dataclass(frozen=True)
class Reference:
    """What an instruction says about the object it means.

    Attributes
    ----------
    owner : str or None
        An owner's name, ``shared``, or None when the instruction names nobody.
    owner_unresolved : str or None
        A possessive that could not be resolved, as said: "my uncle's" without such a
        relation, "dad's" or "my" without a speaker, "taro and jiro's" who are no group.
    classes : tuple of str
        Scene classes the instruction's nouns match (empty: it names none).
    class_words : tuple of str
        The words that matched.
    colors : tuple of str
    places : tuple of str
        Area names and furniture names the instruction mentions.
    unknown_words : tuple of str
        When no class matched: the words that might name an object the scene does not have.
    owner_words : tuple of str
        The answer words whose probabilities make P(owner matches): the owner and every group
        that includes them; for "our X" the speaker's groups; empty means ``(owner,)``.
    owner_unresolved_why : str or None
        Why :attr:`owner_unresolved` names nobody, as the robot says it ("I don't know who
        your uncle is.", "I don't know who is speaking.").
    """

    owner: str | None = None
    owner_unresolved: str | None = None
    classes: tuple[str, ...] = ()
    class_words: tuple[str, ...] = ()
    colors: tuple[str, ...] = ()
    places: tuple[str, ...] = ()
    unknown_words: tuple[str, ...] = ()
    owner_words: tuple[str, ...] = ()
    owner_unresolved_why: str | None = None

    def matches(self, probabilities: Mapping[str, float]) -> float:
        """P(owner matches): the summed probability of :attr:`owner_words` (1 if no owner)."""
        if self.owner is None:
            return 1.0
        words = self.owner_words or (self.owner,)
        return float(sum(probabilities.get(w, 0.0) for w in dict.fromkeys(words)))


def words_including(scene: Scene, owner: str) -> tuple[str, ...]:
    """``owner`` and every group label of the scene whose members include them."""
    groups = [g for g in scene.group_labels if owner in scene.members(g)]
    return (owner, *groups)


@dataclass(frozen=True)
class Resolution:
    """The answer of :func:`resolve_instruction`.

    Attributes
    ----------
    object : str or None
        The object meant, or None when a clarification is needed (or nothing matches).
    probability : float
        The best candidate's share among the candidates, whether it is chosen or not: the
        probability of ``object`` when it is set, else of the first of ``alternatives``; 0.0
        when there is no candidate (``alternatives`` empty).
    alternatives : tuple of Candidate
        The other candidates, most probable first (all candidates when ``object`` is None).
    clarification : str or None
        The question to ask instead of acting, or None.
    reference : Reference
        How the instruction was read.
    options : tuple of str
        The objects named in the clarification, in the order named (for "the first one").
    text : str
        The instruction (with any clarification answers appended).
    """

    object: str | None
    probability: float
    alternatives: tuple[Candidate, ...]
    clarification: str | None
    reference: Reference = field(default_factory=Reference)
    options: tuple[str, ...] = ()
    text: str = ""
    owner_probability: float | None = None

    def to_json(self) -> dict[str, Any]:
        """{object, probability, alternatives, clarification}, ``owner_probability`` (the
        learner's probability that ``object`` is the named owner's; None when the instruction
        names nobody or no object is chosen) and ``owner_unresolved`` (the possessive that
        named nobody, as said; None when the owner was resolved or none was named)."""
        return {
            "object": self.object,
            "probability": round(self.probability, 6),
            "alternatives": [c.to_json() for c in self.alternatives],
            "clarification": self.clarification,
            "owner_probability": _round(self.owner_probability),
            "owner_unresolved": self.reference.owner_unresolved,
        }


# ------------------------------------------------------------------------------------------
# Reading the instruction
# ------------------------------------------------------------------------------------------
def _fold(text: str) -> str:
    from actowl.language.rules import fold

    return fold(text)


def _words(text: str) -> str:
    folded = _fold(text).replace("_", " ").replace("-", " ")
    return " ".join(re.sub(r"[^\w' ]+", " ", folded).split())


@lru_cache(maxsize=1)
def _table() -> Any:
    """The rules backend's bundled commonsense table (synonyms and class phrases)."""
    from actowl.language.rules import bundled_table

    return bundled_table()


def _plurals(word: str) -> list[str]:
    head, _, last = word.rpartition(" ")
    prefix = f"{head} " if head else ""
    forms = [last + "s", last + "es"]
    if last.endswith("y") and len(last) > 2:
        forms.append(last[:-1] + "ies")
    if last.endswith("f"):
        forms.append(last[:-1] + "ves")
    if last.endswith("fe"):
        forms.append(last[:-2] + "ves")
    return [prefix + f for f in forms]


def class_terms(scene: Scene) -> dict[str, tuple[str, ...]]:
    """Phrase → scene classes it names: names and plurals first, then synonyms.

    A phrase that is a scene class's own name (or its plural) names only that class; the
    commonsense table's synonyms and :data:`CLASS_WORDS` count only for phrases no class is
    called. Worked out once per set of classes (every instruction to a scene reads them).
    """
    return dict(_class_terms(tuple(scene.classes)))


@lru_cache(maxsize=64)
def _class_terms(classes: tuple[str, ...]) -> dict[str, tuple[str, ...]]:
    table = _table()
    direct: dict[str, set[str]] = {}
    indirect: dict[str, set[str]] = {}

    def add(into: dict[str, set[str]], phrase: str, cls: str) -> None:
        key = _words(phrase)
        if key:
            into.setdefault(key, set()).add(cls)
            for plural in _plurals(key):
                into.setdefault(plural, set()).add(cls)

    for cls in classes:
        add(direct, cls, cls)
        for part in cls.split("/"):
            add(direct, part, cls)
        match = table.match(cls)
        names = {_words(cls)}
        if match.entry is not None and match.how != "fuzzy":
            entry = table.classes[match.entry]
            names.add(_words(match.entry))
            add(indirect, match.entry, cls)
            add(indirect, str(entry.get("phrase", "")), cls)
            for syn in entry.get("synonyms", ()):
                add(indirect, syn, cls)
        for word, targets in CLASS_WORDS.items():
            if names & {_words(t) for t in targets}:
                add(indirect, word, cls)
    terms = {k: tuple(sorted(v)) for k, v in indirect.items()}
    terms.update({k: tuple(sorted(v)) for k, v in direct.items()})
    return terms


def _find_phrases(text: str, phrases: Sequence[str]) -> tuple[list[str], str]:
    """Phrases found in ``text`` (longest first, no overlaps) and the text with them blanked."""
    found: list[str] = []
    for phrase in sorted(phrases, key=len, reverse=True):
        pattern = re.compile(rf"(?<![\w']){re.escape(phrase)}(?![\w])")
        if pattern.search(text):
            found.append(phrase)
            text = pattern.sub(lambda m: " " * len(m.group(0)), text)
    return found, text


def _alias_owners(scene: Scene) -> dict[str, str]:
    """Each alias of the scene (as instruction words: "dad", "太郎") -> its owner."""
    return {
        _words(name): owner
        for owner, names in scene.aliases.items()
        for name in names
        if _words(name)
    }


def _match_owner_token(
    token: str, owners: Sequence[str], aliases: Mapping[str, str] | None = None
) -> str | None:
    from rapidfuzz.distance import OSA

    from actowl.language.rules import STOPWORDS, max_name_edits

    key = _fold(token)
    for owner in owners:
        if _fold(owner) == key:
            return owner
    if aliases and key in aliases:
        return aliases[key]
    if key in STOPWORDS:
        return None
    best: tuple[int, str] | None = None
    for owner in owners:
        name = _fold(owner)
        d = OSA.distance(key, name)
        if d <= max_name_edits(name) and (best is None or d < best[0]):
            best = (d, owner)
    return None if best is None else best[1]


def _relation_owner(scene: Scene, speaker: str | None, word: str) -> str | None:
    from actowl.language.rules import RELATION_SYNONYMS

    if speaker is None:
        return None
    canon = RELATION_SYNONYMS.get(_fold(word), _fold(word))
    for who, rel in scene.relations.items():
        if _fold(who) != _fold(speaker):
            continue
        for name, target in rel.items():
            if RELATION_SYNONYMS.get(_fold(name), _fold(name)) == canon:
                return target
    return None


def _is_relation_word(word: str) -> bool:
    from actowl.language.rules import RELATION_SYNONYMS

    return _fold(word) in RELATION_SYNONYMS


#: "my X", "mine", "私のX" (the speaker's).
_FIRST_PERSON = re.compile(rf"\b(?:my|mine)\b|(?:{_JP_SELF})の")
#: Relation words read as plain words unless "my" or a name comes before them ("the boy's").
_RELATION_NEEDS_WHOSE = frozenset({"boy", "girl", "pal", "buddy", "son"})


@lru_cache(maxsize=64)
def _relation_patterns(
    names: frozenset[str], scene_words: frozenset[str]
) -> tuple[re.Pattern[str], re.Pattern[str] | None]:
    """The English and Japanese patterns of a relation word with a possessive.

    English: ``(my|mine|our|the|<name>'s)? <modifiers> <relation>('s|s'|')`` — "my older
    sister's", "dad's", "the mom's", "hanako's brother's". Japanese: ``(私|うち|<name>)の?
    <relation>の`` — "私の父の", "お父さんの", "太郎の兄の". The relation words are the rules
    backend's (:data:`~actowl.language.rules.RELATION_SYNONYMS`) and the scene's own; an
    owner's name or alias is never one ("Dad" declared as Taro's alias is Taro).
    """
    from actowl.language.rules import _REL_MODIFIERS, RELATION_SYNONYMS

    words = {_words(w) for w in (*RELATION_SYNONYMS, *scene_words)} - names - {""}
    words = {w for w in words if " " not in w}
    latin = "|".join(re.escape(w) for w in sorted((w for w in words if w.isascii()), key=len,
                                                  reverse=True))  # fmt: skip
    english = re.compile(
        rf"(?<![\w'])(?:(?:(my|mine|our|the)|([^\W\d_]+)'s?)\s+)?"
        rf"(?P<rel>{_REL_MODIFIERS}({latin})(?:'s|s'|'))(?![\w])"
    )
    kanji = sorted((w for w in words if not w.isascii()), key=len, reverse=True)
    if not kanji:
        return english, None
    who = "|".join(
        [_JP_SELF, "うち", *(re.escape(n) for n in sorted(names, key=len, reverse=True))]
    )
    japanese = re.compile(
        rf"(?:((?:{who}){_JP_HONORIFIC}?)の)?({'|'.join(re.escape(w) for w in kanji)})の"
    )
    return english, japanese


def _relation_reference(
    scene: Scene, speaker: str | None, words: str, aliases: Mapping[str, str]
) -> tuple[str | None, str | None, str | None, str]:
    """A relation word with a possessive in ``words``, resolved through the scene's relations.

    Returns (owner, unresolved phrase, why it is unresolved, words with the phrase blanked);
    (None, None, None, words) when the instruction names nobody through a relation. "my",
    "our", "the" or nothing before the relation word make it the speaker's relation; a name
    before it ("Hanako's brother's") that name's.
    """
    from actowl.language.rules import STOPWORDS

    names = frozenset({_words(o) for o in scene.owners} | set(aliases)) - {""}
    scene_words = frozenset(w for rel in scene.relations.values() for w in rel)
    english, japanese = _relation_patterns(names, scene_words)
    found: tuple[int, int, str | None, str] | None = None  # span, name before, relation
    for m in english.finditer(words):
        det, name, word = m.group(1), m.group(2), m.group(4)
        start = m.start()
        if name is not None and name in STOPWORDS:  # "where's dad's": no name before it
            name, start = None, m.start("rel")
        if name is None and det in (None, "the") and word in _RELATION_NEEDS_WHOSE:
            continue
        found = (start, m.end(), name, word)
        break
    if found is None and japanese is not None:
        jm = japanese.search(words)
        if jm is not None:
            name = jm.group(1)
            if name is not None and re.fullmatch(rf"(?:{_JP_SELF}|うち){_JP_HONORIFIC}?", name):
                name = None
            found = (jm.start(), jm.end(), name, jm.group(2))
    if found is None:
        return None, None, None, words
    start, end, name, word = found
    phrase = words[start:end]
    blanked = words[:start] + " " * (end - start) + words[end:]
    base: str | None
    if name is None:
        if speaker is None or speaker not in scene.owners:
            return None, phrase, "I don't know who is speaking.", blanked
        base, whose = speaker, "your"
    else:
        base = _match_owner_token(re.sub(rf"{_JP_HONORIFIC}$", "", name), scene.owners, aliases)
        whose = f"{(base or name).capitalize()}'s"
    owner = None if base is None else _relation_owner(scene, base, word)
    if owner is None:
        return None, phrase, f"I don't know who {whose} {word} is.", blanked
    return owner, None, None, blanked


def _place_names(scene: Scene) -> dict[str, str]:
    """Phrase → place key (``area:<name>`` or ``furniture:<name>``)."""
    out: dict[str, str] = {}
    for item in scene.furniture:
        out[_words(item.name)] = f"furniture:{item.name}"
    for area in scene.areas:
        out[_words(area.name)] = f"area:{area.name}"
    return out


def parse_instruction(scene: Scene, speaker: str | None, text: str) -> Reference:
    """Read whose, what and which object an instruction means (see the module docstring).

    ``speaker`` is canonicalised as every command does it
    (:func:`~actowl.scenes.scene.owner_named`: any case, an alias); a speaker who is no owner
    of the scene is nobody "my" can refer to.
    """
    if speaker is not None:
        speaker = owner_named(scene, speaker) or speaker
    words = _words(text)
    places_by_phrase = _place_names(scene)
    places, words = _find_phrases(words, list(places_by_phrase))
    terms = class_terms(scene)
    owner: str | None = None
    unresolved: str | None = None
    why: str | None = None
    owner_words: tuple[str, ...] = ()
    aliases = _alias_owners(scene)
    # "Taro and Hanako's X", "Taro's and Hanako's X", "mine and Taro's": a group, if declared
    if scene.group_labels:
        m = re.search(r"(?<![\w'])([^\W\d_]+)(?:'s?)?\s+(?:and|&)\s+([^\W\d_]+)'s?(?![\w])", words)
        if m:
            pair = [
                speaker
                if w in ("my", "mine", "me")
                else _match_owner_token(w, scene.owners, aliases)
                for w in (m.group(1), m.group(2))
            ]
            said = f"{m.group(1)} and {m.group(2)}'s"
            if None not in pair and len(set(pair)) == 2:
                label = scene.group_label([p for p in pair if p is not None])
                if label in scene.group_labels:
                    owner, owner_words = label, (label,)
                else:  # two owners who are no group of this scene: ask, never guess
                    unresolved = said
                    why = f"{_whose(label, capital=True)} are not a group here."
                words = words[: m.start()] + " " * (m.end() - m.start()) + words[m.end() :]
            elif speaker not in scene.owners and {m.group(1), m.group(2)} & {"my", "mine", "me"}:
                unresolved, why = said, "I don't know who is speaking."
                words = words[: m.start()] + " " * (m.end() - m.start()) + words[m.end() :]
    # A relation word with a possessive: "my father's", "dad's", "私の父の", "Hanako's brother's"
    if owner is None and unresolved is None:
        owner, unresolved, why, words = _relation_reference(scene, speaker, words, aliases)
    # An alias: "Dad's mug", "my Dad's mug" (Dad an alias of Taro), "太郎のマグ"
    for phrase, alias_owner in sorted(aliases.items(), key=lambda kv: -len(kv[0])):
        if owner is not None or unresolved is not None:
            break
        tail = r"(?:'s?|の)(?![\w])" if phrase.isascii() else "(?:の)?"
        found = re.search(rf"(?:\b(?:my|the)\s+)?(?<![\w']){re.escape(phrase)}{tail}", words)
        if found:
            owner = alias_owner
            words = (
                words[: found.start()] + " " * (found.end() - found.start()) + words[found.end() :]
            )
    if owner is None and unresolved is None:
        for m in re.finditer(r"([^\W\d_]+)'s?(?![\w])", words):
            if m.group(0).endswith("'") or m.group(0).endswith("'s"):
                who = _match_owner_token(m.group(1), scene.owners)
                if who is not None:
                    owner = who
                    break
    if owner is None and unresolved is None:
        for token in words.split():  # "Taros glasses": a name with a bare possessive s
            if len(token) > 3 and token.endswith("s") and token not in terms:
                who = _match_owner_token(token[:-1], scene.owners)
                if who is not None and _fold(who) == token[:-1]:
                    owner = who
                    break
    if owner is None and unresolved is None and re.search(r"\b(?:our|ours)\b", words):
        theirs = [g for g in scene.group_labels if speaker in scene.members(g)]
        if theirs:  # "our X": the speaker's groups
            owner, owner_words = theirs[0], tuple(theirs)
    if owner is None and unresolved is None and _SHARED_WORDS.search(words):
        owner = SHARED
    if owner is None and unresolved is None and _FIRST_PERSON.search(words):
        owner = speaker if speaker in scene.owners else None
        if owner is None:
            unresolved, why = "my", "I don't know who is speaking."
    class_words, words = _find_phrases(words, list(terms))
    classes = tuple(dict.fromkeys(c for w in class_words for c in terms[w]))
    colors = tuple(c for c in COLORS if re.search(rf"\b{c}\b", words))
    unknown: list[str] = []
    if not classes:
        from actowl.language.rules import STOPWORDS

        skip = STOPWORDS | _COMMAND_WORDS | set(COLORS) | {_fold(o) for o in scene.owners}
        skip |= {w for phrase in aliases for w in phrase.split()}
        for token in re.findall(r"[^\W\d_]+(?:'s)?", words):
            bare = token.removesuffix("'s")
            if bare not in skip and not _is_relation_word(bare) and len(bare) > 2:
                unknown.append(bare)
    if owner is not None and not owner_words and owner != SHARED:
        owner_words = words_including(scene, owner)
    return Reference(
        unknown_words=tuple(unknown),
        owner_words=owner_words,
        owner=owner,
        owner_unresolved=unresolved,
        owner_unresolved_why=why,
        classes=classes,
        class_words=tuple(class_words),
        colors=colors,
        places=tuple(places_by_phrase[p] for p in places),
    )


# ------------------------------------------------------------------------------------------
# Scoring
# ------------------------------------------------------------------------------------------
def _distance(obj: SceneObject, x: float, y: float) -> float:
    return math.hypot(obj.x - x, obj.y - y)


def _in_place(scene: Scene, obj: SceneObject, place: str) -> bool:
    kind, _, name = place.partition(":")
    if kind == "area":
        area = scene.area_of(obj)
        return area is not None and area.name == name
    for item in scene.furniture:
        if item.name == name:
            return _distance(obj, item.x, item.y) <= FURNITURE_DISTANCE
    return False


def probabilities_of(belief: Any) -> dict[str, float]:
    """Label probabilities of a Belief, or of a mapping that already is them."""
    return dict(getattr(belief, "probabilities", belief) or {})


def score_objects(
    scene: Scene, beliefs: Mapping[str, Any], ref: Reference, among: Sequence[str] | None = None
) -> dict[str, float]:
    """Unnormalised score of every object (or of ``among``) for a reference."""
    ids = list(among) if among is not None else scene.object_ids
    scores: dict[str, float] = {}
    for oid in ids:
        obj = scene.object(oid)
        s = 1.0
        if ref.owner is not None:
            s *= ref.matches(probabilities_of(beliefs.get(oid)))
        if ref.classes and obj.class_ not in ref.classes:
            s = 0.0
        if ref.colors:
            if obj.color is None:
                s *= COLOR_UNKNOWN
            elif obj.color not in ref.colors:
                s *= COLOR_MISMATCH
        if ref.places and not any(_in_place(scene, obj, p) for p in ref.places):
            s = 0.0
        scores[oid] = s
    return scores


def _phrase(cls: str) -> str:
    return str(_table().phrase(cls))


def describe(scene: Scene, obj: SceneObject, *, place: str = "area") -> str:
    """ "the red cup in the bedroom" / "the blue cup by the sofa" (no coordinates)."""
    words = ["the"]
    if obj.color:
        words.append(obj.color)
    words.append(_phrase(obj.class_))
    text = " ".join(words)
    area = scene.area_of(obj)
    near = None
    for item in scene.furniture:
        d = _distance(obj, item.x, item.y)
        if d <= FURNITURE_DISTANCE and (near is None or d < near[1]):
            near = (item, d)
    by = "" if near is None else plain_place(near[0].name)
    in_ = "" if area is None else plain_place(area.name)
    if place == "furniture" and by:
        return f"{text} by the {by}"
    if in_:
        return f"{text} in the {in_}"
    if by:
        return f"{text} by the {by}"
    return text


def clarification_question(scene: Scene, object_ids: Sequence[str]) -> str:
    """ "Do you mean the red cup in the bedroom or the blue cup by the sofa?"."""
    objs = [scene.object(o) for o in object_ids]
    texts = [describe(scene, o) for o in objs]
    if len(set(texts)) < len(texts):
        texts = [describe(scene, o, place="furniture") for o in objs]
    if len(set(texts)) < len(texts):
        texts = [f"{t} ({o.id})" for t, o in zip(texts, objs)]
    if len(texts) == 1:
        return f"Do you mean {texts[0]}?"
    return "Do you mean " + ", ".join(texts[:-1]) + f" or {texts[-1]}?"


def resolve_instruction(
    scene: Scene,
    beliefs: Mapping[str, Any],
    speaker: str | None,
    text: str,
    *,
    threshold: float = DEFAULT_THRESHOLD,
    among: Sequence[str] | None = None,
) -> Resolution:
    """The object an instruction means, its probability and the runner-up.

    Parameters
    ----------
    scene : Scene
    beliefs : mapping of object id -> Belief (or -> {label: probability})
        The learner's ownership (``Learner.ownership()``).
    speaker : str or None
        Who gives the instruction ("my" refers to them).
    text : str
        The instruction, e.g. "bring me my red cup".
    threshold : float
        Best probability below which a clarification is returned instead of an object.
    among : sequence of str, optional
        Restrict the candidates (used by :func:`clarify`).

    Returns
    -------
    Resolution
    """
    ref = parse_instruction(scene, speaker, text)
    if ref.owner_unresolved is not None:
        why = f"{ref.owner_unresolved_why} " if ref.owner_unresolved_why else ""
        return Resolution(
            None,
            0.0,
            (),
            f'{why}Whose do you mean by "{ref.owner_unresolved}"?',
            ref,
            text=text,
        )
    if ref.unknown_words and among is None:
        what = " ".join(ref.colors + ref.unknown_words[-1:])
        return Resolution(
            None,
            0.0,
            (),
            f"I cannot find {indefinite(what)} here. Which object do you mean?",
            ref,
            text=text,
        )
    scores = score_objects(scene, beliefs, ref, among)
    total = sum(scores.values())
    if total > 0.0 and ref.owner is not None:
        owner_match = max(
            ref.matches(probabilities_of(beliefs.get(o))) for o, s in scores.items() if s > 0
        )
        if owner_match < MIN_OWNER_MATCH:
            whose = "shared" if ref.owner == SHARED else f"{_whose(ref.owner)}'s"
            what = " ".join(ref.class_words) or "object"
            named = [o for o in sorted(scores, key=lambda o: -scores[o]) if scores[o] > 0]
            named = named[:MAX_CLARIFY_OPTIONS]
            return Resolution(
                None,
                scores[named[0]] / total,  # the best share, as in every case (Resolution)
                tuple(Candidate(o, scores[o] / total, _owner_p(ref, beliefs, o)) for o in named),
                f"I don't know of {indefinite(what)} that {'are' if is_plural(what) else 'is'} "
                f"{whose}. " + clarification_question(scene, named),
                ref,
                tuple(named),
                text,
            )
    if total <= 0.0:
        what = " ".join(ref.colors + ref.class_words) or "object"
        whose = (
            ""
            if ref.owner is None
            else ("shared " if ref.owner == SHARED else f"{_whose(ref.owner)}'s ")
        )
        return Resolution(
            None,
            0.0,
            (),
            f"I cannot find {whose}{what} here. Which object do you mean?",
            ref,
            text=text,
        )
    ranked = sorted(
        (Candidate(o, s / total, _owner_p(ref, beliefs, o)) for o, s in scores.items() if s > 0.0),
        key=lambda c: (-c.probability, scene.index_of(c.object_id)),
    )
    best = ranked[0]
    others = tuple(c for c in ranked[1:] if c.probability >= MIN_ALTERNATIVE)[:MAX_ALTERNATIVES]
    if best.probability >= threshold:
        return Resolution(best.object_id, best.probability, others, None, ref, text=text,
                          owner_probability=best.owner_probability)  # fmt: skip
    options = [c.object_id for c in ranked if c.probability >= MIN_ALTERNATIVE][
        :MAX_CLARIFY_OPTIONS
    ]
    if len(options) < 2:
        options = [c.object_id for c in ranked[:2]]
    listed = tuple(c for c in ranked if c.probability >= MIN_ALTERNATIVE)[: MAX_ALTERNATIVES + 1]
    return Resolution(
        None,
        best.probability,
        listed,
        clarification_question(scene, options),
        ref,
        tuple(options),
        text,
    )


def _owner_p(ref: Reference, beliefs: Mapping[str, Any], object_id: str) -> float | None:
    """P(the object is the named owner's), None when the instruction names nobody."""
    if ref.owner is None:
        return None
    return ref.matches(probabilities_of(beliefs.get(object_id)))


def _whose(owner: str, capital: bool = False) -> str:
    """How a message names an owner or a group ("taro+hanako" → "taro and hanako")."""
    return " and ".join(p.capitalize() if capital else p for p in owner.split("+"))


def clarify(
    scene: Scene,
    beliefs: Mapping[str, Any],
    speaker: str | None,
    previous: Resolution,
    answer: str,
    *,
    threshold: float = DEFAULT_THRESHOLD,
) -> Resolution:
    """Read the answer to a clarification ("the red one", "the one in the bedroom", "the first").

    The instruction and the answer are read together, over the candidates of ``previous``;
    an ordinal ("the first", "the second one", "the latter") picks from the objects named in
    the clarification question, in order.
    """
    among = [c.object_id for c in previous.alternatives] or None
    if previous.options:
        words = _words(answer).split()
        for word in words:
            if word in _ORDINALS and _ORDINALS[word] < len(previous.options):
                chosen = previous.options[_ORDINALS[word]]
                if word == "latter":
                    chosen = previous.options[-1]
                return Resolution(chosen, 1.0, (), None, previous.reference, text=answer,
                                  owner_probability=_owner_p(previous.reference, beliefs, chosen))  # fmt: skip
        if "last" in words:
            chosen = previous.options[-1]
            return Resolution(chosen, 1.0, (), None, previous.reference, text=answer,
                              owner_probability=_owner_p(previous.reference, beliefs, chosen))  # fmt: skip
    return resolve_instruction(
        scene, beliefs, speaker, f"{previous.text} {answer}", threshold=threshold, among=among
    )
