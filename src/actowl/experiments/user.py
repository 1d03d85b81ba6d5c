"""Simulated users: people who answer "whose is this?" from the scene's ground truth.

A :class:`SimulatedUser` picks a responder at random for every question (uniform over the
owners) and answers the way people do: the owner says "mine" or "I use it", anyone else names
the owner ("It's Taro's", "That belongs to Hanako") or, when the scene's ``relations`` give a
word for the owner from the responder, uses it ("it's my father's"); shared objects get
"we all use it". An object owned by a group (docs/groups.md) gets a group phrasing: a member
says "Hanako and I share it", "it's mine and Hanako's" or, when exactly one declared group
contains them, "it's ours"; anyone else says "it's Taro's and Hanako's". Noise is optional:
typos in the owner's name, a wrong owner, "I don't know".

Three speech styles are optional too, each at its own rate (all 0 by default): a third-person
pronoun after the name ("Ask Taro, it's theirs."), an alias of the owner from the scene's
``aliases`` instead of the name ("It's Dad's."), and the whole answer in Japanese ("太郎のです。",
"みんなで使っています。", "私のです。"). Their draws come from a generator spawned from ``rng``
(which leaves ``rng``'s own stream untouched), so a run with the styles sees the same
responders and noise as one without, and with every rate 0 nothing changes at all.

Three more styles speak the ways the language layers read (docs/language.md), at their own
rates from a second spawned generator (so the first three styles are untouched by them): a
story (a correction, a contrast of use and ownership, a past owner, a hand-over: "It's Jiro's —
no wait, it's Taro's.", "Jiro gave it to Taro."), another language (German, French, Spanish,
Chinese or Korean: "Das gehört Taro.", "C'est à moi.", "是Taro的。"), and a deferral: someone
who does not own it says whom to ask ("Ask Taro.", "Frag Taro.", "问一下Taro。"), which tells
the owner nothing (``said`` is ``unknown``) but names them as :attr:`Utterance.suggest`.

Every answer takes the same random draws in the same order, so :meth:`SimulatedUser.answer`
(free text) and :meth:`SimulatedUser.structured` (a label) give the same noise for the same
generator state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from actowl.language.base import UNKNOWN
from actowl.language.rules import RELATION_SYNONYMS
from actowl.scenes.scene import SHARED, Scene, SceneError

#: Phrasings when the responder owns the object ({cls} is the class, lower case).
OWN_PHRASES: tuple[str, ...] = (
    "Mine.",
    "That's my {cls}.",
    "It's mine.",
    "I use it.",
    "That one is mine.",
    "It belongs to me.",
    "Oh, that's mine.",
)
#: Phrasings naming another owner ({name} is the owner's name, capitalised).
NAME_PHRASES: tuple[str, ...] = (
    "It's {name}'s.",
    "That belongs to {name}.",
    "{name} uses it.",
    "That's {name}'s {cls}.",
    "I think it's {name}'s.",
    "{name}'s.",
    "It's not mine, it's {name}'s.",
)
#: Phrasings through a relation word ({rel} is the responder's word for the owner).
RELATION_PHRASES: tuple[str, ...] = (
    "It's my {rel}'s.",
    "That belongs to my {rel}.",
    "My {rel} uses it.",
    "That's my {rel}'s {cls}.",
)
#: Phrasings for shared objects.
SHARED_PHRASES: tuple[str, ...] = (
    "We all use it.",
    "It's shared.",
    "Everyone uses it.",
    "That's ours.",
    "It's for everyone.",
    "Nobody's in particular, we share it.",
)
#: Group phrasings of a member ({others}: the other members, "Taro" or "Taro, Jiro").
MEMBER_PHRASES: tuple[str, ...] = (
    "{others} and I share it.",
    "It's mine and {others_poss}.",
    "It's ours.",
    "{others} and I use it.",
)
#: Group phrasings of anyone else ({all}: "Taro and Hanako", {all_poss}: "Taro's and Hanako's").
GROUP_PHRASES: tuple[str, ...] = (
    "It's {all_poss}.",
    "That belongs to {all}.",
    "{all} share it.",
    "{all_poss}.",
    "{all} use it together.",
)
#: Phrasings of "I don't know".
UNKNOWN_PHRASES: tuple[str, ...] = ("I don't know.", "No idea.", "Not sure, sorry.")
#: Deferrals to the owner ({name}) in the languages the rules read.
DEFER_PHRASES: tuple[str, ...] = (
    "Ask {name}.", "No idea, ask {name}.", "{name} would know.", "Frag {name}.",
    "Demande à {name}.", "Pregúntale a {name}.", "问一下{name}。", "{name}に聞いて。",
)  # fmt: skip
#: Stories whose last word is another owner ({name}); {other} is someone else ("I" for the
#: responder).
STORY_PHRASES: tuple[str, ...] = (
    "It's {other}'s — no wait, it's {name}'s.",
    "{other} uses it a lot, but it's {name}'s.",
    "It used to be {other}'s, but now it's {name}'s.",
    "{other} gave it to {name}.",
    "It's {name}'s, although {other} borrows it sometimes.",
)
#: Stories told by the owner ({other}: someone else).
OWN_STORY_PHRASES: tuple[str, ...] = (
    "It's {other}'s... no, actually it's mine.",
    "{other} uses it sometimes, but it's mine.",
    "{other} gave it to me.",
    "I bought it myself.",
)
#: Answers in other languages: own, another owner ({name}), shared, a group, unknown.
FOREIGN: tuple[dict[str, str], ...] = (
    {"own": "Das ist meins.", "name": "Das gehört {name}.", "shared": "Das gehört uns allen.",
     "group": "Das gehört {a} und {b}.", "unknown": "Keine Ahnung."},
    {"own": "C'est à moi.", "name": "C'est à {name}.", "shared": "C'est à tout le monde.",
     "group": "C'est à {a} et {b}.", "unknown": "Aucune idée."},
    {"own": "Es mío.", "name": "Es de {name}.", "shared": "Es de todos.",
     "group": "Es de {a} y {b}.", "unknown": "Ni idea."},
    {"own": "是我的。", "name": "是{name}的。", "shared": "是大家的。",
     "group": "是{a}和{b}的。", "unknown": "不知道。"},
    {"own": "제 거예요.", "name": "{name} 거예요.", "shared": "모두의 거예요.",
     "group": "{a}하고 {b} 거예요.", "unknown": "모르겠어요."},
)  # fmt: skip
#: Phrasings naming another owner, then pointing back with a pronoun ({name}).
PRONOUN_PHRASES: tuple[str, ...] = (
    "Ask {name}, it's theirs.",
    "{name} left it here, it's theirs.",
    "I got it for {name}, it's theirs now.",
    "{name}? Yes, that's theirs.",
)
#: Japanese phrasings, by what the answer says.
JA_OWN_PHRASES: tuple[str, ...] = (
    "私のです。",
    "僕のだよ。",
    "私が使っています。",
    "それは私のです。",
)
JA_NAME_PHRASES: tuple[str, ...] = (
    "{name}のです。",
    "{name}さんのだよ。",
    "それは{name}のです。",
    "{name}が使っています。",
)
JA_PRONOUN_PHRASES: tuple[str, ...] = ("{name}に聞いて、その人のだから。",)
JA_RELATION_PHRASES: tuple[str, ...] = ("{rel}のです。", "{rel}が使っています。")
JA_SHARED_PHRASES: tuple[str, ...] = ("みんなで使っています。", "共有です。", "家族のものです。")
JA_MEMBER_PHRASES: tuple[str, ...] = ("{others}と私のです。",)
JA_GROUP_PHRASES: tuple[str, ...] = ("{all}のです。",)
JA_UNKNOWN_PHRASES: tuple[str, ...] = ("わかりません。", "知らないです。")
#: Japanese words for the relations the simulated user speaks of in Japanese.
JA_RELATIONS: dict[str, str] = {
    "father": "父", "mother": "母", "brother": "兄", "sister": "姉", "son": "息子",
    "daughter": "娘", "husband": "夫", "wife": "妻", "grandfather": "祖父",
    "grandmother": "祖母", "senpai": "先輩", "supervisor": "先生",
}  # fmt: skip


@dataclass(frozen=True)
class Utterance:
    """One simulated answer.

    Attributes
    ----------
    text : str
        What the responder said.
    responder : str
        Who answered (one of the scene's owners).
    truth : str
        The object's true owner (or ``shared``).
    said : str
        What the text means: the owner it names, ``shared`` or ``unknown`` (differs from
        ``truth`` when the answer is wrong or "I don't know").
    suggest : str or None
        Whom the responder deferred to ("Ask Taro."), when they did.
    """

    text: str
    responder: str
    truth: str
    said: str = ""
    suggest: str | None = None


def typo(name: str, kind: int, position: int) -> str:
    """``name`` with one character swapped with the next (kind 0), dropped (1) or doubled (2).

    ``position`` is taken modulo the valid positions; names shorter than 2 characters are
    returned as they are.
    """
    if len(name) < 2:
        return name
    kind = kind % 3
    if kind == 0:
        i = position % (len(name) - 1)
        return name[:i] + name[i + 1] + name[i] + name[i + 2 :]
    i = position % len(name)
    if kind == 1:
        return name[:i] + name[i + 1 :]
    return name[: i + 1] + name[i] + name[i + 1 :]


def _display(name: str) -> str:
    return name[:1].upper() + name[1:] if name.islower() else name


def _join(items: list[str]) -> str:
    """ "A", "A and B", "A, B and C"."""
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _check_rate(value: float, what: str) -> float:
    rate = float(value)
    if not 0.0 <= rate <= 1.0:
        raise ValueError(f"{what} must be between 0 and 1, not {value!r}")
    return rate


@dataclass(frozen=True)
class _Draw:
    responder: str
    said: str
    typo: bool
    typo_kind: int
    typo_position: int
    use_relation: bool
    phrase: int
    pronoun: bool = False
    alias: bool = False
    japanese: bool = False
    alias_pick: int = 0
    story: bool = False
    foreign: bool = False
    defer: bool = False


class SimulatedUser:
    """A household (or lab) that answers questions from the scene's ground truth.

    Parameters
    ----------
    scene : Scene
        Its objects' ``owner`` fields are the ground truth.
    rng : numpy.random.Generator
        The only source of randomness.
    typo_rate : float
        Probability that a spoken owner name has one typo (swap, drop or double a character).
    wrong_answer_rate : float
        Probability that the answer names a wrong word (uniform over the other owners and
        ``shared``).
    unknown_rate : float
        Probability of "I don't know".
    pronoun_rate : float
        Probability that an answer naming another owner points back with a pronoun ("Ask
        Taro, it's theirs.").
    alias_rate : float
        Probability that another owner is named by one of their aliases (scene ``aliases``),
        when they have any.
    japanese_rate : float
        Probability that the answer is in Japanese.
    story_rate : float
        Probability that an answer naming an owner is told as a story (a correction, a
        contrast, a past owner, a hand-over).
    foreign_rate : float
        Probability that the answer is in German, French, Spanish, Chinese or Korean.
    defer_rate : float
        Probability that someone who is not the owner defers to the owner ("Ask Taro.").
    """

    def __init__(
        self,
        scene: Scene,
        rng: np.random.Generator,
        *,
        typo_rate: float = 0.0,
        wrong_answer_rate: float = 0.0,
        unknown_rate: float = 0.0,
        pronoun_rate: float = 0.0,
        alias_rate: float = 0.0,
        japanese_rate: float = 0.0,
        story_rate: float = 0.0,
        foreign_rate: float = 0.0,
        defer_rate: float = 0.0,
    ):
        self.scene = scene
        self.rng = rng
        self.typo_rate = _check_rate(typo_rate, "typo_rate")
        self.wrong_answer_rate = _check_rate(wrong_answer_rate, "wrong_answer_rate")
        self.unknown_rate = _check_rate(unknown_rate, "unknown_rate")
        self.pronoun_rate = _check_rate(pronoun_rate, "pronoun_rate")
        self.alias_rate = _check_rate(alias_rate, "alias_rate")
        self.japanese_rate = _check_rate(japanese_rate, "japanese_rate")
        self._truth = scene.ground_truth()
        styled = self.pronoun_rate > 0 or self.alias_rate > 0 or self.japanese_rate > 0
        self._style = rng.spawn(1)[0] if styled else None
        self.story_rate = _check_rate(story_rate, "story_rate")
        self.foreign_rate = _check_rate(foreign_rate, "foreign_rate")
        self.defer_rate = _check_rate(defer_rate, "defer_rate")
        told = self.story_rate > 0 or self.foreign_rate > 0 or self.defer_rate > 0
        self._told = rng.spawn(1)[0] if told else None

    def _draw(self, object_id: str, avoid: tuple[str, ...] = ()) -> tuple[str, _Draw]:
        """All random draws of one answer, always the same number and in the same order.

        ``avoid``: responders not to pick (a question asked again goes to another person),
        unless nobody else is left.
        """
        self.scene.index_of(object_id)
        truth = self._truth.get(object_id)
        if truth is None:
            raise SceneError([f"objects[{object_id}].owner: no ground truth to answer from"])
        owners = self.scene.owners
        words = self.scene.answer_words
        pool = [o for o in owners if o not in avoid] or list(owners)
        responder = pool[int(self.rng.integers(len(pool)))]
        u_unknown, u_wrong, u_typo, u_relation = self.rng.random(4)
        wrong_pick = int(self.rng.integers(max(len(words) - 1, 1)))
        typo_kind = int(self.rng.integers(3))
        typo_position = int(self.rng.integers(1 << 16))
        phrase = int(self.rng.integers(1 << 16))
        said = truth
        if u_unknown < self.unknown_rate:
            said = UNKNOWN
        elif u_wrong < self.wrong_answer_rate and len(words) > 1:
            others = [w for w in words if w != truth]
            said = others[wrong_pick % len(others)]
        style: dict[str, object] = {}
        if self._style is not None:
            u_pronoun, u_alias, u_japanese = self._style.random(3)
            style = {
                "pronoun": bool(u_pronoun < self.pronoun_rate),
                "alias": bool(u_alias < self.alias_rate),
                "japanese": bool(u_japanese < self.japanese_rate),
                "alias_pick": int(self._style.integers(1 << 16)),
            }
        if self._told is not None:
            u_story, u_foreign, u_defer = self._told.random(3)
            style["story"] = bool(u_story < self.story_rate)
            style["foreign"] = bool(u_foreign < self.foreign_rate)
            style["defer"] = bool(u_defer < self.defer_rate)
            if style["defer"] and said in (UNKNOWN, SHARED, responder, *self.scene.group_labels):
                style["defer"] = False  # only someone else defers, to one owner
            if style["defer"]:
                said = UNKNOWN
        draw = _Draw(
            responder=responder,
            said=said,
            typo=bool(u_typo < self.typo_rate),
            typo_kind=typo_kind,
            typo_position=typo_position,
            use_relation=bool(u_relation < 0.5),
            phrase=phrase,
            **style,  # type: ignore[arg-type]
        )
        return truth, draw

    def structured(self, object_id: str, avoid: tuple[str, ...] = ()) -> str:
        """The structured answer: the truth, a wrong owner, or ``unknown``, as noise says.

        Takes the same random draws as :meth:`answer`.

        Raises
        ------
        SceneError
            If the object has no ground truth (or does not exist).
        """
        _, draw = self._draw(object_id, avoid)
        return draw.said

    def answer(self, object_id: str, avoid: tuple[str, ...] = ()) -> Utterance:
        """A free-text answer about ``object_id`` from a randomly chosen responder.

        Raises
        ------
        SceneError
            If the object has no ground truth (or does not exist).
        """
        truth, draw = self._draw(object_id, avoid)
        cls = self.scene.object(object_id).class_.split("/")[0].strip().lower()
        if draw.defer:
            text = DEFER_PHRASES[draw.phrase % len(DEFER_PHRASES)].format(name=_display(truth))
            return Utterance(text, draw.responder, truth, draw.said, suggest=truth)
        if draw.foreign:
            return Utterance(self._foreign(draw), draw.responder, truth, draw.said)
        if draw.story:
            told = self._story_text(draw)
            if told is not None:
                return Utterance(told, draw.responder, truth, draw.said)
        return Utterance(self._text(draw, cls), draw.responder, truth, draw.said)

    def _other(self, draw: _Draw, *exclude: str) -> str | None:
        """Another owner, picked by the phrase draw (None when there is none)."""
        others = [o for o in self.scene.owners if o not in exclude]
        return others[(draw.phrase // 7) % len(others)] if others else None

    def _story_text(self, draw: _Draw) -> str | None:
        """A story whose last word is the owner (None for shared, groups and unknown)."""
        said, responder = draw.said, draw.responder
        if said in (UNKNOWN, SHARED) or said in self.scene.group_labels:
            return None
        if said == responder:
            other = self._other(draw, responder)
            if other is None:
                return None
            template = OWN_STORY_PHRASES[draw.phrase % len(OWN_STORY_PHRASES)]
            return template.format(other=_display(other))
        other = self._other(draw, said, responder) or self._other(draw, said)
        if other is None:
            return None
        template = STORY_PHRASES[draw.phrase % len(STORY_PHRASES)]
        other_name = "I" if other == responder else _display(other)
        return template.format(name=self._spoken(draw, said), other=other_name)

    def _foreign(self, draw: _Draw) -> str:
        """The answer in German, French, Spanish, Chinese or Korean (picked by the phrase)."""
        said, responder = draw.said, draw.responder
        lang = FOREIGN[draw.phrase % len(FOREIGN)]
        if said == UNKNOWN:
            return lang["unknown"]
        if said == SHARED:
            return lang["shared"]
        if said == responder:
            return lang["own"]
        if said in self.scene.group_labels:
            names = [_display(m) for m in self.scene.members(said)]
            return lang["group"].format(a=names[0], b=" ".join(names[1:]))
        return lang["name"].format(name=self._spoken(draw, said))

    def _spoken(self, draw: _Draw, owner: str, with_typo: bool = True) -> str:
        """How the responder says another owner's name: an alias at the alias rate, a typo."""
        name = _display(owner)
        names = self.scene.aliases.get(owner, ())
        if draw.alias and names:
            name = names[draw.alias_pick % len(names)]
        if with_typo and draw.typo and name.isascii():
            name = typo(name, draw.typo_kind, draw.typo_position)
        return name

    def _text(self, draw: _Draw, cls: str) -> str:
        if draw.japanese:
            return self._japanese(draw)
        said, responder = draw.said, draw.responder
        if said == UNKNOWN:
            return UNKNOWN_PHRASES[draw.phrase % len(UNKNOWN_PHRASES)]
        if said == SHARED:
            phrases = SHARED_PHRASES
            if self._ours_is_a_group(responder):  # "That's ours." would name their group
                phrases = tuple(p for p in SHARED_PHRASES if "ours" not in p)
            return phrases[draw.phrase % len(phrases)]
        if said in self.scene.group_labels:
            return self._group_text(draw, said)
        if said == responder:
            return OWN_PHRASES[draw.phrase % len(OWN_PHRASES)].format(cls=cls)
        relation = self._relation_word(responder, said)
        if relation is not None and draw.use_relation:
            template = RELATION_PHRASES[draw.phrase % len(RELATION_PHRASES)]
            return template.format(rel=relation, cls=cls)
        if self._style is not None:
            name = self._spoken(draw, said)
            if draw.pronoun:
                return PRONOUN_PHRASES[draw.phrase % len(PRONOUN_PHRASES)].format(name=name)
            return NAME_PHRASES[draw.phrase % len(NAME_PHRASES)].format(name=name, cls=cls)
        name = _display(said)
        if draw.typo:
            name = typo(name, draw.typo_kind, draw.typo_position)
        return NAME_PHRASES[draw.phrase % len(NAME_PHRASES)].format(name=name, cls=cls)

    def _japanese(self, draw: _Draw) -> str:
        """The answer in Japanese (names as the scene writes them, or an alias)."""
        said, responder, k = draw.said, draw.responder, draw.phrase

        def pick(phrases: tuple[str, ...]) -> str:
            return phrases[k % len(phrases)]

        if said == UNKNOWN:
            return pick(JA_UNKNOWN_PHRASES)
        if said == SHARED:
            return pick(JA_SHARED_PHRASES)
        if said in self.scene.group_labels:
            members = list(self.scene.members(said))

            def members_but(who: str) -> list[str]:
                return [m for m in members if m != who]

            names = [self._spoken(draw, m, i == 0) for i, m in enumerate(members_but(responder))]
            if responder in members:
                return pick(JA_MEMBER_PHRASES).format(others="と".join(names))
            return pick(JA_GROUP_PHRASES).format(all="と".join(names))
        if said == responder:
            return pick(JA_OWN_PHRASES)
        relation = self._relation_word(responder, said)
        if relation is not None and draw.use_relation:
            word = JA_RELATIONS.get(RELATION_SYNONYMS.get(relation.lower(), relation.lower()))
            if word is not None:
                return pick(JA_RELATION_PHRASES).format(rel=word)
        name = self._spoken(draw, said)
        if draw.pronoun:
            return pick(JA_PRONOUN_PHRASES).format(name=name)
        return pick(JA_NAME_PHRASES).format(name=name)

    def _ours_is_a_group(self, responder: str) -> bool:
        """Exactly one declared group contains the responder ("ours" is then that group)."""
        labels = self.scene.group_labels
        return sum(responder in self.scene.members(g) for g in labels) == 1

    def _group_text(self, draw: _Draw, label: str) -> str:
        members = list(self.scene.members(label))
        responder = draw.responder
        names = [_display(m) for m in members if m != responder]
        if self._style is not None:
            names = [self._spoken(draw, m, with_typo=False) for m in members if m != responder]
        if draw.typo and names:
            names[0] = typo(names[0], draw.typo_kind, draw.typo_position)
        if responder in members:
            phrases = [
                p
                for p in MEMBER_PHRASES
                if "ours" not in p or (len(members) >= 2 and self._ours_is_a_group(responder))
            ]
            template = phrases[draw.phrase % len(phrases)]
            return template.format(
                others=_join(names), others_poss=_join([f"{n}'s" for n in names])
            )
        template = GROUP_PHRASES[draw.phrase % len(GROUP_PHRASES)]
        if len(names) > 2:  # lists of three or more are read as a list of possessives
            template = GROUP_PHRASES[0]
        return template.format(all=_join(names), all_poss=_join([f"{n}'s" for n in names]))

    def _relation_word(self, responder: str, owner: str) -> str | None:
        for word, target in self.scene.relations.get(responder, {}).items():
            if target == owner:
                return word
        return None
