"""The language protocol: the three jobs the paper gives its LLM (Prompts 1-3), plus LLM-only.

Every backend (the offline ``rules`` default, an OpenAI-compatible server, ...) implements
:class:`LanguageBackend`. Whatever a backend does inside, what it returns is validated here:
an interpretation can never name anyone outside the owner list (and the group labels the
scene declares).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Protocol, runtime_checkable

from actowl.scenes.scene import SHARED, Scene

UNKNOWN = "unknown"
#: Below this confidence an understood owner is confirmed with the person ("So it's Mei's?")
#: before anything is stored. Every plain claim (0.95), relation (0.93), pronoun (0.9) and
#: hedged plain claim (0.81) is above it; a fallback name (0.6), a hedge on a story read from
#: one of its parts (0.95 x 0.9 x 0.85 = 0.73), a typo two letters off and a claim next to
#: "I don't know" are below. docs/language.md measures the definite-wrong rate either side.
CONFIRM_THRESHOLD = 0.75


@dataclass(frozen=True)
class Interpretation:
    """How an answer was understood.

    Attributes
    ----------
    owner : str
        An owner's name from the list, ``"shared"``, a group label the scene knows
        (``"taro+hanako"``), or ``"unknown"``.
    confidence : float
        In [0, 1]: how sure the backend is of ``owner``.
    reason : str
        A short trace of why (which rule fired, or "llm"), for logs and debugging.
    relation : str or None
        Set only with ``owner == "unknown"``: the answer names the owner through a relation
        nobody has declared ("my dad's"): the relation word as said (folded, ``"dad"``).
    relative_to : str or None
        Whose relation it is (an owner's name): the responder for "my dad's", Jiro for
        "Jiro's sister's". Set together with ``relation``.
    members : tuple of str
        Set only with ``owner == "unknown"``: two or more owners named together ("mine and
        Jiro's") who form no group the scene knows, in ``owners`` order. Such an answer is
        ownership by those people, never ``shared``.
    suggest : str or None
        An owner the person deferred to ("ask Mei", "Sota would know"): whom to ask next about
        this object. Never the responder; an answer that only defers is ``unknown``.
    """

    owner: str
    confidence: float
    reason: str = ""
    relation: str | None = None
    relative_to: str | None = None
    members: tuple[str, ...] = ()
    suggest: str | None = None

    @property
    def confirm(self) -> bool:
        """Whether to ask "So it's X's?" before storing: an owner below the threshold."""
        return self.owner != UNKNOWN and self.confidence < CONFIRM_THRESHOLD

    @property
    def unresolved_relation(self) -> bool:
        """The answer names someone through a relation the scene does not declare."""
        return self.relation is not None and self.relative_to is not None

    def to_json(self) -> dict[str, object]:
        out: dict[str, object] = {
            "owner": self.owner,
            "confidence": round(float(self.confidence), 4),
        }
        if self.unresolved_relation:
            out["relation"] = self.relation
            out["relative_to"] = self.relative_to
        if self.members:
            out["members"] = list(self.members)
        if self.suggest is not None:
            out["suggest"] = self.suggest
        if self.confirm:
            out["confirm"] = True
        return out


@dataclass(frozen=True)
class SceneContext:
    """What a question generator may use: the scene and the owners known so far.

    Attributes
    ----------
    scene : Scene
    known_owners : mapping of object id -> owner name or ``"shared"``
        Answers (and pre-classified shared objects) so far.
    """

    scene: Scene
    known_owners: Mapping[str, str] = field(default_factory=dict)


@runtime_checkable
class LanguageBackend(Protocol):
    """The protocol every language backend implements."""

    name: str

    def classify(self, classes: Sequence[str], environment: str) -> dict[str, float]:
        """Prompt 1: P(owned) for every class name, for this environment."""
        ...

    def question(self, target: str, context: SceneContext) -> str:
        """Prompt 2: a short natural question about object ``target`` (an id); no coordinates."""
        ...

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
        """Prompt 3: map a free-text answer to an owner, ``shared``, a group or ``unknown``.

        ``groups`` are the group labels the scene knows (:attr:`Scene.group_labels`, e.g.
        ``"taro+hanako"``); the result may be one of them, never another set of owners.
        Callers that know no groups leave it out. ``aliases`` (:attr:`Scene.aliases`) maps
        an owner to other names for them ("Dad", "太郎"); the result is always the owner's
        name, never an alias.
        """
        ...

    def predict_all(self, scene: Scene, answers: Mapping[str, str]) -> dict[str, str]:
        """LLM-only baseline: every object's owner (or ``shared``) from the list and answers."""
        ...


def group_members(label: str) -> tuple[str, ...]:
    """The owners a group label names (``"taro+hanako"`` → ``("taro", "hanako")``)."""
    return tuple(p.strip() for p in str(label).split("+") if p.strip())


def _owner_named(
    name: str, owners: Sequence[str], aliases: Mapping[str, Sequence[str]] | None
) -> str | None:
    """The owner ``name`` is (their name or one of their aliases, ignoring case), else None."""
    key = str(name).strip().casefold()
    for owner in owners:
        if owner.casefold() == key:
            return owner
    for owner, names in (aliases or {}).items():
        if owner in owners and any(str(a).strip().casefold() == key for a in names):
            return owner
    return None


def _checked_extras(
    result: Interpretation, owners: Sequence[str], aliases: Mapping[str, Sequence[str]] | None
) -> Interpretation:
    """An ``unknown`` keeps its relation and members only if they name owners of the list."""
    relation, relative_to = result.relation, result.relative_to
    if relation is not None or relative_to is not None:
        who = _owner_named(relative_to, owners, aliases) if relative_to is not None else None
        word = str(relation or "").strip().casefold()
        ok = who is not None and 0 < len(word) <= 40 and "\n" not in word
        relation, relative_to = (word, who) if ok else (None, None)
    members: tuple[str, ...] = ()
    if result.members:
        named = {_owner_named(m, owners, aliases) for m in result.members}
        if None not in named and 2 <= len(named) < len(owners):
            members = tuple(o for o in owners if o in named)
    if (relation, relative_to, members) == (result.relation, result.relative_to, result.members):
        return result
    return Interpretation(UNKNOWN, 0.0, result.reason, relation, relative_to, members)


def validate_interpretation(
    result: Interpretation,
    owners: Sequence[str],
    groups: Sequence[str] = (),
    aliases: Mapping[str, Sequence[str]] | None = None,
) -> Interpretation:
    """Force an interpretation into the vocabulary: anything else becomes ``unknown``.

    The vocabulary is ``owners``, ``shared``, ``unknown`` and the group labels ``groups``. A
    group may come back with its members in any order or case (``"Hanako+taro"``); it is
    returned as the label given in ``groups``. An owner's alias (``aliases``) is returned as
    the owner's name. Any other set of owners is ``unknown``. Only an ``unknown`` carries a
    relation or members, and only ones naming owners of the list. A ``suggest`` is kept only
    if it names an owner of the list (returned as the owner's name).
    """
    suggest = result.suggest
    checked = _validated(replace(result, suggest=None), owners, groups, aliases)
    if suggest is not None:
        who = _owner_named(str(suggest), owners, aliases)
        if who is not None:
            checked = replace(checked, suggest=who)
    return checked


def _validated(
    result: Interpretation,
    owners: Sequence[str],
    groups: Sequence[str],
    aliases: Mapping[str, Sequence[str]] | None,
) -> Interpretation:
    if result.owner == UNKNOWN:
        return _checked_extras(result, owners, aliases)
    if result.relation is not None or result.relative_to is not None or result.members:
        result = Interpretation(result.owner, result.confidence, result.reason)
    if result.owner == SHARED:
        return result
    if result.owner in owners or result.owner in groups:
        return result
    named = _owner_named(result.owner, owners, aliases)
    if named is not None:
        return Interpretation(named, result.confidence, result.reason)
    if "+" in result.owner:
        found = [_owner_named(m, owners, aliases) for m in group_members(result.owner)]
        members = {m for m in found if m is not None}
        wanted = {m.lower() for m in group_members(result.owner)}
        for label in groups:
            declared = {m.lower() for m in group_members(label)}
            if declared in (wanted, {m.lower() for m in members}):
                return Interpretation(label, result.confidence, result.reason)
        if len(members) == len(found) and members == set(owners) and len(members) > 1:
            return Interpretation(SHARED, result.confidence, result.reason)
        reason = f"not a declared group: {result.owner!r}"
        if len(members) < len(found):
            return Interpretation(UNKNOWN, 0.0, reason)
        together = Interpretation(UNKNOWN, 0.0, reason, members=tuple(members))
        return _checked_extras(together, owners, aliases)
    return Interpretation(UNKNOWN, 0.0, f"not an owner: {result.owner!r}")
