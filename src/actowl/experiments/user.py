"""Simulated users: people who answer "whose is this?" from the scene's ground truth.

A :class:`SimulatedUser` picks a responder at random for every question (uniform over the
owners) and answers the way people do: the owner says "mine" or "I use it", anyone else names
the owner ("It's Taro's", "That belongs to Hanako") or, when the scene's ``relations`` give a
word for the owner from the responder, uses it ("it's my father's"); shared objects get
"we all use it". An object owned by a group (docs/groups.md) gets a group phrasing: a member
says "Hanako and I share it", "it's mine and Hanako's" or, when exactly one declared group
contains them, "it's ours"; anyone else says "it's Taro's and Hanako's". Noise is optional:
typos in the owner's name, a wrong owner, "I don't know".

Every answer takes the same random draws in the same order, so :meth:`SimulatedUser.answer`
(free text) and :meth:`SimulatedUser.structured` (a label) give the same noise for the same
generator state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from actowl.language.base import UNKNOWN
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
    """

    text: str
    responder: str
    truth: str
    said: str = ""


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
    """

    def __init__(
        self,
        scene: Scene,
        rng: np.random.Generator,
        *,
        typo_rate: float = 0.0,
        wrong_answer_rate: float = 0.0,
        unknown_rate: float = 0.0,
    ):
        self.scene = scene
        self.rng = rng
        self.typo_rate = _check_rate(typo_rate, "typo_rate")
        self.wrong_answer_rate = _check_rate(wrong_answer_rate, "wrong_answer_rate")
        self.unknown_rate = _check_rate(unknown_rate, "unknown_rate")
        self._truth = scene.ground_truth()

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
        draw = _Draw(
            responder=responder,
            said=said,
            typo=bool(u_typo < self.typo_rate),
            typo_kind=typo_kind,
            typo_position=typo_position,
            use_relation=bool(u_relation < 0.5),
            phrase=phrase,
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
        return Utterance(self._text(draw, cls), draw.responder, truth, draw.said)

    def _text(self, draw: _Draw, cls: str) -> str:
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
        name = _display(said)
        if draw.typo:
            name = typo(name, draw.typo_kind, draw.typo_position)
        return NAME_PHRASES[draw.phrase % len(NAME_PHRASES)].format(name=name, cls=cls)

    def _ours_is_a_group(self, responder: str) -> bool:
        """Exactly one declared group contains the responder ("ours" is then that group)."""
        labels = self.scene.group_labels
        return sum(responder in self.scene.members(g) for g in labels) == 1

    def _group_text(self, draw: _Draw, label: str) -> str:
        members = list(self.scene.members(label))
        responder = draw.responder
        names = [_display(m) for m in members if m != responder]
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
