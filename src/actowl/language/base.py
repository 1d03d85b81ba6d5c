"""The language protocol: the three jobs the paper gives its LLM (Prompts 1-3), plus LLM-only.

Every backend (the offline ``rules`` default, an OpenAI-compatible server, ...) implements
:class:`LanguageBackend`. Whatever a backend does inside, what it returns is validated here:
an interpretation can never name anyone outside the owner list.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from actowl.scene import SHARED, Scene

UNKNOWN = "unknown"


@dataclass(frozen=True)
class Interpretation:
    """How an answer was understood.

    Attributes
    ----------
    owner : str
        An owner's name from the list, ``"shared"``, or ``"unknown"``.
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
    ) -> Interpretation:
        """Prompt 3: map a free-text answer to an owner, ``shared`` or ``unknown``."""
        ...

    def predict_all(self, scene: Scene, answers: Mapping[str, str]) -> dict[str, str]:
        """LLM-only baseline: every object's owner (or ``shared``) from the list and answers."""
        ...


def validate_interpretation(result: Interpretation, owners: Sequence[str]) -> Interpretation:
    """Force an interpretation into the vocabulary: anything else becomes ``unknown``."""
    if result.owner == SHARED or result.owner == UNKNOWN:
        return result
    if result.owner in owners:
        return result
    for name in owners:
        if name.lower() == result.owner.strip().lower():
            return Interpretation(name, result.confidence, result.reason)
    return Interpretation(UNKNOWN, 0.0, f"not an owner: {result.owner!r}")
