"""Who the owners are as a prior on what they own: P(owner | class, profiles) (docs/profiles.md).

A scene may give each owner a profile (:class:`~actowl.scenes.scene.Profile`: free text, a
role, an age group, interests), and people may tell one ("Taro is a student",
:func:`parse_statement`). This module turns the profiles into the per-object owner prior the
learner takes as a soft pseudo-answer (:meth:`~actowl.engine.learner.Learner.set_profile_prior`):

* the rules backend's prior (:func:`rules_prior`) from the shipped commonsense table
  ``data/profile_table.yaml`` (:class:`ProfileTable`): every tag of an owner multiplies the
  likelihood ratio of each class it lists; P(u | c) ∝ Π_t ratio(t, c). Tags come from the
  structured fields and from the free text's words (a role's name or synonym); with the
  ``embeddings`` extra installed, a free text that names no tag is placed at its nearest role
  by sentence embedding (:func:`nearest_role`);
* the OpenAI-compatible backend's prior (:func:`llm_prior`): one prompt per scene, the reply
  a JSON object validated strictly (every class, every owner, finite probabilities); a class
  the reply misses or gets wrong takes the rules prior, and a failed call the rules prior
  whole (the same fallbacks as the other prompts).

Every prior is a mapping class -> {owner: probability} over the scene's classes for which
the profiles say something; a class whose owners all come out equal is left out (it carries
no information). :func:`object_prior` spreads it over the objects. The rules prior is cached
per (class, profile), so a building's thousand objects cost one look-up per class.
"""

from __future__ import annotations

import json
import logging
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cache, lru_cache
from importlib import resources
from typing import Any

import yaml

from actowl.scenes.scene import AGE_GROUPS, MAX_PROFILE_TAG, Profile, Scene

log = logging.getLogger(__name__)

#: A class -> {owner: P(owner | class, profiles)} prior.
Prior = dict[str, dict[str, float]]
#: The largest likelihood ratio a table may give (and its inverse the smallest).
MAX_RATIO = 100.0
#: The cosine similarity a free text needs to its nearest role to take it (sentence embeddings).
ROLE_SIMILARITY = 0.5
#: Two owners' probabilities closer than this are equal (a class that tells them apart by
#: less says nothing).
EQUAL = 1e-9


def _fold(text: str) -> str:
    return " ".join(re.sub(r"[^\w\s]", " ", str(text).lower()).split())


#: Japanese script (kana, kanji): a word in it is found inside a text without spaces.
_JAPANESE = re.compile(r"[\u3040-\u30ff\u3400-\u9fff]")


@dataclass(frozen=True, eq=False)  # hashed by identity: the cache keys on it
class ProfileTable:
    """Tags (roles, age groups, interests) with the class ratios they imply and their words."""

    ratios: Mapping[tuple[str, str], Mapping[str, float]]
    synonyms: Mapping[str, str]
    #: an interest's words (its name and synonyms) -> the interest
    interest_words: Mapping[str, str] = field(default_factory=dict)

    @classmethod
    def from_data(cls, data: Any) -> ProfileTable:
        """A table from its YAML data; raises ValueError naming the first problem."""
        if not isinstance(data, Mapping):
            raise ValueError("profile table: must be a mapping")
        ratios: dict[tuple[str, str], dict[str, float]] = {}
        synonyms: dict[str, str] = {}
        interest_words: dict[str, str] = {}
        for kind in ("roles", "age_groups", "interests"):
            section = data.get(kind, {})
            if not isinstance(section, Mapping):
                raise ValueError(f"profile table: {kind} must be a mapping")
            for tag, entry in section.items():
                name = _fold(tag)
                if not isinstance(entry, Mapping) or not isinstance(entry.get("classes"), Mapping):
                    raise ValueError(f"profile table: {kind}.{tag} needs a classes mapping")
                row: dict[str, float] = {}
                for c, r in entry["classes"].items():
                    value = float(r)
                    if not (math.isfinite(value) and 1 / MAX_RATIO <= value <= MAX_RATIO):
                        raise ValueError(
                            f"profile table: {kind}.{tag}.{c}: ratio must be in "
                            f"[{1 / MAX_RATIO:g}, {MAX_RATIO:g}]"
                        )
                    row[_fold(c)] = value
                ratios[(kind, name)] = row
                words = {"roles": synonyms, "interests": interest_words}.get(kind)
                if words is not None:
                    for word in (tag, *entry.get("synonyms", ())):
                        words[_fold(word)] = name
        return cls(ratios, synonyms, interest_words)

    def role_of(self, text: str) -> str | None:
        """The table's role a role text or a free text names (its name or a synonym, the
        longest found; a Japanese one anywhere in the text, "夜勤の看護師"), else None."""
        folded = f" {_fold(text)} "
        found = [
            w for w in self.synonyms if f" {w} " in folded or (_JAPANESE.search(w) and w in folded)
        ]
        if not found:
            return None
        return self.synonyms[max(found, key=lambda w: (len(w), w))]

    def tags(self, profile: Profile) -> tuple[tuple[str, str], ...]:
        """The table tags a profile carries: its role (or the role its text names), its age
        group and its interests, those the table knows."""
        out: list[tuple[str, str]] = []
        role = self.role_of(profile.role) if profile.role else None
        if role is None and profile.text:
            role = self.role_of(profile.text)
            if role is None:
                role = nearest_role(profile.text, self)
        if role is not None:
            out.append(("roles", role))
        if profile.age_group:
            out.append(("age_groups", profile.age_group))
        for interest in profile.interests:
            word = _fold(interest)
            out.append(("interests", self.interest_words.get(word, word)))
        return tuple(t for t in out if t in self.ratios)

    def ratio(self, cls_: str, profile: Profile) -> float:
        """Π over the profile's tags of the ratio each gives the class (1: says nothing)."""
        return _ratio(self, _fold(cls_), profile)


@lru_cache(maxsize=65536)
def _ratio(table: ProfileTable, cls_key: str, profile: Profile) -> float:
    """The cache per (class, profile): one product per pair, however many objects."""
    value = 1.0
    for tag in table.tags(profile):
        value *= table.ratios[tag].get(cls_key, 1.0)
    return value


@cache
def default_table() -> ProfileTable:
    """The shipped table, ``data/profile_table.yaml``."""
    text = resources.files("actowl").joinpath("data/profile_table.yaml").read_text("utf-8")
    return ProfileTable.from_data(yaml.safe_load(text))


def nearest_role(text: str, table: ProfileTable) -> str | None:
    """The role a free text is nearest to by sentence embedding (cosine ≥ :data:`ROLE_SIMILARITY`),
    or None — always None without the ``embeddings`` extra and its model."""
    placer = _role_embedder(table)
    if placer is None:
        return None
    encoder, names, vectors = placer
    v = encoder.embed([text])[0]
    sims = vectors @ v
    best = int(sims.argmax())
    return names[best] if float(sims[best]) >= ROLE_SIMILARITY else None


_EMBEDDERS: dict[int, Any] = {}


def _role_embedder(table: ProfileTable) -> Any:
    key = id(table)
    if key not in _EMBEDDERS:
        from actowl.language import embedding

        model = embedding.find_model_dir() if embedding.embeddings_available() else None
        if model is None:
            _EMBEDDERS[key] = None
        else:
            encoder = embedding.MiniLM(model)
            names = sorted({n for (k, n) in table.ratios if k == "roles"})
            _EMBEDDERS[key] = (encoder, names, encoder.embed(names))
    return _EMBEDDERS[key]


def _normalised(scores: Mapping[str, float]) -> dict[str, float] | None:
    total = sum(scores.values())
    if not total > 0:
        return None
    p = {u: s / total for u, s in scores.items()}
    if max(p.values()) - min(p.values()) <= EQUAL:
        return None
    return p


def rules_prior(scene: Scene, table: ProfileTable | None = None) -> Prior:
    """P(owner | class, profiles) for every class of the scene the profiles say something about.

    An owner without a profile, or whose tags the table does not know, has ratio 1.
    """
    if not scene.profiles:
        return {}
    table = table or default_table()
    empty = Profile()
    out: Prior = {}
    for cls_ in scene.classes:
        key = _fold(cls_)
        scores = {u: _ratio(table, key, scene.profiles.get(u, empty)) for u in scene.owners}
        p = _normalised(scores)
        if p is not None:
            out[cls_] = p
    return out


def object_prior(
    scene: Scene, prior: Mapping[str, Mapping[str, float]]
) -> dict[str, dict[str, float]]:
    """The prior of every object whose class has one: object id -> {owner: probability}."""
    return {o.id: dict(prior[o.class_]) for o in scene.objects if o.class_ in prior}


def check_prior(prior: Any, scene: Scene) -> Prior:
    """A prior as it may enter the model: classes of the scene, every owner, probabilities
    finite in [0, 1] summing to 1 (within 1e-6); a class whose owners are all equal is dropped.

    Raises
    ------
    ValueError
        Naming the first problem.
    """
    if not isinstance(prior, Mapping):
        raise ValueError("profile prior: must map a class to {owner: probability}")
    classes, owners = set(scene.classes), list(scene.owners)
    out: Prior = {}
    for cls_, row in prior.items():
        if cls_ not in classes:
            raise ValueError(f"profile prior: {cls_!r} is no class of the scene")
        if not isinstance(row, Mapping) or set(row) != set(owners):
            raise ValueError(f"profile prior[{cls_}]: must give every owner a probability")
        values = {}
        for u in owners:
            v = row[u]
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise ValueError(f"profile prior[{cls_}][{u}]: must be a number")
            if not (math.isfinite(v) and 0.0 <= v <= 1.0):
                raise ValueError(f"profile prior[{cls_}][{u}]: must be in [0, 1]")
            values[u] = float(v)
        if abs(sum(values.values()) - 1.0) > 1e-6:
            raise ValueError(f"profile prior[{cls_}]: the probabilities must sum to 1")
        p = _normalised(values)
        if p is not None:
            out[cls_] = p
    return out


# -- the statement "Taro is a student" ------------------------------------------------------
_IS = re.compile(
    r"^\s*(?P<who>[^\s,.!?]+(?:\s[^\s,.!?]+)?)\s+is\s+(?:an?\s+)?(?P<what>[^.!?]+?)\s*[.!]?\s*$",
    re.I,
)
_LIKES = re.compile(
    r"^\s*(?P<who>[^\s,.!?]+(?:\s[^\s,.!?]+)?)\s+(?:likes|loves|enjoys|is into)\s+(?P<what>[^.!?]+?)\s*[.!]?\s*$",
    re.I,
)
#: Words of an age group in a statement ("Jiro is a kid", "Akiko is elderly").
AGE_WORDS = {
    "child": "child", "kid": "child", "boy": "child", "girl": "child", "little boy": "child",
    "little girl": "child", "teen": "teen", "teenager": "teen", "adult": "adult",
    "grown up": "adult", "senior": "senior", "elderly": "senior", "old man": "senior",
    "old woman": "senior", "retiree": "senior", "pensioner": "senior",
}  # fmt: skip
_NOT_PROFILE = re.compile(r"\b(mine|yours|his|hers|theirs|shared|'s|owner|it|this|that)\b", re.I)
#: Japanese words of an age group ("次郎は子供です").
AGE_WORDS_JA = {
    "子供": "child", "子ども": "child", "こども": "child", "男の子": "child", "女の子": "child",
    "小学生": "child", "幼児": "child", "中学生": "teen", "高校生": "teen", "十代": "teen",
    "大人": "adult", "おとな": "adult", "成人": "adult", "高齢者": "senior",
    "お年寄り": "senior", "老人": "senior", "おじいさん": "senior", "おばあさん": "senior",
}  # fmt: skip
_JA_WHO = r"^\s*(?P<who>[^\s、。！？!?]+?)(?:さん|くん|君|ちゃん|様|さま|先生|氏)?\s*"
_JA_END = r"\s*(?:です|だ|である)?\s*(?:よ|ね|よね)?\s*[。！!]?\s*$"
#: "花子は料理が好きです", "花子の趣味は料理です": an interest.
_JA_LIKES = (
    re.compile(_JA_WHO + r"は\s*(?P<what>[^\s、。！？!?]+?)\s*[がも]\s*(?:大好き|好き)" + _JA_END),
    re.compile(_JA_WHO + r"の趣味は\s*(?P<what>[^\s、。！？!?]+?)" + _JA_END),
)
#: "太郎は学生です", "次郎くんは子供だよ": a role or an age group.
_JA_IS = re.compile(_JA_WHO + r"は\s*(?P<what>[^\s、。！？!?]+?)" + _JA_END)


def _japanese_statement(
    text: str, scene: Scene, table: ProfileTable
) -> tuple[str, dict[str, Any]] | None:
    """A Japanese profile statement; only the table's words (a role, an age group, an
    interest) are taken, so "太郎は知らない" or "太郎は違う" is no statement."""
    from actowl.scenes.scene import owner_named

    for pattern, kind in ((_JA_LIKES[0], "likes"), (_JA_LIKES[1], "likes"), (_JA_IS, "is")):
        m = pattern.match(text)
        if m is None:
            continue
        who = owner_named(scene, m.group("who"))
        what = _fold(m.group("what"))
        if who is None:
            return None
        if kind == "likes":
            interest = table.interest_words.get(what)
            return (who, {"interests": [interest]}) if interest else None
        if what in AGE_WORDS_JA:
            return who, {"age_group": AGE_WORDS_JA[what]}
        role = table.synonyms.get(what)
        return (who, {"role": role}) if role else None
    return None


def parse_statement(
    text: str, scene: Scene, table: ProfileTable | None = None
) -> tuple[str, dict[str, Any]] | None:
    """A profile statement: (owner, profile fields it sets), or None when ``text`` is none.

    "Taro is a student" sets the role (folded), "Jiro is a child" the age group, "Hanako
    likes cooking" adds an interest; the owner is named by name or alias. In Japanese,
    "太郎は学生です", "次郎くんは子供だよ", "花子は料理が好きです" and "花子の趣味は料理です"
    do the same with the table's words (the role or interest stored under its table name,
    "student", "cooking"); a Japanese word the table does not know is no statement. Anything else —
    an answer ("it's Taro's", "Taro is the owner"), a name that is no owner, a role longer
    than :data:`~actowl.scenes.scene.MAX_PROFILE_TAG` — is None.
    """
    from actowl.scenes.scene import owner_named

    if len(text) > 200:
        return None
    if _JAPANESE.search(text):
        return _japanese_statement(text, scene, table or default_table())
    for pattern, kind in ((_IS, "is"), (_LIKES, "likes")):
        m = pattern.match(text)
        if m is None:
            continue
        who = owner_named(scene, m.group("who").strip())
        what = _fold(m.group("what"))
        if who is None or not what or len(what) > MAX_PROFILE_TAG or _NOT_PROFILE.search(what):
            return None
        if kind == "likes":
            return who, {"interests": [what]}
        if what in AGE_WORDS:
            return who, {"age_group": AGE_WORDS[what]}
        if what in AGE_GROUPS:
            return who, {"age_group": what}
        return who, {"role": what}
    return None


def updated_profile(profile: Profile | None, fields: Mapping[str, Any]) -> Profile:
    """``profile`` with a statement's fields set (an interest added, not replacing)."""
    data = (profile or Profile()).model_dump()
    for key, value in fields.items():
        if key == "interests":
            data["interests"] = list(dict.fromkeys([*data.get("interests", ()), *value]))
        else:
            data[key] = value
    return Profile.model_validate(data)


def with_profile(scene: Scene, who: str, fields: Mapping[str, Any]) -> Scene:
    """The scene with ``who``'s profile updated by a statement's fields."""
    from actowl.scenes.scene import scene_from_data

    data = scene.to_dict()
    profiles = dict(data.get("profiles", {}))
    profiles[who] = updated_profile(scene.profiles.get(who), fields).model_dump()
    return scene_from_data({**data, "profiles": profiles})


# -- the OpenAI-compatible backend's prompt -------------------------------------------------
def prior_messages(scene: Scene) -> list[dict[str, str]]:
    """The chat messages asking for P(owner | class, profiles) as one JSON object."""
    people = []
    for u in scene.owners:
        p = scene.profiles.get(u)
        parts: list[str] = []
        if p is not None:
            parts = [p.text, f"role: {p.role}" if p.role else "",
                     f"age group: {p.age_group}" if p.age_group else "",
                     f"interests: {', '.join(p.interests)}" if p.interests else ""]  # fmt: skip
        people.append(f"- {u}: {'; '.join(x for x in parts if x) or 'nothing known'}")
    task = "\n".join(
        [
            f"People living or working here ({scene.environment}):",
            *people,
            "",
            f"Object classes seen: {json.dumps(scene.classes, ensure_ascii=False)}",
            "",
            "For each class, how likely does an object of that class belong to each person, "
            "judging only from who they are? Give probabilities over the people that sum to 1 "
            "for each class; give equal probabilities when who they are says nothing.",
            "Reply with one JSON object only, no other text: "
            '{"<class>": {"<person>": <probability>, ...}, ...}',
        ]
    )
    return [
        {"role": "system", "content": "You are a careful assistant for a service robot."},
        {"role": "user", "content": task},
    ]


def parse_prior_reply(reply: str, scene: Scene) -> tuple[Prior, list[str]]:
    """The classes a reply gives valid rows for, and the classes it misses or gets wrong.

    The reply must hold one JSON object (surrounding text and a code fence are ignored);
    each row is checked by :func:`check_prior`, rows near 1 (within 0.02) renormalised.
    """
    m = re.search(r"\{.*\}", reply, re.S)
    data: Any = None
    if m is not None:
        try:
            data = json.loads(m.group(0))
        except ValueError:
            data = None
    if not isinstance(data, Mapping):
        return {}, list(scene.classes)
    good: Prior = {}
    bad: list[str] = []
    for cls_ in scene.classes:
        row = data.get(cls_)
        try:
            if not isinstance(row, Mapping):
                raise ValueError("missing")
            total = sum(float(v) for v in row.values() if not isinstance(v, bool))
            if not abs(total - 1.0) <= 0.02:
                raise ValueError("does not sum to 1")
            fixed = {k: v / total if isinstance(v, int | float) else v for k, v in row.items()}
            good.update(check_prior({cls_: fixed}, scene))
        except (ValueError, TypeError):
            bad.append(cls_)
    return good, bad


def llm_prior(backend: Any, scene: Scene) -> Prior:
    """The OpenAI-compatible backend's prior: its reply where valid, the rules prior elsewhere.

    ``backend`` is an :class:`~actowl.language.openai_backend.OpenAIBackend` (its ``chat``
    never raises for a server failure, its ``_note_fallback`` counts and logs a fallback).
    """
    if not scene.profiles:
        return {}
    fallback = rules_prior(scene)
    result = backend.chat(prior_messages(scene), 64 + 24 * len(scene.classes) * len(scene.owners))
    if result.text is None:
        backend._note_fallback("profile prior", result.error or "no reply")
        return fallback
    good, bad = parse_prior_reply(result.text, scene)
    if bad:
        backend._note_fallback("profile prior", f"no valid row for {', '.join(bad[:5])}")
    return {c: row for c in scene.classes if (row := good.get(c, fallback.get(c))) is not None}


def prior_of(backend: Any, scene: Scene) -> Prior:
    """P(owner | class, profiles) from ``backend``: its own ``profile_prior`` when it has one
    (the OpenAI-compatible backend), else the rules prior; {} for a scene without profiles."""
    if not scene.profiles:
        return {}
    own = getattr(backend, "profile_prior", None)
    if callable(own):
        return check_prior(own(scene), scene)
    return rules_prior(scene)


def apply_profiles(learner: Any, backend: Any | None = None) -> Prior:
    """Give ``learner`` the owner prior of its scene's profiles (the backend's, else the
    rules'); returns the prior (class -> {owner: p}), {} when the scene has no profiles or
    the settings' ``profile_weight`` is 0 (nothing is computed then)."""
    scene = learner.scene
    if not scene.profiles or learner.config.profile_weight <= 0.0:
        return {}
    prior = prior_of(backend, scene)
    if prior:
        learner.set_profile_prior(object_prior(scene, prior))
    return prior
