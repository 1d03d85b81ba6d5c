"""The language protocol: the three jobs the paper gives its LLM (Prompts 1-3), plus LLM-only.

Every backend (the offline ``rules`` default, an OpenAI-compatible server, ...) implements
:class:`LanguageBackend`. Whatever a backend does inside, what it returns is validated here:
an interpretation can never name anyone outside the owner list (and the group labels the
scene declares).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from actowl.scenes.scene import SHARED, Scene

UNKNOWN = "unknown"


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
    """

    owner: str
    confidence: float
    reason: str = ""

    def to_json(self) -> dict[str, object]:
        return {"owner": self.owner, "confidence": round(float(self.confidence), 4)}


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
    ) -> Interpretation:
        """Prompt 3: map a free-text answer to an owner, ``shared``, a group or ``unknown``.

        ``groups`` are the group labels the scene knows (:attr:`Scene.group_labels`, e.g.
        ``"taro+hanako"``); the result may be one of them, never another set of owners.
        Callers that know no groups leave it out.
        """
        ...

    def predict_all(self, scene: Scene, answers: Mapping[str, str]) -> dict[str, str]:
        """LLM-only baseline: every object's owner (or ``shared``) from the list and answers."""
        ...


def group_members(label: str) -> tuple[str, ...]:
    """The owners a group label names (``"taro+hanako"`` → ``("taro", "hanako")``)."""
    return tuple(p.strip() for p in str(label).split("+") if p.strip())


def validate_interpretation(
    result: Interpretation, owners: Sequence[str], groups: Sequence[str] = ()
) -> Interpretation:
    """Force an interpretation into the vocabulary: anything else becomes ``unknown``.

    The vocabulary is ``owners``, ``shared``, ``unknown`` and the group labels ``groups``. A
    group may come back with its members in any order or case (``"Hanako+taro"``); it is
    returned as the label given in ``groups``. Any other set of owners is ``unknown``.
    """
    if result.owner == SHARED or result.owner == UNKNOWN:
        return result
    if result.owner in owners or result.owner in groups:
        return result
    for name in owners:
        if name.lower() == result.owner.strip().lower():
            return Interpretation(name, result.confidence, result.reason)
    if "+" in result.owner:
        wanted = {m.lower() for m in group_members(result.owner)}
        for label in groups:
            if {m.lower() for m in group_members(label)} == wanted:
                return Interpretation(label, result.confidence, result.reason)
        return Interpretation(UNKNOWN, 0.0, f"not a declared group: {result.owner!r}")
    return Interpretation(UNKNOWN, 0.0, f"not an owner: {result.owner!r}")
